/* dms.h (internal): the DMS (triangular B-spline) basis over a planar
 * triangulation with one knot cloud per vertex, independent of meshes
 * (DESIGN 4.6-4.7). A later layer develops a mesh neighbourhood into the plane,
 * builds an osdm_dms_domain on it and evaluates through this header.
 *
 * Conventions
 *   Degree n (0 <= n <= OSDM_DMS_MAX_DEGREE). Vertex v has the knot cloud
 *   t_{v,0} = v (its position), t_{v,1..n} (input). Global knot id of t_{v,j}:
 *   v * (n + 1) + j.
 *   Face I = (i0, i1, i2), counter-clockwise expected (a clockwise face works
 *   too; validity is then measured against its own orientation).
 *   For |beta| = n:
 *     V^I_beta     = {t_{i0,0..b0}, t_{i1,0..b1}, t_{i2,0..b2}}   (n + 3 knots)
 *     X^I_beta     = (t_{i0,0..b0-1}, t_{i1,0..b1-1}, t_{i2,0..b2-1}) (n knots)
 *     Delta^I_beta = [t_{i0,b0}, t_{i1,b1}, t_{i2,b2}]
 *     N^I_beta(u)  = area(Delta^I_beta) * M(u | V^I_beta)      (simplex.h)
 *   A spline is F(u) = sum_I sum_beta c^I_beta N^I_beta(u); with c^I_beta the
 *   blossom of a degree-n polynomial at X^I_beta, F is that polynomial.
 *   Beta ordering (index 0 .. ncoef-1, ncoef = (n+1)(n+2)/2): b0 from n down to
 *   0, then b1 from n-b0 down to 0, b2 = n-b0-b1. For n = 2: (2,0,0) (1,1,0)
 *   (1,0,1) (0,2,0) (0,1,1) (0,0,2).
 *   Output layout of the evaluators: values[(f * ncoef + beta) * 6 + c], c = 0..5
 *   for N, Nx, Ny, Nxx, Nxy, Nyy (derivatives beyond nderiv are written as 0).
 *   Points on knot lines are evaluated as the limit from the side of the fixed
 *   direction of simplex.h's half-open rule, so sums are exact everywhere.
 *
 * Implementation: at creation every simplex spline the recurrence can reach is
 * compiled into one node graph for the whole domain, deduplicated by knot set
 * (a knot set spanning two clouds is shared by the two faces on that edge, one
 * spanning one cloud by the whole star). Each node (one 64-byte line) stores
 * its W (DESIGN's rule, simplex.h) as knot ids, its children, the bounding box
 * and the convex hull of its knots (about 4.2 KB + 4 KB of hulls per face for
 * n = 3). An evaluation walks
 * the graph top-down with a per-evaluation memo in the workspace and cuts
 * every node whose box or hull misses u (its support is that hull), so a
 * point costs about 90 node visits for n = 3 (a face whose box misses u costs
 * one test). dms_cells.h compiles this walk per cell of a patch.
 *
 * Thread safety: a domain is immutable after creation; concurrent evaluations
 * are safe with one workspace per thread. No allocation while evaluating.
 */
#ifndef OSDM_INTERNAL_DMS_H
#define OSDM_INTERNAL_DMS_H

#include <stddef.h>

#include "osdm/osdm_error.h"

#define OSDM_DMS_MAX_DEGREE 8

typedef struct osdm_dms_domain osdm_dms_domain;
typedef struct osdm_dms_workspace osdm_dms_workspace;

typedef struct osdm_dms_desc {
    int degree;           /* n */
    int nverts;
    const double *verts;  /* 2 * nverts: vertex positions = t_{v,0} */
    int nfaces;
    const int *faces;     /* 3 * nfaces: (i0, i1, i2), CCW */
    const double *knots;  /* 2 * nverts * n: t_{v,j} for j = 1..n as absolute
                             positions, at knots[2 * (v * n + j - 1)] */
} osdm_dms_desc;

/* Number of basis functions per face, (n+1)(n+2)/2. */
static inline int osdm_dms_num_coefs(int n) { return (n + 1) * (n + 2) / 2; }
/* beta of index idx in the ordering above; beta_index is its inverse (-1 if |beta| != n). */
void osdm_dms_beta_from_index(int n, int idx, int beta[3]);
int osdm_dms_beta_index(int n, const int beta[3]);

/* Copies the description (the caller's arrays may be freed afterwards) and
 * compiles the node graph. Refuses (OSDM_ERR_INVALID_ARGUMENT, _INDEX_RANGE,
 * _NONFINITE, _DEGENERATE_FACE) bad sizes, indices, non-finite coordinates,
 * repeated corners and zero-area faces. Invalid knots are accepted (check them
 * with osdm_dms_check_knots); a degenerate W makes its node identically 0. */
osdm_status osdm_dms_domain_create(const osdm_dms_desc *desc, osdm_dms_domain **out,
                                   osdm_error *err);
void osdm_dms_domain_destroy(osdm_dms_domain *d);

int osdm_dms_degree(const osdm_dms_domain *d);
int osdm_dms_num_faces(const osdm_dms_domain *d);
int osdm_dms_num_verts(const osdm_dms_domain *d);
/* Distinct simplex splines in the compiled graph, and its size in bytes. */
int osdm_dms_num_nodes(const osdm_dms_domain *d);
size_t osdm_dms_graph_bytes(const osdm_dms_domain *d);
/* The corners of a face (3 ints). */
void osdm_dms_face_verts(const osdm_dms_domain *d, int face, int v[3]);
/* Position of t_{v,j}, 0 <= j <= n. */
void osdm_dms_knot(const osdm_dms_domain *d, int v, int j, double p[2]);

/* X^I_beta of face `face`, beta index `idx`: its n knots as global ids
 * (v*(n+1)+j, in the order t_{i0,0..b0-1}, t_{i1,..}, t_{i2,..}) and/or
 * positions (2n doubles), and area(Delta^I_beta) (the factor of N^I_beta);
 * each output pointer may be NULL. */
void osdm_dms_control_knots(const osdm_dms_domain *d, int face, int idx, int *knot_ids,
                            double *pos, double *delta_area);

/* Bounding box [xmin, xmax, ymin, ymax] of the three clouds of a face: every
 * N^face_beta vanishes outside it. */
void osdm_dms_face_bbox(const osdm_dms_domain *d, int face, double bb[4]);
/* 1 if a basis function of `face` can be nonzero at u (u in the closed box), else 0. */
int osdm_dms_face_may_touch(const osdm_dms_domain *d, int face, const double u[2]);

/* Workspace of one thread for one domain: sized by the graph (about 100 bytes a node: the
 * walk's memo and the zeroed values of the compiled cells, dms_cells.h). */
osdm_status osdm_dms_workspace_create(const osdm_dms_domain *d, osdm_dms_workspace **out,
                                      osdm_error *err);
void osdm_dms_workspace_destroy(osdm_dms_workspace *ws);

/* All ncoef basis functions of one face at u, values[beta * 6 + c] (layout
 * above), nderiv 0, 1 or 2. */
osdm_status osdm_dms_eval_face(const osdm_dms_domain *d, int face, const double u[2], int nderiv,
                               double *values, osdm_dms_workspace *ws, osdm_error *err);

/* The basis functions of the given faces (any order, repeats allowed) at one
 * point, values[(i * ncoef + beta) * 6 + c] for faces[i]; simplex splines
 * shared between the faces are computed once. */
osdm_status osdm_dms_eval_faces(const osdm_dms_domain *d, int nfaces, const int *faces,
                                const double u[2], int nderiv, double *values,
                                osdm_dms_workspace *ws, osdm_error *err);

/* Distinct simplex splines (graph nodes) the last evaluation with this
 * workspace touched, zero ones included (a statistic; scans the workspace). */
int osdm_dms_workspace_visited(const osdm_dms_workspace *ws);

/* The basis functions of every face that may touch u (osdm_dms_face_may_touch),
 * with the simplex splines shared between faces computed once. Writes up to
 * max_faces face ids to faces (increasing) and their values to
 * values[(i * ncoef + beta) * 6 + c]; *nfaces gets the number of faces found
 * (OSDM_ERR_LIMIT, nothing guaranteed in the outputs, if it exceeds max_faces). */
osdm_status osdm_dms_eval_point(const osdm_dms_domain *d, const double u[2], int nderiv,
                                int max_faces, int *faces, double *values, int *nfaces,
                                osdm_dms_workspace *ws, osdm_error *err);

/* Knot validity (DESIGN 4.6) on a description (before or without a domain):
 * for every face I and every |beta| <= n, the relative margin
 *   area(Delta^I_beta) / area(I) (signed; > 0 means I's orientation)
 * is computed; margins <= tol count as violations. */
typedef struct osdm_dms_knot_report {
    double min_margin;  /* smallest margin (+inf with no face) */
    int min_face;       /* where it occurs (-1 with no face) */
    int min_beta[3];
    int nviolations;
    int nchecked;       /* nfaces * (n+1)(n+2)(n+3)/6 */
} osdm_dms_knot_report;

osdm_status osdm_dms_check_knots_desc(const osdm_dms_desc *desc, double tol,
                                      osdm_dms_knot_report *rep, osdm_error *err);
osdm_status osdm_dms_check_knots(const osdm_dms_domain *d, double tol, osdm_dms_knot_report *rep,
                                 osdm_error *err);

/* Knot clouds for a planar triangulation (DESIGN 4.6):
 *   t_{v,j} = v + rho_v (cos theta_vj, sin theta_vj), j = 1..n,
 *   rho_v = f_v * (distance from v to the nearest opposite edge of its star),
 *   f_v = vertex_fraction[v] if vertex_fraction is given, else fraction
 *   (fraction <= 0 selects the default 0.2),
 *   theta_vj = 2 pi frac(0.7548776662466927 (v + 1)) + j * pi (3 - sqrt 5)
 *   (a per-vertex rotation plus golden-angle steps: deterministic and generic).
 * Writes knots_out[2 * (v * n + j - 1)] (the layout of osdm_dms_desc.knots) and,
 * if rho_out is not NULL, rho_out[v]. A vertex in no face gets rho = 0. */
osdm_status osdm_dms_generate_knots(int degree, int nverts, const double *verts, int nfaces,
                                    const int *faces, double fraction,
                                    const double *vertex_fraction, double *knots_out,
                                    double *rho_out, osdm_error *err);

#endif
