/* simplex.h (internal): bivariate simplex splines M(u|V) in the factor-free
 * normalisation, the half-open rule that makes their degree-0 pieces tile the
 * plane, the choice of the recurrence triple W, and a memoised evaluator with
 * derivatives up to second order. Owns nothing mesh-related; dms.c builds the
 * DMS basis on top of these primitives (DESIGN 4.7).
 *
 * Definitions (V a set of m = k + 3 planar knots, k >= 0 the degree):
 *   k = 0: M(u|a,b,c) = [u in the half-open triangle abc] / area(abc)
 *          (0 when abc is degenerate);
 *   k > 0: M(u|V) = sum_j lambda_j(u|W) M(u|V \ w_j), W = (w0,w1,w2) an
 *          affinely independent triple of V, lambda its barycentric coordinates;
 *   D_y M(u|V) = k sum_j mu_j(y|W) M(u|V \ w_j), mu_j(y|W) = grad(lambda_j) . y;
 *   second derivatives by applying the derivative rule twice.
 * The result does not depend on W in exact arithmetic; the rule below keeps the
 * rounding error small (DESIGN 4.7).
 *
 * Half-open rule. A point u with lambda_j(u) = 0 (exactly, decided by an exact
 * orientation predicate) belongs to the triangle iff lambda_j increases along
 * the fixed direction OSDM_SIMPLEX_DIR; when the edge is parallel to it the
 * second direction OSDM_SIMPLEX_DIR2 decides. Equivalently: u is treated as
 * u + eps d + eps^2 d2 for an infinitesimal eps > 0, so every simplex spline is
 * evaluated as its limit from that side, consistently for all knot sets.
 *
 * W rule (OSDM_SIMPLEX_W_CLOUDS), for a knot subset S with cloud labels:
 *   - >= 3 clouds present: the last knot (highest index) of each of the first
 *     three clouds present (in order of their first knot's index); if that
 *     triple is degenerate, the rule below for 2 clouds;
 *   - 2 clouds present: the triple of largest |area| that takes knots from both
 *     clouds (never a triple from one cloud);
 *   - 1 cloud: the triple of largest |area|.
 *   Ties go to the lexicographically first triple (index order).
 * OSDM_SIMPLEX_W_FIRST takes the first affinely independent triple in index
 * order; it exists only to measure what a careless choice costs.
 */
#ifndef OSDM_INTERNAL_SIMPLEX_H
#define OSDM_INTERNAL_SIMPLEX_H

#include <stdint.h>

#include "osdm/osdm_error.h"

#define OSDM_SIMPLEX_MAX_KNOTS 64

/* Tie-break directions of the half-open rule: d = (cos 0.5, sin 0.5), d2 = d rotated by +90 degrees. */
#define OSDM_SIMPLEX_DIR_X 0.87758256189037276
#define OSDM_SIMPLEX_DIR_Y 0.47942553860420301
#define OSDM_SIMPLEX_DIR2_X (-0.47942553860420301)
#define OSDM_SIMPLEX_DIR2_Y 0.87758256189037276

typedef enum osdm_simplex_wrule {
    OSDM_SIMPLEX_W_CLOUDS = 0,
    OSDM_SIMPLEX_W_FIRST = 1
} osdm_simplex_wrule;

/* Exact sign (+1, 0, -1) of orient(a,b,c) = (b-a) x (c-a): +1 when a,b,c turn
 * counter-clockwise. Floating-point filter, exact expansion arithmetic when the
 * filter cannot decide. Exactly antisymmetric under swapping any two points. */
int osdm_orient2d_sign(const double a[2], const double b[2], const double c[2]);
/* The exact part alone (no filter). */
int osdm_orient2d_sign_exact(const double a[2], const double b[2], const double c[2]);

/* The same, with the filter inlined (hot paths). */
static inline int osdm_orient2d_sign_fast(const double a[2], const double b[2], const double c[2])
{
    double detleft = (a[0] - c[0]) * (b[1] - c[1]);
    double detright = (a[1] - c[1]) * (b[0] - c[0]);
    double det = detleft - detright;
    double bound = 3.3306690738754716e-16 * ((detleft < 0 ? -detleft : detleft) +
                                             (detright < 0 ? -detright : detright));
    if (det > bound) return 1;
    if (-det > bound) return -1;
    /* Both products exactly zero because a factor is (points on a knot line through
     * equal coordinates, common at tessellation vertices): the sign is exactly 0. */
    if ((a[0] == c[0] || b[1] == c[1]) && (a[1] == c[1] || b[0] == c[0])) return 0;
    return osdm_orient2d_sign_exact(a, b, c);
}

/* Tie-break of the half-open rule for a point on the line p->q: the sign of
 * (q-p) x d, else of (q-p) x d2; 0 only when p == q. */
static inline int osdm_simplex_tiebreak(const double p[2], const double q[2])
{
    double ex = q[0] - p[0], ey = q[1] - p[1];
    double c = ex * OSDM_SIMPLEX_DIR_Y - ey * OSDM_SIMPLEX_DIR_X;
    if (c != 0.0) return c > 0.0 ? 1 : -1;
    c = ex * OSDM_SIMPLEX_DIR2_Y - ey * OSDM_SIMPLEX_DIR2_X;
    if (c != 0.0) return c > 0.0 ? 1 : -1;
    return 0;
}

/* Side of u relative to the directed line p->q under the half-open rule: the
 * exact sign of orient(p,q,u), or where that is 0 the tie-break above.
 * side(p,q,u) == -side(q,p,u) always. */
static inline int osdm_simplex_side(const double p[2], const double q[2], const double u[2])
{
    int s = osdm_orient2d_sign_fast(p, q, u);
    return s ? s : osdm_simplex_tiebreak(p, q);
}

/* Half-open test for a triangle known to be counter-clockwise. */
static inline int osdm_simplex_halfopen_inside_ccw(const double a[2], const double b[2],
                                                   const double c[2], const double u[2])
{
    return osdm_simplex_side(a, b, u) > 0 && osdm_simplex_side(b, c, u) > 0 &&
           osdm_simplex_side(c, a, u) > 0;
}

/* 1 if u lies in the half-open triangle abc (either orientation), else 0;
 * 0 for a degenerate triangle. */
int osdm_simplex_halfopen_inside(const double a[2], const double b[2], const double c[2],
                                 const double u[2]);

/* Chooses W among the m points pts[2*i] (m >= 3) by `rule`; cloud[i] labels the
 * clouds (NULL: one cloud). Writes the indices (increasing) to w; returns 0, or
 * -1 when every triple is degenerate. */
int osdm_simplex_choose_w(const double *pts, const int *cloud, int m, osdm_simplex_wrule rule,
                          int w[3]);

/* Coefficients of the barycentric coordinates with respect to W = (w0,w1,w2):
 * c[0..5] = w0, w1, w2 and c[6] = 1 / D, D = (w1-w0) x (w2-w0) computed from
 * the two shortest edges. The step below evaluates
 *   lambda_0 = ((w1-u) x (w2-u)) / D, lambda_1 = ((w2-u) x (w0-u)) / D,
 *   lambda_2 = ((w0-u) x (w1-u)) / D,
 * each from differences to u, so that none loses digits when W is a thin
 * triangle spanning two small clouds far apart (an affine form around one
 * corner loses a factor distance / cloud radius). Returns 0, or -1 if W is
 * degenerate (c untouched). */
#define OSDM_SIMPLEX_NCOEF 7
int osdm_simplex_lambda_coefs(const double w0[2], const double w1[2], const double w2[2],
                              double c[OSDM_SIMPLEX_NCOEF]);

/* One recurrence step: out = M, Mx, My, Mxx, Mxy, Myy of a degree-k spline from
 * its three children's values ch[j] (same layout, child j = V \ w_j) and the
 * coefficients c of simplex_lambda_coefs. nderiv 0, 1, 2 limits what is
 * computed (out entries beyond it are set to 0). */
static inline void osdm_simplex_combine(const double c[OSDM_SIMPLEX_NCOEF], int k, const double u[2],
                                        int nderiv, const double *ch0, const double *ch1,
                                        const double *ch2, double out[6])
{
    const double inv = c[6];
    double ax = c[0] - u[0], ay = c[1] - u[1];
    double bx = c[2] - u[0], by = c[3] - u[1];
    double cx = c[4] - u[0], cy = c[5] - u[1];
    double l0 = (bx * cy - by * cx) * inv;
    double l1 = (cx * ay - cy * ax) * inv;
    double l2 = (ax * by - ay * bx) * inv;
    out[0] = l0 * ch0[0] + l1 * ch1[0] + l2 * ch2[0];
    if (nderiv >= 1) {
        /* grad lambda_0 = (w1y - w2y, w2x - w1x) / D, and cyclically */
        double kk = (double)k * inv;
        double g0x = c[3] - c[5], g0y = c[4] - c[2];
        double g1x = c[5] - c[1], g1y = c[0] - c[4];
        double g2x = c[1] - c[3], g2y = c[2] - c[0];
        out[1] = kk * (g0x * ch0[0] + g1x * ch1[0] + g2x * ch2[0]);
        out[2] = kk * (g0y * ch0[0] + g1y * ch1[0] + g2y * ch2[0]);
        if (nderiv >= 2) {
            out[3] = kk * (g0x * ch0[1] + g1x * ch1[1] + g2x * ch2[1]);
            out[4] = kk * (g0x * ch0[2] + g1x * ch1[2] + g2x * ch2[2]);
            out[5] = kk * (g0y * ch0[2] + g1y * ch1[2] + g2y * ch2[2]);
        } else {
            out[3] = out[4] = out[5] = 0.0;
        }
    } else {
        out[1] = out[2] = out[3] = out[4] = out[5] = 0.0;
    }
}

/* Memo workspace of the generic evaluator: a hash table of knot subsets
 * (bitmasks over the current knot list). One per thread; no allocation after
 * creation. capacity: the most distinct subsets one session may visit
 * (rounded up to a power of two, times two for the load factor). */
typedef struct osdm_simplex_ws osdm_simplex_ws;

osdm_status osdm_simplex_ws_create(int capacity, osdm_simplex_ws **out, osdm_error *err);
void osdm_simplex_ws_destroy(osdm_simplex_ws *ws);

/* Starts a session: knots (2*m doubles, m <= 64), optional cloud labels (m
 * ints, NULL = one cloud), the point u, nderiv 0..2 and the W rule. The arrays
 * must stay alive until the session ends. Memoised values are shared by all
 * osdm_simplex_eval_subset calls of the session. */
osdm_status osdm_simplex_begin(osdm_simplex_ws *ws, const double *knots, const int *cloud, int m,
                               const double u[2], int nderiv, osdm_simplex_wrule rule,
                               osdm_error *err);

/* M(u|V), V = the knots whose bit is set in `subset` (at least 3), written to
 * out[6] = M, Mx, My, Mxx, Mxy, Myy (derivatives beyond nderiv are 0).
 * OSDM_ERR_LIMIT when the memo is full, OSDM_ERR_INVALID_ARGUMENT for a bad subset. */
osdm_status osdm_simplex_eval_subset(osdm_simplex_ws *ws, uint64_t subset, double out[6],
                                     osdm_error *err);

/* Convenience: one session, M(u|all m knots). */
osdm_status osdm_simplex_eval(osdm_simplex_ws *ws, const double *knots, const int *cloud, int m,
                              const double u[2], int nderiv, double out[6], osdm_error *err);

/* Number of distinct subsets the current session has evaluated (memo entries). */
int osdm_simplex_ws_entries(const osdm_simplex_ws *ws);

#endif
