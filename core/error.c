/* error.c: names and classes of osdm_status, and the formatter that fills osdm_error. */
#include "error.h"

#include <stdarg.h>
#include <stdio.h>

const char *osdm_status_name(osdm_status s)
{
    switch (s) {
    case OSDM_OK: return "ok";
    case OSDM_ERR_INVALID_ARGUMENT: return "invalid_argument";
    case OSDM_ERR_OUT_OF_MEMORY: return "out_of_memory";
    case OSDM_ERR_UNSUPPORTED: return "unsupported";
    case OSDM_ERR_IO: return "io";
    case OSDM_ERR_PARSE: return "parse";
    case OSDM_ERR_LIMIT: return "limit";
    case OSDM_ERR_EMPTY_MESH: return "empty_mesh";
    case OSDM_ERR_FACE_SIZE: return "face_size";
    case OSDM_ERR_INDEX_RANGE: return "index_range";
    case OSDM_ERR_NONFINITE: return "nonfinite";
    case OSDM_ERR_DEGENERATE_FACE: return "degenerate_face";
    case OSDM_ERR_DUPLICATE_FACE: return "duplicate_face";
    case OSDM_ERR_NONMANIFOLD_EDGE: return "nonmanifold_edge";
    case OSDM_ERR_NONMANIFOLD_VERTEX: return "nonmanifold_vertex";
    case OSDM_ERR_NONORIENTABLE: return "nonorientable";
    case OSDM_ERR_TOPOLOGY: return "topology";
    case OSDM_ERR_VERSION: return "version";
    case OSDM_ERR_CHECKSUM: return "checksum";
    case OSDM_ERR_NUMERICAL: return "numerical";
    case OSDM_ERR_NOT_EVALUABLE: return "not_evaluable";
    }
    return "unknown";
}

int osdm_status_class(osdm_status s)
{
    if (s == OSDM_OK) return 0;
    if (s == OSDM_ERR_INVALID_ARGUMENT) return 1;
    if (s == OSDM_ERR_NUMERICAL || s == OSDM_ERR_NOT_EVALUABLE) return 3;
    return 2;
}

osdm_status osdm_fail(osdm_error *err, osdm_status s, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->status = s;
    }
    return s;
}
