/* knots.h (internal): the knot clouds of the manifold spline (DESIGN 4.6), one per
 * vertex, stored as offsets in the vertex's reference frame and carried into any
 * face's frame by the atlas's rotations, so they are chart-independent by
 * construction; and their validity check.
 *
 * t_{v,0} = v, t_{v,j} = v + rho_v (cos theta_vj, sin theta_vj), j = 1..n, with
 * rho_v = f_v * (smallest height of v over the opposite edges of its star, in the
 * atlas metric), f_v the fraction (default 0.2, per-vertex override possible), and
 * theta_vj = phi_v + 2 pi (j - 1) / s, s = n for odd n and n + 1 for even n (so no
 * two knots are opposite with v between them). The
 * rotations phi_v are chosen deterministically (two greedy sweeps in vertex order,
 * 16 candidates each) to maximise the thinnest triangle of three knots over the
 * faces of v's star: nearly collinear knots make thin polynomial pieces and large
 * derivatives (golden-angle clouds had knot-triangle heights of 6e-5 rho). The sweeps
 * run in parallel as a wavefront that keeps their sequential order of dependencies,
 * so the clouds are bit-identical for any number of threads (knots.c).
 *
 * Fractions: the global one and every per-vertex override must lie in (0, 0.5)
 * (OSDM_ERR_INVALID_ARGUMENT otherwise). Knots that still make some Delta^I_beta
 * degenerate or reversed are not an error here: they are counted (violations,
 * min_margin, min_face) and the patch table makes the faces whose ring contains
 * such a face not evaluable (OSDM_PATCH_INVALID_KNOTS). */
#ifndef OSDM_INTERNAL_KNOTS_H
#define OSDM_INTERNAL_KNOTS_H

#include "atlas.h"

typedef struct osdm_knots {
    int degree, nv;
    double *rho;      /* nv (0 for unused vertices) */
    double *offset;   /* 2 n nv: t_{v,j} - v, j = 1..n, in v's reference frame, at offset[2 (v n + j - 1)] */
    double *rot;      /* 2 * 3 nf: (c, s) rotating origin(h)'s reference frame into face(h)'s frame */
    /* Validity over all faces I and |beta| <= n: area(Delta^I_beta) / area(I). */
    double min_margin;
    int min_face;
    int violations;
    int sweep_levels; /* wavefront depth of the rotation sweeps (a statistic) */
} osdm_knots;

#define OSDM_KNOTS_DEFAULT_FRACTION 0.2
#define OSDM_KNOTS_MARGIN_TOL 1e-3

/* fraction <= 0 selects the default; vertex_fraction (nv, may be NULL) overrides it
 * per vertex where > 0 (an override must be below 0.5; NaN is refused). Faces outside
 * the atlas domain are skipped. Uses all threads. */
osdm_status osdm_knots_create(const osdm_mesh *m, const osdm_atlas *a, int degree, double fraction,
                              const double *vertex_fraction, osdm_knots *out, osdm_error *err);
/* The same with `threads` threads for the rotation sweeps (<= 0: all); the result does
 * not depend on it. */
osdm_status osdm_knots_create_threads(const osdm_mesh *m, const osdm_atlas *a, int degree, double fraction,
                                      const double *vertex_fraction, int threads, osdm_knots *out,
                                      osdm_error *err);
void osdm_knots_free(osdm_knots *k);
/* Recomputes the validity figures (min_margin, min_face, violations) of k's clouds:
 * knots_create does it; this is for clouds changed afterwards. */
osdm_status osdm_knots_validate(const osdm_mesh *m, const osdm_atlas *a, osdm_knots *k, osdm_error *err);

/* The n + 1 knots t_{v,0..n} of vertex v in the frame of face(h), h an outgoing
 * half-edge of v, then mapped by `to_target` (face(h)'s frame -> target frame):
 * out[2 j], out[2 j + 1]. */
void osdm_knots_of_vertex(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k, int h,
                          const osdm_rigid2 *to_target, double *out);

#endif
