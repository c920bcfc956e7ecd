/* test_dms_planar.c: the planar DMS machinery (core/simplex, core/dms) on a
 * jittered triangulated square: half-open tiling, partition of unity,
 * polynomial reproduction, derivatives against differences, C^(n-1)
 * continuity across knot lines, knot validity, error handling, and a
 * micro-benchmark (printed, not asserted). Tolerances: DESIGN section 7. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dms.h"
#include "simplex.h"

/* ------------------------------------------------------------------ helpers */

typedef struct rng {
    uint64_t s;
} rng;

static double rnd(rng *r) /* uniform [0,1) */
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return (double)((r->s * 2685821657736338717ull) >> 11) * 0x1p-53;
}

static int rndi(rng *r, int n) { return (int)(rnd(r) * n) % n; }

#define GRID_N 6 /* vertices per side */
#define MAXF 64  /* faces a point may touch (generous) */

typedef struct setup {
    int n, nc;
    int nv, nf;
    double verts[2 * GRID_N * GRID_N];
    int faces[3 * 2 * (GRID_N - 1) * (GRID_N - 1)];
    int vint[GRID_N * GRID_N]; /* interior vertex */
    int fint[2 * (GRID_N - 1) * (GRID_N - 1)];
    int interior[2 * (GRID_N - 1) * (GRID_N - 1)];
    int ninterior;
    double *knots; /* 2 nv n */
    osdm_dms_domain *d;
    osdm_dms_workspace *ws;
    double *vals; /* MAXF * nc * 6 */
    int fl[MAXF];
} setup;

/* Grid of (GRID_N-1)^2 unit cells on [0,5]^2, interior vertices jittered by
 * multiples of 1/256 within +-0.15 (dyadic, so dyadic points of an edge lie
 * exactly on it); cells split along alternating diagonals, faces CCW. */
static void make_grid(setup *s, uint64_t seed)
{
    rng r = {seed};
    s->nv = GRID_N * GRID_N;
    for (int j = 0; j < GRID_N; ++j)
        for (int i = 0; i < GRID_N; ++i) {
            int v = j * GRID_N + i;
            int inner = i > 0 && j > 0 && i < GRID_N - 1 && j < GRID_N - 1;
            s->vint[v] = inner;
            double jx = inner ? floor((rnd(&r) - 0.5) * 0.3 * 256.0) / 256.0 : 0.0;
            double jy = inner ? floor((rnd(&r) - 0.5) * 0.3 * 256.0) / 256.0 : 0.0;
            s->verts[2 * v] = i + jx;
            s->verts[2 * v + 1] = j + jy;
        }
    int f = 0;
    for (int j = 0; j + 1 < GRID_N; ++j)
        for (int i = 0; i + 1 < GRID_N; ++i) {
            int a = j * GRID_N + i, b = a + 1, c = a + GRID_N + 1, d = a + GRID_N;
            int t[6];
            if ((i + j) % 2 == 0) {
                int u[6] = {a, b, c, a, c, d};
                memcpy(t, u, sizeof t);
            } else {
                int u[6] = {a, b, d, b, c, d};
                memcpy(t, u, sizeof t);
            }
            memcpy(s->faces + 3 * f, t, sizeof t);
            f += 2;
        }
    s->nf = f;
    s->ninterior = 0;
    for (f = 0; f < s->nf; ++f) {
        const int *t = s->faces + 3 * f;
        s->fint[f] = s->vint[t[0]] && s->vint[t[1]] && s->vint[t[2]];
        if (s->fint[f]) s->interior[s->ninterior++] = f;
    }
}

static void setup_make_frac(setup *s, int n, double fraction, const double *vfrac)
{
    memset(s, 0, sizeof *s);
    s->n = n;
    s->nc = osdm_dms_num_coefs(n);
    make_grid(s, 0x1234567ull);
    s->knots = malloc((size_t)(2 * s->nv * (n > 0 ? n : 1)) * sizeof(double));
    assert_non_null(s->knots);
    osdm_error err = {0};
    assert_int_equal(osdm_dms_generate_knots(n, s->nv, s->verts, s->nf, s->faces, fraction, vfrac,
                                             s->knots, NULL, &err),
                     OSDM_OK);
    osdm_dms_desc desc = {n, s->nv, s->verts, s->nf, s->faces, s->knots};
    assert_int_equal(osdm_dms_domain_create(&desc, &s->d, &err), OSDM_OK);
    assert_int_equal(osdm_dms_workspace_create(s->d, &s->ws, &err), OSDM_OK);
    s->vals = malloc((size_t)MAXF * s->nc * 6 * sizeof(double));
    assert_non_null(s->vals);
}

static void setup_make(setup *s, int n) { setup_make_frac(s, n, 0.2, NULL); }

static void setup_free(setup *s)
{
    osdm_dms_workspace_destroy(s->ws);
    osdm_dms_domain_destroy(s->d);
    free(s->knots);
    free(s->vals);
}

static double bary_min(const setup *s, int f, const double u[2])
{
    const int *t = s->faces + 3 * f;
    const double *a = s->verts + 2 * t[0], *b = s->verts + 2 * t[1], *c = s->verts + 2 * t[2];
    double A = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    double l0 = ((b[0] - u[0]) * (c[1] - u[1]) - (b[1] - u[1]) * (c[0] - u[0])) / A;
    double l1 = ((c[0] - u[0]) * (a[1] - u[1]) - (c[1] - u[1]) * (a[0] - u[0])) / A;
    double l2 = 1.0 - l0 - l1;
    return fmin(l0, fmin(l1, l2));
}

/* u lies in the interior region: every face whose closed triangle holds u has
 * only interior vertices (so every face that touches u exists). */
static int in_region(const setup *s, const double u[2])
{
    int found = 0;
    for (int f = 0; f < s->nf; ++f)
        if (bary_min(s, f, u) >= -1e-9) {
            if (!s->fint[f]) return 0;
            found = 1;
        }
    return found;
}

static void random_point_in_face(const setup *s, rng *r, int f, double u[2])
{
    const int *t = s->faces + 3 * f;
    const double *a = s->verts + 2 * t[0], *b = s->verts + 2 * t[1], *c = s->verts + 2 * t[2];
    double r1 = rnd(r), r2 = rnd(r);
    if (r1 + r2 > 1.0) {
        r1 = 1.0 - r1;
        r2 = 1.0 - r2;
    }
    u[0] = a[0] + r1 * (b[0] - a[0]) + r2 * (c[0] - a[0]);
    u[1] = a[1] + r1 * (b[1] - a[1]) + r2 * (c[1] - a[1]);
}

static const double *knot(const setup *s, int v, int j)
{
    return j == 0 ? s->verts + 2 * v : s->knots + 2 * (v * s->n + j - 1);
}

/* F = sum c N over the faces touching u (coef NULL: all 1); scale = sum |c N|. */
static void spline_eval(setup *s, const double *coef, const double u[2], int nderiv, double F[6],
                        double scale[6])
{
    int nfo = 0;
    osdm_error err = {0};
    assert_int_equal(osdm_dms_eval_point(s->d, u, nderiv, MAXF, s->fl, s->vals, &nfo, s->ws, &err),
                     OSDM_OK);
    for (int k = 0; k < 6; ++k) F[k] = scale[k] = 0.0;
    for (int i = 0; i < nfo; ++i)
        for (int b = 0; b < s->nc; ++b) {
            double c = coef ? coef[s->fl[i] * s->nc + b] : 1.0;
            const double *v = s->vals + 6 * ((size_t)i * s->nc + b);
            for (int k = 0; k < 6; ++k) {
                F[k] += c * v[k];
                scale[k] += fabs(c * v[k]);
            }
        }
}

/* ------------------------------------------------------------------ polynomials */

/* q(s,t) = sum a[i][j] s^i t^j (i + j <= n), s = (x - 2.5)/2.5, t = (y - 2.5)/2.5. */
typedef struct poly {
    int n;
    double a[OSDM_DMS_MAX_DEGREE + 1][OSDM_DMS_MAX_DEGREE + 1];
} poly;

#define PC 2.5
#define PS 2.5

static poly random_poly(int n, rng *r)
{
    poly p;
    memset(&p, 0, sizeof p);
    p.n = n;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) p.a[i][j] = 2.0 * rnd(r) - 1.0;
    return p;
}

static double ipow(double x, int e)
{
    double r = 1.0;
    for (int i = 0; i < e; ++i) r *= x;
    return r;
}

/* value, d/dx, d/dy, d2/dx2, d2/dxdy, d2/dy2 */
static void poly_eval(const poly *p, const double u[2], double out[6])
{
    double s = (u[0] - PC) / PS, t = (u[1] - PC) / PS;
    for (int k = 0; k < 6; ++k) out[k] = 0.0;
    for (int i = 0; i <= p->n; ++i)
        for (int j = 0; i + j <= p->n; ++j) {
            double a = p->a[i][j];
            out[0] += a * ipow(s, i) * ipow(t, j);
            if (i >= 1) out[1] += a * i * ipow(s, i - 1) * ipow(t, j) / PS;
            if (j >= 1) out[2] += a * j * ipow(s, i) * ipow(t, j - 1) / PS;
            if (i >= 2) out[3] += a * i * (i - 1) * ipow(s, i - 2) * ipow(t, j) / (PS * PS);
            if (i >= 1 && j >= 1) out[4] += a * i * j * ipow(s, i - 1) * ipow(t, j - 1) / (PS * PS);
            if (j >= 2) out[5] += a * j * (j - 1) * ipow(s, i) * ipow(t, j - 2) / (PS * PS);
        }
}

/* Blossom of q at n points X (2n doubles): the symmetric multi-affine average
 * over the assignments of the n arguments to the factors s, t, 1. */
static double blossom(const poly *p, const double *X)
{
    const int n = p->n;
    int total = 1;
    for (int i = 0; i < n; ++i) total *= 3;
    double fact[OSDM_DMS_MAX_DEGREE + 1];
    fact[0] = 1.0;
    for (int i = 1; i <= n; ++i) fact[i] = fact[i - 1] * i;
    double sum = 0.0;
    for (int code = 0; code < total; ++code) {
        int c = code, ni = 0, nj = 0;
        double prod = 1.0;
        for (int m = 0; m < n; ++m, c /= 3) {
            int dgt = c % 3;
            if (dgt == 1) {
                prod *= (X[2 * m] - PC) / PS;
                ++ni;
            } else if (dgt == 2) {
                prod *= (X[2 * m + 1] - PC) / PS;
                ++nj;
            }
        }
        double multi = fact[n] / (fact[ni] * fact[nj] * fact[n - ni - nj]);
        sum += p->a[ni][nj] * prod / multi;
    }
    return sum;
}

static double *blossom_coefs(setup *s, const poly *p)
{
    double *c = malloc((size_t)s->nf * s->nc * sizeof *c);
    double X[2 * OSDM_DMS_MAX_DEGREE + 2];
    for (int f = 0; f < s->nf; ++f)
        for (int b = 0; b < s->nc; ++b) {
            osdm_dms_control_knots(s->d, f, b, NULL, X, NULL);
            c[f * s->nc + b] = blossom(p, X);
        }
    return c;
}

/* ------------------------------------------------------------------ test points */

typedef enum { PT_RANDOM, PT_KNOT_LINE, PT_CLOUD_LINE, PT_KNOT, PT_VERTEX, PT_EDGE, PT_KINDS } pt_kind;
static const char *const pt_name[PT_KINDS] = {"random", "knot line (two clouds)",
                                              "knot line (one cloud)", "knot", "mesh vertex",
                                              "mesh edge"};

/* A point of the interior region of the requested kind (rejection sampling). */
static void sample_point(setup *s, rng *r, pt_kind kind, double u[2])
{
    for (int tries = 0; tries < 100000; ++tries) {
        int f = s->interior[rndi(r, s->ninterior)];
        const int *t = s->faces + 3 * f;
        int c = rndi(r, 3), a = t[c], b = t[(c + 1) % 3];
        double sp = rnd(r);
        switch (kind) {
        case PT_RANDOM: random_point_in_face(s, r, f, u); break;
        case PT_KNOT_LINE: {
            const double *p = knot(s, a, rndi(r, s->n + 1)), *q = knot(s, b, rndi(r, s->n + 1));
            u[0] = p[0] + sp * (q[0] - p[0]);
            u[1] = p[1] + sp * (q[1] - p[1]);
            break;
        }
        case PT_CLOUD_LINE: {
            int j1 = rndi(r, s->n + 1), j2 = rndi(r, s->n + 1);
            if (j1 == j2) continue;
            const double *p = knot(s, a, j1), *q = knot(s, a, j2);
            u[0] = p[0] + sp * (q[0] - p[0]);
            u[1] = p[1] + sp * (q[1] - p[1]);
            break;
        }
        case PT_KNOT: {
            const double *p = knot(s, a, rndi(r, s->n + 1));
            u[0] = p[0];
            u[1] = p[1];
            break;
        }
        case PT_VERTEX:
            u[0] = s->verts[2 * a];
            u[1] = s->verts[2 * a + 1];
            break;
        case PT_EDGE: {
            /* dyadic parameter on a dyadic edge: exactly on the edge */
            double k = (double)(1 + rndi(r, 15)) / 16.0;
            const double *p = s->verts + 2 * a, *q = s->verts + 2 * b;
            u[0] = p[0] + k * (q[0] - p[0]);
            u[1] = p[1] + k * (q[1] - p[1]);
            break;
        }
        default: break;
        }
        if (in_region(s, u)) return;
    }
    fail_msg("no sample point found");
}

/* ------------------------------------------------------------------ tests */

/* Degree 0 pieces tile: the grid's half-open triangles hold every interior
 * vertex, edge point and random point exactly once; so does a fan of
 * triangles around a point with edges along the tie-break direction. */
static void test_halfopen_tiling(void **state)
{
    (void)state;
    setup s;
    setup_make(&s, 1);
    rng r = {42};
    for (int kind = 0; kind < PT_KINDS; ++kind)
        for (int it = 0; it < 200; ++it) {
            double u[2];
            sample_point(&s, &r, (pt_kind)kind, u);
            int cnt = 0;
            for (int f = 0; f < s.nf; ++f) {
                const int *t = s.faces + 3 * f;
                cnt += osdm_simplex_halfopen_inside(s.verts + 2 * t[0], s.verts + 2 * t[1],
                                                    s.verts + 2 * t[2], u);
            }
            assert_int_equal(cnt, 1);
        }
    /* fan of 8 triangles around the origin, two edges parallel to d and d2 */
    double ring[8][2];
    for (int i = 0; i < 8; ++i) {
        double a = 0.5 + i * (3.141592653589793 / 4.0);
        ring[i][0] = cos(a);
        ring[i][1] = sin(a);
    }
    ring[0][0] = OSDM_SIMPLEX_DIR_X;
    ring[0][1] = OSDM_SIMPLEX_DIR_Y;
    ring[2][0] = OSDM_SIMPLEX_DIR2_X;
    ring[2][1] = OSDM_SIMPLEX_DIR2_Y;
    const double o[2] = {0.0, 0.0};
    double pts[4][2] = {{0, 0}, {0.5 * OSDM_SIMPLEX_DIR_X, 0.5 * OSDM_SIMPLEX_DIR_Y},
                        {0.25 * OSDM_SIMPLEX_DIR2_X, 0.25 * OSDM_SIMPLEX_DIR2_Y}, {0.1, -0.05}};
    for (int p = 0; p < 4; ++p) {
        int cnt = 0;
        for (int i = 0; i < 8; ++i) cnt += osdm_simplex_halfopen_inside(o, ring[i], ring[(i + 1) % 8], pts[p]);
        assert_int_equal(cnt, 1);
    }
    /* exact predicate: antisymmetric, exact on representable collinear points */
    const double a[2] = {0.1, 0.1}, b[2] = {0.3, 0.3}, c[2] = {0.7, 0.7};
    assert_int_equal(osdm_orient2d_sign(a, b, c), 0);
    const double c2[2] = {0.7, nextafter(0.7, 1.0)};
    assert_int_equal(osdm_orient2d_sign(a, b, c2), 1);
    assert_int_equal(osdm_orient2d_sign(b, a, c2), -1);
    setup_free(&s);
}

/* The compiled graph equals the generic bitmask evaluator (same W rule). */
static void check_graph_vs_generic(int n)
{
    setup s;
    setup_make(&s, n);
    osdm_simplex_ws *sw = NULL;
    osdm_error err = {0};
    assert_int_equal(osdm_simplex_ws_create(4096, &sw, &err), OSDM_OK);
    rng r = {7 + n};
    double maxdiff = 0.0;
    int maxvisit = 0;
    for (int it = 0; it < 100; ++it) {
        double u[2];
        sample_point(&s, &r, (pt_kind)(it % PT_KINDS), u);
        int f = s.interior[rndi(&r, s.ninterior)];
        assert_int_equal(osdm_dms_eval_face(s.d, f, u, 2, s.vals, s.ws, &err), OSDM_OK);
        const int *t = s.faces + 3 * f;
        /* local knot list ordered by vertex id like the graph, so ties match */
        int order[3] = {0, 1, 2};
        for (int a = 0; a < 2; ++a)
            for (int c = 0; c < 2 - a; ++c)
                if (t[order[c]] > t[order[c + 1]]) {
                    int x = order[c];
                    order[c] = order[c + 1];
                    order[c + 1] = x;
                }
        double kn[2 * 3 * (OSDM_DMS_MAX_DEGREE + 1)];
        int cl[3 * (OSDM_DMS_MAX_DEGREE + 1)];
        for (int c = 0; c < 3; ++c)
            for (int j = 0; j <= n; ++j) {
                const double *p = knot(&s, t[order[c]], j);
                kn[2 * (c * (n + 1) + j)] = p[0];
                kn[2 * (c * (n + 1) + j) + 1] = p[1];
                cl[c * (n + 1) + j] = c;
            }
        assert_int_equal(osdm_simplex_begin(sw, kn, cl, 3 * (n + 1), u, 2, OSDM_SIMPLEX_W_CLOUDS, &err),
                         OSDM_OK);
        for (int b = 0; b < s.nc; ++b) {
            int beta[3];
            osdm_dms_beta_from_index(n, b, beta);
            assert_int_equal(osdm_dms_beta_index(n, beta), b);
            uint64_t mask = 0;
            for (int c = 0; c < 3; ++c)
                mask |= ((2ull << beta[order[c]]) - 1ull) << (c * (n + 1));
            double M[6], area;
            assert_int_equal(osdm_simplex_eval_subset(sw, mask, M, &err), OSDM_OK);
            osdm_dms_control_knots(s.d, f, b, NULL, NULL, &area);
            for (int k = 0; k < 6; ++k) {
                double dlt = fabs(area * M[k] - s.vals[6 * b + k]);
                if (dlt > maxdiff) maxdiff = dlt;
            }
        }
        if (osdm_simplex_ws_entries(sw) > maxvisit) maxvisit = osdm_simplex_ws_entries(sw);
    }
    printf("  n=%d graph vs generic evaluator: max diff %.3g, <= %d memo entries per face\n", n,
           maxdiff, maxvisit);
    assert_true(maxdiff == 0.0);
    osdm_simplex_ws_destroy(sw);
    setup_free(&s);
}

static void test_graph_vs_generic(void **state)
{
    (void)state;
    for (int n = 1; n <= 3; ++n) check_graph_vs_generic(n);
}

/* A random triple W gives the same spline (the recurrence does not depend on
 * W); the first-found triple loses digits for small clouds (DESIGN 4.7). */
static void test_w_choice(void **state)
{
    (void)state;
    const int n = 3;
    setup s;
    setup_make(&s, n);
    osdm_simplex_ws *sw = NULL;
    osdm_error err = {0};
    assert_int_equal(osdm_simplex_ws_create(1 << 14, &sw, &err), OSDM_OK);
    rng r = {99};
    double worst[2] = {0, 0};
    for (int it = 0; it < 200; ++it) {
        double u[2];
        sample_point(&s, &r, PT_RANDOM, u);
        int f = s.interior[rndi(&r, s.ninterior)];
        const int *t = s.faces + 3 * f;
        double kn[2 * 3 * (n + 1)];
        int cl[3 * (n + 1)];
        for (int c = 0; c < 3; ++c)
            for (int j = 0; j <= n; ++j) {
                memcpy(kn + 2 * (c * (n + 1) + j), knot(&s, t[c], j), 2 * sizeof(double));
                cl[c * (n + 1) + j] = c;
            }
        assert_int_equal(osdm_dms_eval_face(s.d, f, u, 1, s.vals, s.ws, &err), OSDM_OK);
        for (int rule = 0; rule < 2; ++rule) {
            assert_int_equal(osdm_simplex_begin(sw, kn, cl, 3 * (n + 1), u, 1,
                                                rule ? OSDM_SIMPLEX_W_FIRST : OSDM_SIMPLEX_W_CLOUDS,
                                                &err),
                             OSDM_OK);
            for (int b = 0; b < s.nc; ++b) {
                int beta[3];
                osdm_dms_beta_from_index(n, b, beta);
                uint64_t mask = 0;
                for (int c = 0; c < 3; ++c) mask |= ((2ull << beta[c]) - 1ull) << (c * (n + 1));
                double M[6], area;
                assert_int_equal(osdm_simplex_eval_subset(sw, mask, M, &err), OSDM_OK);
                osdm_dms_control_knots(s.d, f, b, NULL, NULL, &area);
                double dlt = fabs(area * M[0] - s.vals[6 * b]);
                if (dlt > worst[rule]) worst[rule] = dlt;
            }
        }
    }
    printf("  n=3 basis values, DESIGN's W rule vs the same rule on face-ordered knots: %.3g;"
           " vs first-found triples: %.3g\n",
           worst[0], worst[1]);
    assert_true(worst[0] <= 1e-13);
    assert_true(worst[1] < 1.0); /* not wildly wrong, just inaccurate */
    osdm_simplex_ws_destroy(sw);
    setup_free(&s);
}

/* Integral of M(u|V) is 2/((k+1)(k+2)) in the factor-free normalisation. */
static void test_simplex_integral(void **state)
{
    (void)state;
    osdm_simplex_ws *sw = NULL;
    osdm_error err = {0};
    assert_int_equal(osdm_simplex_ws_create(1024, &sw, &err), OSDM_OK);
    rng r = {5};
    for (int k = 0; k <= 2; ++k) {
        int m = k + 3;
        double kn[10];
        for (int i = 0; i < 2 * m; ++i) kn[i] = rnd(&r);
        const int R = 400;
        double sum = 0.0, h = 1.0 / R;
        for (int i = 0; i < R; ++i)
            for (int j = 0; j < R; ++j) {
                double u[2] = {(i + 0.5) * h, (j + 0.5) * h}, out[6];
                assert_int_equal(osdm_simplex_eval(sw, kn, NULL, m, u, 0, out, &err), OSDM_OK);
                sum += out[0] * h * h;
            }
        double expect = 2.0 / ((k + 1.0) * (k + 2.0));
        printf("  integral of M, k=%d: %.6f (expected %.6f)\n", k, sum, expect);
        assert_true(fabs(sum - expect) < 2e-2 * expect);
    }
    osdm_simplex_ws_destroy(sw);
}

static void check_partition_of_unity(int n, double *worst_val, double *worst_der)
{
    setup s;
    setup_make(&s, n);
    rng r = {1000 + n};
    double wv[PT_KINDS] = {0}, wd[PT_KINDS] = {0};
    osdm_error err = {0};
    double *all = malloc((size_t)s.nf * s.nc * 6 * sizeof *all);
    int *fl = malloc((size_t)s.nf * sizeof *fl);
    for (int f = 0; f < s.nf; ++f) fl[f] = f;
    for (int kind = 0; kind < PT_KINDS; ++kind)
        for (int it = 0; it < 300; ++it) {
            double u[2], F[6], sc[6];
            if (kind == PT_CLOUD_LINE && n == 0) break;
            sample_point(&s, &r, (pt_kind)kind, u);
            spline_eval(&s, NULL, u, 2, F, sc);
            double ev = fabs(F[0] - 1.0), ed = 0.0;
            for (int k = 1; k < 6; ++k) ed = fmax(ed, fabs(F[k]));
            wv[kind] = fmax(wv[kind], ev);
            wd[kind] = fmax(wd[kind], ed);
            /* the face filter drops nothing: the sum over all faces agrees */
            if (it % 10 == 0) {
                assert_int_equal(osdm_dms_eval_faces(s.d, s.nf, fl, u, 2, all, s.ws, &err), OSDM_OK);
                double tot = 0.0;
                for (int i = 0; i < s.nf * s.nc; ++i) tot += all[6 * i];
                assert_true(fabs(tot - F[0]) <= 1e-14);
                for (int f = 0; f < s.nf; ++f)
                    if (!osdm_dms_face_may_touch(s.d, f, u))
                        for (int i = 0; i < s.nc * 6; ++i) assert_true(all[(f * s.nc) * 6 + i] == 0.0);
            }
        }
    *worst_val = *worst_der = 0.0;
    for (int kind = 0; kind < PT_KINDS; ++kind) {
        printf("  n=%d partition of unity at %-24s |sum-1| %.2e  |D sum| %.2e\n", n, pt_name[kind],
               wv[kind], wd[kind]);
        *worst_val = fmax(*worst_val, wv[kind]);
        *worst_der = fmax(*worst_der, wd[kind]);
    }
    free(all);
    free(fl);
    setup_free(&s);
}

static void test_partition_of_unity(void **state)
{
    (void)state;
    for (int n = 0; n <= 4; ++n) {
        double wv, wd;
        check_partition_of_unity(n, &wv, &wd);
        assert_true(wv <= 1e-12);
        assert_true(wd <= 1e-10);
    }
}

static void check_reproduction(int n)
{
    setup s;
    setup_make(&s, n);
    rng r = {2000 + n};
    double worst[6] = {0}, worst_abs = 0.0;
    for (int rep = 0; rep < 3; ++rep) {
        poly p = random_poly(n, &r);
        double *c = blossom_coefs(&s, &p);
        for (int kind = 0; kind < PT_KINDS; ++kind)
            for (int it = 0; it < 100; ++it) {
                double u[2], F[6], sc[6], P[6];
                sample_point(&s, &r, (pt_kind)kind, u);
                spline_eval(&s, c, u, 2, F, sc);
                poly_eval(&p, u, P);
                for (int k = 0; k < 6; ++k) {
                    double e = fabs(F[k] - P[k]) / fmax(1.0, fmax(fabs(P[k]), sc[k]));
                    worst[k] = fmax(worst[k], e);
                }
                worst_abs = fmax(worst_abs, fabs(F[0] - P[0]));
            }
        free(c);
    }
    printf("  n=%d reproduction, relative error: value %.2e (abs %.2e)  Dx %.2e Dy %.2e"
           "  Dxx %.2e Dxy %.2e Dyy %.2e\n",
           n, worst[0], worst_abs, worst[1], worst[2], worst[3], worst[4], worst[5]);
    for (int k = 0; k < 6; ++k) assert_true(worst[k] <= 1e-10);
    setup_free(&s);
}

static void test_reproduction(void **state)
{
    (void)state;
    for (int n = 1; n <= 4; ++n) check_reproduction(n);
}

/* Derivatives of every basis function against central differences. Where a
 * knot line passes within h the difference quotient is not the derivative;
 * such samples are recognised (estimates with h and h/2 disagree) and skipped. */
static void check_fd(int n)
{
    setup s;
    setup_make(&s, n);
    rng r = {3000 + n};
    osdm_error err = {0};
    const double h = 1e-5;
    double worst1 = 0.0, worst2 = 0.0;
    int checked = 0, skipped = 0;
    double *v0 = malloc((size_t)s.nc * 6 * sizeof *v0);
    double *vv[6]; /* u + h, u - h, u + h/2, u - h/2, u + h/4, u - h/4 */
    for (int i = 0; i < 6; ++i) vv[i] = malloc((size_t)s.nc * 6 * sizeof *vv[i]);
    for (int it = 0; it < 300; ++it) {
        double u[2];
        sample_point(&s, &r, PT_RANDOM, u);
        int f;
        do f = rndi(&r, s.nf);
        while (!osdm_dms_face_may_touch(s.d, f, u));
        assert_int_equal(osdm_dms_eval_face(s.d, f, u, 2, v0, s.ws, &err), OSDM_OK);
        for (int dir = 0; dir < 2; ++dir) {
            for (int i = 0; i < 6; ++i) {
                double w[2] = {u[0], u[1]};
                w[dir] += (i % 2 ? -1.0 : 1.0) * h / (double)(1 << (i / 2));
                assert_int_equal(osdm_dms_eval_face(s.d, f, w, 2, vv[i], s.ws, &err), OSDM_OK);
            }
            for (int b = 0; b < s.nc; ++b) {
                const double *a = v0 + 6 * b;
                /* (component, its derivative along dir) pairs */
                int pairs[3][2] = {{0, 1 + dir}, {1, dir == 0 ? 3 : 4}, {2, dir == 0 ? 4 : 5}};
                for (int q = 0; q < 3; ++q) {
                    int src = pairs[q][0], der = pairs[q][1];
                    double fd[3];
                    for (int l = 0; l < 3; ++l)
                        fd[l] = (vv[2 * l][6 * b + src] - vv[2 * l + 1][6 * b + src]) /
                                (2.0 * h / (double)(1 << l));
                    /* Richardson: exact on the cubic pieces of n <= 3 */
                    double r1 = (4.0 * fd[1] - fd[0]) / 3.0, r2 = (4.0 * fd[2] - fd[1]) / 3.0;
                    double scale = fmax(1.0, fabs(a[der]));
                    ++checked;
                    if (fabs(r1 - r2) > 1e-7 * scale) { /* a knot line within h */
                        ++skipped;
                        continue;
                    }
                    double e = fabs(r2 - a[der]) / scale;
                    if (q == 0)
                        worst1 = fmax(worst1, e);
                    else
                        worst2 = fmax(worst2, e);
                }
            }
        }
    }
    printf("  n=%d derivatives vs central differences (h=1e-5, Richardson): first %.2e second %.2e"
           " (relative), %d of %d checks skipped near knot lines\n",
           n, worst1, worst2, skipped, checked);
    assert_true(worst1 <= 1e-6);
    assert_true(worst2 <= 1e-6);
    assert_true(skipped * 50 < checked);
    free(v0);
    for (int i = 0; i < 6; ++i) free(vv[i]);
    setup_free(&s);
}

static void test_fd_derivatives(void **state)
{
    (void)state;
    for (int n = 1; n <= 3; ++n) check_fd(n);
}

/* C^(n-1) across knot lines: a random spline on both sides of segments
 * between knots of neighbouring clouds, of one cloud, and of mesh edges. */
static void check_continuity(int n, double jump_out[3])
{
    static const char *const type_name[3] = {"two-cloud knot lines", "one-cloud knot lines",
                                             "mesh edges"};
    setup s;
    setup_make(&s, n);
    rng r = {4000 + n};
    double *c = malloc((size_t)s.nf * s.nc * sizeof *c);
    for (int i = 0; i < s.nf * s.nc; ++i) c[i] = 2.0 * rnd(&r) - 1.0;
    const double eps = 1e-8;
    double jump[3][3] = {{0}};     /* [type][order]: max over crossings at eps */
    double jump_big[3][3] = {{0}}; /* same, at 10 eps */
    int nseg = 0, nonlinear = 0;
    while (nseg < 600) {
        int f = s.interior[rndi(&r, s.ninterior)];
        const int *t = s.faces + 3 * f;
        int cc = rndi(&r, 3), a = t[cc], b = t[(cc + 1) % 3];
        const double *p, *q;
        int type = nseg % 3;
        if (type == 0) {
            p = knot(&s, a, rndi(&r, n + 1));
            q = knot(&s, b, rndi(&r, n + 1));
        } else if (type == 1) {
            int j1 = rndi(&r, n + 1), j2 = rndi(&r, n + 1);
            if (j1 == j2) continue;
            p = knot(&s, a, j1);
            q = knot(&s, a, j2);
        } else {
            p = knot(&s, a, 0);
            q = knot(&s, b, 0);
        }
        double sp = 0.1 + 0.8 * rnd(&r);
        double m[2] = {p[0] + sp * (q[0] - p[0]), p[1] + sp * (q[1] - p[1])};
        double len = hypot(q[0] - p[0], q[1] - p[1]);
        double nu[2] = {-(q[1] - p[1]) / len, (q[0] - p[0]) / len};
        double probe[2] = {m[0] + 20 * eps * nu[0], m[1] + 20 * eps * nu[1]};
        double probe2[2] = {m[0] - 20 * eps * nu[0], m[1] - 20 * eps * nu[1]};
        if (!in_region(&s, m) || !in_region(&s, probe) || !in_region(&s, probe2)) continue;
        double J[2][3], S[3] = {0, 0, 0};
        for (int scale = 0; scale < 2; ++scale) {
            double e = scale ? 10 * eps : eps;
            double up[2] = {m[0] + e * nu[0], m[1] + e * nu[1]};
            double um[2] = {m[0] - e * nu[0], m[1] - e * nu[1]};
            double Fp[6], Fm[6], sc[6];
            spline_eval(&s, c, up, 2, Fp, sc);
            spline_eval(&s, c, um, 2, Fm, sc);
            J[scale][0] = fabs(Fp[0] - Fm[0]);
            J[scale][1] = fmax(fabs(Fp[1] - Fm[1]), fabs(Fp[2] - Fm[2]));
            J[scale][2] = fmax(fabs(Fp[3] - Fm[3]), fmax(fabs(Fp[4] - Fm[4]), fabs(Fp[5] - Fm[5])));
            S[0] = fmax(S[0], sc[0]);
            S[1] = fmax(S[1], fmax(sc[1], sc[2]));
            S[2] = fmax(S[2], fmax(sc[3], fmax(sc[4], sc[5])));
        }
        for (int k = 0; k < 3; ++k) {
            jump[type][k] = fmax(jump[type][k], J[0][k]);
            jump_big[type][k] = fmax(jump_big[type][k], J[1][k]);
            /* orders < n: O(eps) at every crossing (ten times smaller at eps
             * than at 10 eps, down to rounding) */
            if (k < n && J[0][k] > 0.2 * J[1][k] + 1e-12 * (1.0 + S[k])) ++nonlinear;
        }
        ++nseg;
    }
    for (int k = 0; k < 3; ++k) jump_out[k] = fmax(jump[0][k], fmax(jump[1][k], jump[2][k]));
    for (int type = 0; type < 3; ++type)
        printf("  n=%d continuity across %-21s max jump at eps=1e-8 (1e-7): value %.1e (%.1e)"
               "  D %.1e (%.1e)  D2 %.1e (%.1e)\n",
               n, type_name[type], jump[type][0], jump_big[type][0], jump[type][1],
               jump_big[type][1], jump[type][2], jump_big[type][2]);
    assert_int_equal(nonlinear, 0);
    /* the constants are large (thin pieces next to nearly collinear knot triples) */
    for (int k = 0; k < n && k < 3; ++k) assert_true(jump_out[k] <= 1e-1);
    /* order n (n <= 2): a true jump, the same at both distances */
    if (n <= 2) {
        double big = fmax(jump_big[0][n], fmax(jump_big[1][n], jump_big[2][n]));
        assert_true(jump_out[n] >= 1.0);
        assert_true(big < 2.0 * jump_out[n]);
    }
    free(c);
    setup_free(&s);
}

static void test_continuity(void **state)
{
    (void)state;
    double j[3];
    for (int n = 1; n <= 3; ++n) check_continuity(n, j);
}

static void test_knot_validity(void **state)
{
    (void)state;
    osdm_error err = {0};
    for (int n = 1; n <= 3; ++n) {
        setup s;
        setup_make(&s, n);
        osdm_dms_knot_report rep;
        assert_int_equal(osdm_dms_check_knots(s.d, 0.0, &rep, &err), OSDM_OK);
        printf("  n=%d default clouds: %d Delta checked, %d violations, min margin %.3f\n", n,
               rep.nchecked, rep.nviolations, rep.min_margin);
        assert_int_equal(rep.nviolations, 0);
        assert_int_equal(rep.nchecked, s.nf * (n + 1) * (n + 2) * (n + 3) / 6);
        assert_true(rep.min_margin > 0.2);
        setup_free(&s);

        /* one interior vertex with a cloud larger than its faces */
        double vfrac[GRID_N * GRID_N];
        for (int v = 0; v < GRID_N * GRID_N; ++v) vfrac[v] = 0.2;
        vfrac[2 * GRID_N + 2] = 2.5;
        setup_make_frac(&s, n, 0.2, vfrac);
        osdm_dms_desc desc = {n, s.nv, s.verts, s.nf, s.faces, s.knots};
        assert_int_equal(osdm_dms_check_knots_desc(&desc, 0.0, &rep, &err), OSDM_OK);
        printf("  n=%d one oversized cloud: %d violations, min margin %.3f at face %d\n", n,
               rep.nviolations, rep.min_margin, rep.min_face);
        assert_true(rep.nviolations > 0);
        assert_true(rep.min_margin < 0.0);
        int fv[3];
        osdm_dms_face_verts(s.d, rep.min_face, fv);
        assert_true(fv[0] == 2 * GRID_N + 2 || fv[1] == 2 * GRID_N + 2 || fv[2] == 2 * GRID_N + 2);
        setup_free(&s);
    }
}

static void test_api_and_errors(void **state)
{
    (void)state;
    osdm_error err = {0};
    setup s;
    setup_make(&s, 2);
    /* beta ordering and control knots */
    static const int order2[6][3] = {{2, 0, 0}, {1, 1, 0}, {1, 0, 1}, {0, 2, 0}, {0, 1, 1}, {0, 0, 2}};
    for (int i = 0; i < 6; ++i) {
        int b[3];
        osdm_dms_beta_from_index(2, i, b);
        assert_memory_equal(b, order2[i], sizeof b);
    }
    int ids[2];
    double pos[4];
    osdm_dms_control_knots(s.d, 0, 1, ids, pos, NULL); /* beta (1,1,0): t_{i0,0}, t_{i1,0} */
    int fv[3];
    osdm_dms_face_verts(s.d, 0, fv);
    assert_int_equal(ids[0], fv[0] * 3);
    assert_int_equal(ids[1], fv[1] * 3);
    double kp[2];
    osdm_dms_knot(s.d, fv[1], 0, kp);
    assert_true(kp[0] == pos[2] && kp[1] == pos[3]);
    assert_int_equal(osdm_dms_degree(s.d), 2);
    assert_int_equal(osdm_dms_num_faces(s.d), s.nf);
    assert_int_equal(osdm_dms_num_verts(s.d), s.nv);

    /* far away: nothing touches, values 0 */
    const double far[2] = {100.0, 100.0};
    int nfo = -1;
    assert_int_equal(osdm_dms_eval_point(s.d, far, 2, MAXF, s.fl, s.vals, &nfo, s.ws, &err), OSDM_OK);
    assert_int_equal(nfo, 0);
    assert_int_equal(osdm_dms_eval_face(s.d, 0, far, 2, s.vals, s.ws, &err), OSDM_OK);
    for (int i = 0; i < 6 * s.nc; ++i) assert_true(s.vals[i] == 0.0);

    /* bad calls */
    const double u[2] = {2.5, 2.5};
    assert_int_equal(osdm_dms_eval_face(s.d, -1, u, 0, s.vals, s.ws, &err), OSDM_ERR_INDEX_RANGE);
    assert_int_equal(osdm_dms_eval_face(s.d, 0, u, 3, s.vals, s.ws, &err), OSDM_ERR_INVALID_ARGUMENT);
    const double nan_u[2] = {NAN, 0.0};
    assert_int_equal(osdm_dms_eval_face(s.d, 0, nan_u, 0, s.vals, s.ws, &err), OSDM_ERR_NONFINITE);
    assert_int_equal(osdm_dms_eval_point(s.d, u, 0, 1, s.fl, s.vals, &nfo, s.ws, &err), OSDM_ERR_LIMIT);
    assert_true(nfo > 1);
    assert_true(strlen(err.message) > 0);

    osdm_dms_domain *d = NULL;
    osdm_dms_desc desc = {2, s.nv, s.verts, s.nf, s.faces, s.knots};
    desc.degree = OSDM_DMS_MAX_DEGREE + 1;
    assert_int_equal(osdm_dms_domain_create(&desc, &d, &err), OSDM_ERR_INVALID_ARGUMENT);
    desc.degree = 2;
    int badf[3] = {0, 1, s.nv};
    desc.nfaces = 1;
    desc.faces = badf;
    assert_int_equal(osdm_dms_domain_create(&desc, &d, &err), OSDM_ERR_INDEX_RANGE);
    int degf[3] = {0, 1, 2}; /* three collinear boundary vertices */
    desc.faces = degf;
    assert_int_equal(osdm_dms_domain_create(&desc, &d, &err), OSDM_ERR_DEGENERATE_FACE);
    int repf[3] = {0, 1, 1};
    desc.faces = repf;
    assert_int_equal(osdm_dms_domain_create(&desc, &d, &err), OSDM_ERR_DEGENERATE_FACE);
    assert_null(d);
    desc.faces = s.faces;
    desc.nfaces = s.nf;
    double saved = s.knots[3];
    s.knots[3] = INFINITY;
    assert_int_equal(osdm_dms_domain_create(&desc, &d, &err), OSDM_ERR_NONFINITE);
    s.knots[3] = saved;

    /* a workspace belongs to its domain */
    assert_int_equal(osdm_dms_domain_create(&desc, &d, &err), OSDM_OK);
    assert_int_equal(osdm_dms_eval_face(d, 0, u, 0, s.vals, s.ws, &err), OSDM_ERR_INVALID_ARGUMENT);
    osdm_dms_domain_destroy(d);

    /* simplex evaluator limits */
    osdm_simplex_ws *sw = NULL;
    assert_int_equal(osdm_simplex_ws_create(0, &sw, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_int_equal(osdm_simplex_ws_create(2, &sw, &err), OSDM_OK);
    double kn[12] = {0, 0, 1, 0, 0, 1, 1, 1, 0.3, 0.6, 0.7, 0.2}, out[6];
    const double p[2] = {0.4, 0.4};
    assert_int_equal(osdm_simplex_eval(sw, kn, NULL, 6, p, 0, out, &err), OSDM_ERR_LIMIT);
    assert_int_equal(osdm_simplex_eval(sw, kn, NULL, 2, p, 0, out, &err), OSDM_ERR_INVALID_ARGUMENT);
    osdm_simplex_ws_destroy(sw);
    setup_free(&s);
}

/* Concurrent evaluations with one workspace per thread give the serial results
 * bit for bit (OpenMP when the build has it, else the same loop serially). */
static void test_threads(void **state)
{
    (void)state;
    setup s;
    setup_make(&s, 3);
    enum { NP = 2000, NT = 4 };
    rng r = {31};
    double *pts = malloc(2 * NP * sizeof *pts);
    for (int i = 0; i < NP; ++i)
        random_point_in_face(&s, &r, s.interior[rndi(&r, s.ninterior)], pts + 2 * i);
    const int stride = MAXF * s.nc * 6;
    double *ref = calloc((size_t)NP, sizeof *ref), *par = calloc((size_t)NP, sizeof *par);
    osdm_error err = {0};
    int nfo;
    for (int i = 0; i < NP; ++i) {
        assert_int_equal(osdm_dms_eval_point(s.d, pts + 2 * i, 2, MAXF, s.fl, s.vals, &nfo, s.ws, &err),
                         OSDM_OK);
        for (int k = 0; k < nfo * s.nc * 6; ++k) ref[i] += s.vals[k] * (1.0 + 1e-3 * (k % 7));
    }
    osdm_dms_workspace *ws[NT];
    double *buf = malloc((size_t)NT * stride * sizeof *buf);
    int fl[NT][MAXF];
    for (int t = 0; t < NT; ++t) assert_int_equal(osdm_dms_workspace_create(s.d, &ws[t], &err), OSDM_OK);
    int bad = 0;
#ifdef _OPENMP
#pragma omp parallel for num_threads(NT) schedule(dynamic, 16) reduction(+ : bad)
#endif
    for (int i = 0; i < NP; ++i) {
        int t = 0;
#ifdef _OPENMP
        t = omp_get_thread_num();
#endif
        int nf = 0;
        double *v = buf + (size_t)t * stride;
        if (osdm_dms_eval_point(s.d, pts + 2 * i, 2, MAXF, fl[t], v, &nf, ws[t], NULL) != OSDM_OK) ++bad;
        double acc = 0.0;
        for (int k = 0; k < nf * s.nc * 6; ++k) acc += v[k] * (1.0 + 1e-3 * (k % 7));
        par[i] = acc;
    }
    assert_int_equal(bad, 0);
    for (int i = 0; i < NP; ++i) assert_true(par[i] == ref[i]);
    for (int t = 0; t < NT; ++t) osdm_dms_workspace_destroy(ws[t]);
    free(buf);
    free(ref);
    free(par);
    free(pts);
    setup_free(&s);
}

static double now_s(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Cost (printed only): all basis functions of the faces around a point, n = 3. */
static void test_benchmark(void **state)
{
    (void)state;
    const int n = 3;
    setup s;
    setup_make(&s, n);
    osdm_error err = {0};
    rng r = {777};
    enum { NP = 20000 };
    double *pts = malloc(2 * NP * sizeof *pts);
    int *pf = malloc(NP * sizeof *pf);
    for (int i = 0; i < NP; ++i) {
        pf[i] = s.interior[rndi(&r, s.ninterior)];
        random_point_in_face(&s, &r, pf[i], pts + 2 * i);
    }
    /* the faces sharing a vertex with each interior face */
    int ring[2 * (GRID_N - 1) * (GRID_N - 1)][MAXF], nring[2 * (GRID_N - 1) * (GRID_N - 1)];
    for (int f = 0; f < s.nf; ++f) {
        nring[f] = 0;
        for (int g = 0; g < s.nf; ++g) {
            int share = 0;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) share |= s.faces[3 * f + a] == s.faces[3 * g + b];
            if (share) ring[f][nring[f]++] = g;
        }
    }
    double sink = 0.0;
    long long touched = 0, visited = 0, ringfaces = 0;
    printf("  graph: %d nodes, %zu bytes for %d faces (%.0f bytes/face)\n", osdm_dms_num_nodes(s.d),
           osdm_dms_graph_bytes(s.d), s.nf, (double)osdm_dms_graph_bytes(s.d) / s.nf);
    for (int nd = 0; nd <= 2; ++nd) {
        double best[3] = {INFINITY, INFINITY, INFINITY};
        for (int rep = 0; rep < 3; ++rep) { /* best of three: the machine is shared */
            /* (a) the faces sharing a vertex with the point's face, shared memo */
            double t0 = now_s();
            for (int i = 0; i < NP; ++i) {
                osdm_dms_eval_faces(s.d, nring[pf[i]], ring[pf[i]], pts + 2 * i, nd, s.vals, s.ws,
                                    &err);
                sink += s.vals[0];
            }
            best[0] = fmin(best[0], (now_s() - t0) / NP * 1e9);
            /* (b) the faces whose box holds the point, shared memo */
            t0 = now_s();
            for (int i = 0; i < NP; ++i) {
                int nfo;
                osdm_dms_eval_point(s.d, pts + 2 * i, nd, MAXF, s.fl, s.vals, &nfo, s.ws, &err);
                sink += s.vals[0];
                if (nd == 1 && rep == 0) touched += nfo;
            }
            best[1] = fmin(best[1], (now_s() - t0) / NP * 1e9);
            /* (c) face by face, no sharing across faces */
            t0 = now_s();
            for (int i = 0; i < NP; ++i)
                for (int k = 0; k < nring[pf[i]]; ++k) {
                    osdm_dms_eval_face(s.d, ring[pf[i]][k], pts + 2 * i, nd, s.vals, s.ws, &err);
                    sink += s.vals[0];
                }
            best[2] = fmin(best[2], (now_s() - t0) / NP * 1e9);
        }
        if (nd == 1) /* statistics, untimed */
            for (int i = 0; i < NP; ++i) {
                osdm_dms_eval_faces(s.d, nring[pf[i]], ring[pf[i]], pts + 2 * i, nd, s.vals, s.ws,
                                    &err);
                visited += osdm_dms_workspace_visited(s.ws);
                ringfaces += nring[pf[i]];
            }
        printf("  n=3 nderiv=%d ns/point: %.0f (ring faces, shared memo)  %.0f (box-filtered faces,"
               " shared)  %.0f (ring faces one by one)\n",
               nd, best[0], best[1], best[2]);
    }
    printf("  per point: %.1f ring faces, %.1f box-filtered faces, %.1f simplex splines visited"
           " (the rest cut by the face box test)  [sink %g]\n",
           (double)ringfaces / NP, (double)touched / NP, (double)visited / NP, sink);
    free(pts);
    free(pf);
    setup_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_halfopen_tiling),
        cmocka_unit_test(test_graph_vs_generic),
        cmocka_unit_test(test_w_choice),
        cmocka_unit_test(test_simplex_integral),
        cmocka_unit_test(test_partition_of_unity),
        cmocka_unit_test(test_reproduction),
        cmocka_unit_test(test_fd_derivatives),
        cmocka_unit_test(test_continuity),
        cmocka_unit_test(test_knot_validity),
        cmocka_unit_test(test_api_and_errors),
        cmocka_unit_test(test_threads),
        cmocka_unit_test(test_benchmark),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
