/* test_forms.c: harmonic and holomorphic 1-forms and their zeros (DESIGN 4.3) on
 * generated tori and n-holed surfaces and on the closed shared meshes of genus >= 1. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "forms.h"
#include "osdm/osdm_io.h"
#include "test_meshes.h"

typedef struct figures {
    int zeros_sum, flipped, nsing;
    double closed, coclosed, star, angle_mean, angle_max, uniformity;
} figures;

/* Builds the structure and checks what must hold on every eligible component. */
static figures check_structure(osdm_mesh *m, const char *name)
{
    osdm_homology hb;
    osdm_holomorphic h;
    osdm_error err = {0, ""};
    assert_int_equal(osdm_homology_compute(m, &hb, &err), OSDM_OK);
    if (osdm_holomorphic_compute(m, &hb, NULL, &h, &err)) fail_msg("%s: %s", name, err.message);
    figures fg = {0, 0, h.nsing, 0, 0, 0, 0, 0, 0};
    for (int s = 0; s < h.ncomp; ++s) {
        const osdm_conformal_stats *c = &h.stats[s];
        int sum = 0;
        for (int v = 0; v < m->nv; ++v)
            if (m->vert_comp[v] == c->component) sum += h.vertex_order[v];
        int ssum = 0;
        for (int k = 0; k < h.nsing; ++k)
            if (h.sing[k].component == c->component) ssum += h.sing[k].order;
        print_message("%-16s comp %d genus %d: closed %.1e coclosed %.1e |J^2+I| %.3g det %.3g angle mean %.4f "
                      "max %.3f uniformity %.3f flipped %d zeros %d neg.weights %d\n",
                      name, c->component, c->genus, c->closed_residual, c->coclosed_residual, c->star_deviation,
                      c->period_det, c->angle_distortion_mean, c->angle_distortion_max, c->uniformity,
                      c->flipped_faces, sum, c->negative_weights);
        assert_true(c->closed_residual < 1e-12);
        assert_true(c->coclosed_residual < 1e-9);
        assert_true(fabs(c->period_det - 1) < 1e-9);
        assert_int_equal(c->flipped_faces, 0);
        assert_int_equal(sum, 2 * c->genus - 2);
        assert_int_equal(ssum, 2 * c->genus - 2);
        fg.zeros_sum += sum;
        fg.flipped += c->flipped_faces;
        fg.closed = fmax(fg.closed, c->closed_residual);
        fg.coclosed = fmax(fg.coclosed, c->coclosed_residual);
        fg.star = fmax(fg.star, c->star_deviation);
        fg.angle_mean = fmax(fg.angle_mean, c->angle_distortion_mean);
        fg.angle_max = fmax(fg.angle_max, c->angle_distortion_max);
        fg.uniformity = fmax(fg.uniformity, c->uniformity);
    }
    osdm_holomorphic_free(&h);
    osdm_homology_free(&hb);
    return fg;
}

static void test_torus_of_revolution(void **s)
{
    (void)s;
    test_mesh t = tm_torus(48, 24, 2, 0.7);
    osdm_error err;
    osdm_mesh *m = tm_build(&t, &err);
    figures f = check_structure(m, "torus 48x24");
    assert_int_equal(f.nsing, 0);
    print_message("star %.3g\n", f.star);
    osdm_mesh_destroy(m);
    tm_free(&t);
}

static void test_torus_chain(void **s)
{
    (void)s;
    for (int g = 2; g <= 3; ++g) {
        test_mesh t = tm_torus_chain(g, 32, 16);
        osdm_error err;
        osdm_mesh *m = tm_build(&t, &err);
        figures f = check_structure(m, g == 2 ? "double torus" : "triple torus");
        assert_true(f.nsing >= 1);
        osdm_mesh_destroy(m);
        tm_free(&t);
    }
}

static void test_shared_meshes(void **s)
{
    (void)s;
    const char *names[] = {"torus.off", "knot.obj", "rocker_arm.off", "eight.off", "3holes.off", "fertility.off"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        char path[1024];
        tm_shared_path(names[i], path, sizeof path);
        osdm_mesh_arrays a;
        osdm_error err = {0, ""};
        osdm_status st = strstr(names[i], ".obj") ? osdm_read_obj(path, NULL, &a, &err) : osdm_read_off(path, NULL, &a, &err);
        if (st) fail_msg("%s: %s", names[i], err.message);
        osdm_mesh_desc d = {a.num_vertices, a.positions, a.num_faces, a.face_sizes, a.face_vertices};
        osdm_mesh *m = NULL;
        if (osdm_mesh_create(&d, &m, &err)) fail_msg("%s: %s", names[i], err.message);
        check_structure(m, names[i]);
        osdm_mesh_destroy(m);
        osdm_mesh_arrays_free(&a);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torus_of_revolution),
        cmocka_unit_test(test_torus_chain),
        cmocka_unit_test(test_shared_meshes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
