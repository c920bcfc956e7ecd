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
 * derivatives (golden-angle clouds had knot-triangle heights of 6e-5 rho). */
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
} osdm_knots;

#define OSDM_KNOTS_DEFAULT_FRACTION 0.2
#define OSDM_KNOTS_MARGIN_TOL 1e-3

/* fraction <= 0 selects the default; vertex_fraction (nv, may be NULL) overrides it
 * per vertex where > 0. Faces outside the atlas domain are skipped. */
osdm_status osdm_knots_create(const osdm_mesh *m, const osdm_atlas *a, int degree, double fraction,
                              const double *vertex_fraction, osdm_knots *out, osdm_error *err);
void osdm_knots_free(osdm_knots *k);

/* The n + 1 knots t_{v,0..n} of vertex v in the frame of face(h), h an outgoing
 * half-edge of v, then mapped by `to_target` (face(h)'s frame -> target frame):
 * out[2 j], out[2 j + 1]. */
void osdm_knots_of_vertex(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k, int h,
                          const osdm_rigid2 *to_target, double *out);

#endif
