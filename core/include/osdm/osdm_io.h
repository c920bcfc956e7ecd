/* osdm_io.h: mesh files to plain arrays (the input of osdm_mesh_create).
 *
 * core reads OBJ (v, f with v, v/vt, v//vn, v/vt/vn corners, negative relative
 * indices; other statements ignored) and OFF (with optional counts line comments,
 * "COFF"/"NOFF" variants' extra columns ignored). PLY and STL are read by the C++
 * layer through OpenMesh (osd_manifold/meshFile.h), which dispatches by extension.
 * A header or size announcing more than the limits fails with OSDM_ERR_LIMIT
 * before anything of that size is allocated.
 */
#ifndef OSDM_IO_H
#define OSDM_IO_H

#include <stddef.h>
#include "osdm/osdm_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct osdm_mesh_arrays {
    int num_vertices;
    double *positions;     /* 3 * num_vertices */
    int num_faces;
    int *face_sizes;       /* num_faces */
    int *face_vertices;    /* sum of face_sizes, 0-based */
} osdm_mesh_arrays;

typedef struct osdm_read_limits {
    long long max_vertices;  /* <= 0: default 50,000,000 */
    long long max_faces;     /* <= 0: default 100,000,000 */
} osdm_read_limits;

/* limits may be NULL (defaults). On failure *out is left empty (all zero/NULL). */
osdm_status osdm_read_obj(const char *path, const osdm_read_limits *limits,
                          osdm_mesh_arrays *out, osdm_error *err);
osdm_status osdm_read_off(const char *path, const osdm_read_limits *limits,
                          osdm_mesh_arrays *out, osdm_error *err);
/* The same parsers over a memory buffer (need not be NUL-terminated). */
osdm_status osdm_parse_obj(const char *data, size_t size, const osdm_read_limits *limits,
                           osdm_mesh_arrays *out, osdm_error *err);
osdm_status osdm_parse_off(const char *data, size_t size, const osdm_read_limits *limits,
                           osdm_mesh_arrays *out, osdm_error *err);
void osdm_mesh_arrays_free(osdm_mesh_arrays *arrays);

#ifdef __cplusplus
}
#endif
#endif
