/* test_mesh_validation.c: osdm_mesh_create refuses each kind of bad input with its
 * own status and a message naming the offending element; fixes orientation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test_meshes.h"

static osdm_status create(int nv, const double *pos, int nf, const int *sizes, const int *fv,
                          osdm_error *err, osdm_mesh **out)
{
    osdm_mesh_desc d = {nv, pos, nf, sizes, fv};
    osdm_mesh *m = NULL;
    osdm_status st = osdm_mesh_create(&d, &m, err);
    if (out) *out = m;
    else osdm_mesh_destroy(m);
    if (st != OSDM_OK) {
        assert_null(m);
        assert_int_equal(err->status, st);
        assert_non_null(strchr(err->message, ' '));
        assert_null(strchr(err->message, '\n'));
    }
    return st;
}

static const double tet_pos[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
static const int tet_tri[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};

static void test_empty(void **s)
{
    (void)s;
    osdm_error err;
    assert_int_equal(create(0, tet_pos, 4, NULL, tet_tri, &err, NULL), OSDM_ERR_EMPTY_MESH);
    assert_int_equal(create(4, tet_pos, 0, NULL, tet_tri, &err, NULL), OSDM_ERR_EMPTY_MESH);
    assert_int_equal(create(4, tet_pos, 4, NULL, NULL, &err, NULL), OSDM_ERR_INVALID_ARGUMENT);
    /* No positions: topology only (equilateral metric). */
    assert_int_equal(create(4, NULL, 4, NULL, tet_tri, &err, NULL), OSDM_OK);
    assert_int_equal(create(-1, tet_pos, 4, NULL, tet_tri, &err, NULL), OSDM_ERR_INVALID_ARGUMENT);
    osdm_mesh *m = NULL;
    assert_int_equal(osdm_mesh_create(NULL, &m, &err), OSDM_ERR_INVALID_ARGUMENT);
}

static void test_face_size(void **s)
{
    (void)s;
    osdm_error err;
    int sizes[4] = {3, 3, 2, 4};
    assert_int_equal(create(4, tet_pos, 4, sizes, tet_tri, &err, NULL), OSDM_ERR_FACE_SIZE);
    assert_non_null(strstr(err.message, "face 2"));
}

static void test_index_range(void **s)
{
    (void)s;
    osdm_error err;
    int tri[12];
    memcpy(tri, tet_tri, sizeof tri);
    tri[7] = 4;
    assert_int_equal(create(4, tet_pos, 4, NULL, tri, &err, NULL), OSDM_ERR_INDEX_RANGE);
    assert_non_null(strstr(err.message, "face 2"));
    tri[7] = -1;
    assert_int_equal(create(4, tet_pos, 4, NULL, tri, &err, NULL), OSDM_ERR_INDEX_RANGE);
}

static void test_nonfinite(void **s)
{
    (void)s;
    osdm_error err;
    double pos[12];
    memcpy(pos, tet_pos, sizeof pos);
    pos[7] = NAN;
    assert_int_equal(create(4, pos, 4, NULL, tet_tri, &err, NULL), OSDM_ERR_NONFINITE);
    assert_non_null(strstr(err.message, "vertex 2"));
    pos[7] = INFINITY;
    assert_int_equal(create(4, pos, 4, NULL, tet_tri, &err, NULL), OSDM_ERR_NONFINITE);
}

static void test_degenerate(void **s)
{
    (void)s;
    osdm_error err;
    int tri[12];
    memcpy(tri, tet_tri, sizeof tri);
    tri[5] = 0; /* face 1 = (0, 3, 0) */
    assert_int_equal(create(4, tet_pos, 4, NULL, tri, &err, NULL), OSDM_ERR_DEGENERATE_FACE);
    assert_non_null(strstr(err.message, "face 1"));
    /* Collinear corners: zero area. */
    double pos[9] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
    int t1[3] = {0, 1, 2};
    assert_int_equal(create(3, pos, 1, NULL, t1, &err, NULL), OSDM_ERR_DEGENERATE_FACE);
    assert_non_null(strstr(err.message, "zero area"));
}

static void test_duplicate(void **s)
{
    (void)s;
    osdm_error err;
    int tri[15];
    memcpy(tri, tet_tri, sizeof tet_tri);
    tri[12] = 2; tri[13] = 0; tri[14] = 1; /* face 0 again, rotated */
    assert_int_equal(create(4, tet_pos, 5, NULL, tri, &err, NULL), OSDM_ERR_DUPLICATE_FACE);
    assert_non_null(strstr(err.message, "faces 0 and 4"));
    tri[12] = 0; tri[13] = 2; tri[14] = 1; /* reversed */
    assert_int_equal(create(4, tet_pos, 5, NULL, tri, &err, NULL), OSDM_ERR_DUPLICATE_FACE);
}

static void test_nonmanifold_edge(void **s)
{
    (void)s;
    osdm_error err;
    /* Three triangles on edge (0, 1). */
    double pos[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
    int tri[9] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    assert_int_equal(create(5, pos, 3, NULL, tri, &err, NULL), OSDM_ERR_NONMANIFOLD_EDGE);
    assert_non_null(strstr(err.message, "(0, 1)"));
}

static void test_pinched_vertex(void **s)
{
    (void)s;
    osdm_error err;
    /* Two tetrahedra sharing vertex 0. */
    test_mesh a = tm_tetrahedron(), b = tm_tetrahedron();
    test_mesh u = tm_union(&a, &b, 2.0);
    for (int i = 0; i < 3 * u.nf; ++i)
        if (u.tri[i] == 4) u.tri[i] = 0; /* glue b's vertex 0 onto a's */
    assert_int_equal(create(u.nv, u.pos, u.nf, NULL, u.tri, &err, NULL), OSDM_ERR_NONMANIFOLD_VERTEX);
    assert_non_null(strstr(err.message, "vertex 0"));
    /* Two triangles touching at one corner (open fans). */
    double pos[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};
    int tri[6] = {0, 1, 2, 0, 3, 4};
    assert_int_equal(create(5, pos, 2, NULL, tri, &err, NULL), OSDM_ERR_NONMANIFOLD_VERTEX);
    tm_free(&a);
    tm_free(&b);
    tm_free(&u);
}

static void test_nonorientable(void **s)
{
    (void)s;
    osdm_error err;
    /* Moebius strip: n quads around a loop with a half twist. */
    enum { N = 8 };
    double pos[2 * N * 3];
    for (int i = 0; i < N; ++i) {
        double a = 2 * 3.141592653589793 * i / N, w = 0.3;
        double c = cos(a / 2), sn = sin(a / 2);
        for (int k = 0; k < 2; ++k) {
            double t = k ? w : -w;
            pos[3 * (2 * i + k)] = (1 + t * c) * cos(a);
            pos[3 * (2 * i + k) + 1] = (1 + t * c) * sin(a);
            pos[3 * (2 * i + k) + 2] = t * sn;
        }
    }
    int fv[4 * N], sizes[N];
    for (int i = 0; i < N; ++i) {
        int j = (i + 1) % N;
        int a0 = 2 * i, a1 = 2 * i + 1, b0 = 2 * j, b1 = 2 * j + 1;
        if (j == 0) { b0 = 1; b1 = 0; } /* the twist */
        fv[4 * i] = a0; fv[4 * i + 1] = b0; fv[4 * i + 2] = b1; fv[4 * i + 3] = a1;
        sizes[i] = 4;
    }
    assert_int_equal(create(2 * N, pos, N, sizes, fv, &err, NULL), OSDM_ERR_NONORIENTABLE);
}

static void test_reorientation(void **s)
{
    (void)s;
    osdm_error err;
    int tri[12];
    memcpy(tri, tet_tri, sizeof tri);
    tri[4] = 1; tri[5] = 3; /* face 1 flipped */
    osdm_mesh *m = NULL;
    assert_int_equal(create(4, tet_pos, 4, NULL, tri, &err, &m), OSDM_OK);
    assert_int_equal(osdm_mesh_num_reoriented_faces(m), 1);
    /* Every edge now has two opposite half-edges. */
    for (int h = 0; h < 12; ++h) {
        int g = m->twin[h];
        assert_true(g >= 0);
        assert_int_equal(osdm_he_origin(m, h), osdm_he_dest(m, g));
        assert_int_equal(osdm_he_dest(m, h), osdm_he_origin(m, g));
    }
    /* The majority orientation (outward) is kept: face 0 unchanged. */
    assert_memory_equal(osdm_mesh_triangles(m), tet_tri, 3 * sizeof(int));
    osdm_mesh_destroy(m);
}

static void test_fan_triangulation(void **s)
{
    (void)s;
    osdm_error err;
    /* A cube as 6 quads: 12 triangles, face map 0,0,1,1,... */
    double pos[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    int fv[24] = {0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7};
    int sizes[6] = {4, 4, 4, 4, 4, 4};
    osdm_mesh *m = NULL;
    assert_int_equal(create(8, pos, 6, sizes, fv, &err, &m), OSDM_OK);
    assert_int_equal(osdm_mesh_num_triangles(m), 12);
    assert_int_equal(osdm_mesh_num_input_faces(m), 6);
    assert_int_equal(osdm_mesh_num_reoriented_faces(m), 0);
    const int *tf = osdm_mesh_triangle_faces(m), *t = osdm_mesh_triangles(m);
    for (int i = 0; i < 12; ++i) assert_int_equal(tf[i], i / 2);
    /* Quad (a,b,c,d) becomes (a,b,c), (a,c,d). */
    int expect[6] = {0, 3, 2, 0, 2, 1};
    assert_memory_equal(t, expect, sizeof expect);
    osdm_component_info c = osdm_mesh_totals(m);
    assert_int_equal(c.genus, 0);
    assert_int_equal(c.edges, 18);
    osdm_mesh_destroy(m);
}

static void test_unused_vertices(void **s)
{
    (void)s;
    osdm_error err;
    double pos[15];
    memcpy(pos, tet_pos, sizeof tet_pos);
    pos[12] = 5; pos[13] = 5; pos[14] = 5;
    osdm_mesh *m = NULL;
    assert_int_equal(create(5, pos, 4, NULL, tet_tri, &err, &m), OSDM_OK);
    assert_int_equal(osdm_mesh_num_vertices(m), 5);
    assert_int_equal(osdm_mesh_num_used_vertices(m), 4);
    assert_int_equal(osdm_mesh_totals(m).euler_characteristic, 2);
    osdm_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_empty),           cmocka_unit_test(test_face_size),
        cmocka_unit_test(test_index_range),     cmocka_unit_test(test_nonfinite),
        cmocka_unit_test(test_degenerate),      cmocka_unit_test(test_duplicate),
        cmocka_unit_test(test_nonmanifold_edge), cmocka_unit_test(test_pinched_vertex),
        cmocka_unit_test(test_nonorientable),   cmocka_unit_test(test_reorientation),
        cmocka_unit_test(test_fan_triangulation), cmocka_unit_test(test_unused_vertices),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
