/* pole.h (internal): the singular point of a closed genus-0 component (DESIGN
 * 4.4, issue 8), the cone of angle -2 pi "at infinity", and its fill.
 *
 * The component minus the star of one vertex p (osdm_pole_choose) is a disk;
 * the flat cone metric with u = 0 on its rim (conemetric.h) lays it out as one
 * planar domain bounded by the rim, the phantom strip (phantom.h) carries the
 * spline up to the rim, and the star of p, outside the domain, maps to the
 * outside of the rim: p to infinity. The uniformising coordinate there is the
 * inversion
 *     xi = s / (z - c)
 * (a cone of order k = -2: psi = (z - c)^(1 / (k + 1))), c the developed
 * position of the vertex farthest from p (hops; in the frame of one rim face):
 * the flat map concentrates the far side of the surface around one point, not
 * necessarily near the rim's centroid (decimated-knight.off: the centroid put
 * 985 of its 1000 faces in the band, this c 57), s = r_in. Around the rim the surface is
 *     S = F + b(r) (P(xi) - F),   r = |z - c|,
 * F the spline, b the C^2 radial step from 0 at r_in to 1 at r_out, and P a
 * polynomial of degree OSDM_FILL_DEGREE in xi fitted to F on the band
 * r_in <= r <= r_out exactly as the cone fills are (fill.h: least squares on a
 * barycentric grid, thin-plate smoothing on |xi| < 1, constants exact), so a
 * fixed linear map of the control points. r_out is OSDM_POLE_RIM_MARGIN times the
 * distance from c to the rim (c must lie inside the rim) and r_in = r_out / OSDM_POLE_RATIO, so the band
 * lies inside the domain, near the rim: on the surface, a ring around the
 * removed star. The star's faces are P alone, through the map of star face
 * (p, a, b) with barycentric coordinates (l_p, l_a, l_b)
 *     xi = s (1 - l_p)^2 / (l_a (a - c) + l_b (b - c)),
 * which is xi(z) on the rim edge (l_p = 0), linear along the edges from p and 0
 * at p: the surface P(xi) is smooth there; only the parameter speed kinks across
 * the star's edges (at p itself the derivatives are those of the linear map
 * xi = s (l_a / (a - c) + l_b / (b - c)) that agrees with both edges).
 *
 * Faces of a pole: its star (fill only) and its band (the domain faces with a
 * corner at r > r_in: blended). Each has a control point list of its own: a
 * band face's patch control points first, then the fill's other ones; a star
 * face's, the fill's. */
#ifndef OSDM_INTERNAL_POLE_H
#define OSDM_INTERNAL_POLE_H

#include "atlas.h"
#include "fill.h"
#include "patch.h"

#define OSDM_POLE_RATIO 1.3       /* r_out / r_in (measured on spot.obj: max |H| in the disk 1.39 x p95 at 1.3, 4.26 x at 1.45 and 2) */
#define OSDM_POLE_RIM_MARGIN 0.98 /* r_out / distance from c to the rim */

/* The vertex whose star a closed genus-0 component loses. Rule: among the
 * component's vertices of valence 5 to 8 whose spokes (3-D lengths) differ by at
 * most a factor 2, the one whose two rings are smoothest: the smallest largest
 * angle between a face normal and the faces' mean normal over the faces sharing a
 * vertex with its star (the fill and the spline around it then follow a nearly
 * planar surface: the angle defect alone picked vertices beside creases, bunny.off's
 * feet, where the fill's |H| reached 10.7 x the 95th percentile against 0.10 now);
 * ties: the smallest id; meshes without positions: the smallest angle defect; if no
 * vertex qualifies, the one with the smallest angle defect |2 pi - sum of its 3-D
 * face angles| of all. `skip` (may be NULL, nv) excludes vertices (retries after a
 * failed flat metric). -1 if none. */
int osdm_pole_choose(const osdm_mesh *m, int component, const unsigned char *skip);

typedef struct osdm_pole {
    int vertex, component;
    int nstar;
    int *star;              /* star faces (input ids) */
    double *star_ac;        /* 4 per star face: a - c, b - c (complex) of its two rim corners after p */
    int *star_corner;       /* corner of p in each */
    double c[2], s, r_in, r_out;
    int nband;
    int *band;              /* band faces */
    double *band_q;         /* 6 per band face: its corners in the pole frame */
    int ncp;
    int *cp;                /* the fill's control points */
    double *coef;           /* OSDM_FILL_NMONO x ncp: monomial m's coefficient on control point l */
} osdm_pole;

typedef struct osdm_poles {
    int npoles;
    osdm_pole *pole;
    int nf;                 /* input faces */
    int *face_pole;         /* nf: pole, -1 */
    int *face_slot;         /* nf: index in star (>= 0) or -1 - index in band */
    int *cv_off, *ncv, *cv; /* per face with a pole: its control point list (cv[cv_off[f] ..]) */
    int *fill_pos;          /* per face with a pole, at cv_off[f]: composite index of the fill's control point l */
    int max_cv;
    size_t bytes;
} osdm_poles;

/* Builds the fills. dm, a, pt: the domain mesh, its atlas and patch table (the star
 * faces outside the domain, the rim inside it with a phantom strip); m: the input mesh
 * (star faces and ids); vertex[i], i < n: the poles' vertices. A pole whose fill
 * cannot be built (the rim not around its centroid, a band face without a patch)
 * is left out: its star stays not evaluable (*failed counts them, may be NULL). */
osdm_status osdm_poles_create(const osdm_mesh *m, const osdm_mesh *dm, const osdm_atlas *a,
                              const osdm_patch_table *pt, const int *vertex, int n, osdm_poles *out, int *failed,
                              osdm_error *err);
void osdm_poles_free(osdm_poles *p);

/* The poles of a spline (spline.c). */
const osdm_poles *osdm_spline_poles(const osdm_spline *s);

/* 1 if face f belongs to a pole (star or band). */
static inline int osdm_poles_has(const osdm_poles *p, int f) { return p->face_pole && f < p->nf && p->face_pole[f] >= 0; }

/* Basis weights of face f (osdm_poles_has) at (u, v): w[d * ncv + i] for control point
 * cv[cv_off[f] + i], rows P, Du, Dv, Duu, Duv, Dvv up to nderiv (rows beyond: 0). */
osdm_status osdm_poles_eval_basis(const osdm_poles *p, const osdm_patch_table *pt, int f, double u, double v,
                                  int nderiv, double *w, osdm_patch_ws *ws, osdm_error *err);

/* 1 if (u, v) of face f lies in the pole's disk (the star, or r > r_in on a band face). */
int osdm_poles_in_disk(const osdm_poles *p, int f, double u, double v);

#endif
