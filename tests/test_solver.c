/* test_solver.c: the CHOLMOD-backed SPD solver (core/solver.h): known
 * solutions, many right-hand sides, indefinite and singular matrices refused,
 * a 10^5-unknown Poisson problem (timed), separate solvers on separate threads. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>
#include <time.h>

#include "solver.h"

#define ASSERT_LE(a, b)                                                                   \
    do {                                                                                  \
        double a_ = (a), b_ = (b);                                                        \
        if (!(a_ <= b_)) fail_msg("%s = %.6g, expected <= %.6g", #a, a_, b_);             \
    } while (0)

static double now(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static double urand(void) /* [0, 1) */
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

typedef struct trip {
    int n;
    size_t nnz, cap;
    int *i, *j;
    double *x;
} trip;

static void trip_add(trip *t, int i, int j, double x)
{
    if (t->nnz == t->cap) {
        t->cap = t->cap ? 2 * t->cap : 64;
        t->i = realloc(t->i, t->cap * sizeof *t->i);
        t->j = realloc(t->j, t->cap * sizeof *t->j);
        t->x = realloc(t->x, t->cap * sizeof *t->x);
        assert_non_null(t->i);
        assert_non_null(t->j);
        assert_non_null(t->x);
    }
    t->i[t->nnz] = i;
    t->j[t->nnz] = j;
    t->x[t->nnz] = x;
    t->nnz++;
}

static void trip_free(trip *t)
{
    free(t->i);
    free(t->j);
    free(t->x);
    memset(t, 0, sizeof *t);
}

/* m x m grid, 5-point stencil with edge weights w (random in [0.5, 1.5] when
 * random_weights), diagonal = sum of weights + shift (shift 0: singular,
 * Neumann; Dirichlet-like when dirichlet: diagonal 4 * mean weight). */
static trip grid_matrix(int m, int random_weights, double shift, int dirichlet)
{
    trip t = {0};
    t.n = m * m;
    double *d = calloc((size_t)t.n, sizeof *d);
    for (int y = 0; y < m; y++)
        for (int x = 0; x < m; x++) {
            int v = y * m + x;
            if (x + 1 < m) {
                double w = random_weights ? 0.5 + urand() : 1.0;
                trip_add(&t, v + 1, v, -w);
                d[v] += w;
                d[v + 1] += w;
            }
            if (y + 1 < m) {
                double w = random_weights ? 0.5 + urand() : 1.0;
                trip_add(&t, v, v + m, -w); /* upper triangle on purpose: mixed input */
                d[v] += w;
                d[v + m] += w;
            }
        }
    for (int v = 0; v < t.n; v++) {
        int x = v % m, y = v / m;
        double extra = 0.0;
        if (dirichlet) extra = (x == 0) + (x == m - 1) + (y == 0) + (y == m - 1);
        trip_add(&t, v, v, d[v] + extra + shift);
    }
    free(d);
    return t;
}

static void test_small_known_solution(void **state)
{
    (void)state;
    /* A = [4 1 0 1; 1 5 2 0; 0 2 6 1; 1 0 1 3], x = [1 -2 3 0.5] */
    const double A[4][4] = {{4, 1, 0, 1}, {1, 5, 2, 0}, {0, 2, 6, 1}, {1, 0, 1, 3}};
    const double xt[4] = {1, -2, 3, 0.5};
    double b[4];
    for (int i = 0; i < 4; i++) {
        b[i] = 0;
        for (int j = 0; j < 4; j++) b[i] += A[i][j] * xt[j];
    }
    /* one triangle, mixed: (0,1) upper, (2,1) lower, (3,0) lower, (2,3) upper;
     * diagonals split into duplicates that must be summed */
    int r1[] = {0, 2, 3, 2, 0, 0, 1, 1, 2, 3};
    int c1[] = {1, 1, 0, 3, 0, 0, 1, 1, 2, 3};
    double v1[] = {1, 2, 1, 1, 3, 1, 2.5, 2.5, 6, 3};
    double x[4];
    osdm_error err = {0};
    assert_int_equal(osdm_spd_solve_once(4, 10, r1, c1, v1, NULL, 1, b, x, &err), OSDM_OK);
    double e = 0, nx = 0;
    for (int i = 0; i < 4; i++) {
        e += (x[i] - xt[i]) * (x[i] - xt[i]);
        nx += xt[i] * xt[i];
    }
    printf("small 4x4 (one triangle, duplicates): relative error %.3g\n", sqrt(e / nx));
    ASSERT_LE(sqrt(e / nx), 1e-12);

    /* both triangles: full matrix, upper entries ignored */
    int r2[16], c2[16];
    double v2[16];
    int k = 0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            if (A[i][j] != 0) {
                r2[k] = i;
                c2[k] = j;
                v2[k] = A[i][j];
                k++;
            }
    osdm_spd_options opt;
    osdm_spd_options_default(&opt);
    opt.input = OSDM_SPD_BOTH_TRIANGLES;
    double x2[4];
    memcpy(x2, b, sizeof b);
    assert_int_equal(osdm_spd_solve_once(4, (size_t)k, r2, c2, v2, &opt, 1, x2, x2, &err), OSDM_OK); /* in place */
    for (int i = 0; i < 4; i++) ASSERT_LE(fabs(x2[i] - xt[i]), 1e-13);

    /* a 2000 x 2000 tridiagonal (-1, 4, -1), x = sin */
    int n = 2000;
    trip t = {0};
    for (int i = 0; i < n; i++) {
        trip_add(&t, i, i, 4.0);
        if (i + 1 < n) trip_add(&t, i + 1, i, -1.0);
    }
    double *xs = malloc((size_t)n * sizeof *xs), *bs = malloc((size_t)n * sizeof *bs);
    for (int i = 0; i < n; i++) xs[i] = sin(0.01 * i) + 0.3;
    for (int i = 0; i < n; i++) bs[i] = 4 * xs[i] - (i > 0 ? xs[i - 1] : 0) - (i + 1 < n ? xs[i + 1] : 0);
    osdm_spd_solver *s = NULL;
    assert_int_equal(osdm_spd_solver_create(n, t.nnz, t.i, t.j, t.x, NULL, &s, &err), OSDM_OK);
    assert_int_equal(osdm_spd_solver_size(s), n);
    double *xx = malloc((size_t)n * sizeof *xx);
    assert_int_equal(osdm_spd_solver_solve(s, 1, bs, xx, &err), OSDM_OK);
    e = 0, nx = 0;
    for (int i = 0; i < n; i++) {
        e += (xx[i] - xs[i]) * (xx[i] - xs[i]);
        nx += xs[i] * xs[i];
    }
    printf("tridiagonal n=%d: relative error %.3g\n", n, sqrt(e / nx));
    ASSERT_LE(sqrt(e / nx), 1e-12);
    double res;
    assert_int_equal(osdm_spd_solver_residual(s, 1, bs, xx, &res, &err), OSDM_OK);
    ASSERT_LE(res, 1e-14);
    osdm_spd_info info;
    osdm_spd_solver_get_info(s, &info);
    assert_int_equal(info.n, n);
    assert_int_equal((int)info.nnz_a, 2 * n - 1);
    assert_string_equal(info.ordering, "amd");
    assert_true(info.min_pivot_ratio > 0.5 && info.min_pivot_ratio <= 1.0);
    osdm_spd_solver_destroy(s);
    osdm_spd_solver_destroy(NULL);
    free(xs);
    free(bs);
    free(xx);
    trip_free(&t);
}

static void test_many_rhs(void **state)
{
    (void)state;
    /* random sparse SPD: random symmetric pattern, diagonally dominant */
    int n = 600, nrhs = 11;
    trip t = {0};
    double *d = calloc((size_t)n, sizeof *d);
    for (int k = 0; k < 5 * n; k++) {
        int i = (int)(urand() * n), j = (int)(urand() * n);
        if (i == j) continue;
        double w = urand() - 0.5;
        trip_add(&t, i, j, w);
        d[i] += fabs(w);
        d[j] += fabs(w);
    }
    for (int i = 0; i < n; i++) trip_add(&t, i, i, d[i] + 0.1 + urand());
    free(d);
    osdm_spd_solver *s = NULL;
    osdm_error err = {0};
    assert_int_equal(osdm_spd_solver_create(n, t.nnz, t.i, t.j, t.x, NULL, &s, &err), OSDM_OK);
    double *b = malloc((size_t)n * nrhs * sizeof *b), *x = malloc((size_t)n * nrhs * sizeof *x);
    double *x1 = malloc((size_t)n * sizeof *x1);
    for (int k = 0; k < n * nrhs; k++) b[k] = urand() - 0.5;
    assert_int_equal(osdm_spd_solver_solve(s, nrhs, b, x, &err), OSDM_OK);
    double worst = 0;
    for (int c = 0; c < nrhs; c++) {
        assert_int_equal(osdm_spd_solver_solve(s, 1, b + (size_t)c * n, x1, &err), OSDM_OK);
        for (int i = 0; i < n; i++) worst = fmax(worst, fabs(x1[i] - x[(size_t)c * n + i]));
    }
    double res;
    assert_int_equal(osdm_spd_solver_residual(s, nrhs, b, x, &res, &err), OSDM_OK);
    printf("many rhs: n=%d nrhs=%d, max |X - one-by-one| = %.3g, max residual %.3g\n", n, nrhs, worst, res);
    ASSERT_LE(worst, 1e-14);
    ASSERT_LE(res, 1e-13);
    /* in place gives the same */
    double *bb = malloc((size_t)n * nrhs * sizeof *bb);
    memcpy(bb, b, (size_t)n * nrhs * sizeof *bb);
    assert_int_equal(osdm_spd_solver_solve(s, nrhs, bb, bb, &err), OSDM_OK);
    for (int k = 0; k < n * nrhs; k++) ASSERT_LE(fabs(bb[k] - x[k]), 0.0);
    /* multiply gives b back */
    double *y = malloc((size_t)n * nrhs * sizeof *y);
    assert_int_equal(osdm_spd_solver_multiply(s, nrhs, x, y, &err), OSDM_OK);
    for (int k = 0; k < n * nrhs; k++) ASSERT_LE(fabs(y[k] - b[k]), 1e-13);
    assert_int_equal(osdm_spd_solver_solve(s, 0, NULL, NULL, &err), OSDM_OK);
    osdm_spd_solver_destroy(s);
    free(b);
    free(x);
    free(x1);
    free(bb);
    free(y);
    trip_free(&t);
}

static void expect_numerical(int n, const trip *t, const char *what, const char *needle)
{
    osdm_spd_solver *s = (osdm_spd_solver *)&s; /* must be reset to NULL */
    osdm_error err = {0};
    osdm_status st = osdm_spd_solver_create(n, t->nnz, t->i, t->j, t->x, NULL, &s, &err);
    printf("%s: %s: %s\n", what, osdm_status_name(st), err.message);
    assert_int_equal(st, OSDM_ERR_NUMERICAL);
    assert_null(s);
    if (needle) assert_non_null(strstr(err.message, needle));
    /* either documented message (solver.h): a singular matrix's last pivot is roundoff of either sign */
    else assert_true(strstr(err.message, "not positive definite (pivot") ||
                     strstr(err.message, "singular to working precision (pivot"));
}

static void test_indefinite(void **state)
{
    (void)state;
    trip t = {0};
    trip_add(&t, 0, 0, 1);
    trip_add(&t, 1, 0, 2);
    trip_add(&t, 1, 1, 1);
    trip_add(&t, 2, 2, 3);
    expect_numerical(3, &t, "[1 2; 2 1] + [3]", "not positive definite (pivot");
    trip_free(&t);
    /* shifted Dirichlet grid: lambda_min ~ 2 pi^2 / m^2, shift -0.05 makes it indefinite */
    t = grid_matrix(60, 0, -0.05, 1);
    expect_numerical(t.n, &t, "Dirichlet grid - 0.05 I", "not positive definite");
    trip_free(&t);
    /* negative diagonal */
    trip_add(&t, 0, 0, -1);
    expect_numerical(1, &t, "[-1]", "pivot 1 of 1");
    trip_free(&t);
    /* empty matrix */
    expect_numerical(5, &t, "zero 5x5", "not positive definite");
}

static void test_singular(void **state)
{
    (void)state;
    /* unpinned graph Laplacians: exactly singular; the last pivot is roundoff of either sign */
    int sizes[] = {2, 10, 100, 317};
    for (int k = 0; k < 4; k++)
        for (int rw = 0; rw < 3; rw++) {
            trip t = grid_matrix(sizes[k], rw > 0, 0.0, 0);
            char what[64];
            snprintf(what, sizeof what, "Neumann grid %dx%d%s", sizes[k], sizes[k], rw ? " random weights" : "");
            expect_numerical(t.n, &t, what, NULL);
            trip_free(&t);
        }
    /* a path Laplacian */
    trip t = {0};
    int n = 1000;
    for (int i = 0; i + 1 < n; i++) {
        trip_add(&t, i, i + 1, -1.0);
        trip_add(&t, i, i, 1.0);
        trip_add(&t, i + 1, i + 1, 1.0);
    }
    expect_numerical(n, &t, "path Laplacian", NULL);
    trip_free(&t);
    /* a zero row (unused vertex) */
    trip_add(&t, 0, 0, 2.0);
    trip_add(&t, 2, 2, 2.0);
    expect_numerical(3, &t, "zero row", "pivot");
    trip_free(&t);
}

static void test_invalid_and_nonfinite(void **state)
{
    (void)state;
    osdm_error err = {0};
    osdm_spd_solver *s = NULL;
    int r[] = {0, 1}, c[] = {0, 1};
    double v[] = {1.0, 2.0};
    assert_int_equal(osdm_spd_solver_create(0, 0, NULL, NULL, NULL, NULL, &s, &err), OSDM_ERR_INVALID_ARGUMENT);
    int rbad[] = {0, 2};
    assert_int_equal(osdm_spd_solver_create(2, 2, rbad, c, v, NULL, &s, &err), OSDM_ERR_INVALID_ARGUMENT);
    printf("out of range: %s\n", err.message);
    double vnan[] = {1.0, NAN};
    assert_int_equal(osdm_spd_solver_create(2, 2, r, c, vnan, NULL, &s, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_null(s);
    assert_int_equal(osdm_spd_solver_create(2, 2, r, c, v, NULL, NULL, &err), OSDM_ERR_INVALID_ARGUMENT);

    assert_int_equal(osdm_spd_solver_create(2, 2, r, c, v, NULL, &s, &err), OSDM_OK);
    double b[2] = {1.0, NAN}, x[2];
    assert_int_equal(osdm_spd_solver_solve(s, 1, b, x, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_int_equal(osdm_spd_solver_solve(s, -1, b, x, &err), OSDM_ERR_INVALID_ARGUMENT);
    osdm_spd_solver_destroy(s);

    /* a well-scaled tiny matrix whose solution overflows */
    double tiny[] = {1e-300, 1e-300};
    assert_int_equal(osdm_spd_solver_create(2, 2, r, c, tiny, NULL, &s, &err), OSDM_OK);
    double big[2] = {1e300, 1.0};
    assert_int_equal(osdm_spd_solver_solve(s, 1, big, x, &err), OSDM_ERR_NUMERICAL);
    printf("overflow: %s\n", err.message);
    osdm_spd_solver_destroy(s);
}

static void test_poisson_1e5(void **state)
{
    (void)state;
    int m = 317; /* 100489 unknowns */
    trip t = grid_matrix(m, 0, 0.0, 1);
    int n = t.n;
    /* exact solution: smooth plus noise; b = A x */
    double *xt = malloc((size_t)n * sizeof *xt), *b = malloc((size_t)n * sizeof *b), *x = malloc((size_t)n * sizeof *x);
    for (int v = 0; v < n; v++) xt[v] = sin(0.05 * (v % m)) * cos(0.03 * (v / m)) + 0.01 * urand();
    osdm_error err = {0};
    const osdm_spd_ordering orders[] = {OSDM_SPD_ORDER_AMD, OSDM_SPD_ORDER_NESDIS, OSDM_SPD_ORDER_CHOLMOD_DEFAULT};
    const char *names[] = {"AMD", "NESDIS", "CHOLMOD default"};
    for (int o = 0; o < 3; o++) {
        osdm_spd_options opt;
        osdm_spd_options_default(&opt);
        opt.ordering = orders[o];
        osdm_spd_solver *s = NULL;
        double t0 = now();
        assert_int_equal(osdm_spd_solver_create(n, t.nnz, t.i, t.j, t.x, &opt, &s, &err), OSDM_OK);
        double t1 = now();
        assert_int_equal(osdm_spd_solver_multiply(s, 1, xt, b, &err), OSDM_OK);
        double t2 = now();
        assert_int_equal(osdm_spd_solver_solve(s, 1, b, x, &err), OSDM_OK);
        double t3 = now();
        double res, e = 0, nx = 0;
        assert_int_equal(osdm_spd_solver_residual(s, 1, b, x, &res, &err), OSDM_OK);
        for (int v = 0; v < n; v++) {
            e += (x[v] - xt[v]) * (x[v] - xt[v]);
            nx += xt[v] * xt[v];
        }
        osdm_spd_info info;
        osdm_spd_solver_get_info(s, &info);
        /* 8 right-hand sides at once */
        double *B = malloc((size_t)n * 8 * sizeof *B);
        for (int c = 0; c < 8; c++) memcpy(B + (size_t)c * n, b, (size_t)n * sizeof *B);
        double t4 = now();
        assert_int_equal(osdm_spd_solver_solve(s, 8, B, B, &err), OSDM_OK);
        double t5 = now();
        free(B);
        printf("Poisson %dx%d (n=%d, %s -> %s): analyse %.3f s, factorise %.3f s (create %.3f s), "
               "solve %.4f s, 8 rhs %.4f s; nnz(L) %.3g, %.3g flops, min pivot ratio %.3g; "
               "relative residual %.3g, relative error %.3g\n",
               m, m, n, names[o], info.ordering, info.analyse_seconds, info.factor_seconds, t1 - t0, t3 - t2,
               t5 - t4, info.nnz_l, info.flops, info.min_pivot_ratio, res, sqrt(e / nx));
        ASSERT_LE(res, 1e-10);
        ASSERT_LE(sqrt(e / nx), 1e-10);
        osdm_spd_solver_destroy(s);
    }
    free(xt);
    free(b);
    free(x);
    trip_free(&t);
}

/* Two solvers on two threads at once. */
typedef struct job {
    double shift;
    int m;
    double *x;
    int status;
} job;

static int run_job(void *arg)
{
    job *j = arg;
    trip t = grid_matrix(j->m, 0, j->shift, 1);
    int n = t.n;
    double *b = malloc((size_t)n * sizeof *b);
    for (int v = 0; v < n; v++) b[v] = 1.0 + 0.001 * (v % 17);
    j->x = malloc((size_t)n * sizeof *j->x);
    j->status = osdm_spd_solve_once(n, t.nnz, t.i, t.j, t.x, NULL, 1, b, j->x, NULL);
    free(b);
    trip_free(&t);
    return 0;
}

static void test_threads(void **state)
{
    (void)state;
    enum { NJ = 4 };
    job par[NJ], seq[NJ];
    thrd_t th[NJ];
    for (int k = 0; k < NJ; k++) {
        par[k] = (job){.shift = 0.1 * k, .m = 120};
        seq[k] = par[k];
    }
    for (int k = 0; k < NJ; k++) assert_int_equal(thrd_create(&th[k], run_job, &par[k]), thrd_success);
    for (int k = 0; k < NJ; k++) assert_int_equal(thrd_join(th[k], NULL), thrd_success);
    for (int k = 0; k < NJ; k++) run_job(&seq[k]);
    for (int k = 0; k < NJ; k++) {
        assert_int_equal(par[k].status, OSDM_OK);
        assert_int_equal(seq[k].status, OSDM_OK);
        assert_memory_equal(par[k].x, seq[k].x, 120 * 120 * sizeof(double));
        free(par[k].x);
        free(seq[k].x);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_small_known_solution),
        cmocka_unit_test(test_many_rhs),
        cmocka_unit_test(test_indefinite),
        cmocka_unit_test(test_singular),
        cmocka_unit_test(test_invalid_and_nonfinite),
        cmocka_unit_test(test_poisson_1e5),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
