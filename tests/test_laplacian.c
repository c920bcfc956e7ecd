/* test_laplacian.c: cotangent weights and Laplacian (core/laplacian.h) on
 * generated meshes (grids, jittered grids, a deliberately obtuse grid of long
 * thin triangles, an obtuse torus), the pinned SPD system through the solver,
 * and the intrinsic Delaunay flips (known quad, multi-edges on a tetrahedron,
 * self-loops on a one-vertex flat torus, random obtuse meshes). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "laplacian.h"
#include "solver.h"

#define PI 3.14159265358979323846

#define ASSERT_LE(a, b)                                                                   \
    do {                                                                                  \
        double a_ = (a), b_ = (b);                                                        \
        if (!(a_ <= b_)) fail_msg("%s = %.6g, expected <= %.6g", #a, a_, b_);             \
    } while (0)
#define ASSERT_NEAR(a, b, tol)                                                            \
    do {                                                                                  \
        double a_ = (a), b_ = (b);                                                        \
        if (!(fabs(a_ - b_) <= (tol))) fail_msg("%s = %.17g, expected %.17g", #a, a_, b_); \
    } while (0)

static uint64_t rng_state = 0x2545f4914f6cdd1dull;
static double urand(void) /* [0, 1) */
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

typedef struct tmesh {
    int nv, nf;
    double *pos;
    int *tri;
} tmesh;

static void tmesh_free(tmesh *m)
{
    free(m->pos);
    free(m->tri);
    memset(m, 0, sizeof *m);
}

static tmesh tmesh_alloc(int nv, int nf)
{
    tmesh m = {nv, nf, calloc(3 * (size_t)nv, sizeof(double)), malloc(3 * (size_t)nf * sizeof(int))};
    assert_non_null(m.pos);
    assert_non_null(m.tri);
    return m;
}

/* (nx+1) x (ny+1) grid in the plane z = 0, spacing hx, hy, interior vertices
 * jittered by up to +-jitter * spacing; quads split along alternating diagonals. */
static tmesh grid_mesh(int nx, int ny, double hx, double hy, double jitter)
{
    tmesh m = tmesh_alloc((nx + 1) * (ny + 1), 2 * nx * ny);
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++) {
            double *p = m.pos + 3 * (j * (nx + 1) + i);
            int interior = i > 0 && i < nx && j > 0 && j < ny;
            p[0] = hx * (i + (interior ? jitter * (2 * urand() - 1) : 0));
            p[1] = hy * (j + (interior ? jitter * (2 * urand() - 1) : 0));
            p[2] = 0;
        }
    int *t = m.tri;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            int v00 = j * (nx + 1) + i, v10 = v00 + 1, v01 = v00 + nx + 1, v11 = v01 + 1;
            if ((i + j) % 2 == 0) {
                *t++ = v00; *t++ = v10; *t++ = v11;
                *t++ = v00; *t++ = v11; *t++ = v01;
            } else {
                *t++ = v00; *t++ = v10; *t++ = v01;
                *t++ = v10; *t++ = v11; *t++ = v01;
            }
        }
    return m;
}

/* The deliberately obtuse grid: rows j = 0..ny of nx+1 points at x = i + (j odd
 * ? 1/2 : 0), y = j h, joined into isosceles triangles of base 1 and height h.
 * For h < 1/2 the apex angles are obtuse: every horizontal edge (length 1) has
 * a negative weight, cot(apex) = h - 1/(4h) per side; the slanted edges have
 * cot(base) = 1/(2h) per side. jitter moves every vertex by up to
 * +-jitter * (0.5, h). */
static tmesh obtuse_grid(int nx, int ny, double h, double jitter)
{
    tmesh m = tmesh_alloc((nx + 1) * (ny + 1), 2 * nx * ny);
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++) {
            double *p = m.pos + 3 * (j * (nx + 1) + i);
            p[0] = i + 0.5 * (j % 2) + 0.5 * jitter * (2 * urand() - 1);
            p[1] = h * (j + jitter * (2 * urand() - 1));
            p[2] = 0;
        }
    int *t = m.tri;
#define V(i, j) ((j) * (nx + 1) + (i))
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            if (j % 2 == 0) {
                *t++ = V(i, j); *t++ = V(i + 1, j); *t++ = V(i, j + 1);
                *t++ = V(i + 1, j); *t++ = V(i + 1, j + 1); *t++ = V(i, j + 1);
            } else {
                *t++ = V(i, j); *t++ = V(i + 1, j); *t++ = V(i + 1, j + 1);
                *t++ = V(i, j); *t++ = V(i + 1, j + 1); *t++ = V(i, j + 1);
            }
        }
#undef V
    return m;
}

/* The same shifted-row pattern wrapped onto a torus (nv rows, even): a closed
 * genus-1 mesh of long thin obtuse triangles, randomly perturbed. */
static tmesh obtuse_torus(int nu, int nvr, double R, double r, double jitter)
{
    tmesh m = tmesh_alloc(nu * nvr, 2 * nu * nvr);
    for (int j = 0; j < nvr; j++)
        for (int i = 0; i < nu; i++) {
            double u = 2 * PI * (i + 0.5 * (j % 2) + 0.3 * jitter * (2 * urand() - 1)) / nu;
            double v = 2 * PI * (j + 0.2 * jitter * (2 * urand() - 1)) / nvr;
            double rr = r * (1 + 0.1 * jitter * (2 * urand() - 1));
            double *p = m.pos + 3 * (j * nu + i);
            p[0] = (R + rr * cos(v)) * cos(u);
            p[1] = (R + rr * cos(v)) * sin(u);
            p[2] = rr * sin(v);
        }
    int *t = m.tri;
#define V(i, j) ((((j) % nvr) * nu) + ((i) % nu))
    for (int j = 0; j < nvr; j++)
        for (int i = 0; i < nu; i++) {
            if (j % 2 == 0) {
                *t++ = V(i, j); *t++ = V(i + 1, j); *t++ = V(i, j + 1);
                *t++ = V(i + 1, j); *t++ = V(i + 1, j + 1); *t++ = V(i, j + 1);
            } else {
                *t++ = V(i, j); *t++ = V(i + 1, j); *t++ = V(i + 1, j + 1);
                *t++ = V(i, j); *t++ = V(i + 1, j + 1); *t++ = V(i, j + 1);
            }
        }
#undef V
    return m;
}

static int *twins_of(const tmesh *m)
{
    int *twin = malloc(3 * (size_t)m->nf * sizeof *twin);
    osdm_error err = {0};
    assert_int_equal(osdm_twins_from_triangles(m->nv, m->nf, m->tri, twin, &err), OSDM_OK);
    return twin;
}

static double *lengths_of(const tmesh *m)
{
    double *len = malloc(3 * (size_t)m->nf * sizeof *len);
    osdm_error err = {0};
    assert_int_equal(osdm_edge_lengths_from_positions(m->nv, m->pos, m->nf, m->tri, len, &err), OSDM_OK);
    return len;
}

static unsigned char *boundary_vertices(const tmesh *m, const int *twin)
{
    unsigned char *bd = calloc((size_t)m->nv, 1);
    for (int h = 0; h < 3 * m->nf; h++)
        if (twin[h] < 0) {
            bd[m->tri[h]] = 1;
            bd[m->tri[h - h % 3 + (h % 3 + 1) % 3]] = 1;
        }
    return bd;
}

/* max |(L f)_i| over interior vertices for f = a linear function of position */
static double linear_defect(const osdm_laplacian *L, const tmesh *m, const unsigned char *bd)
{
    double *f = malloc((size_t)m->nv * sizeof *f), *y = malloc((size_t)m->nv * sizeof *y);
    for (int v = 0; v < m->nv; v++) {
        const double *p = m->pos + 3 * v;
        f[v] = 2.0 * p[0] - 3.0 * p[1] + 0.5 * p[2] + 1.0;
    }
    osdm_laplacian_apply(L, f, y);
    double worst = 0;
    for (int v = 0; v < m->nv; v++)
        if (!bd[v]) worst = fmax(worst, fabs(y[v]));
    free(f);
    free(y);
    return worst;
}

static double row_sum_defect(const osdm_laplacian *L)
{
    double *one = malloc((size_t)L->nv * sizeof *one), *y = malloc((size_t)L->nv * sizeof *y);
    for (int v = 0; v < L->nv; v++) one[v] = 1.0;
    osdm_laplacian_apply(L, one, y);
    double worst = 0;
    for (int v = 0; v < L->nv; v++) worst = fmax(worst, fabs(y[v]));
    free(one);
    free(y);
    return worst;
}

static double total_area(int nf, const double *len)
{
    double *cot = malloc(3 * (size_t)nf * sizeof *cot), *area = malloc((size_t)nf * sizeof *area);
    osdm_error err = {0};
    assert_int_equal(osdm_cotangents_from_lengths(nf, len, cot, area, &err), OSDM_OK);
    double s = 0;
    for (int t = 0; t < nf; t++) s += area[t];
    free(cot);
    free(area);
    return s;
}

/* Pins one vertex per component, factorises, solves for a random zero-mean
 * right-hand side; returns the relative residual, and *ratio the min pivot ratio. */
static double pinned_solve(const osdm_laplacian *L, double *ratio)
{
    int *pins = malloc((size_t)(L->ncomp > 0 ? L->ncomp : 1) * sizeof *pins);
    osdm_laplacian_component_pins(L, pins);
    osdm_pinned_laplacian P;
    osdm_error err = {0};
    assert_int_equal(osdm_laplacian_pin(L, L->ncomp, pins, &P, &err), OSDM_OK);
    int used = 0;
    for (int v = 0; v < L->nv; v++) used += L->comp[v] >= 0;
    assert_int_equal(P.n, used - L->ncomp);
    osdm_spd_solver *s = NULL;
    osdm_status st = osdm_spd_solver_create(P.n, P.nnz, P.row, P.col, P.val, NULL, &s, &err);
    if (st != OSDM_OK) fail_msg("pinned system refused: %s", err.message);
    double *b = malloc((size_t)P.n * sizeof *b), *x = malloc((size_t)P.n * sizeof *x);
    for (int i = 0; i < P.n; i++) b[i] = urand() - 0.5;
    assert_int_equal(osdm_spd_solver_solve(s, 1, b, x, &err), OSDM_OK);
    double res;
    assert_int_equal(osdm_spd_solver_residual(s, 1, b, x, &res, &err), OSDM_OK);
    osdm_spd_info info;
    osdm_spd_solver_get_info(s, &info);
    if (ratio) *ratio = info.min_pivot_ratio;
    osdm_spd_solver_destroy(s);
    osdm_pinned_laplacian_free(&P);
    free(pins);
    free(b);
    free(x);
    return res;
}

/* ---- Laplacian ------------------------------------------------------------ */

static void test_flat_grid_linear(void **state)
{
    (void)state;
    tmesh m = grid_mesh(30, 20, 0.1, 0.15, 0.3);
    /* tilt the plane into 3-D: a linear function of position stays linear on it */
    for (int v = 0; v < m.nv; v++) {
        double *p = m.pos + 3 * v;
        double x = p[0], y = p[1];
        p[0] = 0.8 * x;
        p[1] = y;
        p[2] = 0.6 * x + 0.25 * y;
    }
    osdm_laplacian L, L2;
    osdm_error err = {0};
    assert_int_equal(osdm_laplacian_from_positions(m.nv, m.pos, m.nf, m.tri, &L, &err), OSDM_OK);
    int *twin = twins_of(&m);
    double *len = lengths_of(&m);
    assert_int_equal(osdm_laplacian_from_lengths(m.nv, m.nf, m.tri, twin, len, &L2, &err), OSDM_OK);
    unsigned char *bd = boundary_vertices(&m, twin);
    double d1 = linear_defect(&L, &m, bd), d2 = linear_defect(&L2, &m, bd);
    double rs = row_sum_defect(&L);
    double wdiff = 0;
    for (int h = 0; h < 3 * m.nf; h++) wdiff = fmax(wdiff, fabs(L.weight[h] - L2.weight[h]));
    printf("jittered flat grid (%d verts): |L f| interior max %.3g (positions), %.3g (lengths); "
           "row sums %.3g; weights positions vs lengths %.3g; %d negative weights, min %.3f\n",
           m.nv, d1, d2, rs, wdiff, L.stats.nnegative, L.stats.min_weight);
    ASSERT_LE(d1, 1e-12);
    ASSERT_LE(d2, 1e-12);
    ASSERT_LE(rs, 1e-12);
    ASSERT_LE(wdiff, 1e-12);
    /* counts: a disk, chi = 1 */
    assert_int_equal(L.stats.nedges, m.nv + m.nf - 1);
    assert_int_equal(L.stats.nboundary, 2 * (30 + 20));
    assert_int_equal(L.ncomp, 1);
    assert_int_equal((int)L.nnz, m.nv + L.stats.nedges);
    /* symmetric triplets in one triangle: row >= col */
    for (size_t k = 0; k < L.nnz; k++) assert_true(L.row[k] >= L.col[k]);
    double ratio;
    double res = pinned_solve(&L, &ratio);
    printf("  pinned: residual %.3g, min pivot ratio %.3g\n", res, ratio);
    ASSERT_LE(res, 1e-12);
    osdm_laplacian_free(&L);
    osdm_laplacian_free(&L2);
    osdm_laplacian_free(&L2); /* twice is fine */
    free(twin);
    free(len);
    free(bd);
    tmesh_free(&m);
}

static void test_equilateral(void **state)
{
    (void)state;
    const double s3 = sqrt(3.0);
    /* one equilateral triangle of side 2, and a rhombus of two */
    double pos[] = {0, 0, 0, 2, 0, 0, 1, s3, 0, 3, s3, 0};
    int tri[] = {0, 1, 2, 1, 3, 2};
    osdm_laplacian L;
    osdm_error err = {0};
    assert_int_equal(osdm_laplacian_from_positions(3, pos, 1, tri, &L, &err), OSDM_OK);
    double expect = 0.5 / tan(PI / 3.0); /* cot(60)/2 on the boundary */
    for (int h = 0; h < 3; h++) {
        ASSERT_NEAR(L.cot[h], 1.0 / s3, 1e-15);
        ASSERT_NEAR(L.weight[h], expect, 1e-15);
    }
    ASSERT_NEAR(L.area[0], s3, 1e-15);
    ASSERT_NEAR(L.val[0], 2 * expect, 1e-15);
    osdm_laplacian_free(&L);
    double len[] = {2, 2, 2};
    assert_int_equal(osdm_laplacian_from_lengths(3, 1, tri, NULL, len, &L, &err), OSDM_OK);
    for (int h = 0; h < 3; h++) ASSERT_NEAR(L.weight[h], expect, 1e-15);
    osdm_laplacian_free(&L);

    assert_int_equal(osdm_laplacian_from_positions(4, pos, 2, tri, &L, &err), OSDM_OK);
    /* shared edge 1-2: w = (cot 60 + cot 60)/2 = cot 60 */
    assert_int_equal(L.stats.nedges, 5);
    assert_int_equal(L.stats.nboundary, 4);
    ASSERT_NEAR(L.weight[1], 1.0 / s3, 1e-15);
    ASSERT_NEAR(L.weight[5], 1.0 / s3, 1e-15);
    ASSERT_NEAR(L.stats.min_weight, expect, 1e-15);
    ASSERT_NEAR(L.stats.max_weight, 1.0 / s3, 1e-15);
    assert_int_equal(L.stats.nnegative, 0);
    osdm_laplacian_free(&L);
}

static void test_obtuse_grid(void **state)
{
    (void)state;
    int nx = 20, ny = 10;
    double h = 0.1;
    tmesh m = obtuse_grid(nx, ny, h, 0.0);
    osdm_laplacian L;
    osdm_error err = {0};
    assert_int_equal(osdm_laplacian_from_positions(m.nv, m.pos, m.nf, m.tri, &L, &err), OSDM_OK);
    double capex = h - 0.25 / h; /* -2.4 */
    printf("obtuse grid %dx%d, h=%g: %d edges, %d negative (%d interior), min weight %.6f, max %.6f\n", nx, ny, h,
           L.stats.nedges, L.stats.nnegative, L.stats.nnegative_interior, L.stats.min_weight, L.stats.max_weight);
    assert_int_equal(L.stats.nedges, m.nv + m.nf - 1);
    assert_int_equal(L.stats.nnegative, (ny + 1) * nx);          /* every horizontal edge */
    assert_int_equal(L.stats.nnegative_interior, (ny - 1) * nx); /* the interior ones */
    ASSERT_NEAR(L.stats.min_weight, capex, 1e-12);
    ASSERT_NEAR(L.stats.min_interior_weight, capex, 1e-12);
    ASSERT_NEAR(L.stats.max_weight, 0.5 / h, 1e-12);
    ASSERT_LE(row_sum_defect(&L), 1e-12);
    int *twin = twins_of(&m);
    unsigned char *bd = boundary_vertices(&m, twin);
    ASSERT_LE(linear_defect(&L, &m, bd), 1e-12); /* linear precision holds with negative weights */

    /* PSD despite negative weights: pinned system is SPD, solves accurately */
    double ratio;
    double res = pinned_solve(&L, &ratio);
    printf("  pinned obtuse system: factorised, residual %.3g, min pivot ratio %.3g\n", res, ratio);
    ASSERT_LE(res, 1e-12);
    assert_true(ratio > 1e-6);
    /* and the unpinned one is refused as singular */
    osdm_spd_solver *s = NULL;
    osdm_status st = osdm_spd_solver_create(L.nv, L.nnz, L.row, L.col, L.val, NULL, &s, &err);
    printf("  unpinned: %s\n", err.message);
    assert_int_equal(st, OSDM_ERR_NUMERICAL);
    /* quadratic form of the unpinned L is >= 0 on random vectors */
    double *x = malloc((size_t)L.nv * sizeof *x), *y = malloc((size_t)L.nv * sizeof *y);
    for (int trial = 0; trial < 20; trial++) {
        for (int v = 0; v < L.nv; v++) x[v] = urand() - 0.5;
        osdm_laplacian_apply(&L, x, y);
        double q = 0;
        for (int v = 0; v < L.nv; v++) q += x[v] * y[v];
        assert_true(q > 0);
    }
    free(x);
    free(y);
    osdm_laplacian_free(&L);

    /* a bumpy, jittered 3-D version, much larger */
    tmesh m3 = obtuse_grid(150, 300, 0.08, 0.3);
    for (int v = 0; v < m3.nv; v++) {
        double *p = m3.pos + 3 * v;
        p[2] = 0.3 * sin(1.3 * p[0]) * cos(7.0 * p[1]);
    }
    assert_int_equal(osdm_laplacian_from_positions(m3.nv, m3.pos, m3.nf, m3.tri, &L, &err), OSDM_OK);
    res = pinned_solve(&L, &ratio);
    printf("  bumpy jittered obtuse mesh (%d verts): %d of %d weights negative, min %.3f; pinned residual %.3g, "
           "min pivot ratio %.3g\n", m3.nv, L.stats.nnegative, L.stats.nedges, L.stats.min_weight, res, ratio);
    assert_true(L.stats.nnegative > L.stats.nedges / 5);
    ASSERT_LE(res, 1e-10);
    osdm_laplacian_free(&L);
    tmesh_free(&m3);
    free(twin);
    free(bd);
    tmesh_free(&m);
}

static void test_pinned_dirichlet(void **state)
{
    (void)state;
    /* pin the whole boundary to a linear function u; solve L u = 0 inside: u is reproduced */
    tmesh m = grid_mesh(25, 25, 0.04, 0.04, 0.25);
    osdm_laplacian L;
    osdm_error err = {0};
    assert_int_equal(osdm_laplacian_from_positions(m.nv, m.pos, m.nf, m.tri, &L, &err), OSDM_OK);
    int *twin = twins_of(&m);
    unsigned char *bd = boundary_vertices(&m, twin);
    int npin = 0;
    int *pins = malloc((size_t)m.nv * sizeof *pins);
    double *u = calloc((size_t)m.nv, sizeof *u), *b = calloc((size_t)m.nv, sizeof *b);
    for (int v = 0; v < m.nv; v++) {
        const double *p = m.pos + 3 * v;
        if (bd[v]) {
            pins[npin++] = v;
            u[v] = 1.0 - p[0] + 2.0 * p[1];
        }
    }
    osdm_pinned_laplacian P;
    assert_int_equal(osdm_laplacian_pin(&L, npin, pins, &P, &err), OSDM_OK);
    assert_int_equal(P.n, m.nv - npin);
    double *br = malloc((size_t)P.n * sizeof *br), *xr = malloc((size_t)P.n * sizeof *xr);
    double *x = malloc((size_t)m.nv * sizeof *x);
    osdm_pinned_rhs(&P, 1, b, u, br);
    assert_int_equal(osdm_spd_solve_once(P.n, P.nnz, P.row, P.col, P.val, NULL, 1, br, xr, &err), OSDM_OK);
    osdm_pinned_expand(&P, 1, xr, u, x);
    double worst = 0;
    for (int v = 0; v < m.nv; v++) {
        const double *p = m.pos + 3 * v;
        worst = fmax(worst, fabs(x[v] - (1.0 - p[0] + 2.0 * p[1])));
    }
    printf("Dirichlet problem with linear boundary data: max error %.3g\n", worst);
    ASSERT_LE(worst, 1e-12);

    osdm_pinned_laplacian_free(&P);

    /* errors */
    int dup[] = {0, 0};
    assert_int_equal(osdm_laplacian_pin(&L, 2, dup, &P, &err), OSDM_ERR_INVALID_ARGUMENT);
    int out[] = {m.nv};
    assert_int_equal(osdm_laplacian_pin(&L, 1, out, &P, &err), OSDM_ERR_INDEX_RANGE);
    assert_int_equal(osdm_laplacian_pin(&L, 0, NULL, &P, &err), OSDM_ERR_INVALID_ARGUMENT);
    printf("  no pin: %s\n", err.message);

    osdm_pinned_laplacian_free(&P);
    osdm_laplacian_free(&L);
    free(twin);
    free(bd);
    free(pins);
    free(u);
    free(b);
    free(br);
    free(xr);
    free(x);
    tmesh_free(&m);
}

static void test_components(void **state)
{
    (void)state;
    /* two disjoint grids and an unused vertex */
    tmesh a = grid_mesh(6, 5, 1, 1, 0.2), c = grid_mesh(4, 7, 1, 1, 0.2);
    tmesh m = tmesh_alloc(a.nv + c.nv + 1, a.nf + c.nf);
    memcpy(m.pos, a.pos, 3 * (size_t)a.nv * sizeof(double));
    for (int v = 0; v < c.nv; v++) {
        m.pos[3 * (a.nv + v)] = c.pos[3 * v] + 10;
        m.pos[3 * (a.nv + v) + 1] = c.pos[3 * v + 1];
    }
    memcpy(m.tri, a.tri, 3 * (size_t)a.nf * sizeof(int));
    for (int k = 0; k < 3 * c.nf; k++) m.tri[3 * a.nf + k] = c.tri[k] + a.nv;
    osdm_laplacian L;
    osdm_error err = {0};
    assert_int_equal(osdm_laplacian_from_positions(m.nv, m.pos, m.nf, m.tri, &L, &err), OSDM_OK);
    assert_int_equal(L.ncomp, 2);
    assert_int_equal(L.comp[0], 0);
    assert_int_equal(L.comp[a.nv], 1);
    assert_int_equal(L.comp[m.nv - 1], -1);
    int pins[2];
    osdm_laplacian_component_pins(&L, pins);
    assert_int_equal(pins[0], 0);
    assert_int_equal(pins[1], a.nv);
    osdm_pinned_laplacian P;
    assert_int_equal(osdm_laplacian_pin(&L, 1, pins, &P, &err), OSDM_ERR_INVALID_ARGUMENT);
    printf("one pin for two components: %s\n", err.message);
    assert_int_equal(osdm_laplacian_pin(&L, 2, pins, &P, &err), OSDM_OK);
    assert_int_equal(P.n, m.nv - 3); /* two pinned, one unused */
    assert_int_equal(P.reduced[m.nv - 1], -1);
    osdm_pinned_laplacian_free(&P);
    double res = pinned_solve(&L, NULL);
    ASSERT_LE(res, 1e-12);
    osdm_laplacian_free(&L);
    tmesh_free(&a);
    tmesh_free(&c);
    tmesh_free(&m);
}

static void test_degenerate(void **state)
{
    (void)state;
    double pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0};
    int tri[] = {0, 1, 2, 0, 3, 1}; /* triangle 1 is collinear */
    osdm_laplacian L;
    osdm_error err = {0};
    assert_int_equal(osdm_laplacian_from_positions(4, pos, 2, tri, &L, &err), OSDM_ERR_NUMERICAL);
    printf("collinear: %s\n", err.message);
    assert_non_null(strstr(err.message, "triangle 1"));
    double len[] = {1, 1, 1, 1, 3, 1}; /* triangle 1: 1 + 1 < 3 */
    int tri2[] = {0, 1, 2, 3, 4, 5};
    assert_int_equal(osdm_laplacian_from_lengths(6, 2, tri2, NULL, len, &L, &err), OSDM_ERR_NUMERICAL);
    printf("triangle inequality: %s\n", err.message);
    assert_non_null(strstr(err.message, "triangle 1"));
    double flat[] = {1, 1, 2};
    assert_int_equal(osdm_laplacian_from_lengths(3, 1, tri2, NULL, flat, &L, &err), OSDM_ERR_NUMERICAL);
    double neg[] = {1, -1, 1};
    assert_int_equal(osdm_laplacian_from_lengths(3, 1, tri2, NULL, neg, &L, &err), OSDM_ERR_NUMERICAL);
    double nan_pos[] = {0, 0, 0, 1, 0, 0, 0, NAN, 0};
    assert_int_equal(osdm_laplacian_from_positions(3, nan_pos, 1, tri, &L, &err), OSDM_ERR_NONFINITE);
    int badtri[] = {0, 1, 7};
    assert_int_equal(osdm_laplacian_from_positions(3, pos, 1, badtri, &L, &err), OSDM_ERR_INDEX_RANGE);
    /* bad twins */
    int twin[] = {1, 0, -1};
    double l3[] = {1, 1, 1};
    assert_int_equal(osdm_laplacian_from_lengths(3, 1, tri2, twin, l3, &L, &err), OSDM_ERR_INVALID_ARGUMENT);
    printf("bad twins: %s\n", err.message);
    /* non-manifold edge: the same directed edge twice */
    int nm[] = {0, 1, 2, 0, 1, 3};
    int tw[6];
    assert_int_equal(osdm_twins_from_triangles(4, 2, nm, tw, &err), OSDM_ERR_NONMANIFOLD_EDGE);
}

/* ---- intrinsic Delaunay --------------------------------------------------- */

/* Half-edge consistency of an intrinsic triangulation. */
static void check_structure(const osdm_intrinsic_delaunay *D)
{
    for (int h = 0; h < 3 * D->nf; h++) {
        int g = D->twin[h];
        int hn = h - h % 3 + (h % 3 + 1) % 3;
        if (g < 0) continue;
        int gn = g - g % 3 + (g % 3 + 1) % 3;
        assert_int_equal(D->twin[g], h);
        assert_int_equal(D->tri[g], D->tri[hn]);
        assert_int_equal(D->tri[gn], D->tri[h]);
        assert_true(D->len[g] == D->len[h]);
    }
    for (int t = 0; t < D->nf; t++) {
        const double *l = D->len + 3 * t;
        assert_true(l[0] < l[1] + l[2] && l[1] < l[2] + l[0] && l[2] < l[0] + l[1]);
    }
}

/* Number of vertex pairs {i, j} (i != j) joined by more than one edge. */
static int count_multi_edges(const osdm_intrinsic_delaunay *D)
{
    int nm = 0;
    for (int h = 0; h < 3 * D->nf; h++) {
        int g = D->twin[h];
        if (g >= 0 && g < h) continue;
        int a = D->tri[h], b = D->tri[h - h % 3 + (h % 3 + 1) % 3];
        if (a == b) continue;
        for (int k = h + 1; k < 3 * D->nf; k++) {
            int gk = D->twin[k];
            if (gk >= 0 && gk < k) continue;
            int c = D->tri[k], d = D->tri[k - k % 3 + (k % 3 + 1) % 3];
            if ((a == c && b == d) || (a == d && b == c)) nm++;
        }
    }
    return nm;
}

static void check_vertex_set(const tmesh *m, const osdm_intrinsic_delaunay *D)
{
    unsigned char *in0 = calloc((size_t)m->nv, 1), *in1 = calloc((size_t)m->nv, 1);
    for (int h = 0; h < 3 * m->nf; h++) in0[m->tri[h]] = 1;
    for (int h = 0; h < 3 * D->nf; h++) in1[D->tri[h]] = 1;
    assert_memory_equal(in0, in1, (size_t)m->nv);
    free(in0);
    free(in1);
}

static void test_delaunay_quad(void **state)
{
    (void)state;
    /* kite: long edge 0-1 with both opposite angles obtuse (sum > pi) */
    double pos[] = {-1, 0, 0, 1, 0, 0, 0, 0.3, 0, 0, -0.3, 0};
    int tri[] = {0, 1, 2, 1, 0, 3};
    tmesh m = {4, 2, pos, tri};
    int *twin = twins_of(&m);
    double *len = lengths_of(&m);
    osdm_laplacian L;
    osdm_error err = {0};
    assert_int_equal(osdm_laplacian_from_lengths(4, 2, tri, twin, len, &L, &err), OSDM_OK);
    assert_int_equal(L.stats.nnegative_interior, 1);
    osdm_laplacian_free(&L);
    osdm_intrinsic_delaunay D;
    assert_int_equal(osdm_intrinsic_delaunay_build(4, 2, tri, twin, len, NULL, &D, &err), OSDM_OK);
    check_structure(&D);
    assert_int_equal((int)D.nflips, 1);
    /* the new diagonal joins 2 and 3 with length 0.6 */
    assert_int_equal(D.twin[0], 3);
    int a = D.tri[0], b = D.tri[1];
    assert_true((a == 2 && b == 3) || (a == 3 && b == 2));
    ASSERT_NEAR(D.len[0], 0.6, 1e-15);
    ASSERT_NEAR(total_area(2, D.len), total_area(2, len), 1e-15);
    assert_int_equal(D.stats.nnegative, 0);
    ASSERT_LE(-D.stats.min_weight, 0.0);
    /* expected weight of the new diagonal: angles at 0 and 1 are 2 atan(0.3) each */
    ASSERT_NEAR(D.weight[0], 1.0 / tan(2 * atan(0.3)), 1e-14);
    printf("kite: %lld flip, new diagonal %.17g, its weight %.6f\n", D.nflips, D.len[0], D.weight[0]);
    /* already Delaunay: no flips */
    osdm_intrinsic_delaunay D2;
    assert_int_equal(osdm_intrinsic_delaunay_build(4, 2, D.tri, D.twin, D.len, NULL, &D2, &err), OSDM_OK);
    assert_int_equal((int)D2.nflips, 0);
    osdm_intrinsic_delaunay_free(&D2);
    osdm_intrinsic_delaunay_free(&D);
    osdm_intrinsic_delaunay_free(&D); /* twice is fine */
    free(twin);
    free(len);
}

static void test_delaunay_tetrahedron_multi_edge(void **state)
{
    (void)state;
    /* a flat tetrahedron: edge a-b has opposite angles of ~145 degrees on both
     * faces; its flip joins c and d a second time, across a-b. */
    double pos[] = {-1, 0, 0, 1, 0, 0, 0, 0.3, 0.1, 0, -0.3, 0.1};
    int tri[] = {0, 1, 2, 1, 0, 3, 0, 2, 3, 1, 3, 2};
    tmesh m = {4, 4, pos, tri};
    int *twin = twins_of(&m);
    for (int h = 0; h < 12; h++) assert_true(twin[h] >= 0); /* closed */
    double *len = lengths_of(&m);
    osdm_intrinsic_delaunay D;
    osdm_error err = {0};
    assert_int_equal(osdm_intrinsic_delaunay_build(4, 4, tri, twin, len, NULL, &D, &err), OSDM_OK);
    check_structure(&D);
    int nmulti = count_multi_edges(&D);
    printf("flat tetrahedron: %lld flips, %d multi-edge pairs, %d edges, min weight %.3g\n", D.nflips, nmulti,
           D.stats.nedges, D.stats.min_weight);
    assert_true(D.nflips >= 1);
    assert_true(nmulti >= 1);
    assert_int_equal(D.stats.nedges, 6);
    ASSERT_LE(-D.stats.min_weight, 1e-12);
    /* the two c-d edges: 0.6 (original) and 2 * dist(c, line ab) through a-b */
    int found06 = 0, found_across = 0;
    double across = 2.0 * sqrt(0.3 * 0.3 + 0.1 * 0.1);
    for (int h = 0; h < 12; h++) {
        int p = D.tri[h], q = D.tri[h - h % 3 + (h % 3 + 1) % 3];
        if (!((p == 2 && q == 3) || (p == 3 && q == 2))) continue;
        if (fabs(D.len[h] - 0.6) < 1e-14) found06 = 1;
        if (fabs(D.len[h] - across) < 1e-14) found_across = 1;
    }
    assert_true(found06 && found_across);
    ASSERT_NEAR(total_area(4, D.len), total_area(4, len), 1e-14);
    check_vertex_set(&m, &D);
    /* its Laplacian: multi-edge entries summed by the solver; pinned SPD */
    osdm_laplacian L;
    assert_int_equal(osdm_laplacian_from_lengths(4, 4, D.tri, D.twin, D.len, &L, &err), OSDM_OK);
    ASSERT_LE(row_sum_defect(&L), 1e-14);
    double res = pinned_solve(&L, NULL);
    ASSERT_LE(res, 1e-13);
    osdm_laplacian_free(&L);
    osdm_intrinsic_delaunay_free(&D);
    free(twin);
    free(len);
}

static void test_delaunay_flat_torus_self_loops(void **state)
{
    (void)state;
    /* a one-vertex flat torus, lattice e1 = (1, 0), e2 = (5.3, 0.7): two
     * triangles, three self-loop edges; flips perform lattice reduction. */
    double e1[2] = {1, 0}, e2[2] = {5.3, 0.7};
    double s[2] = {e1[0] + e2[0], e1[1] + e2[1]};
    double l1 = hypot(e1[0], e1[1]), l2 = hypot(e2[0], e2[1]), ls = hypot(s[0], s[1]);
    int tri[6] = {0, 0, 0, 0, 0, 0};
    double len[6] = {l1, l2, ls, ls, l1, l2};
    int twin[6] = {4, 5, 3, 2, 0, 1};
    osdm_intrinsic_delaunay D;
    osdm_error err = {0};
    assert_int_equal(osdm_intrinsic_delaunay_build(1, 2, tri, twin, len, NULL, &D, &err), OSDM_OK);
    check_structure(&D);
    /* reduced (obtuse superbase) lengths: |(1,0)|, |(0.3,0.7)|, |(-0.7,0.7)| */
    double want[3] = {hypot(0.3, 0.7), hypot(0.7, 0.7), 1.0};
    double got[3];
    int k = 0;
    for (int h = 0; h < 6; h++)
        if (D.twin[h] > h) got[k++] = D.len[h];
    assert_int_equal(k, 3);
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (got[j] < got[i]) {
                double t = got[i];
                got[i] = got[j];
                got[j] = t;
            }
    printf("flat torus: %lld flips, edge lengths %.15f %.15f %.15f, min weight %.3g\n", D.nflips, got[0], got[1],
           got[2], D.stats.min_weight);
    for (int i = 0; i < 3; i++) ASSERT_NEAR(got[i], want[i], 1e-12);
    assert_int_equal(D.stats.nloops, 3);
    ASSERT_LE(-D.stats.min_weight, 1e-12);
    ASSERT_NEAR(total_area(2, D.len), 0.7, 1e-12);
    assert_true(D.nflips >= 5);
    osdm_laplacian L;
    assert_int_equal(osdm_laplacian_from_lengths(1, 2, D.tri, D.twin, D.len, &L, &err), OSDM_OK);
    assert_int_equal((int)L.nnz, 1); /* self-loops contribute nothing */
    ASSERT_NEAR(L.val[0], 0.0, 0.0);
    osdm_pinned_laplacian P;
    int pin = 0;
    assert_int_equal(osdm_laplacian_pin(&L, 1, &pin, &P, &err), OSDM_OK);
    assert_int_equal(P.n, 0);
    osdm_pinned_laplacian_free(&P);
    osdm_laplacian_free(&L);
    osdm_intrinsic_delaunay_free(&D);
}

static void test_delaunay_obtuse_torus(void **state)
{
    (void)state;
    tmesh m = obtuse_torus(16, 64, 1.0, 0.4, 1.0);
    int *twin = twins_of(&m);
    for (int h = 0; h < 3 * m.nf; h++) assert_true(twin[h] >= 0);
    double *len = lengths_of(&m);
    osdm_laplacian L0;
    osdm_error err = {0};
    assert_int_equal(osdm_laplacian_from_lengths(m.nv, m.nf, m.tri, twin, len, &L0, &err), OSDM_OK);
    osdm_intrinsic_delaunay D;
    assert_int_equal(osdm_intrinsic_delaunay_build(m.nv, m.nf, m.tri, twin, len, NULL, &D, &err), OSDM_OK);
    check_structure(&D);
    check_vertex_set(&m, &D);
    double a0 = total_area(m.nf, len), a1 = total_area(D.nf, D.len);
    printf("obtuse torus (%d verts, %d faces): before %d of %d weights negative (min %.3f); %lld flips; after: %d "
           "negative, min weight %.3g, %d self-loops, %d multi-edge pairs; area %.15f -> %.15f\n",
           m.nv, m.nf, L0.stats.nnegative, L0.stats.nedges, L0.stats.min_weight, D.nflips, D.stats.nnegative,
           D.stats.min_weight, D.stats.nloops, count_multi_edges(&D), a0, a1);
    assert_true(L0.stats.nnegative > 0);
    assert_true(D.nflips > 0);
    ASSERT_LE(-D.stats.min_weight, 1e-12);
    ASSERT_LE(fabs(a1 - a0), 1e-12 * a0);
    assert_int_equal(D.stats.nedges, L0.stats.nedges);
    for (int h = 0; h < 3 * D.nf; h++) ASSERT_LE(-D.weight[h], 1e-12);
    osdm_laplacian L;
    assert_int_equal(osdm_laplacian_from_lengths(D.nv, D.nf, D.tri, D.twin, D.len, &L, &err), OSDM_OK);
    double r0 = pinned_solve(&L0, NULL), r1 = pinned_solve(&L, NULL);
    printf("  pinned residual: original %.3g, Delaunay %.3g\n", r0, r1);
    ASSERT_LE(r0, 1e-10);
    ASSERT_LE(r1, 1e-10);
    osdm_laplacian_free(&L);
    osdm_laplacian_free(&L0);
    osdm_intrinsic_delaunay_free(&D);

    /* several random seeds, smaller */
    for (int seed = 0; seed < 10; seed++) {
        tmesh r = obtuse_torus(7 + seed, 2 * (10 + 3 * seed), 1.0, 0.3 + 0.03 * seed, 1.0);
        int *tw = twins_of(&r);
        double *ln = lengths_of(&r);
        assert_int_equal(osdm_intrinsic_delaunay_build(r.nv, r.nf, r.tri, tw, ln, NULL, &D, &err), OSDM_OK);
        check_structure(&D);
        ASSERT_LE(-D.stats.min_weight, 1e-12);
        ASSERT_LE(fabs(total_area(D.nf, D.len) - total_area(r.nf, ln)), 1e-12 * total_area(r.nf, ln));
        osdm_intrinsic_delaunay_free(&D);
        free(tw);
        free(ln);
        tmesh_free(&r);
    }
    free(twin);
    free(len);
    tmesh_free(&m);
}

static void test_delaunay_spiky_torus(void **state)
{
    (void)state;
    /* 45000 vertices on a torus, rows of very thin triangles and a radial
     * noise far larger than the row spacing: the surface is spiky (small cone
     * angles), and its intrinsic Delaunay triangulation has self-loops around
     * spike tips. */
    rng_state = 0x2545f4914f6cdd1dull;
    tmesh m = obtuse_torus(150, 300, 1.0, 0.4, 1.0);
    int *twin = twins_of(&m);
    double *len = lengths_of(&m);
    osdm_intrinsic_delaunay D;
    osdm_error err = {0};
    struct timespec t0, t1;
    timespec_get(&t0, TIME_UTC);
    assert_int_equal(osdm_intrinsic_delaunay_build(m.nv, m.nf, m.tri, twin, len, NULL, &D, &err), OSDM_OK);
    timespec_get(&t1, TIME_UTC);
    check_structure(&D);
    check_vertex_set(&m, &D);
    double a0 = total_area(m.nf, len), a1 = total_area(D.nf, D.len);
    osdm_laplacian L;
    assert_int_equal(osdm_laplacian_from_lengths(D.nv, D.nf, D.tri, D.twin, D.len, &L, &err), OSDM_OK);
    double ratio, res = pinned_solve(&L, &ratio);
    printf("spiky torus (%d verts): %lld flips in %.3f s, %d self-loops, min weight %.3g, area rel. change %.3g, "
           "pinned residual %.3g (min pivot ratio %.3g)\n",
           m.nv, D.nflips, (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec),
           D.stats.nloops, D.stats.min_weight, fabs(a1 - a0) / a0, res, ratio);
    assert_true(D.stats.nloops > 0);
    ASSERT_LE(-D.stats.min_weight, 1e-12);
    ASSERT_LE(fabs(a1 - a0), 1e-12 * a0);
    ASSERT_LE(res, 1e-10);
    osdm_laplacian_free(&L);
    osdm_intrinsic_delaunay_free(&D);
    free(twin);
    free(len);
    tmesh_free(&m);
}

static void test_delaunay_planar(void **state)
{
    (void)state;
    /* flat jittered obtuse grid: the intrinsic triangulation stays flat, so
     * its Laplacian still annihilates linear functions at interior vertices */
    tmesh m = obtuse_grid(30, 40, 0.12, 0.4);
    int *twin = twins_of(&m);
    double *len = lengths_of(&m);
    unsigned char *bd = boundary_vertices(&m, twin);
    osdm_laplacian L0, L;
    osdm_error err = {0};
    assert_int_equal(osdm_laplacian_from_lengths(m.nv, m.nf, m.tri, twin, len, &L0, &err), OSDM_OK);
    osdm_intrinsic_delaunay D;
    assert_int_equal(osdm_intrinsic_delaunay_build(m.nv, m.nf, m.tri, twin, len, NULL, &D, &err), OSDM_OK);
    check_structure(&D);
    check_vertex_set(&m, &D);
    assert_int_equal(osdm_laplacian_from_lengths(D.nv, D.nf, D.tri, D.twin, D.len, &L, &err), OSDM_OK);
    double d0 = linear_defect(&L0, &m, bd), d1 = linear_defect(&L, &m, bd);
    /* boundary stays as it was */
    int nb0 = 0, nb1 = 0;
    for (int h = 0; h < 3 * m.nf; h++) {
        nb0 += twin[h] < 0;
        nb1 += D.twin[h] < 0;
    }
    assert_int_equal(nb0, nb1);
    printf("planar jittered obtuse grid (%d verts): %lld flips; interior negative weights %d -> %d "
           "(min interior %.3g -> %.3g); boundary negative %d -> %d; |L f| interior %.3g -> %.3g; "
           "multi-edge pairs %d\n",
           m.nv, D.nflips, L0.stats.nnegative_interior, D.stats.nnegative_interior, L0.stats.min_interior_weight,
           D.stats.min_interior_weight, L0.stats.nnegative - L0.stats.nnegative_interior,
           D.stats.nnegative - D.stats.nnegative_interior, d0, d1, count_multi_edges(&D));
    assert_true(L0.stats.nnegative_interior > 0);
    ASSERT_LE(-D.stats.min_interior_weight, 1e-12);
    ASSERT_LE(d0, 1e-12);
    ASSERT_LE(d1, 1e-11);
    ASSERT_LE(fabs(total_area(D.nf, D.len) - total_area(m.nf, len)), 1e-12 * total_area(m.nf, len));
    double res = pinned_solve(&L, NULL);
    ASSERT_LE(res, 1e-12);
    osdm_laplacian_free(&L);
    osdm_laplacian_free(&L0);
    osdm_intrinsic_delaunay_free(&D);
    free(twin);
    free(len);
    free(bd);
    tmesh_free(&m);
}

static void test_delaunay_limits(void **state)
{
    (void)state;
    tmesh m = obtuse_torus(12, 40, 1.0, 0.4, 1.0);
    int *twin = twins_of(&m);
    double *len = lengths_of(&m);
    osdm_delaunay_options opt;
    osdm_delaunay_options_default(&opt);
    opt.max_flips = 3;
    osdm_intrinsic_delaunay D;
    osdm_error err = {0};
    assert_int_equal(osdm_intrinsic_delaunay_build(m.nv, m.nf, m.tri, twin, len, &opt, &D, &err), OSDM_ERR_NUMERICAL);
    printf("max_flips 3: %s\n", err.message);
    assert_null(D.tri);
    assert_int_equal(osdm_intrinsic_delaunay_build(m.nv, m.nf, m.tri, NULL, len, NULL, &D, &err),
                     OSDM_ERR_INVALID_ARGUMENT);
    len[5] *= 1.01; /* twin lengths disagree */
    assert_int_equal(osdm_intrinsic_delaunay_build(m.nv, m.nf, m.tri, twin, len, NULL, &D, &err),
                     OSDM_ERR_INVALID_ARGUMENT);
    free(twin);
    free(len);
    tmesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_grid_linear),
        cmocka_unit_test(test_equilateral),
        cmocka_unit_test(test_obtuse_grid),
        cmocka_unit_test(test_pinned_dirichlet),
        cmocka_unit_test(test_components),
        cmocka_unit_test(test_degenerate),
        cmocka_unit_test(test_delaunay_quad),
        cmocka_unit_test(test_delaunay_tetrahedron_multi_edge),
        cmocka_unit_test(test_delaunay_flat_torus_self_loops),
        cmocka_unit_test(test_delaunay_obtuse_torus),
        cmocka_unit_test(test_delaunay_spiky_torus),
        cmocka_unit_test(test_delaunay_planar),
        cmocka_unit_test(test_delaunay_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
