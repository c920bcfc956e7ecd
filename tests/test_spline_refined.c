/* test_spline_refined.c: the holomorphic atlas with its singular points' stars refined
 * (osdm_spline_options.singular_refinement, core/refine.h: the frames subdivided, the
 * zeros kept) on the closed dev meshes of genus 2, 3 and 4 (issue 5): every face
 * evaluable with partition of unity, the fills' rim figures (position gap, normal jump
 * across every edge of a fill face), derivatives against central differences there,
 * singular area <= 1 % with the default rounds (reported beside the unrefined figure), and
 * the largest |H| in and near the disks against the surface's 95th percentile (two grids,
 * spline_fillcheck.h; the fine one's by issue 5's 3 x where a mesh meets it, eight.off, else
 * bounded as a regression check). Default control points: the tangent-plane fit
 * (controlnet.h), whose 95th percentile is 2.5-5 x lower than the Greville spline's. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "spline_fillcheck.h"

/* bound_disk, bound_near: the largest |H| on the fine grid in the disks and on the two rings of
 * faces around them, in multiples of the 95th percentile: issue 5's 3 where the mesh meets it,
 * else a regression bound (1.5 x the figure measured when it was set). */
static void check_refined(const char *name, double bound_disk, double bound_near)
{
    osdm_mesh *m = st_load_shared(name);
    assert_non_null(m);
    osdm_error err;
    double area0;
    {
        st_spline c0;
        osdm_spline_options o0;
        osdm_spline_options_default(&o0);
        o0.singular_refinement = 0;
        assert_int_equal(st_build_opts(&c0, m, &o0), 0);
        assert_int_equal(osdm_spline_singular_area_fraction(c0.s, &area0, &err), OSDM_OK);
        st_free(&c0);
    }
    st_spline c;
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    assert_int_equal(st_build_opts(&c, m, &o), 0);
    /* the orders still sum to 2g - 2 and the singular points are input vertices */
    int sum = 0;
    for (int i = 0; i < osdm_spline_num_singular_points(c.s); ++i) {
        osdm_spline_singular_point z = osdm_spline_singular_point_at(c.s, i);
        assert_true(z.vertex >= 0 && z.vertex < m->nv);
        sum += z.order;
    }
    assert_int_equal(sum, 2 * osdm_mesh_totals(m).genus - 2);
    const fill_figures F = fill_check(&c);
    print_message("%s, %d round(s) of refinement: singular area %.3f %% (unrefined %.3f %%); partition of unity "
                  "%.1e (derivatives %.1e); derivatives vs central differences %.1e (second %.1e); across %d "
                  "edge points of fill faces: position %.1e (diagonal), normal %.1e rad; max |H| in the disks "
                  "%.2f x the 95th percentile (the spline's own largest: %.2f x); on the fine grid: in the disks %.2f x, "
                  "within two rings of faces outside them %.2f x\n",
                  name, o.singular_refinement, 100 * F.area, 100 * area0, F.pu, F.pud, F.dworst, F.d2worst, F.pairs,
                  F.dp, F.dn, F.hmax_fill / F.p95, F.hmax / F.p95, F.hfine_disk / F.p95, F.hfine_near / F.p95);
    assert_true(F.area <= 0.01);
    assert_true(F.area < area0);
    assert_true(F.pu <= 1e-12);
    assert_true(F.pud <= 1e-10); /* (derivative weights of the refined faces grow with the Jacobian) */
    assert_true(F.dworst <= 1e-6);
    assert_true(F.d2worst <= 1e-5);
    assert_true(F.dp <= 1e-9);
    assert_true(F.dn <= 1e-6);
    /* Issue 5's figure, measured with one round and tangent-plane fitted control points: 1.09 /
     * 9.43 / 116 x in the disks and 2.82 / 13.0 / 52 x around them (Greville points and two
     * rounds, the default before: 1.65 / 6.33 / 236 and 2.98 / 15.0 / 1418 x, of a 95th
     * percentile 4.4 / 4.8 / 2.5 x higher). */
    assert_true(F.hfine_disk <= bound_disk * F.p95);
    assert_true(F.hfine_near <= bound_near * F.p95);
    st_free(&c);
    osdm_mesh_destroy(m);
}

static void test_eight(void **state)
{
    (void)state;
    check_refined("eight.off", 3, 3);
}

static void test_3holes(void **state)
{
    (void)state;
    check_refined("3holes.off", 15, 20);
}

static void test_fertility(void **state)
{
    (void)state;
    check_refined("fertility.off", 175, 80);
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
