/* fuzz_parser.h: the body shared by the OBJ and OFF harnesses (fuzz_obj.c,
 * fuzz_off.c): one parse of the bytes with default limits, checked (error record,
 * arrays empty on failure, well formed on success); a second parse that must be
 * identical bit for bit (determinism); a parse with limits of 16 vertices and 16
 * faces that must agree with the first (refused, with OSDM_ERR_LIMIT or for an
 * index beyond the limit OSDM_ERR_INDEX_RANGE, exactly when a count exceeds them); then osdm_mesh_create on the result with its structure checked.
 * The bytes are libFuzzer's own exactly-sized heap copy, so ASan reports any read
 * past the buffer (the parsers are told the size and get no NUL terminator).
 */
#ifndef OSDM_FUZZ_PARSER_H
#define OSDM_FUZZ_PARSER_H

#include <stdint.h>

#include "fuzz_common.h"

typedef osdm_status (*fuzz_parse_fn)(const char *data, size_t size, const osdm_read_limits *limits,
                                     osdm_mesh_arrays *out, osdm_error *err);

static inline osdm_status fuzz_parse(fuzz_parse_fn parse, const char *data, size_t size, const osdm_read_limits *lim,
                              osdm_mesh_arrays *a, osdm_error *e)
{
    memset(a, 0xA5, sizeof *a); /* the parser must empty it on failure */
    memset(e, 0x5A, sizeof *e);
    osdm_status st = parse(data, size, lim, a, e);
    fuzz_check_error(st, e, 2);
    fuzz_check_arrays(st, a);
    return st;
}

static inline int fuzz_parser_one(fuzz_parse_fn parse, const uint8_t *bytes, size_t size)
{
    enum { SMALL = 16 };
    const char *data = (const char *)bytes;
    osdm_mesh_arrays a1, a2, a3;
    osdm_error e1, e2, e3;
    osdm_status s1 = fuzz_parse(parse, data, size, NULL, &a1, &e1);
    fuzz_note("parse", s1, &e1);
    osdm_status s2 = fuzz_parse(parse, data, size, NULL, &a2, &e2);
    fuzz_check_same(s1, &e1, &a1, s2, &e2, &a2);
    osdm_mesh_arrays_free(&a2);

    const osdm_read_limits small = {SMALL, SMALL};
    osdm_status s3 = fuzz_parse(parse, data, size, &small, &a3, &e3);
    if (s3 == OSDM_OK) {
        FUZZ_CHECKF(s1 == OSDM_OK, "accepted under small limits, refused under the defaults: %s", e1.message);
        fuzz_check_same(s1, &e1, &a1, s3, &e3, &a3);
    } else if (s1 == OSDM_OK) {
        /* The OBJ reader refuses an index beyond the vertex limit (a forward
         * reference) as soon as it sees it, with OSDM_ERR_INDEX_RANGE. */
        FUZZ_CHECKF((s3 == OSDM_ERR_LIMIT || s3 == OSDM_ERR_INDEX_RANGE) &&
                        (a1.num_vertices > SMALL || a1.num_faces > SMALL),
                    "%d vertices, %d faces refused under limits of %d: %s", a1.num_vertices, a1.num_faces,
                    SMALL, e3.message);
    }
    osdm_mesh_arrays_free(&a3);

    if (size == 0) { /* data may be NULL when size is 0 */
        osdm_status s0 = fuzz_parse(parse, NULL, 0, NULL, &a2, &e2);
        fuzz_check_same(s1, &e1, &a1, s0, &e2, &a2);
        osdm_mesh_arrays_free(&a2);
    }
    if (s1 == OSDM_OK) fuzz_mesh_from_arrays(&a1);
    osdm_mesh_arrays_free(&a1);
    return 0;
}

#endif
