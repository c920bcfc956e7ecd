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
#include "spline_fillcheck.h"
#include "test_meshes.h"

/* Evaluation through the public API (pole faces are not patches of the patch table). */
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
        npole += fc_on_fill(&c, f);
        if (fc_on_fill(&c, f)) assert_int_equal(osdm_spline_patch_type(c.s, f), OSDM_PATCH_FILL);
    }
    assert_true(npole >= 1);

    const fill_figures F = fill_check(&c);
    print_message("%s: pole at vertex %d (%d star + %d band faces, %d fill control points), partition of unity "
                  "%.1e (derivatives %.1e); derivatives vs central differences %.1e (second %.1e); across %d "
                  "edge points of fill faces: position %.1e (diagonal), normal %.1e rad; max |H| in the fill's disk "
                  "%.2f x the surface's 95th percentile (whole surface: %.2f x); singular area %.3f %%\n",
                  name, z.vertex, P->pole[0].nstar, P->pole[0].nband, P->pole[0].ncp, F.pu, F.pud, F.dworst,
                  F.d2worst, F.pairs, F.dp, F.dn, F.hmax_fill / F.p95, F.hmax / F.p95, 100 * F.area);
    print_message("  (max |H| in the disk at face %d, u %.2f v %.2f; on the fine grid: in the disk %.2f x, within two "
                  "rings of faces outside it %.2f x)\n",
                  F.hmax_at, F.hmax_u, F.hmax_v, F.hfine_disk / F.p95, F.hfine_near / F.p95);
    assert_true(F.pu <= 1e-12);
    /* (derivative weights of the refined star carry the Jacobians, as in test_spline_refined; measured
     * on bunny: 6e-13 to 1e-11 depending on where within its tolerance the flat metric's Newton path
     * stops, i.e. roundoff) */
    assert_true(F.pud <= 1e-10);
    assert_true(F.dworst <= 1e-6);
    assert_true(F.d2worst <= 1e-6);
    assert_true(F.dp <= 1e-9);
    assert_true(F.dn <= 1e-6);
    assert_true(F.area <= max_area);
    /* spike_bound > 0: the figure (max |H| in the disk <= spike_bound x the 95th percentile,
     * on both grids); 0: no worse than half the spline's own largest |H| elsewhere (the Greville
     * spline's creases) */
    if (spike_bound > 0) {
        assert_true(F.hmax_fill <= spike_bound * F.p95);
        assert_true(F.hfine_disk <= spike_bound * F.p95);
    } else {
        assert_true(F.hmax_fill <= 0.5 * F.hmax);
    }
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
    check_sphere("bunny.off", m, 0.01, 3);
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
