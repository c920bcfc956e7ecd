/* osdm_mesh.h: the validated triangle mesh every other osdm_ object is built on.
 *
 * Input is plain arrays (OpenSubdiv's TopologyDescriptor shape): xyz positions,
 * per-face corner counts and face-vertex indices. Polygons are fan-triangulated in
 * order (a k-gon becomes k-2 consecutive triangles: (v0,v1,v2), (v0,v2,v3), ...),
 * and each triangle remembers its input face.
 *
 * Validation refuses, each with its own status and a message naming the first
 * offending element: empty input, faces with fewer than 3 corners, indices out of
 * range, NaN/Inf coordinates (of any vertex), repeated corners or zero-area
 * triangles, duplicate triangles, edges of more than two faces, pinched vertices,
 * non-orientable components. A component given with inconsistent orientation is
 * re-oriented (the count is reported), never refused. Vertices no face uses are
 * kept (indices stay the caller's) but take no part in topology.
 * Positions define the domain metric (the conformal structure of the spline).
 * Without positions the metric is equilateral (every edge of length 1), as
 * OpenSubdiv's topology-only descriptors need; zero-area checks are then moot.
 * Note: OpenSubdiv accepts some of these inputs (non-manifold, non-orientable);
 * osd_manifold refuses them because the spline needs a manifold domain.
 */
#ifndef OSDM_MESH_H
#define OSDM_MESH_H

#include "osdm/osdm_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct osdm_mesh osdm_mesh;

typedef struct osdm_mesh_desc {
    int num_vertices;
    const double *positions;    /* 3 * num_vertices; NULL: topology only, equilateral domain metric */
    int num_faces;
    const int *face_sizes;      /* num_faces corner counts; NULL means all triangles */
    const int *face_vertices;   /* sum of face_sizes indices, counter-clockwise */
} osdm_mesh_desc;

/* Per connected component. genus = (2 - chi - boundary_loops) / 2. */
typedef struct osdm_component_info {
    int vertices, edges, faces;
    int boundary_loops;
    int euler_characteristic;
    int genus;
} osdm_component_info;

osdm_status osdm_mesh_create(const osdm_mesh_desc *desc, osdm_mesh **out, osdm_error *err);
void osdm_mesh_destroy(osdm_mesh *mesh);

int osdm_mesh_num_vertices(const osdm_mesh *mesh);      /* as given, including unused ones */
int osdm_mesh_num_used_vertices(const osdm_mesh *mesh);
int osdm_mesh_num_triangles(const osdm_mesh *mesh);
int osdm_mesh_num_edges(const osdm_mesh *mesh);
int osdm_mesh_num_input_faces(const osdm_mesh *mesh);
int osdm_mesh_num_reoriented_faces(const osdm_mesh *mesh);
const double *osdm_mesh_positions(const osdm_mesh *mesh);      /* 3 * num_vertices, NULL if none were given */
const int *osdm_mesh_triangles(const osdm_mesh *mesh);         /* 3 * num_triangles, consistently oriented */
const int *osdm_mesh_triangle_faces(const osdm_mesh *mesh);    /* input face of each triangle */

int osdm_mesh_num_components(const osdm_mesh *mesh);
const int *osdm_mesh_triangle_components(const osdm_mesh *mesh);
osdm_component_info osdm_mesh_component(const osdm_mesh *mesh, int component);
int osdm_mesh_num_boundary_loops(const osdm_mesh *mesh);
/* Totals over components. */
osdm_component_info osdm_mesh_totals(const osdm_mesh *mesh);

#ifdef __cplusplus
}
#endif
#endif
