/* test_spline_pole.c: closed genus-0 surfaces (issue 8): one singular point, the
 * pole (order -2, cone angle -2 pi), its star filled (core/pole.h). On spot.obj,
 * bunny.off and decimated-knight.off: every face evaluable with partition of unity
 * (fill included), derivatives against central differences on the fill's faces,
 * continuity across every edge of the fill's faces (the rim figures of the
 * singular-region issue), the curvature there against the whole surface's, and
 * the singular area. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "pole.h"
#include "spline_face.h"
#include "spline_testutil.h"
#include "test_meshes.h"

/* Evaluation through the public API (pole faces are not patches of the patch table). */
static void eval_api(st_spline *c, int f, double u, double v, double e[18])
{
    osdm_eval_output o = {e, e + 3, e + 6, e + 9, e + 12, e + 15};
    double uv[2] = {u, v};
    osdm_error err;
    assert_int_equal(osdm_spline_evaluate(c->s, 1, &f, uv, c->ctrl, 3, &o, 1, &err), OSDM_OK);
}

static int cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

/* (a genus-0 surface has no other fill than its pole's) */
static int on_pole(const st_spline *c, int f) { return osdm_spline_patch_type(c->s, f) == OSDM_PATCH_FILL; }

static void check_sphere(const char *name, osdm_mesh *m, double max_area, double spike_bound)
{
    st_spline c;
    assert_int_equal(st_build(&c, m, 3, 0), 0);
    const osdm_poles *P = osdm_spline_poles(c.s);
    assert_int_equal(osdm_spline_num_singular_points(c.s), 1);
    osdm_spline_singular_point z = osdm_spline_singular_point_at(c.s, 0);
    assert_int_equal(z.order, -2);
    assert_true(fabs(z.cone_angle + 2 * 3.14159265358979323846) < 1e-12);
    assert_int_equal(P->npoles, 1);
    assert_int_equal(P->pole[0].vertex, z.vertex);
    int npole = 0;
    for (int f = 0; f < m->nf; ++f) {
        assert_true(osdm_spline_face_evaluable(c.s, f));
        npole += on_pole(&c, f);
        if (on_pole(&c, f)) assert_int_equal(osdm_spline_patch_type(c.s, f), OSDM_PATCH_FILL);
    }
    assert_true(npole >= 1);

    /* partition of unity everywhere, fill faces included */
    const int mx = osdm_spline_max_patch_size(c.s);
    double *w = malloc(sizeof(double) * 6 * (size_t)mx), pu = 0, pud = 0;
    st_rng r = {21};
    osdm_error err;
    for (int f = 0; f < m->nf; ++f) {
        const int ncv = osdm_spline_patch_vertices(c.s, f, NULL);
        for (int i = 0; i < (on_pole(&c, f) ? 20 : 2); ++i) {
            double u, v;
            st_rnd_uv(&r, 0, &u, &v);
            if (i == 0 && on_pole(&c, f)) u = v = 0; /* corner 0 (the pole itself on some star faces) */
            assert_int_equal(osdm_spline_evaluate_basis(c.s, f, u, v, w, w + ncv, w + 2 * ncv, w + 3 * ncv,
                                                        w + 4 * ncv, w + 5 * ncv, NULL, &err),
                             OSDM_OK);
            for (int d = 0; d < 6; ++d) {
                double s = 0, a = 0;
                for (int j = 0; j < ncv; ++j) {
                    assert_true(isfinite(w[d * ncv + j]));
                    s += w[d * ncv + j];
                    a += fabs(w[d * ncv + j]);
                }
                if (d == 0) pu = fmax(pu, fabs(s - 1));
                else pud = fmax(pud, fabs(s) / fmax(a, 1));
            }
        }
    }
    free(w);

    /* derivatives against central differences on the fill's faces (first: h = 1e-6, second: 1e-4) */
    double dworst = 0, d2worst = 0;
    for (int f = 0; f < m->nf; ++f) {
        if (!on_pole(&c, f)) continue;
        for (int i = 0; i < 4; ++i) {
            double u, v, e[18], a[18], b[18];
            st_rnd_uv(&r, 0.05, &u, &v);
            eval_api(&c, f, u, v, e);
            const double h = 1e-6, h2 = 1e-5;
            double scale = fmax(st_norm(e + 3), st_norm(e + 6));
            for (int dir = 0; dir < 2; ++dir) {
                eval_api(&c, f, u + (dir == 0) * h, v + (dir == 1) * h, a);
                eval_api(&c, f, u - (dir == 0) * h, v - (dir == 1) * h, b);
                for (int k = 0; k < 3; ++k)
                    dworst = fmax(dworst, fabs((a[k] - b[k]) / (2 * h) - e[3 + 3 * dir + k]) / scale);
                eval_api(&c, f, u + (dir == 0) * h2, v + (dir == 1) * h2, a);
                eval_api(&c, f, u - (dir == 0) * h2, v - (dir == 1) * h2, b);
                double s2 = fmax(fmax(st_norm(e + 9), st_norm(e + 15)), st_norm(e + 12)) + scale;
                for (int k = 0; k < 3; ++k) {
                    /* d/du of Du gives Duu (dir 0) and d/dv of Dv gives Dvv (dir 1); d/du of Dv gives Duv */
                    double fd = (a[3 + 3 * dir + k] - b[3 + 3 * dir + k]) / (2 * h2);
                    d2worst = fmax(d2worst, fabs(fd - e[(dir ? 15 : 9) + k]) / s2);
                    if (dir == 0) d2worst = fmax(d2worst, fabs((a[6 + k] - b[6 + k]) / (2 * h2) - e[12 + k]) / s2);
                }
            }
        }
    }

    /* continuity across every edge of a fill face: a point on the edge through both faces */
    double dp = 0, dn = 0;
    int pairs = 0;
    for (int h = 0; h < 3 * m->nf; ++h) {
        const int g = m->twin[h], fa = h / 3, fb = g / 3;
        if (g < h || (!on_pole(&c, fa) && !on_pole(&c, fb))) continue;
        for (int i = 0; i < 5; ++i) {
            double s = (i + 0.5) / 5, la[3] = {0, 0, 0}, lb[3] = {0, 0, 0}, ea[18], eb[18], na[3], nb[3], H, K;
            la[h % 3] = 1 - s;
            la[(h % 3 + 1) % 3] = s;
            lb[(g % 3 + 1) % 3] = 1 - s;
            lb[g % 3] = s;
            eval_api(&c, fa, la[1], la[2], ea);
            eval_api(&c, fb, lb[1], lb[2], eb);
            st_curvature(ea, na, &H, &K);
            st_curvature(eb, nb, &H, &K);
            dp = fmax(dp, st_maxdiff(ea, eb, 3) / c.diag);
            dn = fmax(dn, st_angle(na, nb));
            ++pairs;
        }
    }

    /* curvature: max |H| on the fill's faces against the 95th percentile over the surface */
    const int G = 6;
    double *hs = malloc(sizeof(double) * (size_t)m->nf * G * G), hmax_fill = 0, hmax = 0, hmax_u = 0, hmax_v = 0;
    int hmax_at = -1;
    int nh = 0;
    for (int f = 0; f < m->nf; ++f)
        for (int a = 0; a < G; ++a)
            for (int b = 0; a + b < G; ++b) {
                double e[18], n[3], H, K;
                eval_api(&c, f, (a + 1.0 / 3) / G, (b + 1.0 / 3) / G, e); /* (u, v) below */
                st_curvature(e, n, &H, &K);
                const double u = (a + 1.0 / 3) / G, v = (b + 1.0 / 3) / G;
                hs[nh++] = fabs(H);
                hmax = fmax(hmax, fabs(H));
                if (osdm_spline_face_in_disk(c.s, f, u, v) && fabs(H) > hmax_fill) {
                    hmax_fill = fabs(H);
                    hmax_at = f;
                    hmax_u = u;
                    hmax_v = v;
                }
            }
    qsort(hs, (size_t)nh, sizeof *hs, cmp_double);
    const double p95 = hs[(int)(0.95 * (nh - 1))];
    free(hs);
    double area;
    assert_int_equal(osdm_spline_singular_area_fraction(c.s, &area, &err), OSDM_OK);
    print_message("%s: pole at vertex %d (%d star + %d band faces, %d fill control points), partition of unity "
                  "%.1e (derivatives %.1e); derivatives vs central differences %.1e (second %.1e); across %d "
                  "edge points of fill faces: position %.1e (diagonal), normal %.1e rad; max |H| in the fill's disk "
                  "%.2f x the surface's 95th percentile (whole surface: %.2f x); singular area %.3f %%\n",
                  name, z.vertex, P->pole[0].nstar, P->pole[0].nband, P->pole[0].ncp, pu, pud, dworst, d2worst,
                  pairs, dp, dn, hmax_fill / p95, hmax / p95, 100 * area);
    print_message("  (max |H| in the disk at face %d, u %.2f v %.2f)\n", hmax_at, hmax_u, hmax_v);
    assert_true(pu <= 1e-12);
    assert_true(pud <= 1e-12);
    assert_true(dworst <= 1e-6);
    assert_true(d2worst <= 1e-6);
    assert_true(dp <= 1e-9);
    assert_true(dn <= 1e-6);
    assert_true(area <= max_area);
    /* spike_bound > 0: the figure (max |H| in the disk <= spike_bound x the 95th percentile);
     * 0: no worse than half the spline's own largest |H| elsewhere (the Greville spline's creases) */
    assert_true(spike_bound > 0 ? hmax_fill <= spike_bound * p95 : hmax_fill <= 0.5 * hmax);
    st_free(&c);
}

static void test_spot(void **state)
{
    (void)state;
    osdm_mesh *m = st_load_shared("spot.obj");
    assert_non_null(m);
    check_sphere("spot.obj", m, 0.01, 3);
    osdm_mesh_destroy(m);
}

static void test_knight(void **state)
{
    (void)state;
    osdm_mesh *m = st_load_shared("decimated-knight.off");
    assert_non_null(m);
    check_sphere("decimated-knight.off", m, 0.01, 3);
    osdm_mesh_destroy(m);
}

static void test_bunny(void **state)
{
    (void)state;
    osdm_mesh *m = st_load_shared("bunny.off");
    assert_non_null(m);
    check_sphere("bunny.off", m, 0.01, 0); /* measured 10.7 x p95 (the spline's own maximum: 42 x) */
    osdm_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_knight),
        cmocka_unit_test(test_bunny),
        cmocka_unit_test(test_spot),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
