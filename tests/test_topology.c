/* test_topology.c: components, boundary loops, Euler characteristic, genus and the
 * tree-cotree homology basis on generated meshes of known topology. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "osdm/osdm_io.h"
#include "test_meshes.h"
#include "topology.h"

/* Determinant by Gaussian elimination with partial pivoting. */
static double det(double *a, int n)
{
    double d = 1;
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int r = c + 1; r < n; ++r)
            if (fabs(a[r * n + c]) > fabs(a[p * n + c])) p = r;
        if (a[p * n + c] == 0) return 0;
        if (p != c) {
            for (int k = 0; k < n; ++k) {
                double s = a[c * n + k];
                a[c * n + k] = a[p * n + k];
                a[p * n + k] = s;
            }
            d = -d;
        }
        d *= a[c * n + c];
        for (int r = c + 1; r < n; ++r) {
            double f = a[r * n + c] / a[c * n + c];
            for (int k = c; k < n; ++k) a[r * n + k] -= f * a[c * n + k];
        }
    }
    return d;
}

/* Checks every property of a homology basis that does not depend on the choice. */
static void check_homology(const osdm_mesh *m, int expected_loops)
{
    osdm_homology hb;
    osdm_error err = {0, ""};
    assert_int_equal(osdm_homology_compute(m, &hb, &err), OSDM_OK);
    assert_int_equal(hb.nloops, expected_loops);
    int n = hb.nloops;
    /* Primal loops are closed edge paths. */
    for (int i = 0; i < n; ++i) {
        int b = hb.loop_offset[i], e = hb.loop_offset[i + 1];
        assert_true(e > b);
        for (int k = b; k < e; ++k) {
            int next = k + 1 < e ? hb.loop_vert[k + 1] : hb.loop_vert[b];
            int h = m->edge_he[hb.loop_edge[k]];
            int from = hb.loop_sign[k] > 0 ? osdm_he_origin(m, h) : osdm_he_dest(m, h);
            int to = hb.loop_sign[k] > 0 ? osdm_he_dest(m, h) : osdm_he_origin(m, h);
            assert_int_equal(from, hb.loop_vert[k]);
            assert_int_equal(to, next);
            assert_int_equal(m->tri_comp[osdm_he_face(h)], hb.loop_comp[i]);
        }
    }
    /* Dual cycles are closed face paths; their 1-forms are closed on every face. */
    double *w = calloc((size_t)n * (size_t)m->ne, sizeof *w);
    for (int j = 0; j < n; ++j) {
        int b = hb.dual_offset[j], e = hb.dual_offset[j + 1];
        assert_true(e > b);
        int first_from = -1, prev_to = -1;
        for (int k = b; k < e; ++k) {
            int ed = hb.dual_edge[k], h = m->edge_he[ed];
            int left = osdm_he_face(h);
            int right = m->twin[h] >= 0 ? osdm_he_face(m->twin[h]) : m->nf + m->tri_comp[left];
            int from = hb.dual_sign[k] > 0 ? left : right, to = hb.dual_sign[k] > 0 ? right : left;
            if (k == b) first_from = from;
            else assert_int_equal(from, prev_to);
            prev_to = to;
            w[(size_t)j * m->ne + ed] += hb.dual_sign[k];
        }
        assert_int_equal(prev_to, first_from);
        for (int t = 0; t < m->nf; ++t) {
            double circ = 0;
            for (int c = 0; c < 3; ++c) {
                int h = 3 * t + c, ed = m->he_edge[h];
                circ += (m->edge_he[ed] == h ? 1 : -1) * w[(size_t)j * m->ne + ed];
            }
            assert_true(circ == 0);
        }
    }
    /* Periods of the dual forms on the primal loops: a unimodular integer matrix. */
    if (n > 0) {
        double *p = calloc((size_t)n * (size_t)n, sizeof *p);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                for (int k = hb.loop_offset[i]; k < hb.loop_offset[i + 1]; ++k)
                    p[i * n + j] += hb.loop_sign[k] * w[(size_t)j * m->ne + hb.loop_edge[k]];
        assert_true(fabs(fabs(det(p, n)) - 1) < 1e-9);
        free(p);
    }
    free(w);
    osdm_homology_free(&hb);
}

static void expect_topology(test_mesh *t, int comps, int genus, int loops, int chi, int gens)
{
    osdm_error err = {0, ""};
    osdm_mesh *m = tm_build(t, &err);
    if (!m) fail_msg("mesh refused: %s", err.message);
    osdm_component_info s = osdm_mesh_totals(m);
    assert_int_equal(osdm_mesh_num_components(m), comps);
    assert_int_equal(s.genus, genus);
    assert_int_equal(s.boundary_loops, loops);
    assert_int_equal(s.euler_characteristic, chi);
    assert_int_equal(s.vertices - s.edges + s.faces, chi);
    check_homology(m, gens);
    osdm_mesh_destroy(m);
    tm_free(t);
}

static void test_tetrahedron(void **s) { (void)s; test_mesh t = tm_tetrahedron(); expect_topology(&t, 1, 0, 0, 2, 0); }
static void test_octahedron(void **s) { (void)s; test_mesh t = tm_octahedron(); expect_topology(&t, 1, 0, 0, 2, 0); }
static void test_torus(void **s)
{
    (void)s;
    test_mesh t = tm_torus(24, 12, 2, 0.7);
    expect_topology(&t, 1, 1, 0, 0, 2);
    t = tm_torus(7, 5, 3, 1);
    expect_topology(&t, 1, 1, 0, 0, 2);
}
static void test_double_torus(void **s) { (void)s; test_mesh t = tm_torus_chain(2, 16, 8); expect_topology(&t, 1, 2, 0, -2, 4); }
static void test_triple_torus(void **s) { (void)s; test_mesh t = tm_torus_chain(3, 16, 8); expect_topology(&t, 1, 3, 0, -4, 6); }
static void test_disk(void **s) { (void)s; test_mesh t = tm_disk(5, 12); expect_topology(&t, 1, 0, 1, 1, 0); }
static void test_annulus(void **s) { (void)s; test_mesh t = tm_annulus(5, 16); expect_topology(&t, 1, 0, 2, 0, 1); }
static void test_grid(void **s) { (void)s; test_mesh t = tm_grid(6); expect_topology(&t, 1, 0, 1, 1, 0); }
static void test_two_components(void **s)
{
    (void)s;
    test_mesh a = tm_torus(12, 8, 2, 0.7), b = tm_octahedron();
    test_mesh u = tm_union(&a, &b, 10);
    expect_topology(&u, 2, 1, 0, 2, 2);
    tm_free(&a);
    tm_free(&b);
    test_mesh c = tm_annulus(4, 10), d = tm_torus_chain(2, 12, 6);
    u = tm_union(&c, &d, 20);
    expect_topology(&u, 2, 2, 2, -2, 5);
    tm_free(&c);
    tm_free(&d);
}

/* A torus with holes punched in: genus 1, b boundary loops, 2g + b - 1 generators. */
static void test_holed_torus(void **s)
{
    (void)s;
    test_mesh t = tm_torus(24, 12, 2, 0.7);
    /* Drop the two triangles of quads (0,0), (8,4) and (16,8): three separate holes. */
    int drop[3] = {0, 8 * 12 + 4, 16 * 12 + 8}, k = 0;
    for (int f = 0; f < t.nf; ++f) {
        int q = f / 2;
        if (q == drop[0] || q == drop[1] || q == drop[2]) continue;
        for (int c = 0; c < 3; ++c) t.tri[3 * k + c] = t.tri[3 * f + c];
        ++k;
    }
    t.nf = k;
    expect_topology(&t, 1, 1, 3, -3, 4);
}


/* The shared test meshes: counts from ../shared/meshes/README.md. */
typedef struct shared_case {
    const char *name;
    int v, f, genus, loops;
} shared_case;

static const shared_case shared_cases[] = {
    {"spot.obj", 2930, 5856, 0, 0},      {"bunny.off", 3485, 6966, 0, 0},
    {"torus.off", 1200, 2400, 1, 0},     {"knot.obj", 1440, 2880, 1, 0},
    {"rocker_arm.off", 800, 1600, 1, 0}, {"eight.off", 766, 1536, 2, 0},
    {"3holes.off", 3596, 7200, 3, 0},    {"fertility.off", 4494, 9000, 4, 0},
    {"eight.hole.off", 765, 1530, 2, 1}, {"face.off", 1180, 2000, 0, 1},
    {"decimated-knight.off", 502, 1000, 0, 0},
};

static osdm_status read_shared(const char *name, osdm_mesh_arrays *a, osdm_error *err)
{
    char path[1024];
    tm_shared_path(name, path, sizeof path);
    size_t n = strlen(name);
    if (n > 4 && !strcmp(name + n - 4, ".obj")) return osdm_read_obj(path, NULL, a, err);
    return osdm_read_off(path, NULL, a, err);
}

static void test_shared_meshes(void **s)
{
    (void)s;
    for (size_t i = 0; i < sizeof shared_cases / sizeof shared_cases[0]; ++i) {
        const shared_case *c = &shared_cases[i];
        osdm_mesh_arrays a;
        osdm_error err = {0, ""};
        if (read_shared(c->name, &a, &err)) fail_msg("%s: %s", c->name, err.message);
        osdm_mesh_desc d = {a.num_vertices, a.positions, a.num_faces, a.face_sizes, a.face_vertices};
        osdm_mesh *m = NULL;
        if (osdm_mesh_create(&d, &m, &err)) fail_msg("%s: %s", c->name, err.message);
        osdm_component_info t = osdm_mesh_totals(m);
        print_message("%-22s V %5d E %5d F %5d genus %d loops %d components %d\n", c->name, t.vertices,
                      t.edges, t.faces, t.genus, t.boundary_loops, osdm_mesh_num_components(m));
        assert_int_equal(t.vertices, c->v);
        assert_int_equal(t.faces, c->f);
        assert_int_equal(t.genus, c->genus);
        assert_int_equal(t.boundary_loops, c->loops);
        assert_int_equal(osdm_mesh_num_components(m), 1);
        check_homology(m, 2 * c->genus + (c->loops > 0 ? c->loops - 1 : 0));
        osdm_mesh_destroy(m);
        osdm_mesh_arrays_free(&a);
    }
}

static void test_shared_bad_meshes(void **s)
{
    (void)s;
    struct { const char *name; osdm_status st; } bad[] = {
        {"bad/moebius.obj", OSDM_ERR_NONORIENTABLE},
        {"bad/hourglass_ico.obj", OSDM_ERR_NONMANIFOLD_VERTEX},
        {"bad/cow-pinched.obj", OSDM_ERR_NONMANIFOLD_VERTEX},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        osdm_mesh_arrays a;
        osdm_error err = {0, ""};
        if (read_shared(bad[i].name, &a, &err)) fail_msg("%s: %s", bad[i].name, err.message);
        osdm_mesh_desc d = {a.num_vertices, a.positions, a.num_faces, a.face_sizes, a.face_vertices};
        osdm_mesh *m = NULL;
        osdm_status st = osdm_mesh_create(&d, &m, &err);
        print_message("%-22s -> %s: %s\n", bad[i].name, osdm_status_name(st), err.message);
        assert_int_equal(st, bad[i].st);
        assert_null(m);
        osdm_mesh_arrays_free(&a);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tetrahedron),  cmocka_unit_test(test_octahedron),
        cmocka_unit_test(test_torus),        cmocka_unit_test(test_double_torus),
        cmocka_unit_test(test_triple_torus), cmocka_unit_test(test_disk),
        cmocka_unit_test(test_annulus),      cmocka_unit_test(test_grid),
        cmocka_unit_test(test_two_components), cmocka_unit_test(test_holed_torus),
        cmocka_unit_test(test_shared_meshes), cmocka_unit_test(test_shared_bad_meshes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
