/* test_io.c: the core OBJ and OFF readers (osdm_read_obj/off, osdm_parse_obj/off):
 * syntax variants, every error status, limits, file errors, hostile bytes, and the
 * real meshes of ../shared/meshes with the counts their files hold. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "osdm/osdm_io.h"
#include "io_text.h"

/* ---- helpers -------------------------------------------------------------- */

/* Parses s from a malloc'ed copy without a terminating NUL, so that ASan sees any over-read. */
static osdm_status parse_n(int off, const char *s, size_t n, const osdm_read_limits *lim, osdm_mesh_arrays *a,
                           osdm_error *err)
{
    char *copy = malloc(n ? n : 1);
    assert_non_null(copy);
    memcpy(copy, s, n);
    osdm_status st = off ? osdm_parse_off(copy, n, lim, a, err) : osdm_parse_obj(copy, n, lim, a, err);
    free(copy);
    if (st != OSDM_OK) {
        /* failure leaves the output empty */
        assert_int_equal(a->num_vertices, 0);
        assert_int_equal(a->num_faces, 0);
        assert_null(a->positions);
        assert_null(a->face_sizes);
        assert_null(a->face_vertices);
        assert_int_equal(err->status, st);
        assert_null(strchr(err->message, '\n'));
        assert_true(strlen(err->message) > 0);
    } else {
        assert_int_equal(err->status, OSDM_OK);
    }
    return st;
}

static osdm_status parse_obj(const char *s, osdm_mesh_arrays *a, osdm_error *err)
{
    return parse_n(0, s, strlen(s), NULL, a, err);
}

static osdm_status parse_off(const char *s, osdm_mesh_arrays *a, osdm_error *err)
{
    return parse_n(1, s, strlen(s), NULL, a, err);
}

static void assert_contains(const char *hay, const char *needle)
{
    if (!strstr(hay, needle)) fail_msg("'%s' does not contain '%s'", hay, needle);
}

static void assert_faces(const osdm_mesh_arrays *a, int nf, const int *sizes, const int *fv)
{
    assert_int_equal(a->num_faces, nf);
    int c = 0;
    for (int f = 0; f < nf; f++) {
        assert_int_equal(a->face_sizes[f], sizes[f]);
        for (int k = 0; k < sizes[f]; k++, c++) assert_int_equal(a->face_vertices[c], fv[c]);
    }
}

/* Consistency of any successful result. */
static void assert_sane(const osdm_mesh_arrays *a)
{
    assert_true(a->num_faces > 0);
    assert_non_null(a->positions);
    long long c = 0;
    for (int f = 0; f < a->num_faces; f++) {
        assert_true(a->face_sizes[f] >= 3);
        for (int k = 0; k < a->face_sizes[f]; k++, c++) {
            assert_true(a->face_vertices[c] >= 0);
            assert_true(a->face_vertices[c] < a->num_vertices);
        }
    }
}

static char g_tmpdir[256];

static int setup_tmpdir(void **state)
{
    (void)state;
    snprintf(g_tmpdir, sizeof g_tmpdir, "/tmp/osdm_test_io_XXXXXX");
    return mkdtemp(g_tmpdir) ? 0 : -1;
}

static int teardown_tmpdir(void **state)
{
    (void)state;
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static void write_file(const char *path, const char *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    fclose(f);
}

/* ---- OBJ ------------------------------------------------------------------ */

static void obj_triangles(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1.5e0\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4";
    assert_int_equal(parse_obj(s, &a, &err), OSDM_OK);
    assert_int_equal(a.num_vertices, 4);
    assert_true(a.positions[11] == 1.5 && a.positions[3] == 1.0 && a.positions[0] == 0.0);
    static const int sizes[] = {3, 3, 3, 3};
    static const int fv[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    assert_faces(&a, 4, sizes, fv);
    osdm_mesh_arrays_free(&a);
    assert_null(a.positions);
    assert_int_equal(a.num_faces, 0);
}

static void obj_corner_forms(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                    "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                    "f 1/1 2/2 3/3\n"
                    "f 2//1 4//1 3//1\n"
                    "f 1/1/1 2/2/1 4/3/1\n"
                    "f 3/1/1 2//1 1\n";
    assert_int_equal(parse_obj(s, &a, &err), OSDM_OK);
    static const int sizes[] = {3, 3, 3, 3};
    static const int fv[] = {0, 1, 2, 1, 3, 2, 0, 1, 3, 2, 1, 0};
    assert_faces(&a, 4, sizes, fv);
    osdm_mesh_arrays_free(&a);
}

static void obj_negative_indices(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -3/-1 -1/-2 -2//-1\n";
    assert_int_equal(parse_obj(s, &a, &err), OSDM_OK);
    static const int sizes[] = {3, 3};
    static const int fv[] = {0, 1, 2, 1, 3, 2};
    assert_faces(&a, 2, sizes, fv);
    osdm_mesh_arrays_free(&a);
}

static void obj_polygons(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *s = "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nv 0 0 1\n"
                    "f 1 2 3 4 5\nf 1 2 6\nf 2 3 4 6\n";
    assert_int_equal(parse_obj(s, &a, &err), OSDM_OK);
    static const int sizes[] = {5, 3, 4};
    static const int fv[] = {0, 1, 2, 3, 4, 0, 1, 5, 1, 2, 3, 5};
    assert_faces(&a, 3, sizes, fv);
    osdm_mesh_arrays_free(&a);
}

static void obj_crlf_comments_ignored_statements(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *s = "\xEF\xBB\xBF# header comment\r\n"
                    "mtllib x.mtl\r\no thing\r\ng group one\r\ns 1\r\nusemtl mat#1\r\n"
                    "v 0 0 0 # a comment\r\n\r\n   \t\r\n"
                    "v 1 0 0\r\nv 0 1 0\r\nv 0 0 1\rvt 0.5 0.5\r\nvn 0 0 1\r\nvp 0.1\r\n"
                    "l 1 2 3\r\np 1\r\ncstype bspline\r\n"
                    "f 1 2 \\\r\n 3\r\n"
                    "f 1 3 4#c\r\n"
                    "f\t2   3\t 4 \\   \n";
    assert_int_equal(parse_obj(s, &a, &err), OSDM_OK);
    assert_int_equal(a.num_vertices, 4);
    static const int sizes[] = {3, 3, 3};
    static const int fv[] = {0, 1, 2, 0, 2, 3, 1, 2, 3};
    assert_faces(&a, 3, sizes, fv);
    osdm_mesh_arrays_free(&a);
}

static void obj_index_zero(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\nf 0 1 2\n";
    assert_int_equal(parse_obj(s, &a, &err), OSDM_ERR_INDEX_RANGE);
    assert_contains(err.message, "line 6");
    assert_contains(err.message, "face 1");
    assert_contains(err.message, "index 0");
}

static void obj_index_out_of_range(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    /* relative index before the first vertex */
    assert_int_equal(parse_obj("v 0 0 0\nv 1 0 0\nf -1 -2 -3\n", &a, &err), OSDM_ERR_INDEX_RANGE);
    assert_contains(err.message, "line 3");
    assert_contains(err.message, "-3");
    /* positive index beyond the file's vertices (forward references are allowed) */
    assert_int_equal(parse_obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", &a, &err), OSDM_OK);
    osdm_mesh_arrays_free(&a);
    assert_int_equal(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n", &a, &err), OSDM_ERR_INDEX_RANGE);
    assert_contains(err.message, "line 5");
    assert_contains(err.message, "face 1");
    /* index overflow */
    assert_int_equal(parse_obj("v 0 0 0\nf 1 1 99999999999999999999999\n", &a, &err), OSDM_ERR_INDEX_RANGE);
    assert_int_equal(parse_obj("v 0 0 0\nf 1 1 2147483648\n", &a, &err), OSDM_ERR_INDEX_RANGE);
    assert_int_equal(parse_obj("v 0 0 0\nf 1 1 -99999999999999999999999\n", &a, &err), OSDM_ERR_INDEX_RANGE);
}

static void obj_face_size(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    assert_int_equal(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n", &a, &err), OSDM_ERR_FACE_SIZE);
    assert_contains(err.message, "line 5");
    assert_int_equal(parse_obj("v 0 0 0\nf\n", &a, &err), OSDM_ERR_FACE_SIZE);
}

static void obj_malformed(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    assert_int_equal(parse_obj("v 0 0 0\nv 1 0 x\n", &a, &err), OSDM_ERR_PARSE);
    assert_contains(err.message, "line 2");
    assert_contains(err.message, "'x'");
    assert_int_equal(parse_obj("v 1 2\n", &a, &err), OSDM_ERR_PARSE);
    assert_contains(err.message, "expected 3 coordinates");
    static const char *bad[] = {
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 a\n",   "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/2/3/4 2 3\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x 2 3\n", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1.0 2 3\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf /1 2 3\n",  "v 1,5 0 0\n",
        "v 1e 0 0\n",                               "v 1.2.3 0 0\n",
        "v 0x10 0 0\n",                             "v --1 0 0\n",
        "v . 0 0\n",                                "v e5 0 0\n",
        "\x01\x02 garbage\n",                       "v 0 0 0\n\xff\xfe\n",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        osdm_status st = parse_obj(bad[i], &a, &err);
        if (st != OSDM_ERR_PARSE) fail_msg("case %zu: status %d (%s)", i, (int)st, err.message);
    }
    /* an embedded NUL is garbage, not the end of the text */
    static const char nul[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 0\0 0 0\n";
    assert_int_equal(parse_n(0, nul, sizeof nul - 1, NULL, &a, &err), OSDM_ERR_PARSE);
}

static void obj_numbers(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *s = "v .5 5. -.25e-1\nv +1 1E2 -0\nv 1e999 -inf NaN\nv 123456789012345678901234567890 1e-400 0\n"
                    "f 1 2 3 4\n";
    assert_int_equal(parse_obj(s, &a, &err), OSDM_OK);
    assert_true(a.positions[0] == 0.5 && a.positions[1] == 5.0 && a.positions[2] == -0.025);
    assert_true(a.positions[3] == 1.0 && a.positions[4] == 100.0 && a.positions[5] == 0.0);
    assert_true(isinf(a.positions[6]) && a.positions[6] > 0); /* refused later by validation (NONFINITE) */
    assert_true(isinf(a.positions[7]) && a.positions[7] < 0);
    assert_true(isnan(a.positions[8]));
    assert_true(a.positions[9] == 123456789012345678901234567890.0);
    assert_true(a.positions[10] == 0.0);
    osdm_mesh_arrays_free(&a);
    /* the shared parser directly */
    double d;
    long long i;
    const char *t = "0.1";
    assert_int_equal(osdm_parse_double_token(t, t + 3, &d), 1);
    assert_true(d == 0.1);
    t = "12x";
    assert_int_equal(osdm_parse_double_token(t, t + 3, &d), 0);
    assert_int_equal(osdm_parse_double_token(t, t + 2, &d), 1); /* only the range is read */
    assert_true(d == 12.0);
    t = "-42";
    assert_int_equal(osdm_parse_int_token(t, t + 3, &i), 1);
    assert_int_equal(i, -42);
    t = "99999999999999999999";
    assert_int_equal(osdm_parse_int_token(t, t + strlen(t), &i), -1);
}

static void obj_empty(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    assert_int_equal(parse_obj("", &a, &err), OSDM_ERR_EMPTY_MESH);
    assert_int_equal(parse_obj("\n\n  \r\n", &a, &err), OSDM_ERR_EMPTY_MESH);
    assert_int_equal(parse_obj("# only a comment\n", &a, &err), OSDM_ERR_EMPTY_MESH);
    assert_int_equal(parse_obj("v 0 0 0\nv 1 0 0\n", &a, &err), OSDM_ERR_EMPTY_MESH);
    assert_contains(err.message, "no faces");
    assert_int_equal(osdm_parse_obj(NULL, 0, NULL, &a, &err), OSDM_ERR_EMPTY_MESH);
    assert_int_equal(osdm_parse_obj(NULL, 5, NULL, &a, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_int_equal(osdm_parse_obj("v", 1, NULL, NULL, &err), OSDM_ERR_INVALID_ARGUMENT);
    /* err may be NULL */
    assert_int_equal(osdm_parse_obj("f 0 1 2", 7, NULL, &a, NULL), OSDM_ERR_INDEX_RANGE);
    osdm_mesh_arrays_free(NULL);
}

static void obj_limits(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
    osdm_read_limits lim = {3, 0};
    assert_int_equal(parse_n(0, s, strlen(s), &lim, &a, &err), OSDM_ERR_LIMIT);
    assert_contains(err.message, "line 4");
    lim.max_vertices = 4;
    lim.max_faces = 1;
    assert_int_equal(parse_n(0, s, strlen(s), &lim, &a, &err), OSDM_ERR_LIMIT);
    assert_contains(err.message, "line 6");
    lim.max_faces = 2;
    assert_int_equal(parse_n(0, s, strlen(s), &lim, &a, &err), OSDM_OK);
    osdm_mesh_arrays_free(&a);
    /* an index beyond the vertex limit can never become valid */
    lim.max_vertices = 4;
    assert_int_equal(parse_n(0, "v 0 0 0\nf 1 2 5\n", 16, &lim, &a, &err), OSDM_ERR_INDEX_RANGE);
}

/* ---- OFF ------------------------------------------------------------------ */

static void off_basic(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *s = "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    assert_int_equal(parse_off(s, &a, &err), OSDM_OK);
    assert_int_equal(a.num_vertices, 4);
    assert_true(a.positions[11] == 1.0 && a.positions[3] == 1.0);
    static const int sizes[] = {3, 3, 3, 3};
    static const int fv[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    assert_faces(&a, 4, sizes, fv);
    osdm_mesh_arrays_free(&a);
}

static void off_variants(void **state)
{
    (void)state;
    static const int sizes[] = {4, 3};
    static const int fv[] = {0, 1, 2, 3, 0, 2, 4};
    static const char *ok[] = {
        /* header on the counts line, E missing */
        "OFF 5 2\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n4 0 1 2 3\n3 0 2 4\n",
        /* comments, blank lines, CRLF, colours on vertices and faces */
        "COFF\r\n# comment\r\n\r\n5 2 0 # counts\r\n0 0 0 1 0 0 1\r\n1 0 0 1 0 0 1\r\n1 1 0 1 0 0 1\r\n"
        "0 1 0 1 0 0 1\r\n0 0 1 1 0 0 1\r\n4 0 1 2 3 255 0 0\r\n3 0 2 4 0.1 0.2 0.3 0.4\r\n",
        /* normals */
        "NOFF\n5 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n0 0 1 0 0 1\n4 0 1 2 3\n3 0 2 4 7\n",
        "CNOFF\n5 2 0\n0 0 0 0 0 1 1 1 1 1\n1 0 0 0 0 1 1 1 1 1\n1 1 0 0 0 1 1 1 1 1\n0 1 0 0 0 1 1 1 1 1\n"
        "0 0 1 0 0 1 1 1 1 1\n4 0 1 2 3\n3 0 2 4\n",
        "STOFF\n5 2 0\n0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n0 0 1 0 0\n4 0 1 2 3\n3 0 2 4\n",
        /* headerless, lower-case header, CR-only line ends, trailing garbage after the faces */
        "5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n4 0 1 2 3\n3 0 2 4\n",
        "off\r5 2 0\r0 0 0\r1 0 0\r1 1 0\r0 1 0\r0 0 1\r4 0 1 2 3\r3 0 2 4\rextra stuff\r",
        /* counts split over lines, tabs */
        "OFF\n5\n2 0\n\t0\t0\t0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n4\t0 1 2 3\n3 0 2 4",
    };
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        osdm_mesh_arrays a;
        osdm_error err;
        osdm_status st = parse_off(ok[i], &a, &err);
        if (st != OSDM_OK) fail_msg("case %zu: %s", i, err.message);
        assert_int_equal(a.num_vertices, 5);
        assert_true(a.positions[6] == 1.0 && a.positions[7] == 1.0 && a.positions[14] == 1.0);
        assert_faces(&a, 2, sizes, fv);
        osdm_mesh_arrays_free(&a);
    }
}

static void off_truncated(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *full = "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    /* missing faces, with realistic line lengths (a file shorter than 6 bytes per vertex
     * and 8 per face is refused as OSDM_ERR_LIMIT before parsing, see off_huge_counts) */
    const char *s1 = "OFF\n4 4 6\n0.000000 0.000000 0.000000\n1.000000 0.000000 0.000000\n"
                     "0.000000 1.000000 0.000000\n0.000000 0.000000 1.000000\n3 0 2 1\n3 0 1 3\n3 0 3 2\n";
    assert_int_equal(parse_off(s1, &a, &err), OSDM_ERR_PARSE);
    assert_contains(err.message, "truncated");
    assert_contains(err.message, "3 of the 4 announced faces");
    /* missing vertices (the file is still big enough for the counts) */
    const char *s2 = "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n                              \n";
    assert_int_equal(parse_off(s2, &a, &err), OSDM_ERR_PARSE);
    assert_contains(err.message, "truncated");
    assert_int_equal(parse_off("OFF\n", &a, &err), OSDM_ERR_PARSE);
    assert_int_equal(parse_off("OFF\n4", &a, &err), OSDM_ERR_PARSE);
    /* every prefix of a valid file fails cleanly or (the full file) succeeds */
    size_t n = strlen(full);
    for (size_t k = 0; k <= n; k++) {
        osdm_status st = parse_n(1, full, k, NULL, &a, &err);
        if (st == OSDM_OK) {
            assert_true(k >= n - 1);
            assert_sane(&a);
            osdm_mesh_arrays_free(&a);
        }
    }
}

static void off_huge_counts(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    clock_t t0 = clock();
    assert_int_equal(parse_off("OFF\n1000000000000 1 0\n0 0 0\n", &a, &err), OSDM_ERR_LIMIT);
    assert_contains(err.message, "1000000000000");
    /* raised limits are capped, and the file size still rules the counts out */
    osdm_read_limits big = {10000000000000LL, 10000000000000LL};
    const char *s = "OFF\n1000000000000 1000000000000 0\n0 0 0\n";
    assert_int_equal(parse_n(1, s, strlen(s), &big, &a, &err), OSDM_ERR_LIMIT);
    /* within the limits but impossible for the file size */
    assert_int_equal(parse_off("OFF\n10000000 20000000 0\n0 0 0\n3 0 0 0\n", &a, &err), OSDM_ERR_LIMIT);
    assert_contains(err.message, "bytes");
    assert_int_equal(parse_off("OFF\n99999999999999999999999 1 0\n", &a, &err), OSDM_ERR_LIMIT);
    double secs = (double)(clock() - t0) / CLOCKS_PER_SEC;
    assert_true(secs < 0.5);
    /* configured limits */
    const char *tet = "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    osdm_read_limits lim = {3, 0};
    assert_int_equal(parse_n(1, tet, strlen(tet), &lim, &a, &err), OSDM_ERR_LIMIT);
    lim.max_vertices = 4;
    lim.max_faces = 3;
    assert_int_equal(parse_n(1, tet, strlen(tet), &lim, &a, &err), OSDM_ERR_LIMIT);
    lim.max_faces = 4;
    assert_int_equal(parse_n(1, tet, strlen(tet), &lim, &a, &err), OSDM_OK);
    osdm_mesh_arrays_free(&a);
}

static void off_bad_counts_and_headers(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    assert_int_equal(parse_off("OFF\n-4 4 6\n", &a, &err), OSDM_ERR_PARSE);
    assert_contains(err.message, "negative");
    assert_int_equal(parse_off("OFF\n4 -1 6\n", &a, &err), OSDM_ERR_PARSE);
    assert_int_equal(parse_off("OFF\n4.0 4 6\n", &a, &err), OSDM_ERR_PARSE);
    assert_int_equal(parse_off("OFF\n4 4 x\n", &a, &err), OSDM_ERR_PARSE);
    assert_int_equal(parse_off("OFF\n4 4 6 9\n", &a, &err), OSDM_ERR_PARSE);
    assert_int_equal(parse_off("PLY\n4 4 6\n", &a, &err), OSDM_ERR_PARSE);
    assert_contains(err.message, "line 1");
    assert_int_equal(parse_off("OFFX\n4 4 6\n", &a, &err), OSDM_ERR_PARSE);
    assert_int_equal(parse_off("4OFF\n4 4 6\n", &a, &err), OSDM_ERR_UNSUPPORTED);
    assert_int_equal(parse_off("nOFF\n3\n4 4 6\n", &a, &err), OSDM_ERR_UNSUPPORTED);
    assert_int_equal(parse_off("OFF BINARY\n", &a, &err), OSDM_ERR_UNSUPPORTED);
    /* zero faces, empty file */
    assert_int_equal(parse_off("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", &a, &err), OSDM_ERR_EMPTY_MESH);
    assert_int_equal(parse_off("OFF\n0 0 0\n", &a, &err), OSDM_ERR_EMPTY_MESH);
    assert_int_equal(parse_off("", &a, &err), OSDM_ERR_EMPTY_MESH);
    assert_int_equal(parse_off("  \n# nothing\n", &a, &err), OSDM_ERR_EMPTY_MESH);
}

static void off_face_errors(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *head = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n";
    char buf[256];
    struct {
        const char *face;
        osdm_status st;
        const char *msg;
    } cases[] = {
        {"3 0 1 4\n", OSDM_ERR_INDEX_RANGE, "[0, 4)"},
        {"3 0 -1 2\n", OSDM_ERR_INDEX_RANGE, "face 1"},
        {"3 0 1 99999999999999999999999\n", OSDM_ERR_INDEX_RANGE, "line 8"},
        {"2 0 1\n", OSDM_ERR_FACE_SIZE, "face 1"},
        {"0                \n", OSDM_ERR_FACE_SIZE, "line 8"}, /* padded: the size check assumes faces of >= 8 bytes */
        {"-3 0 1 2\n", OSDM_ERR_PARSE, "corner count"},
        {"3 0 1\n", OSDM_ERR_PARSE, "expected 3 vertex indices, found 2"},
        {"1000000000 0 1 2\n", OSDM_ERR_PARSE, "found 3"},
        {"99999999999999999999999 0 1 2\n", OSDM_ERR_PARSE, "found 3"},
        {"3 0 1 x\n", OSDM_ERR_PARSE, "'x'"},
        {"3 0 1 2 1 1 1 1 1\n", OSDM_ERR_PARSE, "more than 4 values"},
        {"3 0 1 2 red\n", OSDM_ERR_PARSE, "colour"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        snprintf(buf, sizeof buf, "%s%s", head, cases[i].face);
        osdm_status st = parse_off(buf, &a, &err);
        if (st != cases[i].st) fail_msg("case %zu: status %d (%s)", i, (int)st, err.message);
        assert_contains(err.message, cases[i].msg);
    }
    assert_int_equal(parse_off("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 z\n0 0 1\n3 0 1 2\n", &a, &err), OSDM_ERR_PARSE);
    assert_contains(err.message, "line 5");
    assert_int_equal(parse_off("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1\n0 0 1\n3 0 1 2\n", &a, &err), OSDM_ERR_PARSE);
    assert_contains(err.message, "expected 3 coordinates");
}

/* ---- hostile bytes ------------------------------------------------------- */

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

static void garbage_bytes(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    uint32_t seed = 12345;
    char buf[512];
    for (int round = 0; round < 300; round++) {
        size_t n = lcg(&seed) % sizeof buf;
        for (size_t i = 0; i < n; i++) buf[i] = (char)lcg(&seed);
        for (int off = 0; off < 2; off++) {
            osdm_status st = parse_n(off, buf, n, NULL, &a, &err);
            if (st == OSDM_OK) {
                assert_sane(&a);
                osdm_mesh_arrays_free(&a);
            }
        }
    }
    /* a fixed garbage buffer is a parse error for both */
    static const char g[] = "\x7f\x45\x4c\x46\x02\x01\x01\x00\x00\x00\xff\xfe\x10 v f 3";
    assert_int_equal(parse_n(0, g, sizeof g - 1, NULL, &a, &err), OSDM_ERR_PARSE);
    assert_int_equal(parse_n(1, g, sizeof g - 1, NULL, &a, &err), OSDM_ERR_PARSE);
}

/* Mutations and every prefix of valid files: no crash, any success is consistent. */
static void mutated_files(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    const char *obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nf 1/1 3/1 2/1\nf 1//1 2//1 4//1\n"
                      "f -4 -1 -2\nf 2 3 4 \\\n\n";
    const char *off = "COFF\n4 4 6\n0 0 0 1 1 1 1\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3 1 0 0\n3 0 3 2\n3 1 2 3\n";
    static const char alphabet[] = "0123456789 -+./\\#\nvfeE\r\t";
    const char *src[2] = {obj, off};
    uint32_t seed = 99;
    char buf[256];
    for (int off_fmt = 0; off_fmt < 2; off_fmt++) {
        size_t n = strlen(src[off_fmt]);
        for (size_t k = 0; k <= n; k++) {
            if (parse_n(off_fmt, src[off_fmt], k, NULL, &a, &err) == OSDM_OK) {
                assert_sane(&a);
                osdm_mesh_arrays_free(&a);
            }
        }
        for (int round = 0; round < 2000; round++) {
            memcpy(buf, src[off_fmt], n);
            int edits = 1 + (int)(lcg(&seed) % 4);
            for (int j = 0; j < edits; j++) buf[lcg(&seed) % n] = alphabet[lcg(&seed) % (sizeof alphabet - 1)];
            if (parse_n(off_fmt, buf, n, NULL, &a, &err) == OSDM_OK) {
                assert_sane(&a);
                osdm_mesh_arrays_free(&a);
            }
        }
    }
}

static void locale_independent(void **state)
{
    (void)state;
    static const char *names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8", "de_DE", "fr_FR"};
    const char *got = NULL;
    for (size_t i = 0; i < sizeof names / sizeof names[0] && !got; i++) got = setlocale(LC_NUMERIC, names[i]);
    if (!got) {
        /* none installed: compile one into the temp dir when the locale sources are there */
        char cmd[1200], dir[300];
        snprintf(dir, sizeof dir, "%s/locales", g_tmpdir);
        snprintf(cmd, sizeof cmd,
                 "command -v localedef >/dev/null 2>&1 && test -f /usr/share/i18n/locales/de_DE && mkdir -p '%s' && "
                 "localedef -i de_DE -f UTF-8 '%s/de_DE.UTF-8' >/dev/null 2>&1",
                 dir, dir);
        if (system(cmd) == 0 && setenv("LOCPATH", dir, 1) == 0) got = setlocale(LC_NUMERIC, "de_DE.UTF-8");
    }
    if (got) assert_string_equal(localeconv()->decimal_point, ",");
    if (!got) {
        /* tools/setup.sh installs Debian's `locales` (localedef and the de_DE source) */
        setlocale(LC_NUMERIC, "C");
        fail_msg("no comma-decimal locale could be made (is the 'locales' package installed?)");
    }
    osdm_mesh_arrays a;
    osdm_error err;
    osdm_status st = parse_obj("v 0.5 1.25 -2.5e-1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &a, &err);
    int ok = st == OSDM_OK && a.positions[0] == 0.5 && a.positions[1] == 1.25 && a.positions[2] == -0.25;
    osdm_mesh_arrays_free(&a);
    st = parse_off("OFF\n3 1 0\n0.5 1.25 -2.5e-1\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n", &a, &err);
    ok = ok && st == OSDM_OK && a.positions[0] == 0.5 && a.positions[1] == 1.25 && a.positions[2] == -0.25;
    osdm_mesh_arrays_free(&a);
    setlocale(LC_NUMERIC, "C");
    assert_true(ok);
}

/* ---- files ----------------------------------------------------------------- */

static void file_errors(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    assert_int_equal(osdm_read_obj("/nonexistent/dir/mesh.obj", NULL, &a, &err), OSDM_ERR_IO);
    assert_contains(err.message, "/nonexistent/dir/mesh.obj");
    assert_contains(err.message, "No such file");
    assert_null(a.positions);
    assert_int_equal(osdm_read_off("/nonexistent/mesh.off", NULL, &a, &err), OSDM_ERR_IO);
    /* a directory */
    assert_int_equal(osdm_read_off(g_tmpdir, NULL, &a, &err), OSDM_ERR_IO);
    assert_contains(err.message, g_tmpdir);
    assert_contains(err.message, "directory");
    assert_int_equal(osdm_read_obj(OSDM_TEST_DATA, NULL, &a, &err), OSDM_ERR_IO);
    assert_int_equal(osdm_read_obj(NULL, NULL, &a, &err), OSDM_ERR_INVALID_ARGUMENT);
    /* permission denied (not testable as root, who may read anything) */
    char path[400];
    snprintf(path, sizeof path, "%s/secret.obj", g_tmpdir);
    write_file(path, "v 0 0 0\n", 8);
    assert_int_equal(chmod(path, 0), 0);
    FILE *probe = fopen(path, "rb");
    if (probe) {
        fclose(probe);
    } else {
        assert_int_equal(osdm_read_obj(path, NULL, &a, &err), OSDM_ERR_IO);
        assert_contains(err.message, "ermission denied");
    }
    /* empty file */
    snprintf(path, sizeof path, "%s/empty.off", g_tmpdir);
    write_file(path, "", 0);
    assert_int_equal(osdm_read_off(path, NULL, &a, &err), OSDM_ERR_EMPTY_MESH);
    assert_contains(err.message, "empty.off: ");
    assert_int_equal(osdm_read_obj(path, NULL, &a, &err), OSDM_ERR_EMPTY_MESH);
    /* messages name the file, not the directory */
    snprintf(path, sizeof path, "%s/bunny.off", g_tmpdir);
    const char *bunny = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
    write_file(path, bunny, strlen(bunny));
    assert_int_equal(osdm_read_off(path, NULL, &a, &err), OSDM_ERR_INDEX_RANGE);
    assert_int_equal(strncmp(err.message, "bunny.off: line 6: face 0", 25), 0);
}

static void data_files(void **state)
{
    (void)state;
    osdm_mesh_arrays a;
    osdm_error err;
    assert_int_equal(osdm_read_obj(OSDM_TEST_DATA "/cube_quads.obj", NULL, &a, &err), OSDM_OK);
    assert_int_equal(a.num_vertices, 8);
    static const int sizes[] = {4, 4, 4, 4, 4, 4};
    static const int fv[] = {0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7};
    assert_faces(&a, 6, sizes, fv);
    assert_true(a.positions[3 * 6 + 0] == 1 && a.positions[3 * 6 + 1] == 1 && a.positions[3 * 6 + 2] == 1);
    osdm_mesh_arrays_free(&a);

    assert_int_equal(osdm_read_off(OSDM_TEST_DATA "/tetra_coff.off", NULL, &a, &err), OSDM_OK);
    assert_int_equal(a.num_vertices, 4);
    static const int tsizes[] = {3, 3, 3, 3};
    static const int tfv[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    assert_faces(&a, 4, tsizes, tfv);
    assert_true(a.positions[11] == 1.0);
    osdm_mesh_arrays_free(&a);
}

static void shared_meshes(void **state)
{
    (void)state;
    static const struct {
        const char *file;
        int v, f;
    } meshes[] = {
        {"spot.obj", 2930, 5856},        {"bunny.off", 3485, 6966},       {"torus.off", 1200, 2400},
        {"knot.obj", 1440, 2880},        {"rocker_arm.off", 800, 1600},   {"eight.off", 766, 1536},
        {"3holes.off", 3596, 7200},      {"fertility.off", 4494, 9000},   {"eight.hole.off", 765, 1530},
        {"face.off", 1180, 2000},        {"decimated-knight.off", 502, 1000},
        /* refused later by validation, not by the reader */
        {"bad/moebius.obj", 280, 224},   {"bad/hourglass_ico.obj", 23, 40}, {"bad/cow-pinched.obj", 2903, 5804},
    };
    for (size_t i = 0; i < sizeof meshes / sizeof meshes[0]; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/%s", OSDM_SHARED_MESHES, meshes[i].file);
        size_t n = strlen(path);
        int is_off = n > 4 && strcmp(path + n - 4, ".off") == 0;
        osdm_mesh_arrays a;
        osdm_error err;
        osdm_status st = is_off ? osdm_read_off(path, NULL, &a, &err) : osdm_read_obj(path, NULL, &a, &err);
        if (st != OSDM_OK) fail_msg("%s: %s", meshes[i].file, err.message);
        assert_int_equal(a.num_vertices, meshes[i].v);
        assert_int_equal(a.num_faces, meshes[i].f);
        assert_sane(&a);
        int want = strcmp(meshes[i].file, "bad/moebius.obj") == 0 ? 4 : 3;
        for (int f = 0; f < a.num_faces; f++) assert_int_equal(a.face_sizes[f], want);
        for (int k = 0; k < 3 * a.num_vertices; k++) assert_true(isfinite(a.positions[k]));
        osdm_mesh_arrays_free(&a);
    }
    /* spot-check values: first vertex and face of bunny.off */
    osdm_mesh_arrays a;
    osdm_error err;
    assert_int_equal(osdm_read_off(OSDM_SHARED_MESHES "/bunny.off", NULL, &a, &err), OSDM_OK);
    assert_true(a.positions[0] == -0.0260146 && a.positions[1] == 0.112578 && a.positions[2] == 0.0363871);
    osdm_mesh_arrays_free(&a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(obj_triangles),
        cmocka_unit_test(obj_corner_forms),
        cmocka_unit_test(obj_negative_indices),
        cmocka_unit_test(obj_polygons),
        cmocka_unit_test(obj_crlf_comments_ignored_statements),
        cmocka_unit_test(obj_index_zero),
        cmocka_unit_test(obj_index_out_of_range),
        cmocka_unit_test(obj_face_size),
        cmocka_unit_test(obj_malformed),
        cmocka_unit_test(obj_numbers),
        cmocka_unit_test(obj_empty),
        cmocka_unit_test(obj_limits),
        cmocka_unit_test(off_basic),
        cmocka_unit_test(off_variants),
        cmocka_unit_test(off_truncated),
        cmocka_unit_test(off_huge_counts),
        cmocka_unit_test(off_bad_counts_and_headers),
        cmocka_unit_test(off_face_errors),
        cmocka_unit_test(garbage_bytes),
        cmocka_unit_test(mutated_files),
        cmocka_unit_test(locale_independent),
        cmocka_unit_test(file_errors),
        cmocka_unit_test(data_files),
        cmocka_unit_test(shared_meshes),
    };
    return cmocka_run_group_tests(tests, setup_tmpdir, teardown_tmpdir);
}
