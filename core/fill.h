/* fill.h (internal): singular regions (DESIGN 4.5, 4.9). The stars of cone
 * vertices (total angle 2 pi (k + 1), k >= 1) with their cumulative angles;
 * the sector rule that chooses which faces of a cone's star the patch of a face
 * incident to the cone develops; and the fill of each singular disk.
 *
 * Sector rule. The patch of face I with a cone corner z develops I's ring
 * without the faces of z's star whose angular span around z (cumulative
 * angles) stays farther than OSDM_FILL_SECTOR_MARGIN from I's own span. What is
 * left is a fan around z that develops into the plane without wrapping onto
 * itself near I. Why that suffices: a star face J's basis functions live in the
 * hull of J and the knot clouds of its corners; at distance r from z that hull
 * reaches past J's span by at most asin(rho_z / r) in angle (the tangent from
 * a far corner to z's cloud), 0.93 rad at r = r1 = 1.25 rho_z. So beyond r1
 * every basis function that reaches a point of I is in the fan, and partition
 * of unity holds there. (DESIGN 4.5 states the rule with centroid directions
 * within pi; that drops adjacent faces when a face's angle at z is near pi, as
 * on eight.off, where it broke partition of unity along whole edges.)
 *
 * Fill. Around z, with r the flat distance from z, the surface is
 *   S = F + b(r) (P(xi) - F),
 * F the spline, b a C^2 radial step (1 for r <= r1, 0 for r >= r2), and P a
 * polynomial of total degree OSDM_FILL_DEGREE in the real coordinates of
 *   xi = psi / s,  psi = r^(1/(k+1)) exp(i Theta / (k+1))   (r >= rb),
 * Theta the cumulative angle around z, s = r2^(1/(k+1)): the uniformising
 * coordinate, in which the star of z is an ordinary planar fan. Below rb the
 * map psi turns (C^2 radial step from ra to rb) into the piecewise linear map
 * of the fan that sends each edge ray t e to lambda t |e| exp(i Theta_e / (k+1)),
 * lambda = rb^(1/(k+1) - 1), so that derivatives stay finite at z itself (the
 * surface P(xi) is smooth; only its parameter speed kinks across the star's
 * edges inside r < rb); ra = 0.25 rho_z, rb = 0.75 rho_z.
 *
 * Where the blend happens. The spline inside a cone's star is poorly shaped:
 * its pieces are polynomials in w, i.e. even functions of zeta, while the
 * surface goes once around the cone, so it folds (|H| hundreds of times the
 * surface's typical values within the star, measured on eight.off) and no
 * polynomial in xi fits it. So the fill is "wide" when it can be: it covers
 * the star and the ring of faces around it (the faces sharing a vertex with
 * the star, whose spline is normal), with r1 just beyond the star's outer
 * corners and r2 just inside the ring's outer boundary (patch.c,
 * cone_fill_faces); a second ring when the first leaves no band r2 / r1 of
 * OSDM_FILL_WIDE_RATIO, and for a flat-metric cone (osdm_patch_options.wide_cones)
 * up to OSDM_FILL_MAX_RINGS while every face sees the cone at one place and angle
 * from all its listed neighbours (not round a handle), the band then the outer
 * r2 / OSDM_FILL_WIDE_RATIO .. r2
 * (fertility.off's 14 pi cone: its refined faces next to the star are thin and
 * uneven in the flat metric, band ratio 0.23 at 2 rings, 14 at 4; the fill
 * polynomial alone covers them). When the ring is not available (another cone's fill, a
 * non-evaluable face, a band thinner than r2 / r1 = 1.4) the fill is "narrow":
 * the star only, r1 = 1.25 rho_z, r2 = 3 rho_z (inside the star: rho_z is at
 * most 0.2 of z's smallest height, DESIGN 4.6), with the poor shape described.
 * P's coefficients are a fixed linear map of the control points: least
 * squares against F on a barycentric grid of the band r1 <= r <= r2 (w-area
 * weighted) plus OSDM_FILL_SMOOTHING times the thin-plate energy of P on the
 * unit disk in xi (relative to the data term's trace), with the reproduction of
 * constants made exact; so any primvar goes through the fill. */
#ifndef OSDM_INTERNAL_FILL_H
#define OSDM_INTERNAL_FILL_H

#include "atlas.h"
#include "mesh.h"

#define OSDM_FILL_DEGREE 8
#define OSDM_FILL_NMONO ((OSDM_FILL_DEGREE + 1) * (OSDM_FILL_DEGREE + 2) / 2)
#define OSDM_FILL_RA 0.25
#define OSDM_FILL_RB 0.75
#define OSDM_FILL_R1 1.25
#define OSDM_FILL_R2 3.0
#define OSDM_FILL_SECTOR_MARGIN 1.0 /* > asin(1 / OSDM_FILL_R1) */
#define OSDM_FILL_SMOOTHING 1e-2     /* weight of the thin-plate term in the fill's fit */
#define OSDM_FILL_WIDE_RATIO 1.45    /* a wide fill's band r2 / r1 wanted: else one more ring */
#define OSDM_FILL_MIN_RATIO 1.4      /* and accepted (else the narrow fill) */
#define OSDM_FILL_RINGS 2            /* rings a wide fill may take around the star */
#define OSDM_FILL_MAX_RINGS 4        /* the same for a flat-metric cone (osdm_patch_options.wide_cones) */

/* A cone vertex and its star, faces in counter-clockwise order. */
typedef struct osdm_cone {
    int vertex, order; /* order k: total angle 2 pi (k + 1) */
    int nfaces, off;   /* star arrays at [off, off + nfaces) */
    double total;      /* the measured total angle */
} osdm_cone;

typedef struct osdm_cones {
    int ncones;
    osdm_cone *cone;
    int *face;      /* star faces */
    int *corner;    /* corner of z in each star face */
    double *theta;  /* cumulative angle of the edge z -> next corner of each face (first face: 0) */
    double *alpha;  /* angle of each face at z */
    int *cone_of_vertex; /* nv: cone index, -1 */
} osdm_cones;

/* Cones of the atlas: interior vertices with vertex_order >= 1 whose star is
 * made of positively oriented, unflipped frames and holds no other singular
 * vertex. Other singular vertices are left out (their faces stay not evaluable). */
osdm_status osdm_cones_create(const osdm_mesh *m, const osdm_atlas *a, osdm_cones *out, osdm_error *err);
void osdm_cones_free(osdm_cones *c);

/* The cone at a corner of face t: returns the cone index and sets *corner and
 * *star_index, or -1 if no corner of t is a cone (or more than one is). */
int osdm_cones_of_face(const osdm_mesh *m, const osdm_cones *c, int t, int *corner, int *star_index);

/* The ring of face t (osdm_atlas_face_ring) with the sector rule applied when a
 * corner of t is a cone. Same contract as osdm_atlas_face_ring. */
int osdm_cones_face_ring(const osdm_mesh *m, const osdm_cones *c, int t, int *faces, int cap);

/* Geometry of one fill patch, in its chart's frame. */
typedef struct osdm_fill_geom {
    int order;           /* k */
    double z[2];         /* the cone vertex */
    double ea[2];        /* unit direction of the edge z -> next corner */
    double theta;        /* cumulative angle of that edge */
    double lin[4];       /* the piecewise linear map on this face, row-major 2 x 2 (chart vector -> psi) */
    double rho, ra, rb, r1, r2, scale;
} osdm_fill_geom;

/* Sets up g for the face with corners q (chart frame, 6 doubles), cone corner
 * `corner`, edge angle theta, angle alpha at z, cone order k, cloud radius rho. */
void osdm_fill_geom_init(osdm_fill_geom *g, const double q[6], int corner, double theta, double alpha, int k,
                         double rho);

/* A fill patch of a face not incident to the cone (the ring around the star): the
 * cone at z and a vertex a of the face that is a neighbour of the cone, whose edge
 * from the cone has cumulative angle theta (chart frame). */
void osdm_fill_geom_init_outer(osdm_fill_geom *g, const double z[2], const double a[2], double theta, int k,
                               double rho);
/* The blend radii (and the normalisation of xi, scale = r2^(1/(k+1))). */
void osdm_fill_geom_set_radii(osdm_fill_geom *g, double r1, double r2);

/* Region of a chart point: 0 spline only (r >= r2), 1 blend, 2 fill only (r <= r1). */
int osdm_fill_region(const osdm_fill_geom *g, const double x[2]);

/* Jets at the chart point x(u, v) = q0 + u e1 + v e2 (e = {e1x, e1y, e2x, e2y}),
 * rows (value, d/du, d/dv, d2/du2, d2/dudv, d2/dv2) up to nderiv:
 * b[6] of the blend weight and mono[m * 6 + row] of each monomial of xi. */
void osdm_fill_jets(const osdm_fill_geom *g, const double x[2], const double e[4], int nderiv, double b[6],
                    double *mono);

/* Monomial values of xi at a point of the ring (psi conformal there): mono[m]. */
void osdm_fill_monomials_at(const osdm_fill_geom *g, const double x[2], double *mono);

/* Jets of the monomials of xi (mono[m * 6 + row]) from the jets px, py of xi's real and
 * imaginary parts (rows up to nderiv). */
void osdm_fill_monomial_jets(const double px[6], const double py[6], int nderiv, double *mono);

/* The C^2 step 0 -> 1 on [0, 1]: s = {value, first, second derivative} at t (clamped outside). */
void osdm_fill_smoothstep(double t, double s[3]);

/* Jet of the C^2 radial step of r = |d|: 0 for r <= lo, 1 for r >= hi (d = x - centre,
 * e the edge vectors of x(u, v) as in osdm_fill_jets). */
void osdm_fill_radial_step(const double d[2], double lo, double hi, const double e[4], int nderiv, double b[6]);

/* The fit of a fill (nm = OSDM_FILL_NMONO monomials against ncl control points):
 * osdm_fill_regularize adds OSDM_FILL_SMOOTHING trace(N) / trace(T) T to the normal
 * matrix, T the thin-plate energy int_{|xi| < 1} |D^2 P|^2 of the monomials (the fill stays
 * smooth inside the disk where no data constrains it); osdm_fill_spd_solve solves
 * N X = R by Cholesky (both overwritten, X in R; -1 if N is not positive definite);
 * osdm_fill_fix_constants removes the normal equations' rounding from sum_l R[m][l] = (m == 0)
 * (the data has partition of unity, so the exact fit reproduces constants). */
void osdm_fill_regularize(double *N, int nm);
int osdm_fill_spd_solve(double *N, int nm, double *R, int ncol);
void osdm_fill_fix_constants(double *R, int nm, int ncl);

/* The 6-row product jet a * b (rows up to nderiv). */
void osdm_jet_mul(const double a[6], const double b[6], int nderiv, double out[6]);

#endif
