/* forms.h (internal): the conformal structure of closed components of genus >= 1
 * (DESIGN 4.3): cohomology basis, harmonic projection, Hodge star by the wedge
 * system, holomorphic basis, selection of one holomorphic form, face images,
 * flipped faces and zeros.
 *
 * 1-forms are stored per undirected edge, as the value along edge_he[e]'s direction.
 *
 * Selection criterion (uniformity, after Jin, Wang, Yau and Gu 2004). A holomorphic
 * form is w_c = sum_i c_i (h_i + i *h_i), c real in R^2g (the real span of these 2g
 * forms is the whole complex g-dimensional space, since i (h + i*h) = (-*h) + i*(-*h)).
 * On each face f, w_c is an affine map to the plane; s_f(c) = |J_f|_F^2 / 2 is its
 * area stretch (|w|^2 for a conformal map). The chosen c minimises the squared
 * coefficient of variation of s over the surface, area weighted:
 *     U(c) = A * sum_f A_f s_f^2 / (sum_f A_f s_f)^2 - 1,
 * which is scale invariant and 0 for a perfectly uniform |w|. It is minimised by
 * gradient descent with backtracking on the unit sphere, from each basis vector
 * e_i and from their pairwise sums (deterministic), keeping the best. The reported
 * `uniformity` is sqrt(U), the coefficient of variation of |w|^2.
 * Explicit coefficients (options) bypass the search.
 *
 * Zero placement (on meshes with positions, unless uniform_only). The spline near a
 * zero is its fill blended into Greville control points, which follow the mesh, so
 * it is only as smooth as the mesh is gentle there (on 3holes.off the uniform form
 * puts a zero on a sharp bend: max |H| near it 48 x the surface's 95th percentile).
 * Each vertex gets a bend score (zero_sites.h: 1 = as sharp as the mesh's 95th
 * percentile edge). When the uniform form's worst zero scores above
 * FORMS_PLACE_KEEP, FORMS_PLACE_CANDIDATES forms of random coefficients
 * (deterministic) are tried; the one whose worst zero scores lowest, with its zeros
 * at least FORMS_PLACE_SEPARATION edges apart (their fills need room), replaces the
 * uniform form if it scores at most FORMS_PLACE_GAIN of the uniform form's score.
 * Uniformity is not a constraint (it changes the charts' scale across the surface,
 * not their conformality).
 *
 * Laplacian. The cotangent Laplacian is the P1 finite-element stiffness matrix, so
 * it is SPD after pinning one vertex even with negative weights (obtuse triangles);
 * negative weights do however break the discrete maximum principle and can flip
 * face images. Remedy (OSDM_LAPLACIAN_AUTO): when any cotangent weight is negative,
 * the harmonic projection, wedge and inner products are computed on the intrinsic
 * Delaunay triangulation of the same metric (edge flips, all weights >= 0); the
 * cohomology classes are carried through the flips exactly (a flipped edge's value
 * is the sum along the quad), and h = w + df transfers back to the mesh's own edges
 * because df lives on vertices and *h is a combination of the h's.
 */
#ifndef OSDM_INTERNAL_FORMS_H
#define OSDM_INTERNAL_FORMS_H

#include "mesh.h"
#include "topology.h"

typedef enum osdm_laplacian_kind {
    OSDM_LAPLACIAN_AUTO = 0,     /* intrinsic Delaunay when some cotangent weight is negative */
    OSDM_LAPLACIAN_COTAN = 1,    /* the mesh's own cotangent weights, always */
    OSDM_LAPLACIAN_INTRINSIC_DELAUNAY = 2
} osdm_laplacian_kind;

typedef struct osdm_holomorphic_options {
    osdm_laplacian_kind laplacian;
    /* Optional explicit selection: for each eligible component in component order,
     * 2g real coefficients; NULL selects by uniformity. */
    const double *coefficients;
    int num_coefficients;
    int uniform_only;            /* 1: the most uniform form, wherever its zeros fall (no placement) */
} osdm_holomorphic_options;

typedef struct osdm_conformal_stats {
    int component;
    int genus;
    int laplacian;               /* OSDM_LAPLACIAN_COTAN or _INTRINSIC_DELAUNAY: what was used */
    int negative_weights;        /* cotangent weights < 0 on the mesh itself */
    int delaunay_flips;
    double closed_residual;      /* max |circulation| of any basis or conjugate form around a face */
    double coclosed_residual;    /* max over basis forms of |delta h|_2 / |sum |w_ij h_ij||_2 */
    double star_deviation;       /* max |(J^2 + I)_ij| */
    double period_det;           /* |det| of the periods of the harmonic basis on the generators */
    double angle_distortion_mean;/* radians, |image angle - original angle| over all corners */
    double angle_distortion_max;
    double uniformity;           /* sqrt(U(c)) of the chosen form */
    int flipped_faces;           /* all of them belong to singular points (zeros inside faces) */
    int zeros_placed;            /* 1: zero placement replaced the uniform form */
    double zero_site_score;      /* the chosen form's worst zero site (zero_sites.h); 0 without placement */
    int coef_offset;             /* into osdm_holomorphic.coefficients, 2g entries */
} osdm_conformal_stats;

/* A zero of the chosen form: a cluster of vertices of nonzero winding index and
 * of flipped faces (a zero inside a face flips its linear image), see forms.c. */
typedef struct osdm_singular_point {
    int vertex;                  /* representative: the cluster's vertex where |w| is smallest */
    int order;                   /* summed zero order of the merged cluster */
    int component;
} osdm_singular_point;

typedef struct osdm_holomorphic {
    int ncomp;                   /* eligible components (closed, genus >= 1) */
    osdm_conformal_stats *stats; /* ncomp */
    double *coefficients;        /* the chosen c of each component, concatenated */
    int ncoef;
    double *omega;               /* 2 * ne: (re, im) of the chosen form per edge; 0 off eligible components */
    int *vertex_order;           /* nv: zero order at each vertex (0 regular) */
    unsigned char *face_flipped; /* nf: image not clearly positive, or the form nearly vanishes (forms.c) */
    int nsing;
    osdm_singular_point *sing;
    /* Harmonic basis and conjugates, per eligible component: 2g forms each of ne values. */
    double **basis;              /* ncomp arrays of 2g * ne */
    double **conjugate;          /* ncomp arrays of 2g * ne */
} osdm_holomorphic;

/* True when component c is closed and of genus >= 1. */
int osdm_holomorphic_eligible(const osdm_mesh *m, int c);

osdm_status osdm_holomorphic_compute(const osdm_mesh *m, const osdm_homology *hb,
                                     const osdm_holomorphic_options *opt, osdm_holomorphic *out,
                                     osdm_error *err);
void osdm_holomorphic_free(osdm_holomorphic *h);

/* Texture coordinates per triangle corner (6 * nf doubles) by integrating the chosen
 * form over the surface cut along the homology generators; corners of other
 * components get (0, 0). `scale` multiplies them (checkerboards). */
osdm_status osdm_holomorphic_uv(const osdm_mesh *m, const osdm_homology *hb, const osdm_holomorphic *h,
                                double scale, double *uv, osdm_error *err);

#endif
