/* laplacian.h (internal): cotangent weights, the cotangent Laplacian (as
 * triplets for solver.h), its pinned SPD version, and the intrinsic Delaunay
 * triangulation by edge flips (the project's remedy for obtuse triangles).
 *
 * Input is raw arrays, no osdm_mesh needed:
 *   tri[3*nf]   corners of triangle t are tri[3t+0..2], counter-clockwise;
 *   half-edge h = 3t+k goes from corner k to corner k+1 (mod 3) of triangle t,
 *               so the angle opposite h is at corner k+2 (mod 3);
 *   len[3*nf]   len[h] = length of half-edge h (both halves of an edge carry
 *               the same length);
 *   twin[3*nf]  the opposite half-edge, -1 on the boundary.
 * Intrinsic triangulations may contain self-loops (an edge from a vertex to
 * itself) and multi-edges (two vertices joined by several edges): everything
 * here works on half-edges, never on vertex pairs, except
 * osdm_twins_from_triangles, which is for ordinary (extrinsic) meshes.
 *
 * Conventions:
 *   cot[h]    cotangent of the angle opposite half-edge h in its triangle,
 *             cot = (b^2 + c^2 - a^2) / (4 A) from lengths (A by Kahan's stable
 *             Heron formula), dot(u, v) / |u x v| from positions.
 *   weight[h] the cotangent weight of h's edge, w = (cot a + cot b)/2 =
 *             (cot[h] + cot[twin[h]])/2, or cot[h]/2 on the boundary; both
 *             halves of an edge hold the same value.
 *   L         the cotangent Laplacian, positive semidefinite convention:
 *             L_ii = sum_j w_ij, L_ij = -w_ij (summed over all edges joining
 *             i and j). Self-loops contribute nothing: (u_i - u_i)^2 = 0.
 * L is exactly the P1 finite-element stiffness matrix, u'Lu = int |grad u|^2
 * over the piecewise linear interpolant u: so it is positive SEMIdefinite even
 * when some weights are negative (obtuse triangles: a weight is negative when
 * the two opposite angles sum to more than pi), with kernel = the functions
 * constant on each connected component. Pinning (removing) one vertex per
 * component makes it SPD. Negative weights break the discrete maximum
 * principle, not definiteness; intrinsic Delaunay removes them on interior
 * edges (below).
 *
 * Degenerate triangles are refused with OSDM_ERR_NUMERICAL naming the
 * triangle: a non-positive or non-finite length, a violated triangle
 * inequality, or area A <= DBL_EPSILON * (a^2 + b^2 + c^2) (relative, since
 * roundoff makes exactly collinear triangles come out with tiny areas).
 * Non-finite positions give OSDM_ERR_NONFINITE, indices out of range
 * OSDM_ERR_INDEX_RANGE, inconsistent twins OSDM_ERR_INVALID_ARGUMENT.
 */
#ifndef OSDM_INTERNAL_LAPLACIAN_H
#define OSDM_INTERNAL_LAPLACIAN_H

#include <stddef.h>

#include "osdm/osdm_error.h"

/* ---- building blocks ------------------------------------------------------ */

/* len[h] = |pos[dest(h)] - pos[origin(h)]| (pos: xyz per vertex). */
osdm_status osdm_edge_lengths_from_positions(int nv, const double *pos, int nf, const int *tri, double *len,
                                             osdm_error *err);

/* cot[3nf] from lengths; area[nf] may be NULL. */
osdm_status osdm_cotangents_from_lengths(int nf, const double *len, double *cot, double *area, osdm_error *err);

/* cot[3nf] from positions (vector formula, more accurate than lengths for
 * thin triangles); area[nf] may be NULL. */
osdm_status osdm_cotangents_from_positions(int nv, const double *pos, int nf, const int *tri, double *cot,
                                           double *area, osdm_error *err);

/* twin[3nf] of an ordinary mesh by matching vertex pairs: a->b with b->a.
 * Refuses (OSDM_ERR_NONMANIFOLD_EDGE) a directed pair used twice, and
 * (OSDM_ERR_DEGENERATE_FACE) a triangle with a repeated corner. Not for
 * intrinsic triangulations: give their twins explicitly. */
osdm_status osdm_twins_from_triangles(int nv, int nf, const int *tri, int *twin, osdm_error *err);

/* Statistics of the weights, one entry per undirected edge. */
typedef struct osdm_cotan_stats {
    int nedges;             /* undirected edges (a boundary half-edge is one edge) */
    int nboundary;          /* edges on the boundary */
    int nloops;             /* self-loop edges (origin == destination) */
    int nnegative;          /* edges with w < 0 (obtuse pairs), boundary included */
    int nnegative_interior; /* interior edges with w < 0 */
    double min_weight;      /* the most negative (smallest) weight; 0 if no edge */
    int min_weight_he;      /* a half-edge of that edge, -1 if no edge */
    double min_interior_weight; /* smallest weight of an interior edge (+inf if none) */
    double max_weight;
} osdm_cotan_stats;

/* weight[3nf] from cot and twin (twin NULL = all boundary); stats may be
 * NULL; tri is only used to count self-loops (NULL: nloops = 0). */
void osdm_cotan_weights(int nf, const int *tri, const double *cot, const int *twin, double *weight,
                        osdm_cotan_stats *stats);

/* ---- the Laplacian -------------------------------------------------------- */

/* The cotangent Laplacian of a triangulation, as triplets ready for
 * osdm_spd_solver_create with OSDM_SPD_ONE_TRIANGLE:
 *   entries 0 .. nv-1:  (v, v, L_vv) for every vertex (0 for an unused one);
 *   then one entry per undirected edge that is not a self-loop:
 *                       (max(i,j), min(i,j), -w_ij).
 * Multi-edges give repeated (i, j) entries, which the solver sums; nnz =
 * nv + nedges - nloops. Owns all its arrays. */
typedef struct osdm_laplacian {
    int nv, nf;
    double *cot;     /* 3nf */
    double *weight;  /* 3nf, per half-edge (see above) */
    double *area;    /* nf */
    int ncomp;       /* connected components of the triangles (through shared corners) */
    int *comp;       /* nv: component of each vertex, -1 for a vertex in no triangle */
    size_t nnz;
    int *row, *col;
    double *val;
    osdm_cotan_stats stats;
} osdm_laplacian;

/* From positions (pos: xyz per vertex). Twins are found by vertex pairs. */
osdm_status osdm_laplacian_from_positions(int nv, const double *pos, int nf, const int *tri, osdm_laplacian *L,
                                          osdm_error *err);

/* From edge lengths (the entry used by intrinsic / flat-metric code). twin may
 * be NULL for an ordinary mesh (then found by vertex pairs); an intrinsic
 * triangulation must pass it. Twins are checked: twin[twin[h]] == h, reversed
 * endpoints, equal lengths (relative 1e-12). */
osdm_status osdm_laplacian_from_lengths(int nv, int nf, const int *tri, const int *twin, const double *len,
                                        osdm_laplacian *L, osdm_error *err);

/* Frees the arrays and zeroes *L (NULL or a zeroed struct is fine). */
void osdm_laplacian_free(osdm_laplacian *L);

/* y = L x (nv values each; y must not overlap x). */
void osdm_laplacian_apply(const osdm_laplacian *L, const double *x, double *y);

/* pins[c] = the smallest vertex of component c (pins has L->ncomp entries):
 * a valid choice for osdm_laplacian_pin. */
void osdm_laplacian_component_pins(const osdm_laplacian *L, int *pins);

/* ---- pinned (SPD) system -------------------------------------------------- */

/* The Laplacian with the pinned vertices' rows and columns REMOVED (not
 * replaced by identity rows): an n x n SPD matrix over the free vertices,
 * n = (vertices in some triangle) - (pinned vertices). Vertices in no triangle
 * are excluded like pinned ones (their rows are zero). The entries of L
 * between a free and a pinned vertex are kept apart (couple_*) to move known
 * pinned values to the right-hand side. */
typedef struct osdm_pinned_laplacian {
    int nv;          /* full size */
    int n;           /* reduced size */
    int *reduced;    /* nv: reduced index of a free vertex, -1 if pinned or unused */
    int *vertex;     /* n: vertex of each reduced index (increasing) */
    size_t nnz;      /* reduced matrix, OSDM_SPD_ONE_TRIANGLE triplets (row >= col) */
    int *row, *col;
    double *val;
    size_t ncouple;  /* L_{free, pinned} entries: row = reduced index, vertex = pinned vertex */
    int *couple_row, *couple_vertex;
    double *couple_val;
} osdm_pinned_laplacian;

/* Pins the npin vertices pins[] (each in range, used by a triangle, listed
 * once). Every component must contain at least one pinned vertex (else
 * OSDM_ERR_INVALID_ARGUMENT naming it: its block would be singular); more
 * than one per component is allowed (Dirichlet conditions). */
osdm_status osdm_laplacian_pin(const osdm_laplacian *L, int npin, const int *pins, osdm_pinned_laplacian *P,
                               osdm_error *err);

void osdm_pinned_laplacian_free(osdm_pinned_laplacian *P);

/* Reduced right-hand sides for L u = b with u fixed at the pinned vertices:
 * b_red[r] = b[vertex[r]] - sum_{pinned p} L_{vertex[r], p} u[p], for nrhs
 * columns (b, u: nv x nrhs column-major; u NULL = 0; b_red: n x nrhs). */
void osdm_pinned_rhs(const osdm_pinned_laplacian *P, int nrhs, const double *b, const double *u, double *b_red);

/* Full-size solution: x[vertex[r]] = x_red[r]; pinned / unused vertices take
 * u's value (u NULL = 0). nv x nrhs column-major. */
void osdm_pinned_expand(const osdm_pinned_laplacian *P, int nrhs, const double *x_red, const double *u, double *x);

/* ---- intrinsic Delaunay triangulation ------------------------------------- */

/* Edge flips on the edge lengths (Bobenko-Springborn 2007; Fisher,
 * Springborn, Schroeder, Sharp 2007): an interior edge h with opposite
 * cotangents ca = cot[h], cb = cot[twin[h]] is flipped while
 *     ca + cb < -tol * (K_t + K_s),   K = (a^2 + b^2 + c^2) / (4 A)
 * (K, the sum of the three cotangents of a triangle, scales the roundoff of a
 * cotangent). ca + cb < 0 means the opposite angles sum to more than pi, so
 * the quad of the two triangles is convex and the flip is valid; its new
 * length comes from laying the quad out in the plane. The result has the same
 * vertex set, the same number of triangles and edges, the same total area,
 * the same metric (a flat mesh stays flat: the cotan Laplacian keeps its
 * linear precision) and every interior weight >= -tol (K_t + K_s) / 2.
 * Boundary edges are never flipped, and their weight is cot/2 of a single
 * angle: it is negative whenever that angle is obtuse, before and after (flips
 * of neighbouring interior edges change that angle, so the number of negative
 * boundary weights can go up or down: measured 60 -> 84 on a jittered planar
 * obtuse grid). stats.nnegative counts them, stats.nnegative_interior does not.
 * The Laplacian stays PSD either way (see above).
 * The triangulation is kept as half-edge arrays (h = 3t+k as above, the two
 * triangles of a flip rewritten in place), so self-loops and multi-edges
 * appear and are handled. */
typedef struct osdm_delaunay_options {
    double tol;          /* default 1e-13 */
    long long max_flips; /* give up (OSDM_ERR_NUMERICAL) beyond this; default 0 = 1000 * 3nf + 10^6 */
    /* Optional closed 1-forms carried through the flips, in place: nforms blocks of
     * 3nf half-edge values (form q's value along h at forms[q * 3nf + h]). A flipped
     * edge c -> d takes the value along c -> a -> d of its quad, so closedness and
     * periods are kept exactly. Default 0 / NULL. */
    int nforms;
    double *forms;
} osdm_delaunay_options;

typedef struct osdm_intrinsic_delaunay {
    int nv, nf;
    int *tri;        /* 3nf: vertex ids of the input */
    int *twin;       /* 3nf */
    double *len;     /* 3nf */
    double *cot;     /* 3nf */
    double *weight;  /* 3nf: Laplacian weights of the Delaunay triangulation */
    long long nflips;
    osdm_cotan_stats stats;
} osdm_intrinsic_delaunay;

void osdm_delaunay_options_default(osdm_delaunay_options *opt);

/* tri, twin (required), len as described at the top; opt NULL = defaults. The
 * Laplacian is then osdm_laplacian_from_lengths(D.nv, D.nf, D.tri, D.twin,
 * D.len, ...). */
osdm_status osdm_intrinsic_delaunay_build(int nv, int nf, const int *tri, const int *twin, const double *len,
                                          const osdm_delaunay_options *opt, osdm_intrinsic_delaunay *D,
                                          osdm_error *err);

void osdm_intrinsic_delaunay_free(osdm_intrinsic_delaunay *D);

#endif
