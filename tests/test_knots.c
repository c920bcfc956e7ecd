/* test_knots.c: knot clouds on the holomorphic atlas: validity of every Delta
 * triangle, chart independence (a vertex's knots seen from two faces differ by the
 * transition between them), and no thin knot triangles. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dms.h"
#include "knots.h"
#include "osdm/osdm_io.h"
#include "test_meshes.h"

static osdm_mesh *load(const char *name)
{
    char path[1024];
    osdm_mesh_arrays a;
    osdm_error err = {0, ""};
    tm_shared_path(name, path, sizeof path);
    osdm_status st = strstr(name, ".obj") ? osdm_read_obj(path, NULL, &a, &err) : osdm_read_off(path, NULL, &a, &err);
    if (st) fail_msg("%s: %s", name, err.message);
    osdm_mesh_desc d = {a.num_vertices, a.positions, a.num_faces, a.face_sizes, a.face_vertices};
    osdm_mesh *m = NULL;
    if (osdm_mesh_create(&d, &m, &err)) fail_msg("%s: %s", name, err.message);
    osdm_mesh_arrays_free(&a);
    return m;
}

static double min_height(const double *kn, int nk)
{
    double best = INFINITY;
    for (int i = 0; i < nk; ++i)
        for (int j = i + 1; j < nk; ++j)
            for (int l = j + 1; l < nk; ++l) {
                const double *p = kn + 2 * i, *q = kn + 2 * j, *r = kn + 2 * l;
                double ax = q[0] - p[0], ay = q[1] - p[1], bx = r[0] - p[0], by = r[1] - p[1], cx = r[0] - q[0], cy = r[1] - q[1];
                double lmax = sqrt(fmax(ax * ax + ay * ay, fmax(bx * bx + by * by, cx * cx + cy * cy)));
                double h = fabs(ax * by - ay * bx) / lmax;
                if (h < best) best = h;
            }
    return best;
}

static void check_mesh(const char *name, int degree)
{
    osdm_mesh *m = load(name);
    osdm_error err = {0, ""};
    osdm_homology hb;
    osdm_holomorphic h;
    osdm_atlas a;
    osdm_knots k;
    assert_int_equal(osdm_homology_compute(m, &hb, &err), OSDM_OK);
    assert_int_equal(osdm_holomorphic_compute(m, &hb, NULL, &h, &err), OSDM_OK);
    assert_int_equal(osdm_atlas_from_holomorphic(m, &h, &a, &err), OSDM_OK);
    assert_int_equal(osdm_knots_create(m, &a, degree, 0, NULL, &k, &err), OSDM_OK);
    const int n = degree;
    /* Chart independence: across every interior edge, the knots of both endpoints
     * seen from the two faces agree after the transition. */
    double worst = 0, scale = 0;
    for (int hh = 0; hh < 3 * m->nf; ++hh) {
        int g = m->twin[hh];
        if (g < 0 || !a.in_domain[hh / 3]) continue;
        double kh[2 * (OSDM_DMS_MAX_DEGREE + 1)], kg[2 * (OSDM_DMS_MAX_DEGREE + 1)];
        osdm_rigid2 id = osdm_rigid2_identity();
        /* origin(hh) is the vertex at corner (g%3 + 1) % 3 of face(g) */
        osdm_knots_of_vertex(m, &a, &k, hh, &id, kh);
        osdm_knots_of_vertex(m, &a, &k, 3 * (g / 3) + (g % 3 + 1) % 3, &a.to_face[hh], kg);
        for (int j = 0; j < 2 * (n + 1); ++j) {
            worst = fmax(worst, fabs(kh[j] - kg[j]));
            scale = fmax(scale, fabs(kh[j]));
        }
    }
    /* Thinnest knot triangle of each face's three clouds, relative to the smallest radius. */
    double thin = INFINITY;
    osdm_rigid2 id = osdm_rigid2_identity();
    for (int t = 0; t < m->nf; ++t) {
        double kn[6 * (OSDM_DMS_MAX_DEGREE + 1)];
        double rmin = INFINITY;
        for (int q = 0; q < 3; ++q) {
            osdm_knots_of_vertex(m, &a, &k, 3 * t + q, &id, kn + 2 * (n + 1) * q);
            rmin = fmin(rmin, k.rho[m->tri[3 * t + q]]);
        }
        thin = fmin(thin, min_height(kn, 3 * (n + 1)) / rmin);
    }
    print_message("%-16s n=%d: knot violations %d, min margin %.3f, chart independence %.1e (rel), thinnest knot "
                  "triangle %.3g rho\n", name, n, k.violations, k.min_margin, worst / scale, thin);
    assert_int_equal(k.violations, 0);
    assert_true(k.min_margin > 0.2);
    assert_true(worst <= 1e-13 * scale);
    assert_true(thin > 1e-3);
    osdm_knots_free(&k);
    osdm_atlas_free(&a);
    osdm_holomorphic_free(&h);
    osdm_homology_free(&hb);
    osdm_mesh_destroy(m);
}

static void test_torus(void **s) { (void)s; check_mesh("torus.off", 3); check_mesh("torus.off", 2); }
static void test_knot(void **s) { (void)s; check_mesh("knot.obj", 3); }
static void test_rocker(void **s) { (void)s; check_mesh("rocker_arm.off", 3); }
static void test_eight(void **s) { (void)s; check_mesh("eight.off", 3); }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torus), cmocka_unit_test(test_knot), cmocka_unit_test(test_rocker),
        cmocka_unit_test(test_eight),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
