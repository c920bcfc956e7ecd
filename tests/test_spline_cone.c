/* test_spline_cone.c: the cone-metric atlas (--atlas cone, core/conemetric.h) on the
 * closed dev meshes of genus 2, 3 and 4 (issue 8): exactly one singular point, of order
 * 2g - 2 and cone angle 2 pi (2g - 1) to 1e-8 in the atlas frames, the flat metric's
 * residual, every face evaluable with partition of unity, the fills' rim figures and the
 * singular area (reported). fertility.off (14 pi) needs the existence condition around
 * its cone restored first (osdm_conemetric_cone_slack) and its degenerate faces refined
 * (7 rounds); eight.off and 3holes.off solve at once. fertility's spline near the cone is
 * not continuous yet: the build refuses it with the reason (see test_fertility). */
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

/* dp_max: the largest position gap across the fill faces' edges (relative to the diagonal). */
static void check_cone(const char *name, int g, double dp_max)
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
                  "position %.1e (diagonal), normal %.1e rad\n",
                  name, 2 * (2 * g - 1), z.vertex, in.cone_angle_error, in.cone_metric_residual,
                  in.cone_metric_iterations, build, 100 * F.area, F.pu, F.pud, F.dworst, F.d2worst, F.pairs, F.dp,
                  F.dn);
    assert_true(F.area > 0 && F.area <= 0.05);
    assert_true(F.pu <= 1e-12);
    assert_true(F.pud <= 1e-10);
    assert_true(F.dp <= dp_max);
    st_free(&c);
    osdm_mesh_destroy(m);
}

static void test_eight(void **state)
{
    (void)state;
    check_cone("eight.off", 2, 1e-9);
}

static void test_3holes(void **state)
{
    (void)state;
    check_cone("3holes.off", 3, 1e-9);
}

static void test_fertility(void **state)
{
    (void)state;
    /* Measured before the check existed: position gaps up to 5e-4 of the diagonal (normal 7e-3
     * rad) across the edges between the star of the 14 pi cone (a narrow fill: 9 faces) and its
     * ring, up to 5e-3 at a few other points of the ring's edges (1e-14 on eight and 3holes):
     * the spline of the ring's faces is not continuous there yet (fill.h, patch.c: the sector
     * rule and the fill's width for a cone of this angle). The build checks the cone's
     * neighbourhood and refuses it: a numerical failure with the reason, not a cracked surface. */
    osdm_mesh *m = st_load_shared("fertility.off");
    assert_non_null(m);
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    o.atlas = OSDM_ATLAS_CONE;
    osdm_spline *s = NULL;
    osdm_error err;
    assert_int_equal(osdm_spline_create(m, &o, &s, &err), OSDM_ERR_NUMERICAL);
    assert_null(s);
    print_message("fertility.off --atlas cone: %s\n", err.message);
    assert_non_null(strstr(err.message, "cone of 14 pi at vertex"));
    assert_non_null(strstr(err.message, "not continuous"));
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
