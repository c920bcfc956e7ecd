/* refine.h (internal): local refinement of the spline's domain and the map from
 * the input's faces to the refined ones (issue 8).
 *
 * The domain can be refined by splitting edges at their midpoints (the 3-D
 * midpoint: the polyhedral metric does not change): the two faces of edge
 * a -> b, (a, b, c) and (b, a, d), become (a, m, c) + (m, b, c) and
 * (b, m, d) + (m, a, d); the first child keeps the face's id, the second is
 * appended, and the new vertex m gets the next vertex id. So input ids stay
 * valid: input vertex v is refined vertex v, and every refined face remembers
 * its input face (parent) and its corners' barycentric coordinates there.
 * Uses: a flat metric whose triangle inequality fails on a few faces (split
 * their longest edges and solve again), a boundary vertex whose angle leaves
 * no room for the phantom strip (split its boundary edges).
 *
 * A refined vertex's value is the mean of the two ends of the edge it halves
 * (recursively: a fixed stencil over input vertices), so data linear over an
 * input face stays linear over its children.
 *
 * Evaluation of input face f at (u, v): the child whose barycentric coordinates
 * of the point are all >= its smallest (the one containing it), the point's
 * (u', v') in the child, and the child's derivatives mapped back through the
 * constant Jacobian of (u', v') -> (u, v). */
#ifndef OSDM_INTERNAL_REFINE_H
#define OSDM_INTERNAL_REFINE_H

#include <stddef.h>

#include "atlas.h"
#include "mesh.h"

typedef struct osdm_refinement {
    int nv_in, nf_in;
    int nv, nf, cap_v, cap_f;
    int *tri;               /* 3 nf */
    double *pos;            /* 3 nv, NULL without positions */
    int *parent;            /* nf: input face */
    double *bary;           /* 9 nf: corner k's barycentric coordinates in the parent at [9 t + 3 k] */
    int *vedge;             /* 2 (nv - nv_in): the ends of the edge each new vertex halves */
} osdm_refinement;

/* The identity refinement of m (no split yet). */
osdm_status osdm_refinement_init(const osdm_mesh *m, osdm_refinement *r, osdm_error *err);
void osdm_refinement_free(osdm_refinement *r);

/* Splits the edge between refined vertices a and b (interior or boundary) at its
 * midpoint; returns the new vertex, -1 if a and b share no face (no longer an edge:
 * err untouched), -2 out of memory (err filled). */
int osdm_refinement_split(osdm_refinement *r, int a, int b, osdm_error *err);

/* Flips the edge a - b shared by two children of one input face to the other diagonal of
 * their quad (the pair keeps its two face ids); 0, or -1 if a - b is no such edge. */
int osdm_refinement_flip(osdm_refinement *r, int a, int b);

/* The star of refined vertex v: the spokes' other ends nb[0..n) and the link edges
 * ln[2 i], ln[2 i + 1] (the star face i is (v, ln[2 i], ln[2 i + 1]), ln[2 i] = nb[i]);
 * returns n (at most cap are written, *nl = 2 min(n, cap)). */
int osdm_refinement_star(const osdm_refinement *r, int v, int *nb, int *ln, int cap, int *nl);

/* One split of the star of interior vertex v: its spokes and then its link edges halved
 * (each face across a link edge is halved); with `red`, in each star face the diagonal the
 * bisections leave from a spoke's midpoint to the far corner is then flipped to the
 * midpoints' edge, so that the face becomes four triangles similar to it (the bisections
 * alone leave two of half its smallest angle there, and each further round halves them
 * again). v keeps its valence, its star halves in size. 0, or -1 out of memory (err filled). */
int osdm_refinement_split_star(osdm_refinement *r, int v, int red, osdm_error *err);

/* The refined mesh (osdm_mesh_create on the arrays; ids as above). */
osdm_status osdm_refinement_mesh(const osdm_refinement *r, osdm_mesh **out, osdm_error *err);

/* The stencil of refined vertex v over input vertices (idx, w: at most cap entries, equal
 * indices merged); returns the count, or -1 if cap is too small. */
int osdm_refinement_vertex_stencil(const osdm_refinement *r, int v, int *idx, double *w, int cap);

/* The atlas of the refined mesh rm (made from r) from the input's atlas a, the frames
 * subdivided: each child lives in its parent's frame, its corners the parent's corners at
 * the child's barycentric coordinates (so the spline's domain is the same plane pieces);
 * transitions are the identity between children of one parent and, between children of
 * two parents, a translation matching the shared vertex (translation atlases: it stays
 * one) or the rigid map matching the shared edge. Input vertices keep their order; angle
 * sums are recomputed. */
osdm_status osdm_atlas_refine(const osdm_refinement *r, const osdm_mesh *rm, const osdm_atlas *a, osdm_atlas *out,
                              osdm_error *err);

/* For the zeros zero[0..nzero) (input vertices of order k = a->vertex_order >= 1) of the
 * translation atlas a of rm (from osdm_atlas_refine), the refined vertices inside each
 * zero's input star moved in the chart to the midpoints of the edges they halve in the
 * uniformising coordinate zeta = (w - w_z)^(1 / (k + 1)), taken in creation order (a
 * spoke's midpoint goes to a 2^-(k+1) of it, not half): the linear subdivision of the
 * chart, where the star's faces span 4 pi / valence round the zero, gives refined faces
 * that wrap round it, the zeta-midpoints ones shaped as the surface's own (and as their
 * 3-D midpoints). The midpoints of the star's rim move too, into the faces across it,
 * unless that turns one of those faces over; then they stay at their chords' midpoints.
 * Each moved vertex gets one displacement in every frame, so the translations between
 * frames stay valid (recomputed). A zero whose refined faces would still not all stay
 * positively oriented keeps the linear subdivision. *placed (may be NULL): how many zeros
 * were placed. A rigid atlas is left as it is. OSDM_ERR_OUT_OF_MEMORY. */
osdm_status osdm_atlas_zeta_midpoints(const osdm_refinement *r, const osdm_mesh *rm, osdm_atlas *a, const int *zero,
                                      int nzero, int *placed, osdm_error *err);

/* Input face -> children, with the inverse barycentric matrices for locating points. */
typedef struct osdm_facemap {
    int nf_in;
    int *off;               /* nf_in + 1 */
    int *child;             /* refined faces of each input face */
    double *inv;            /* 9 per child: mu = lambda * inv (row vector lambda over the parent's corners) */
} osdm_facemap;

osdm_status osdm_facemap_create(const osdm_refinement *r, osdm_facemap *out, osdm_error *err);
void osdm_facemap_free(osdm_facemap *fm);

/* 1 if input face f is its own only child (nothing to map). */
static inline int osdm_facemap_direct(const osdm_facemap *fm, int f)
{
    return !fm->off || (fm->off[f + 1] - fm->off[f] == 1 && fm->child[fm->off[f]] == f);
}

/* The child of input face f holding (u, v): returns its index k in [off[f], off[f+1]) and
 * writes the child's (u', v') and the Jacobian J = d(u', v') / d(u, v) (row-major
 * {du'/du, du'/dv, dv'/du, dv'/dv}). */
int osdm_facemap_locate(const osdm_facemap *fm, int f, double u, double v, double *u2, double *v2, double J[4]);

/* Maps derivative rows (P, Du', Dv', Du'u', Du'v', Dv'v', each `stride` apart, `count`
 * values per row) of a child to the parent's (u, v) through J, in place. */
void osdm_facemap_apply_jacobian(const double J[4], int nderiv, double *rows, size_t stride, int count);

#endif
