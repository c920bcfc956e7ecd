/* phantom.h (internal): the phantom strip that carries the spline up to a mesh
 * boundary (issue 8).
 *
 * A basis function reaches a point only from the faces sharing a vertex with
 * its face, so a face with a corner on the boundary misses the basis functions
 * of the faces that would lie beyond it: partition of unity fails there. The
 * strip adds those faces. At each boundary vertex a (interior angle theta_a in
 * the atlas) a phantom vertex p_a is placed at distance h_a (the mean length of
 * the two boundary edges at a) along the bisector of the exterior angle
 * phi_a = 2 pi - theta_a, and each boundary edge a -> b gets the quad
 * (a, b, p_b, p_a) as two phantom triangles (the diagonal giving the better
 * shaped pair), laid out in the frame of the edge's face. Around a the phantom
 * angles add phi_a / 2 + phi_a / 2, so a becomes a flat interior vertex of the
 * domain mesh, and every input face gets its whole ring; the phantom faces
 * themselves touch the new boundary and get no patch.
 *
 * Data through the strip: p_a's value is the affine extrapolation of the two
 * boundary faces at a (p_a's barycentric coordinates in each face's frame,
 * averaged), a fixed stencil over input vertices, so control data of any
 * primvar comes from the same base values and data that is linear in the
 * domain (a flat mesh) is reproduced exactly up to the boundary.
 *
 * Where phi_a < OSDM_PHANTOM_MIN_ANGLE (a boundary vertex whose atlas angle is
 * close to 2 pi or beyond) the vertex gets no phantom and the quads at it are
 * left out; the faces at it then have a corner on the domain's boundary and
 * are not evaluable (counted in weak_vertices).
 *
 * Ids: the domain mesh keeps the input's vertices and triangles with their ids
 * (phantom vertices and faces are appended), so faces, half-edges and vertices
 * of the input mean the same in both. */
#ifndef OSDM_INTERNAL_PHANTOM_H
#define OSDM_INTERNAL_PHANTOM_H

#include "atlas.h"
#include "mesh.h"

#define OSDM_PHANTOM_MIN_ANGLE 0.15 /* radians */

typedef struct osdm_phantom {
    osdm_mesh *dm;          /* domain mesh: input + phantom vertices and faces */
    osdm_atlas at;          /* the input's atlas extended over the phantom faces */
    int nv_in, nf_in;       /* the input's sizes (ids below these are the input's) */
    int nphantom_vertices, nphantom_faces;
    int weak_vertices;      /* boundary vertices without a phantom (phi_a too small) */
    /* CSR over the phantom vertices (vertex nv_in + i): value = sum w[k] base[idx[k]] */
    int *st_off, *st_idx;
    double *st_w;
} osdm_phantom;

/* Extends mesh m and its atlas a (whose domain components may have boundary loops)
 * by the phantom strip. Loops of components outside a's domain are left alone.
 * When no loop is extended, out->dm is NULL and out->at is empty (use m and a).
 * Positions of phantom vertices: their stencils applied to m's positions (m must
 * have positions when it has boundary loops in the domain). */
osdm_status osdm_phantom_extend(const osdm_mesh *m, const osdm_atlas *a, osdm_phantom *out, osdm_error *err);
void osdm_phantom_free(osdm_phantom *p);

#endif
