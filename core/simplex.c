/* simplex.c: bivariate simplex splines (factor-free normalisation): exact
 * orientation predicate, half-open rule, choice of W, and the generic memoised
 * evaluator over bitmask subsets of up to 64 knots. See simplex.h. */
#include "simplex.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

/* ---------------------------------------------------------------- predicates */

static inline void two_sum(double a, double b, double *s, double *e)
{
    double x = a + b;
    double bv = x - a;
    double av = x - bv;
    *e = (a - av) + (b - bv);
    *s = x;
}

/* Exact sign of sum_i x_i via Shewchuk's GROW-EXPANSION (nonoverlapping,
 * increasing magnitude); the sign is that of the largest nonzero component. */
static int exact_sign_of_sum(const double *x, int n)
{
    double e[16];
    int len = 0;
    for (int i = 0; i < n; ++i) {
        double q = x[i];
        for (int j = 0; j < len; ++j) {
            double h;
            two_sum(q, e[j], &q, &h);
            e[j] = h;
        }
        e[len++] = q;
    }
    for (int j = len - 1; j >= 0; --j) {
        if (e[j] > 0.0) return 1;
        if (e[j] < 0.0) return -1;
    }
    return 0;
}

int osdm_orient2d_sign_exact(const double a[2], const double b[2], const double c[2])
{
    /* ax by - ax cy - cx by - ay bx + ay cx + cy bx as 12 doubles (products split by fma). */
    double p[6], t[12];
    p[0] = a[0] * b[1];
    p[1] = -(a[0] * c[1]);
    p[2] = -(c[0] * b[1]);
    p[3] = -(a[1] * b[0]);
    p[4] = a[1] * c[0];
    p[5] = c[1] * b[0];
    t[0] = fma(a[0], b[1], -p[0]);
    t[1] = -fma(a[0], c[1], p[1]);
    t[2] = -fma(c[0], b[1], p[2]);
    t[3] = -fma(a[1], b[0], p[3]);
    t[4] = fma(a[1], c[0], -p[4]);
    t[5] = fma(c[1], b[0], -p[5]);
    /* Fast stage, still exact: det = sum + sum(small) exactly, where sum and 5 of the
     * small terms come from error-free TwoSums of the p's and the other 6 are the
     * product errors. Summing the small terms naively errs by at most ~10 u sum|small|
     * (u = 2^-53), so a result beyond 44 u sum|small| has det's sign; otherwise the
     * full expansion below decides. */
    double sum = p[0], small[11], asum = 0.0, e = 0.0;
    for (int i = 1; i < 6; ++i) two_sum(sum, p[i], &sum, &small[i - 1]);
    for (int i = 0; i < 6; ++i) small[5 + i] = t[i];
    for (int i = 0; i < 11; ++i) {
        e += small[i];
        asum += fabs(small[i]);
    }
    const double r = sum + e;
    if (fabs(r) > 44.0 * 1.1102230246251565e-16 * asum) return r > 0 ? 1 : -1;
    for (int i = 0; i < 6; ++i) t[6 + i] = p[i];
    return exact_sign_of_sum(t, 12);
}

int osdm_orient2d_sign(const double a[2], const double b[2], const double c[2])
{
    /* Shewchuk's orient2d filter: orient = (a-c) x (b-c); bound (3 + 16 eps) eps. */
    return osdm_orient2d_sign_fast(a, b, c);
}

int osdm_simplex_halfopen_inside(const double a[2], const double b[2], const double c[2],
                                 const double u[2])
{
    int s = osdm_orient2d_sign(a, b, c);
    if (s == 0) return 0;
    if (osdm_simplex_side(a, b, u) != s) return 0;
    if (osdm_simplex_side(b, c, u) != s) return 0;
    if (osdm_simplex_side(c, a, u) != s) return 0;
    return 1;
}

/* ---------------------------------------------------------------- W choice */

static double tri_area2(const double *pts, int i, int j, int k)
{
    const double *a = pts + 2 * i, *b = pts + 2 * j, *c = pts + 2 * k;
    return fabs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

/* Largest-area triple; with need_two, only triples using >= 2 distinct clouds. */
static int largest_triple(const double *pts, const int *cloud, int m, int need_two, int w[3])
{
    double best = 0.0;
    int found = 0;
    for (int i = 0; i < m; ++i)
        for (int j = i + 1; j < m; ++j)
            for (int k = j + 1; k < m; ++k) {
                if (need_two && cloud && cloud[i] == cloud[j] && cloud[j] == cloud[k]) continue;
                double a = tri_area2(pts, i, j, k);
                if (a > best) {
                    best = a;
                    w[0] = i;
                    w[1] = j;
                    w[2] = k;
                    found = 1;
                }
            }
    return found ? 0 : -1;
}

int osdm_simplex_choose_w(const double *pts, const int *cloud, int m, osdm_simplex_wrule rule,
                          int w[3])
{
    if (m < 3) return -1;
    if (rule == OSDM_SIMPLEX_W_FIRST) {
        for (int i = 0; i < m; ++i)
            for (int j = i + 1; j < m; ++j)
                for (int k = j + 1; k < m; ++k)
                    if (osdm_orient2d_sign(pts + 2 * i, pts + 2 * j, pts + 2 * k) != 0) {
                        w[0] = i;
                        w[1] = j;
                        w[2] = k;
                        return 0;
                    }
        return -1;
    }
    /* Distinct clouds in order of first appearance, and the last knot of each. */
    int label[3], last[3], nc = 0;
    if (cloud) {
        for (int i = 0; i < m; ++i) {
            int c;
            for (c = 0; c < nc; ++c)
                if (label[c] == cloud[i]) break;
            if (c == nc) {
                if (nc == 3) continue; /* a fourth cloud: not used for W */
                label[nc++] = cloud[i];
            }
            last[c] = i;
        }
    } else {
        nc = 1;
    }
    if (nc >= 3) {
        int t[3] = {last[0], last[1], last[2]};
        if (osdm_orient2d_sign(pts + 2 * t[0], pts + 2 * t[1], pts + 2 * t[2]) != 0) {
            /* sort increasing */
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2 - a; ++b)
                    if (t[b] > t[b + 1]) {
                        int x = t[b];
                        t[b] = t[b + 1];
                        t[b + 1] = x;
                    }
            w[0] = t[0];
            w[1] = t[1];
            w[2] = t[2];
            return 0;
        }
    }
    if (nc >= 2) return largest_triple(pts, cloud, m, 1, w);
    return largest_triple(pts, NULL, m, 0, w);
}

int osdm_simplex_lambda_coefs(const double w0[2], const double w1[2], const double w2[2],
                              double c[OSDM_SIMPLEX_NCOEF])
{
    const double *w[3] = {w0, w1, w2};
    /* origin at the corner opposite the longest edge: D from the two shortest edges */
    double best = -1.0;
    int o = 0;
    for (int i = 0; i < 3; ++i) {
        const double *p = w[(i + 1) % 3], *q = w[(i + 2) % 3];
        double l = (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]);
        if (l > best) {
            best = l;
            o = i;
        }
    }
    const double *a = w[o], *b = w[(o + 1) % 3], *cc = w[(o + 2) % 3];
    double D = (b[0] - a[0]) * (cc[1] - a[1]) - (b[1] - a[1]) * (cc[0] - a[0]);
    if (D == 0.0 || !isfinite(D) || osdm_orient2d_sign(w0, w1, w2) == 0) return -1;
    c[0] = w0[0];
    c[1] = w0[1];
    c[2] = w1[0];
    c[3] = w1[1];
    c[4] = w2[0];
    c[5] = w2[1];
    c[6] = 1.0 / D;
    return 0;
}

/* ---------------------------------------------------------------- evaluator */

struct osdm_simplex_ws {
    int cap;   /* slots, power of two */
    int bits;
    int used;
    uint32_t cur;
    uint32_t *stamp;
    uint64_t *key;
    double *val; /* 6 per slot */
    /* session */
    const double *knots;
    const int *cloud;
    int m;
    double u[2];
    int nderiv;
    osdm_simplex_wrule rule;
    osdm_status status;
};

osdm_status osdm_simplex_ws_create(int capacity, osdm_simplex_ws **out, osdm_error *err)
{
    if (!out || capacity < 1 || capacity > (1 << 24))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "simplex workspace: bad capacity %d",
                         capacity);
    int bits = 1;
    while ((1 << bits) < 2 * capacity) ++bits;
    osdm_simplex_ws *ws = calloc(1, sizeof *ws);
    if (!ws) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "simplex workspace: out of memory");
    ws->bits = bits;
    ws->cap = 1 << bits;
    ws->stamp = calloc((size_t)ws->cap, sizeof *ws->stamp);
    ws->key = malloc((size_t)ws->cap * sizeof *ws->key);
    ws->val = malloc((size_t)ws->cap * 6 * sizeof *ws->val);
    if (!ws->stamp || !ws->key || !ws->val) {
        osdm_simplex_ws_destroy(ws);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "simplex workspace: out of memory");
    }
    ws->cur = 0;
    *out = ws;
    return OSDM_OK;
}

void osdm_simplex_ws_destroy(osdm_simplex_ws *ws)
{
    if (!ws) return;
    free(ws->stamp);
    free(ws->key);
    free(ws->val);
    free(ws);
}

int osdm_simplex_ws_entries(const osdm_simplex_ws *ws) { return ws ? ws->used : 0; }

osdm_status osdm_simplex_begin(osdm_simplex_ws *ws, const double *knots, const int *cloud, int m,
                               const double u[2], int nderiv, osdm_simplex_wrule rule,
                               osdm_error *err)
{
    if (!ws || !knots || !u || m < 3 || m > OSDM_SIMPLEX_MAX_KNOTS || nderiv < 0 || nderiv > 2)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "simplex: bad arguments (m = %d, nderiv = %d)",
                         m, nderiv);
    if (++ws->cur == 0) {
        memset(ws->stamp, 0, (size_t)ws->cap * sizeof *ws->stamp);
        ws->cur = 1;
    }
    ws->used = 0;
    ws->knots = knots;
    ws->cloud = cloud;
    ws->m = m;
    ws->u[0] = u[0];
    ws->u[1] = u[1];
    ws->nderiv = nderiv;
    ws->rule = rule;
    ws->status = OSDM_OK;
    return OSDM_OK;
}

static const double k_zero6[6] = {0, 0, 0, 0, 0, 0};

static const double *eval_rec(osdm_simplex_ws *ws, uint64_t mask)
{
    uint32_t h = (uint32_t)((mask * 0x9E3779B97F4A7C15ull) >> (64 - ws->bits));
    for (;;) {
        if (ws->stamp[h] != ws->cur) break;
        if (ws->key[h] == mask) return ws->val + 6 * (size_t)h;
        h = (h + 1) & (uint32_t)(ws->cap - 1);
    }
    if (2 * (ws->used + 1) > ws->cap) {
        ws->status = OSDM_ERR_LIMIT;
        return k_zero6;
    }
    ws->stamp[h] = ws->cur;
    ws->key[h] = mask;
    ws->used++;
    double *out = ws->val + 6 * (size_t)h;
    memset(out, 0, 6 * sizeof *out);

    double pts[2 * OSDM_SIMPLEX_MAX_KNOTS];
    int cl[OSDM_SIMPLEX_MAX_KNOTS], idx[OSDM_SIMPLEX_MAX_KNOTS];
    int n = 0;
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    for (int i = 0; i < ws->m; ++i) {
        if (!((mask >> i) & 1u)) continue;
        const double *p = ws->knots + 2 * i;
        pts[2 * n] = p[0];
        pts[2 * n + 1] = p[1];
        cl[n] = ws->cloud ? ws->cloud[i] : 0;
        idx[n] = i;
        if (p[0] < xmin) xmin = p[0];
        if (p[0] > xmax) xmax = p[0];
        if (p[1] < ymin) ymin = p[1];
        if (p[1] > ymax) ymax = p[1];
        ++n;
    }
    const double *u = ws->u;
    if (u[0] < xmin || u[0] > xmax || u[1] < ymin || u[1] > ymax) return out;
    if (n == 3) {
        double a2 = tri_area2(pts, 0, 1, 2);
        if (a2 > 0.0 && osdm_simplex_halfopen_inside(pts, pts + 2, pts + 4, u)) out[0] = 2.0 / a2;
        return out;
    }
    int w[3];
    if (osdm_simplex_choose_w(pts, ws->cloud ? cl : NULL, n, ws->rule, w) != 0) return out;
    double c[OSDM_SIMPLEX_NCOEF];
    if (osdm_simplex_lambda_coefs(pts + 2 * w[0], pts + 2 * w[1], pts + 2 * w[2], c) != 0)
        return out;
    const double *ch[3];
    for (int j = 0; j < 3; ++j) {
        ch[j] = eval_rec(ws, mask & ~(1ull << idx[w[j]]));
        if (ws->status != OSDM_OK) return out;
    }
    osdm_simplex_combine(c, n - 3, u, ws->nderiv, ch[0], ch[1], ch[2], out);
    return out;
}

osdm_status osdm_simplex_eval_subset(osdm_simplex_ws *ws, uint64_t subset, double out[6],
                                     osdm_error *err)
{
    if (!ws || !ws->knots || !out)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "simplex: no session");
    if (ws->m < 64 && (subset >> ws->m) != 0)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "simplex: subset outside the knot list");
    int cnt = 0;
    for (uint64_t s = subset; s; s &= s - 1) ++cnt;
    if (cnt < 3)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "simplex: subset of %d knots (need >= 3)",
                         cnt);
    const double *v = eval_rec(ws, subset);
    if (ws->status != OSDM_OK)
        return osdm_fail(err, ws->status, "simplex: memo full (%d slots)", ws->cap / 2);
    memcpy(out, v, 6 * sizeof *out);
    return OSDM_OK;
}

osdm_status osdm_simplex_eval(osdm_simplex_ws *ws, const double *knots, const int *cloud, int m,
                              const double u[2], int nderiv, double out[6], osdm_error *err)
{
    osdm_status s = osdm_simplex_begin(ws, knots, cloud, m, u, nderiv, OSDM_SIMPLEX_W_CLOUDS, err);
    if (s != OSDM_OK) return s;
    uint64_t all = m == 64 ? ~0ull : ((1ull << m) - 1);
    return osdm_simplex_eval_subset(ws, all, out, err);
}
