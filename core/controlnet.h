/* controlnet.h (internal): the reduced control net of the manifold spline
 * (DESIGN 4.8): one control point per distinct knot set X^I_beta, its key, and
 * the stencil table that makes control points from base vertices (Greville
 * quasi-interpolation). Owns nothing about evaluation (patch.h does).
 *
 * Keys. X^I_beta = {t_{i0,0..b0-1}, t_{i1,0..b1-1}, t_{i2,0..b2-1}} depends only
 * on the corners with beta_c > 0, so
 *   one corner  (beta = n e_c):            vertex key  (v)
 *   two corners (beta_a, beta_b >= 1):      edge key    (e, m), m = beta at
 *                                           origin(edge_he[e]), 1 <= m <= n-1
 *   three corners (all beta_c >= 1):        face key    (t, beta)
 * over every face of the components the atlas covers (atlas in_domain), so the
 * count is V + (n-1) E + (n-1)(n-2)/2 F summed over those components.
 * Index order: vertex keys by vertex id, then edge keys by edge id and
 * increasing m, then face keys by face id and the DMS beta order (dms.h).
 *
 * Greville stencils. The Greville site of a key is the mean of its X in the
 * frame of its home face (vertex v: face(vert_he[v]); edge e: face(edge_he[e]);
 * face key: the face), located among the faces sharing a vertex with the home
 * face developed into that frame (the face whose smallest barycentric
 * coordinate is largest); the stencil is that face's three base vertices with
 * the site's barycentric coordinates (from cross products of differences,
 * normalised to sum 1). Chart-linear base data is reproduced exactly.
 */
#ifndef OSDM_INTERNAL_CONTROLNET_H
#define OSDM_INTERNAL_CONTROLNET_H

#include <stddef.h>

#include "atlas.h"
#include "knots.h"

typedef enum osdm_cp_kind { OSDM_CP_VERTEX = 0, OSDM_CP_EDGE = 1, OSDM_CP_FACE = 2 } osdm_cp_kind;

typedef struct osdm_cp_key {
    int kind;     /* osdm_cp_kind */
    int id;       /* vertex, edge or face */
    int beta[3];  /* edge: beta[0] = m (multiplicity at origin(edge_he[e])); face: beta over its corners */
} osdm_cp_key;

typedef struct osdm_controlnet {
    int degree;
    int ncp;                 /* control points */
    int nvert, nedge, nface; /* keys of each kind */
    int *vert_cp;            /* nv: control point of vertex v, -1 if not covered */
    int *edge_cp;            /* ne: control point of (e, m = 1), then m = 2 .. n-1 follow; -1 if not covered */
    int *face_cp;            /* nf: first face key of t ((n-1)(n-2)/2 in beta order); -1 if none */
    osdm_cp_key *key;        /* ncp */
    /* stencils (CSR): control point i = sum_k weight[k] base[index[k]], k in [offset[i], offset[i+1]) */
    int *stencil_offset;     /* ncp + 1 */
    int *stencil_index;
    double *stencil_weight;
    int *greville_face;      /* ncp: the face the Greville site was located in */
} osdm_controlnet;

osdm_status osdm_controlnet_create(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                                   osdm_controlnet *out, osdm_error *err);
void osdm_controlnet_free(osdm_controlnet *cn);

/* Replaces cn's stencil table (CSR, as in osdm_controlnet) by off/idx/w, which cn takes over. */
void osdm_controlnet_set_stencils(osdm_controlnet *cn, int *off, int *idx, double *w);

/* Fitted control points (osdm_spline_options.control_points = OSDM_CONTROL_FIT, see
 * controlnet_fit.c): each control point's stencil becomes the blossom, at its key's knots,
 * of a moving-least-squares polynomial of degree min(n, 3) centred at its Greville site,
 * fitted to the data vertices (is_data[v]: vertices whose data is their own) of its home
 * face's neighbourhood developed into the home face's frame (grown ring by ring until it
 * holds enough of them, kept to one sheet: no more than 2 pi around any vertex). Weights
 * (1 - r)^4 (4 r + 1) over 1.5 times the distance to the 2K-th nearest sample (K terms);
 * terms of degree >= 2 damped by 1e-3 of the normal matrix's mean diagonal, so affine data
 * is fitted exactly: linear precision and constants (weights summing to 1) stay. Only home
 * faces with fit_face[t] (NULL: all); a control point that gets no fit (too few samples, a
 * neighbourhood that does not develop) takes its Greville site on the fitted positions of
 * the vertices around it where they have one, else keeps its Greville row. *nfitted: the
 * rows fitted. */
osdm_status osdm_controlnet_fit(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                                const unsigned char *is_data, const unsigned char *fit_face, osdm_controlnet *cn,
                                int *nfitted, osdm_error *err);

/* Fitted control points without a development, for components where the chart fit does not
 * apply (zeros of the form, a boundary of negative Euler characteristic, away from a pole;
 * spline.c chooses): each control point homed on a face with fit_face[t] becomes the
 * blossom, at its key's
 * knots, of a moving-least-squares quadratic (linear for degree 1) in the tangent plane at
 * its Greville site (normal: the area-weighted normals around the home face's corners),
 * fitted to the data vertices in the rings around the home face (grown until they hold
 * 3 K of them); the knots reach the plane through the home face's affine map from its chart
 * to 3-D. Samples on another sheet over the plane (a vertex normal more than 60 degrees from
 * the plane's, or a vertex more than 45 degrees off the plane seen from the site) are left
 * out. Weights and damping as in osdm_controlnet_fit (constants and data linear in 3-D are
 * reproduced: positions on a flat region stay on it). blend (NULL: all 1): per control point,
 * the fitted row is blend[i] fit + (1 - blend[i]) the row it replaces (0: the row stays, not
 * fitted). A row without a fit stays. Needs positions (none: nothing changes). *nfitted: the
 * rows fitted (blend > 0). */
osdm_status osdm_controlnet_fit_tangent(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                                        const unsigned char *is_data, const unsigned char *fit_face,
                                        const double *blend, osdm_controlnet *cn, int *nfitted, osdm_error *err);

/* Control point of (face t, beta) (|beta| = n, beta over t's corners); -1 if t is not covered. */
int osdm_controlnet_index(const osdm_controlnet *cn, const osdm_mesh *m, int t, const int beta[3]);

/* Bytes the net holds. */
size_t osdm_controlnet_bytes(const osdm_controlnet *cn, const osdm_mesh *m);

#endif
