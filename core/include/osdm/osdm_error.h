/* osdm_error.h: status codes and the error record every osdm_ call can fill.
 * No global state: the caller owns the osdm_error it passes (or passes NULL). */
#ifndef OSDM_ERROR_H
#define OSDM_ERROR_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum osdm_status {
    OSDM_OK = 0,
    /* usage */
    OSDM_ERR_INVALID_ARGUMENT = 1,  /* a NULL pointer, a negative size, an unknown option */
    OSDM_ERR_OUT_OF_MEMORY = 2,
    OSDM_ERR_UNSUPPORTED = 3,       /* input this build or this method cannot handle (an input error) */
    /* input */
    OSDM_ERR_IO = 10,               /* file cannot be opened or read (missing, directory, permission) */
    OSDM_ERR_PARSE = 11,            /* malformed or truncated file */
    OSDM_ERR_LIMIT = 12,            /* announced sizes exceed the configured limit */
    OSDM_ERR_EMPTY_MESH = 13,       /* no vertices or no faces */
    OSDM_ERR_FACE_SIZE = 14,        /* a face with fewer than 3 corners */
    OSDM_ERR_INDEX_RANGE = 15,      /* a face-vertex index outside [0, nverts) */
    OSDM_ERR_NONFINITE = 16,        /* NaN or Inf coordinate */
    OSDM_ERR_DEGENERATE_FACE = 17,  /* repeated corner or zero area */
    OSDM_ERR_DUPLICATE_FACE = 18,   /* two faces on the same three vertices */
    OSDM_ERR_NONMANIFOLD_EDGE = 19, /* an edge shared by more than two faces */
    OSDM_ERR_NONMANIFOLD_VERTEX = 20, /* a pinched vertex: its faces form several fans */
    OSDM_ERR_NONORIENTABLE = 21,    /* a component that admits no consistent orientation */
    OSDM_ERR_TOPOLOGY = 22,         /* valid mesh of a topology the method refuses (e.g. genus 0 for the holomorphic atlas) */
    OSDM_ERR_VERSION = 23,          /* saved spline of another format version, byte order or type sizes */
    OSDM_ERR_CHECKSUM = 24,         /* saved spline whose checksum does not match its contents (corrupted) */
    /* numerics */
    OSDM_ERR_NUMERICAL = 30,        /* indefinite or singular matrix, non-convergence, flipped charts, invalid knots */
    OSDM_ERR_NOT_EVALUABLE = 31     /* a point the surface does not cover */
} osdm_status;

#define OSDM_ERROR_MESSAGE_SIZE 256

typedef struct osdm_error {
    osdm_status status;
    char message[OSDM_ERROR_MESSAGE_SIZE]; /* one line, no trailing newline */
} osdm_error;

/* Short stable name of a status ("nonmanifold_vertex"). */
const char *osdm_status_name(osdm_status status);

/* Class of a status for exit codes: 0 ok, 1 usage, 2 invalid input, 3 numerical. */
int osdm_status_class(osdm_status status);

#ifdef __cplusplus
}
#endif
#endif
