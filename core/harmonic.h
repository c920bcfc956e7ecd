/* harmonic.h (internal): harmonic projection of closed 1-forms on one component,
 * with the wedge-product and inner-product matrices the Hodge star needs
 * (DESIGN 4.3 steps 2-3). The cotangent Laplacian of the chosen triangulation
 * (the mesh's own, or its intrinsic Delaunay triangulation: see forms.h) is
 * factorised once for all forms, one vertex pinned. */
#ifndef OSDM_INTERNAL_HARMONIC_H
#define OSDM_INTERNAL_HARMONIC_H

#include "forms.h"

typedef struct osdm_harmonic_result {
    int n;                    /* forms */
    int laplacian;            /* OSDM_LAPLACIAN_COTAN or OSDM_LAPLACIAN_INTRINSIC_DELAUNAY */
    int negative_weights;     /* on the mesh's own triangulation */
    int flips;                /* intrinsic Delaunay flips */
    double coclosed_residual; /* max over forms of |delta h|_2 / |(sum_j |w_ij h_ij|)_i|_2 */
    double wedge[256];        /* n x n: int h_j ^ h_k */
    double inner[256];        /* n x n: int h_j ^ *h_k */
} osdm_harmonic_result;

/* forms: n closed 1-forms of component comp, n * ne edge values (layout of forms.h);
 * replaced in place by their harmonic representatives h = w + df. */
osdm_status osdm_harmonic_project(const osdm_mesh *m, int comp, osdm_laplacian_kind kind, double *forms,
                                  int n, osdm_harmonic_result *out, osdm_error *err);
void osdm_harmonic_result_free(osdm_harmonic_result *r);

#endif
