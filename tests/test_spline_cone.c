/* test_spline_cone.c: the cone-metric atlas (--atlas cone, core/conemetric.h) on the
 * closed dev meshes of genus 2, 3 and 4 (issue 8): exactly one singular point, of order
 * 2g - 2 and cone angle 2 pi (2g - 1) to 1e-8 in the atlas frames, the flat metric's
 * residual, every face evaluable with partition of unity, the fills' rim figures and the
 * singular area (reported). fertility.off (14 pi) needs the existence condition around
 * its cone restored first (osdm_conemetric_cone_slack) and its degenerate faces refined
 * (7 rounds); eight.off and 3holes.off solve at once. fertility's faces near the cone are
 * tiny in the flat metric (~1e-6 of their chart coordinates' size), where the compiled
 * cells once dropped live basis functions (dms_cells.c): test_fertility also holds the
 * cells to the graph walk around the cone, and |H| near the cone to 1e3 x the 95th
 * percentile (its fill: 4 rings). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "spline_fillcheck.h"

#define PI 3.14159265358979323846

static double now_s(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* dp_max, dn_max: the largest position gap (relative to the diagonal) and normal jump (rad)
 * across the fill faces' edges; area_max: the largest singular area fraction. The spline is
 * left in *out (st_free it, then destroy out->m) when out is not NULL. */
static fill_figures check_cone(const char *name, int g, double dp_max, double dn_max, double area_max, st_spline *out)
{
    osdm_mesh *m = st_load_shared(name);
    assert_non_null(m);
    assert_int_equal(osdm_mesh_totals(m).genus, g);
    st_spline c;
    const double t0 = now_s();
    assert_int_equal(st_build_atlas(&c, m, 3, 0, OSDM_ATLAS_CONE), 0);
    const double build = now_s() - t0;
    osdm_spline_info in;
    osdm_spline_get_info(c.s, &in);
    assert_int_equal(in.cone_components, 1);
    assert_int_equal(in.holomorphic_components, 0);
    assert_int_equal(in.patches, m->nf);
    assert_int_equal(osdm_spline_num_singular_points(c.s), 1);
    const osdm_spline_singular_point z = osdm_spline_singular_point_at(c.s, 0);
    assert_true(z.vertex >= 0 && z.vertex < m->nv); /* an input vertex */
    assert_int_equal(z.order, 2 * g - 2);
    assert_true(fabs(z.cone_angle - 2 * PI * (2 * g - 1)) <= 1e-12);
    assert_true(in.cone_angle_error <= 1e-8);
    assert_true(in.cone_metric_residual <= 1e-10);
    const fill_figures F = fill_check(&c);
    print_message("%s, --atlas cone: one cone of %d pi at vertex %d, angle error %.1e, residual %.1e, %d Newton "
                  "steps, built in %.2f s; singular area %.4f %%; partition of unity %.1e (derivatives %.1e); "
                  "derivatives vs central differences %.1e (second %.1e); across %d edge points of fill faces: "
                  "position %.1e (diagonal), normal %.1e rad; |H| in the disk %.3g, 95th percentile %.3g, largest %.3g\n",
                  name, 2 * (2 * g - 1), z.vertex, in.cone_angle_error, in.cone_metric_residual,
                  in.cone_metric_iterations, build, 100 * F.area, F.pu, F.pud, F.dworst, F.d2worst, F.pairs, F.dp,
                  F.dn, F.hmax_fill, F.p95, F.hmax);
    assert_true(F.area > 0 && F.area <= area_max);
    assert_true(F.pu <= 1e-12);
    assert_true(F.pud <= 1e-10);
    assert_true(F.dp <= dp_max);
    assert_true(F.dn <= dn_max);
    if (out) {
        *out = c; /* with its mesh (c.m) */
    } else {
        st_free(&c);
        osdm_mesh_destroy(m);
    }
    return F;
}

static void test_eight(void **state)
{
    (void)state;
    check_cone("eight.off", 2, 1e-9, 1e-6, 0.05, NULL);
}

static void test_3holes(void **state)
{
    (void)state;
    check_cone("3holes.off", 3, 1e-9, 1e-6, 0.05, NULL);
}

/* The compiled cells (force_full 1) and the fast path (0) against the plain graph walk (2) on
 * every patch with a corner within `rings` vertex rings of the cone of domain vertex z:
 * random points and a lattice (edges, corners). Returns the largest difference of the
 * basis weights. */
static double cells_vs_walk(const st_spline *c, int z, int rings)
{
    const osdm_mesh *dm = osdm_spline_mesh(c->s);
    const osdm_patch_table *pt = osdm_spline_patch_table(c->s);
    int *dist = malloc(sizeof(int) * (size_t)dm->nv);
    assert_non_null(dist);
    for (int v = 0; v < dm->nv; ++v) dist[v] = rings + 1;
    dist[z] = 0;
    for (int r = 0; r < rings; ++r)
        for (int f = 0; f < dm->nf; ++f) {
            int d = rings + 1;
            for (int k = 0; k < 3; ++k) d = dist[dm->tri[3 * f + k]] < d ? dist[dm->tri[3 * f + k]] : d;
            for (int k = 0; k < 3; ++k)
                if (dist[dm->tri[3 * f + k]] > d + 1) dist[dm->tri[3 * f + k]] = d + 1;
        }
    double *w[3];
    for (int i = 0; i < 3; ++i) {
        w[i] = malloc(sizeof(double) * 6 * (size_t)pt->max_cv);
        assert_non_null(w[i]);
    }
    osdm_patch_ws *ws = NULL;
    osdm_error err;
    assert_int_equal(osdm_patch_ws_create(pt, &ws, &err), OSDM_OK);
    st_rng r = {4242};
    double worst = 0;
    int npatches = 0;
    for (int p = 0; p < pt->npatches; ++p) {
        const int f = pt->patch[p].face;
        if (dist[dm->tri[3 * f]] > rings && dist[dm->tri[3 * f + 1]] > rings && dist[dm->tri[3 * f + 2]] > rings)
            continue;
        ++npatches;
        for (int i = 0; i < 30 + 21; ++i) {
            double u, v;
            if (i < 30) st_rnd_uv(&r, 0.0, &u, &v);
            else { /* the lattice of step 1/5 */
                int a = 0, b = i - 30;
                while (b > 5 - a) b -= 6 - a++;
                u = a / 5.0;
                v = b / 5.0;
            }
            for (int k = 0; k < 3; ++k)
                assert_int_equal(osdm_patch_eval_basis(pt, p, u, v, 0, k, w[k], NULL, ws, &err), OSDM_OK);
            for (int j = 0; j < pt->patch[p].ncv; ++j)
                worst = fmax(worst, fmax(fabs(w[0][j] - w[2][j]), fabs(w[1][j] - w[2][j])));
        }
    }
    print_message("compiled cells and fast path vs the graph walk on the %d patches within %d rings of the cone: "
                  "%.1e\n", npatches, rings, worst);
    osdm_patch_ws_destroy(ws);
    for (int i = 0; i < 3; ++i) free(w[i]);
    free(dist);
    return worst;
}

static void test_fertility(void **state)
{
    (void)state;
    /* Once refused ("not continuous near it", gaps up to 5.6e-3 of the diagonal at refined
     * vertices next to the cone): the compiled cells of three faces 500 times smaller than
     * their chart coordinates dropped live degree-0 nodes (dms_cells.c: a sliver edge of a
     * clipped cell, its direction the rounding of its ends, used as a separating axis). The
     * build's own check (3 rings, 1e-9 of the diagonal) passes now; the fill's rim and the
     * cells are checked here. */
    st_spline c;
    const fill_figures F = check_cone("fertility.off", 4, 1e-9, 1e-6, 0.01, &c);
    /* its fill takes 4 rings (patch.h wide_cones), the band the outer part: the spline of the
     * star and of the thin refined faces beside it, whose |H| reached 1.2e4 (2.6e4 x the 95th
     * percentile) under the star-only fill, is replaced: now about 190 x */
    assert_true(F.hmax <= 1e3 * F.p95);
    assert_true(F.hmax_fill <= 1e3 * F.p95);
    const int z = osdm_spline_singular_point_at(c.s, 0).vertex;
    assert_true(cells_vs_walk(&c, z, 4) <= 1e-10); /* (the core Bezier form on faces this small: ~7e-13) */
    osdm_mesh *m = c.m;
    st_free(&c);
    osdm_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eight),
        cmocka_unit_test(test_3holes),
        cmocka_unit_test(test_fertility),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
