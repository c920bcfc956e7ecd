/* test_spline_io.c: saved splines (osdm_spline_io.h). Round trips on data/torus.off
 * and data/eight.off give the same mesh, control stencils, patches, figures and
 * bit-identical osdm_spline_evaluate / _evaluate_basis results at random points, and
 * saving the loaded spline gives the same bytes; every truncation in a sampled set
 * of lengths and single-byte flips at many offsets (every header byte, every section
 * header, spread over the payload) are refused with a one-line message; wrong magic,
 * version, byte order and type sizes give the documented statuses and messages;
 * corruption behind a recomputed checksum is caught by validation; limits; files. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "osdm/osdm_spline_io.h"
#include "spline_testutil.h"

#define DATA_DIR OSDM_TEST_DATA "/../../data/"

typedef struct saved_case {
    osdm_mesh *m;
    osdm_spline *s;
    void *buf;
    size_t size;
} saved_case;

static saved_case torus, eight;

static osdm_mesh *load_off(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s%s", DATA_DIR, name);
    osdm_mesh_arrays a;
    osdm_error err = {OSDM_OK, ""};
    if (osdm_read_off(path, NULL, &a, &err)) {
        fprintf(stderr, "%s: %s\n", path, err.message);
        return NULL;
    }
    osdm_mesh_desc d = {a.num_vertices, a.positions, a.num_faces, a.face_sizes, a.face_vertices};
    osdm_mesh *m = NULL;
    if (osdm_mesh_create(&d, &m, &err)) fprintf(stderr, "%s: %s\n", path, err.message);
    osdm_mesh_arrays_free(&a);
    return m;
}

static int make_case(saved_case *c, const char *name)
{
    memset(c, 0, sizeof *c);
    osdm_error err = {OSDM_OK, ""};
    if (!(c->m = load_off(name))) return -1;
    if (osdm_spline_create(c->m, NULL, &c->s, &err) || osdm_spline_save(c->s, &c->buf, &c->size, &err)) {
        fprintf(stderr, "%s: %s\n", name, err.message);
        return -1;
    }
    return 0;
}

static void free_case(saved_case *c)
{
    osdm_spline_buffer_free(c->buf);
    osdm_spline_destroy(c->s);
    osdm_mesh_destroy(c->m);
    memset(c, 0, sizeof *c);
}

static int setup(void **state)
{
    (void)state;
    return make_case(&torus, "torus.off") || make_case(&eight, "eight.off") ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    free_case(&torus);
    free_case(&eight);
    return 0;
}

static void assert_one_line(const osdm_error *err)
{
    assert_true(err->message[0] != '\0');
    assert_null(strchr(err->message, '\n'));
}

/* ---- round trips ---------------------------------------------------------- */

/* base: the control data's base positions (the mesh's own when it has them). */
static void compare_splines(const saved_case *c, const osdm_spline *l, const double *base)
{
    const osdm_spline *s = c->s;
    const osdm_mesh *m = c->m, *lm = osdm_spline_base_mesh(l);
    assert_non_null(lm);
    assert_ptr_not_equal(lm, m);
    assert_ptr_equal(osdm_spline_base_mesh(s), m);
    /* the mesh */
    const int nv = osdm_mesh_num_vertices(m), nf = osdm_mesh_num_triangles(m);
    assert_int_equal(osdm_mesh_num_vertices(lm), nv);
    assert_int_equal(osdm_mesh_num_triangles(lm), nf);
    assert_int_equal(osdm_mesh_num_edges(lm), osdm_mesh_num_edges(m));
    assert_int_equal(osdm_mesh_num_input_faces(lm), osdm_mesh_num_input_faces(m));
    assert_int_equal(osdm_mesh_num_reoriented_faces(lm), osdm_mesh_num_reoriented_faces(m));
    assert_int_equal(osdm_mesh_num_components(lm), osdm_mesh_num_components(m));
    if (osdm_mesh_positions(m))
        assert_memory_equal(osdm_mesh_positions(lm), osdm_mesh_positions(m), sizeof(double) * 3 * (size_t)nv);
    else
        assert_null(osdm_mesh_positions(lm));
    assert_int_equal(osdm_mesh_num_used_vertices(lm), osdm_mesh_num_used_vertices(m));
    for (int i = 0; i < osdm_mesh_num_components(m); ++i) {
        osdm_component_info a = osdm_mesh_component(m, i), b = osdm_mesh_component(lm, i);
        assert_memory_equal(&a, &b, sizeof a);
    }
    assert_memory_equal(osdm_mesh_triangles(lm), osdm_mesh_triangles(m), sizeof(int) * 3 * (size_t)nf);
    assert_memory_equal(osdm_mesh_triangle_faces(lm), osdm_mesh_triangle_faces(m), sizeof(int) * (size_t)nf);
    /* control stencils */
    const int ncp = osdm_spline_num_control_points(s);
    assert_int_equal(osdm_spline_num_control_points(l), ncp);
    assert_int_equal(osdm_spline_degree(l), osdm_spline_degree(s));
    const int *o1, *i1, *o2, *i2;
    const double *w1, *w2;
    osdm_spline_control_stencils(s, &o1, &i1, &w1);
    osdm_spline_control_stencils(l, &o2, &i2, &w2);
    assert_memory_equal(o1, o2, sizeof(int) * ((size_t)ncp + 1));
    assert_memory_equal(i1, i2, sizeof(int) * (size_t)o1[ncp]);
    assert_memory_equal(w1, w2, sizeof(double) * (size_t)o1[ncp]);
    /* patches, singular points, figures */
    assert_int_equal(osdm_spline_num_patches(l), osdm_spline_num_patches(s));
    assert_int_equal(osdm_spline_max_patch_size(l), osdm_spline_max_patch_size(s));
    for (int f = 0; f < nf; ++f) {
        const int *c1, *c2;
        int n1 = osdm_spline_patch_vertices(s, f, &c1), n2 = osdm_spline_patch_vertices(l, f, &c2);
        assert_int_equal(n1, n2);
        if (n1) assert_memory_equal(c1, c2, sizeof(int) * (size_t)n1);
        assert_int_equal(osdm_spline_patch_type(l, f), osdm_spline_patch_type(s, f));
    }
    assert_int_equal(osdm_spline_num_singular_points(l), osdm_spline_num_singular_points(s));
    for (int i = 0; i < osdm_spline_num_singular_points(s); ++i) {
        osdm_spline_singular_point a = osdm_spline_singular_point_at(s, i), b = osdm_spline_singular_point_at(l, i);
        assert_memory_equal(&a, &b, sizeof a);
    }
    osdm_spline_info a, b;
    osdm_spline_get_info(s, &a);
    osdm_spline_get_info(l, &b);
    a.seconds_homology = a.seconds_conformal = a.seconds_atlas = a.seconds_knots = a.seconds_control_net =
        a.seconds_patches = 0;
    b.seconds_patches = 0;
    assert_memory_equal(&a, &b, sizeof a);
    /* evaluation at random points, all derivatives, bit for bit */
    double *ctrl1 = malloc(sizeof(double) * 3 * (size_t)ncp), *ctrl2 = malloc(sizeof(double) * 3 * (size_t)ncp);
    osdm_error err = {OSDM_OK, ""};
    if (!base) base = osdm_mesh_positions(m);
    assert_int_equal(osdm_spline_control_values(s, base, 3, ctrl1, &err), OSDM_OK);
    assert_int_equal(osdm_spline_control_values(l, osdm_mesh_positions(lm) ? osdm_mesh_positions(lm) : base, 3,
                                                 ctrl2, &err),
                     OSDM_OK);
    assert_memory_equal(ctrl1, ctrl2, sizeof(double) * 3 * (size_t)ncp);
    enum { NP = 3000 };
    int *faces = malloc(sizeof(int) * NP);
    double *uv = malloc(sizeof(double) * 2 * NP), *r1 = malloc(sizeof(double) * 18 * NP),
           *r2 = malloc(sizeof(double) * 18 * NP);
    st_rng rng = {0x9e3779b97f4a7c15ull ^ (uint64_t)nf};
    for (int i = 0; i < NP; ++i) {
        faces[i] = st_rndi(&rng, nf);
        st_rnd_uv(&rng, i % 7 == 0 ? 0 : 0.01, &uv[2 * i], &uv[2 * i + 1]);
    }
    const size_t n3 = 3 * (size_t)NP;
    osdm_eval_output e1 = {r1, r1 + n3, r1 + 2 * n3, r1 + 3 * n3, r1 + 4 * n3, r1 + 5 * n3};
    osdm_eval_output e2 = {r2, r2 + n3, r2 + 2 * n3, r2 + 3 * n3, r2 + 4 * n3, r2 + 5 * n3};
    osdm_status st1 = osdm_spline_evaluate(s, NP, faces, uv, ctrl1, 3, &e1, 0, &err);
    osdm_status st2 = osdm_spline_evaluate(l, NP, faces, uv, ctrl2, 3, &e2, 0, &err);
    assert_int_equal(st1, st2);
    assert_memory_equal(r1, r2, sizeof(double) * 18 * NP);
    /* basis weights of a few faces */
    const int mx = osdm_spline_max_patch_size(s);
    double *b1 = malloc(sizeof(double) * 6 * (size_t)mx), *b2 = malloc(sizeof(double) * 6 * (size_t)mx);
    for (int i = 0; i < 50; ++i) {
        int f = faces[i];
        if (!osdm_spline_face_evaluable(s, f)) continue;
        int k = osdm_spline_patch_vertices(s, f, NULL);
        double u = uv[2 * i], v = uv[2 * i + 1];
        assert_int_equal(osdm_spline_evaluate_basis(s, f, u, v, b1, b1 + k, b1 + 2 * k, b1 + 3 * k, b1 + 4 * k,
                                                    b1 + 5 * k, NULL, &err),
                         OSDM_OK);
        assert_int_equal(osdm_spline_evaluate_basis(l, f, u, v, b2, b2 + k, b2 + 2 * k, b2 + 3 * k, b2 + 4 * k,
                                                    b2 + 5 * k, NULL, &err),
                         OSDM_OK);
        assert_memory_equal(b1, b2, sizeof(double) * 6 * (size_t)k);
    }
    free(b1);
    free(b2);
    free(faces);
    free(uv);
    free(r1);
    free(r2);
    free(ctrl1);
    free(ctrl2);
}

static void round_trip(const saved_case *c, int threads, const double *base)
{
    osdm_spline *l = NULL;
    osdm_error err = {OSDM_OK, ""};
    osdm_spline_load_options lo = {threads, NULL};
    osdm_status st = osdm_spline_load_ex(c->buf, c->size, &lo, &l, &err);
    if (st) fail_msg("load: %s", err.message);
    compare_splines(c, l, base);
    /* saving the loaded spline gives the same bytes */
    void *buf2;
    size_t size2;
    assert_int_equal(osdm_spline_save(l, &buf2, &size2, &err), OSDM_OK);
    assert_int_equal(size2, c->size);
    assert_memory_equal(buf2, c->buf, c->size);
    osdm_spline_buffer_free(buf2);
    osdm_spline_destroy(l);
}

static void test_round_trip_torus(void **state)
{
    (void)state;
    round_trip(&torus, 1, NULL);
}

static void test_round_trip_eight(void **state)
{
    (void)state;
    round_trip(&eight, 0, NULL);
}

/* A quad torus with some quads given reversed (fan-triangulated, re-oriented) next to an
 * octahedron the atlas does not cover, with and without positions. */
static void test_round_trip_polygons(void **state)
{
    (void)state;
    enum { NU = 12, NV = 6, NQ = NU * NV, NVT = NQ + 6 };
    double pos[3 * NVT];
    int sizes[NQ + 8], fv[4 * NQ + 24], k = 0;
    for (int i = 0; i < NU; ++i)
        for (int j = 0; j < NV; ++j) {
            double a = 2 * 3.14159265358979323846 * i / NU, b = 2 * 3.14159265358979323846 * j / NV, *p = pos + 3 * (i * NV + j);
            p[0] = (2 + 0.7 * cos(b)) * cos(a);
            p[1] = (2 + 0.7 * cos(b)) * sin(a);
            p[2] = 0.7 * sin(b);
            int A = i * NV + j, B = (i + 1) % NU * NV + j, C = (i + 1) % NU * NV + (j + 1) % NV,
                D = i * NV + (j + 1) % NV, q = i * NV + j;
            sizes[q] = 4;
            int quad[4] = {A, B, C, D}, rev[4] = {A, D, C, B};
            memcpy(fv + k, q % 5 == 0 ? rev : quad, sizeof quad);
            k += 4;
        }
    static const double op[18] = {11, 0, 0, 9, 0, 0, 10, 1, 0, 10, -1, 0, 10, 0, 1, 10, 0, -1};
    static const int ot[24] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    memcpy(pos + 3 * NQ, op, sizeof op);
    for (int t = 0; t < 8; ++t) {
        sizes[NQ + t] = 3;
        for (int c = 0; c < 3; ++c) fv[k++] = NQ + ot[3 * t + c];
    }
    for (int with_pos = 1; with_pos >= 0; --with_pos) {
        saved_case c;
        memset(&c, 0, sizeof c);
        osdm_mesh_desc d = {NVT, with_pos ? pos : NULL, NQ + 8, sizes, fv};
        osdm_error err = {OSDM_OK, ""};
        if (osdm_mesh_create(&d, &c.m, &err)) fail_msg("mesh: %s", err.message);
        assert_true(osdm_mesh_num_reoriented_faces(c.m) > 0);
        assert_int_equal(osdm_mesh_num_input_faces(c.m), NQ + 8);
        osdm_spline_options o;
        osdm_spline_options_default(&o);
        o.degree = 2;
        o.chart_faces = 40;
        o.atlas = OSDM_ATLAS_HOLOMORPHIC; /* (saving the cone-metric atlas is not supported yet) */
        if (osdm_spline_create(c.m, &o, &c.s, &err)) fail_msg("spline: %s", err.message);
        assert_int_equal(osdm_spline_save(c.s, &c.buf, &c.size, &err), OSDM_OK);
        round_trip(&c, 0, pos);
        free_case(&c);
    }
}

/* ---- refusals --------------------------------------------------------------- */

static osdm_status try_load(const void *buf, size_t size, osdm_error *err)
{
    osdm_spline *l = (osdm_spline *)(uintptr_t)1;
    osdm_status st = osdm_spline_load(buf, size, &l, err);
    if (st == OSDM_OK) {
        osdm_spline_destroy(l);
        return OSDM_OK;
    }
    assert_null(l);
    assert_int_equal(err->status, st);
    assert_one_line(err);
    return st;
}

/* Offsets of the six section headers. */
static int section_offsets(const unsigned char *p, size_t size, size_t off[6])
{
    size_t at = OSDM_SPLINE_HEADER_SIZE;
    for (int i = 0; i < 6; ++i) {
        if (at + 16 > size) return -1;
        off[i] = at;
        uint64_t n;
        memcpy(&n, p + at + 8, 8);
        at += 16 + (size_t)n;
    }
    return at == size ? 0 : -1;
}

static void test_truncated(void **state)
{
    (void)state;
    const saved_case *c = &torus;
    unsigned char *cut = malloc(c->size);
    size_t off[6];
    assert_int_equal(section_offsets(c->buf, c->size, off), 0);
    size_t lens[600];
    int n = 0;
    for (size_t k = 0; k <= 2 * OSDM_SPLINE_HEADER_SIZE; ++k) lens[n++] = k;
    for (int i = 0; i < 6; ++i)
        for (int d = -2; d <= 18; d += 4) lens[n++] = off[i] + (size_t)d;
    for (int i = 1; i < 300; ++i) lens[n++] = c->size * (size_t)i / 300;
    lens[n++] = c->size - 1;
    osdm_error err;
    for (int i = 0; i < n; ++i) {
        size_t len = lens[i];
        if (len >= c->size) continue;
        memcpy(cut, c->buf, len);
        osdm_status st = try_load(len ? cut : NULL, len, &err);
        if (st != OSDM_ERR_PARSE) fail_msg("truncated to %zu bytes: status %d (%s)", len, (int)st, err.message);
        if (len > 0 && !strstr(err.message, "truncated")) fail_msg("truncated to %zu bytes: '%s'", len, err.message);
    }
    /* too long is refused as well */
    unsigned char *longer = malloc(c->size + 8);
    memcpy(longer, c->buf, c->size);
    memset(longer + c->size, 0, 8);
    assert_int_equal(try_load(longer, c->size + 8, &err), OSDM_ERR_PARSE);
    assert_non_null(strstr(err.message, "after its end"));
    free(longer);
    free(cut);
}

static void test_flipped_bytes(void **state)
{
    (void)state;
    const saved_case *c = &torus;
    unsigned char *p = malloc(c->size);
    memcpy(p, c->buf, c->size);
    size_t off[6];
    assert_int_equal(section_offsets(c->buf, c->size, off), 0);
    size_t at[700];
    int n = 0;
    for (size_t k = 0; k < OSDM_SPLINE_HEADER_SIZE; ++k) at[n++] = k;
    for (int i = 0; i < 6; ++i)
        for (size_t k = 0; k < 16; ++k) at[n++] = off[i] + k;
    st_rng rng = {12345};
    for (int i = 0; i < 400; ++i) at[n++] = OSDM_SPLINE_HEADER_SIZE + (size_t)(st_rnd(&rng) * (double)(c->size - 64));
    at[n++] = c->size - 1;
    osdm_error err;
    int checksum = 0;
    for (int i = 0; i < n; ++i) {
        const unsigned char mask = (unsigned char)(i % 3 == 0 ? 0x01 : (i % 3 == 1 ? 0x80 : 0xff));
        p[at[i]] ^= mask;
        osdm_status st = try_load(p, c->size, &err);
        p[at[i]] ^= mask;
        if (st == OSDM_OK) fail_msg("byte %zu flipped (0x%02x) was accepted", at[i], mask);
        if (at[i] >= OSDM_SPLINE_HEADER_SIZE) assert_int_equal(st, OSDM_ERR_CHECKSUM);
        checksum += st == OSDM_ERR_CHECKSUM;
    }
    assert_true(checksum > 400);
    assert_memory_equal(p, c->buf, c->size);
    free(p);
}

static void test_magic_and_version(void **state)
{
    (void)state;
    const saved_case *c = &torus;
    unsigned char *p = malloc(c->size);
    osdm_error err;
    /* wrong magic */
    memcpy(p, c->buf, c->size);
    p[0] = 'X';
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_PARSE);
    assert_string_equal(err.message, "not a saved spline (no OSDM-SPL magic)");
    assert_false(osdm_spline_is_saved(p, c->size));
    assert_true(osdm_spline_is_saved(c->buf, c->size));
    assert_int_equal(try_load("OFF\n3 1 0\n", 10, &err), OSDM_ERR_PARSE);
    assert_string_equal(err.message, "not a saved spline (no OSDM-SPL magic)");
    /* wrong version */
    memcpy(p, c->buf, c->size);
    uint32_t v = 2;
    memcpy(p + 8, &v, 4);
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_VERSION);
    assert_string_equal(err.message, "saved spline of format version 2: this build reads version 1");
    /* the other byte order */
    memcpy(p, c->buf, c->size);
    for (int k = 0; k < 2; ++k) {
        unsigned char *f = p + 8 + 4 * k, t;
        t = f[0], f[0] = f[3], f[3] = t;
        t = f[1], f[1] = f[2], f[2] = t;
    }
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_VERSION);
    assert_non_null(strstr(err.message, "other byte order (format version 1)"));
    /* other type sizes */
    memcpy(p, c->buf, c->size);
    p[16] = 8;
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_VERSION);
    assert_non_null(strstr(err.message, "other type sizes"));
    /* checksum */
    memcpy(p, c->buf, c->size);
    p[48] ^= 1;
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_CHECKSUM);
    assert_non_null(strstr(err.message, "saved spline corrupted: checksum"));
    assert_string_equal(osdm_status_name(OSDM_ERR_CHECKSUM), "checksum");
    assert_string_equal(osdm_status_name(OSDM_ERR_VERSION), "version");
    assert_int_equal(osdm_status_class(OSDM_ERR_CHECKSUM), 2);
    free(p);
}

static uint64_t fnv(const unsigned char *p, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

static void reseal(unsigned char *p, size_t size)
{
    uint64_t payload = size - OSDM_SPLINE_HEADER_SIZE, h = fnv(p + OSDM_SPLINE_HEADER_SIZE, payload);
    memcpy(p + 32, &payload, 8);
    memcpy(p + 48, &h, 8);
}

/* Corruption that keeps the checksum right (a forged file) is caught by validation. */
static void test_validation(void **state)
{
    (void)state;
    const saved_case *c = &torus;
    unsigned char *p = malloc(c->size);
    size_t off[6];
    assert_int_equal(section_offsets(c->buf, c->size, off), 0);
    osdm_error err;
    const int nv = osdm_mesh_num_vertices(c->m), nf = osdm_mesh_num_triangles(c->m);
    const int ncp = osdm_spline_num_control_points(c->s);
    struct {
        size_t at;   /* byte offset of an int32 to overwrite */
        int value;
        const char *msg;
    } cases[] = {
        {off[0] + 16, 9, "degree 9"},                          /* OPTS degree */
        {off[1] + 16, nv + 1, "section MESH has"},             /* MESH vertex count: sizes no longer agree */
        {off[1] + 16 + 4, -5, "mesh counts"},                  /* negative triangle count */
        {off[1] + 16 + 24 + 24 * (size_t)nv, nv, "its mesh is invalid"}, /* a triangle index out of range */
        {off[1] + 16 + 24 + 24 * (size_t)nv + 4, osdm_mesh_triangles(c->m)[2], "its mesh is invalid"}, /* degenerate */
        {off[1] + 16 + 24 + 24 * (size_t)nv + 12 * (size_t)nf + 4, 5, "input face of triangle 1"},
        {off[2] + 16 + 8, nv + 1, "form counts"},              /* FORM nsing */
        {off[3] + 16, 2, "atlas flags"},                       /* ATLS translation_only */
        {off[4] + 16, 2, "knot figures"},                      /* KNOT degree */
        {off[5] + 16 + 4, ncp + 1, "control net counts"},      /* CNET ncp */
        {off[5] + 16 + 24 + 4, 7, "key of control point 0"},   /* key 0's id */
        {off[5] + 16 + 24 + 20 * (size_t)ncp + 4 * ((size_t)ncp + 1), nv, "control stencil index 0"},
        {off[5] + 16 + 24 + 20 * (size_t)ncp + 4, 7, "control stencil offsets"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        memcpy(p, c->buf, c->size);
        memcpy(p + cases[i].at, &cases[i].value, 4);
        reseal(p, c->size);
        osdm_status st = try_load(p, c->size, &err);
        if (st != OSDM_ERR_PARSE || !strstr(err.message, "saved spline corrupted: ") ||
            !strstr(err.message, cases[i].msg))
            fail_msg("case %zu: status %d, '%s' (expected '%s')", i, (int)st, err.message, cases[i].msg);
    }
    /* a non-finite stencil weight */
    memcpy(p, c->buf, c->size);
    double nan = NAN;
    const int *so;
    osdm_spline_control_stencils(c->s, &so, NULL, NULL);
    memcpy(p + off[5] + 16 + 24 + 24 * (size_t)ncp + 4 + 4 * (size_t)so[ncp] + 8 * 5, &nan, 8); /* weight 5 */
    reseal(p, c->size);
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_PARSE);
    assert_non_null(strstr(err.message, "control stencil weights are not finite"));
    /* sections in another order */
    memcpy(p, c->buf, c->size);
    memcpy(p + off[0], "OPTZ", 4);
    reseal(p, c->size);
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_PARSE);
    assert_non_null(strstr(err.message, "section OPTS expected"));
    /* limits, before anything of the mesh's size is allocated */
    osdm_read_limits lim = {nv - 1, 0};
    osdm_spline_load_options lo = {1, &lim};
    osdm_spline *l = NULL;
    assert_int_equal(osdm_spline_load_ex(c->buf, c->size, &lo, &l, &err), OSDM_ERR_LIMIT);
    assert_null(l);
    /* arguments */
    assert_int_equal(osdm_spline_load(c->buf, c->size, NULL, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_int_equal(osdm_spline_load(NULL, 100, &l, &err), OSDM_ERR_INVALID_ARGUMENT);
    void *b;
    size_t n;
    assert_int_equal(osdm_spline_save(NULL, &b, &n, &err), OSDM_ERR_INVALID_ARGUMENT);
    free(p);
}

static void test_files(void **state)
{
    (void)state;
    char path[1024], mesh[1024];
    snprintf(path, sizeof path, "%s/test_spline_io.osdm", OSDM_BINARY_DIR);
    snprintf(mesh, sizeof mesh, "%storus.off", DATA_DIR);
    osdm_error err;
    assert_int_equal(osdm_spline_save_file(torus.s, path, &err), OSDM_OK);
    assert_true(osdm_spline_file_is_saved(path));
    assert_false(osdm_spline_file_is_saved(mesh));
    assert_false(osdm_spline_file_is_saved("/nonexistent/x.osdm"));
    /* the file holds exactly the saved bytes */
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    unsigned char *p = malloc(torus.size + 1);
    assert_int_equal(fread(p, 1, torus.size + 1, f), torus.size);
    fclose(f);
    assert_memory_equal(p, torus.buf, torus.size);
    free(p);
    /* a mesh is not a saved spline; a missing file is an I/O error; messages name the file */
    osdm_spline *l = NULL;
    assert_int_equal(osdm_spline_load_file(mesh, &l, &err), OSDM_ERR_PARSE);
    assert_non_null(strstr(err.message, "torus.off: not a saved spline"));
    assert_int_equal(osdm_spline_load_file("/nonexistent/x.osdm", &l, &err), OSDM_ERR_IO);
    assert_non_null(strstr(err.message, "/nonexistent/x.osdm"));
    assert_int_equal(osdm_spline_save_file(torus.s, "/nonexistent/x.osdm", &err), OSDM_ERR_IO);
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_torus), cmocka_unit_test(test_round_trip_eight),
        cmocka_unit_test(test_round_trip_polygons),
        cmocka_unit_test(test_truncated),        cmocka_unit_test(test_flipped_bytes),
        cmocka_unit_test(test_magic_and_version), cmocka_unit_test(test_validation),
        cmocka_unit_test(test_files),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
