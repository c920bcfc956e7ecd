/* test_knots.c: knot clouds on the holomorphic atlas: validity of every Delta
 * triangle, chart independence (a vertex's knots seen from two faces differ by the
 * transition between them), and no thin knot triangles; the clouds bit-identical for
 * 1, 2 and 4 threads and to a plain sequential implementation of the rotation sweeps
 * (knots.h); fraction overrides checked; invalid (reversed) knots reported by the
 * validity check and making the faces around them not evaluable. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "controlnet.h"
#include "dms.h"
#include "knots.h"
#include "patch.h"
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

/* ---- the rotation sweeps as knots.h specifies them, plainly (the library's were
 * these loops before they were made fast and parallel: the clouds must be the same) */

#define REF_PI 3.14159265358979323846

static void ref_set_cloud(osdm_knots *k, int v, double phi)
{
    const int n = k->degree, slots = n % 2 ? n : n + 1;
    for (int j = 1; j <= n; ++j) {
        double th = phi + 2 * REF_PI * (j - 1) / slots;
        k->offset[2 * ((size_t)v * n + j - 1)] = k->rho[v] * cos(th);
        k->offset[2 * ((size_t)v * n + j - 1) + 1] = k->rho[v] * sin(th);
    }
}

static double ref_face_thinness(const double *kn, int n, int own, double rho)
{
    const int nk = 3 * (n + 1);
    double best = INFINITY;
    for (int i = 0; i < nk; ++i)
        for (int j = i + 1; j < nk; ++j)
            for (int l = j + 1; l < nk; ++l) {
                int touches = 0;
                const int idx[3] = {i, j, l};
                for (int q = 0; q < 3; ++q)
                    if (idx[q] / (n + 1) == own && idx[q] % (n + 1) != 0) touches = 1;
                if (!touches) continue;
                const double *p = kn + 2 * i, *q = kn + 2 * j, *r = kn + 2 * l;
                double ax = q[0] - p[0], ay = q[1] - p[1], bx = r[0] - p[0], by = r[1] - p[1];
                double cx = r[0] - q[0], cy = r[1] - q[1];
                double a2 = fabs(ax * by - ay * bx);
                double lmax = sqrt(fmax(ax * ax + ay * ay, fmax(bx * bx + by * by, cx * cx + cy * cy)));
                double h = lmax > 0 ? a2 / lmax : 0;
                if (h < best) best = h;
            }
    return best / rho;
}

/* Starting from k's radii: the initial clouds, then two sweeps in vertex order, each
 * vertex taking the first of 16 rotations with the largest thinnest knot triangle. */
static void ref_spread(const osdm_mesh *m, const osdm_atlas *a, osdm_knots *k)
{
    const int n = k->degree, ncand = 16;
    osdm_rigid2 id = osdm_rigid2_identity();
    double kn[6 * (OSDM_DMS_MAX_DEGREE + 1)];
    for (int v = 0; v < m->nv; ++v) ref_set_cloud(k, v, 2 * REF_PI * fmod(0.7548776662466927 * (double)(v + 1), 1.0));
    for (int sweep = 0; sweep < 2; ++sweep)
        for (int v = 0; v < m->nv; ++v) {
            int h0 = m->vert_he[v];
            if (h0 < 0 || !a->in_domain[h0 / 3] || !(k->rho[v] > 0)) continue;
            double best_score = -1, best_phi = 0;
            for (int c = 0; c < ncand; ++c) {
                double phi = 2 * REF_PI * c / (ncand * (n % 2 ? n : n + 1));
                ref_set_cloud(k, v, phi);
                double score = INFINITY;
                int h = h0;
                do {
                    int t = h / 3, own = h % 3;
                    for (int q = 0; q < 3; ++q) osdm_knots_of_vertex(m, a, k, 3 * t + q, &id, kn + 2 * (n + 1) * q);
                    double sc = ref_face_thinness(kn, n, own, k->rho[v]);
                    if (sc < score) score = sc;
                    h = osdm_he_rotate_ccw(m, h);
                } while (h >= 0 && h != h0);
                if (score > best_score) {
                    best_score = score;
                    best_phi = phi;
                }
            }
            ref_set_cloud(k, v, best_phi);
        }
}

typedef struct pipeline {
    osdm_mesh *m;
    osdm_homology hb;
    osdm_holomorphic h;
    osdm_atlas a;
} pipeline;

static void pipeline_build(pipeline *p, osdm_mesh *m)
{
    osdm_error err = {0, ""};
    p->m = m;
    assert_int_equal(osdm_homology_compute(m, &p->hb, &err), OSDM_OK);
    assert_int_equal(osdm_holomorphic_compute(m, &p->hb, NULL, &p->h, &err), OSDM_OK);
    assert_int_equal(osdm_atlas_from_holomorphic(m, &p->h, &p->a, &err), OSDM_OK);
}

static void pipeline_free(pipeline *p)
{
    osdm_atlas_free(&p->a);
    osdm_holomorphic_free(&p->h);
    osdm_homology_free(&p->hb);
    osdm_mesh_destroy(p->m);
}

/* The clouds for 1, 2 and 4 threads, bit for bit, and against ref_spread. */
static void check_threads(const char *name, int degree)
{
    pipeline p;
    pipeline_build(&p, load(name));
    const osdm_mesh *m = p.m;
    osdm_error err = {0, ""};
    osdm_knots k[3];
    const int threads[3] = {1, 2, 4};
    for (int i = 0; i < 3; ++i)
        assert_int_equal(osdm_knots_create_threads(m, &p.a, degree, 0, NULL, threads[i], &k[i], &err), OSDM_OK);
    const size_t noff = 2 * (size_t)degree * m->nv;
    for (int i = 1; i < 3; ++i) {
        assert_memory_equal(k[i].offset, k[0].offset, noff * sizeof(double));
        assert_memory_equal(k[i].rho, k[0].rho, (size_t)m->nv * sizeof(double));
        assert_true(k[i].min_margin == k[0].min_margin);
        assert_int_equal(k[i].min_face, k[0].min_face);
        assert_int_equal(k[i].violations, k[0].violations);
    }
    /* the sequential specification, from the same radii */
    osdm_knots ref = k[0];
    ref.offset = malloc(noff * sizeof(double));
    assert_non_null(ref.offset);
    ref_spread(m, &p.a, &ref);
    size_t differ = 0;
    for (size_t i = 0; i < noff; ++i) differ += memcmp(&ref.offset[i], &k[0].offset[i], sizeof(double)) != 0;
    print_message("%-16s n=%d: clouds for 1, 2, 4 threads identical; %zu of %zu coordinates differ from the "
                  "sequential sweeps; %d wavefront levels for %d vertices\n",
                  name, degree, differ, noff, k[0].sweep_levels, m->nv);
    assert_int_equal(differ, 0);
    free(ref.offset);
    for (int i = 0; i < 3; ++i) osdm_knots_free(&k[i]);
    pipeline_free(&p);
}

/* eight.off and rocker_arm.off: levels of many vertices run in parallel; torus.off: its
 * vertex order chains every vertex to the previous one (one task per level). */
static void test_threads(void **s)
{
    (void)s;
    check_threads("eight.off", 3);
    check_threads("rocker_arm.off", 3);
    check_threads("torus.off", 2);
}

static void test_fraction_overrides(void **s)
{
    (void)s;
    test_mesh tor = tm_torus(12, 6, 2, 0.7);
    osdm_error err = {0, ""};
    pipeline p;
    pipeline_build(&p, tm_build(&tor, &err));
    const osdm_mesh *m = p.m;
    double *vf = calloc((size_t)m->nv, sizeof *vf);
    assert_non_null(vf);
    osdm_knots k, kd;
    assert_int_equal(osdm_knots_create(m, &p.a, 3, 0, NULL, &kd, &err), OSDM_OK);
    /* an override applies to its vertex alone; <= 0 means none */
    vf[5] = 0.1;
    vf[6] = -1;
    assert_int_equal(osdm_knots_create(m, &p.a, 3, 0, vf, &k, &err), OSDM_OK);
    assert_true(k.rho[5] * 2 == kd.rho[5]);
    for (int v = 0; v < m->nv; ++v)
        if (v != 5) assert_true(k.rho[v] == kd.rho[v]);
    osdm_knots_free(&k);
    /* overrides at or above 0.5, or NaN, are refused like the global fraction */
    const double bad[3] = {0.5, 0.95, NAN};
    for (int i = 0; i < 3; ++i) {
        vf[7] = bad[i];
        err.status = OSDM_OK;
        assert_int_equal(osdm_knots_create(m, &p.a, 3, 0, vf, &k, &err), OSDM_ERR_INVALID_ARGUMENT);
        print_message("override %g: %s\n", bad[i], err.message);
        assert_non_null(strstr(err.message, "of vertex 7 not below 0.5"));
        assert_null(k.offset);
    }
    assert_int_equal(osdm_knots_create(m, &p.a, 3, 0.5, NULL, &k, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "knot radius fraction 0.5 not below 0.5"));
    assert_int_equal(osdm_knots_create(m, &p.a, 9, 0, NULL, &k, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "degree 9 outside [1, 8]"));
    osdm_knots_free(&kd);
    free(vf);
    pipeline_free(&p);
    tm_free(&tor);
}

/* 1 if every Delta^t_beta of face t is positively oriented (what the patch table asks). */
static int face_knots_positive(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k, int t)
{
    const int n = k->degree;
    osdm_rigid2 id = osdm_rigid2_identity();
    double cl[3][2 * (OSDM_DMS_MAX_DEGREE + 1)];
    for (int c = 0; c < 3; ++c) osdm_knots_of_vertex(m, a, k, 3 * t + c, &id, cl[c]);
    for (int b0 = 0; b0 <= n; ++b0)
        for (int b1 = 0; b0 + b1 <= n; ++b1)
            for (int b2 = 0; b0 + b1 + b2 <= n; ++b2) {
                const double *p = cl[0] + 2 * b0, *q = cl[1] + 2 * b1, *r = cl[2] + 2 * b2;
                if (!((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]) > 0)) return 0;
            }
    return 1;
}

/* Invalid knots: one knot of a vertex moved across the opposite edge of a face (so
 * Delta^I_(1,0,0) is reversed). The validity check reports it (violations, a negative
 * margin, the face); the patch table makes exactly the faces whose ring holds a face
 * with such knots not evaluable, with the reason "degenerate knot triangles". */
static void test_invalid_knots(void **s)
{
    (void)s;
    test_mesh tor = tm_torus(12, 6, 2, 0.7);
    osdm_error err = {0, ""};
    pipeline p;
    pipeline_build(&p, tm_build(&tor, &err));
    const osdm_mesh *m = p.m;
    const osdm_atlas *a = &p.a;
    const int n = 3, t = 40, h = 3 * t;
    osdm_knots k;
    osdm_controlnet cn;
    assert_int_equal(osdm_knots_create(m, a, n, 0, NULL, &k, &err), OSDM_OK);
    assert_int_equal(k.violations, 0);
    assert_int_equal(osdm_controlnet_create(m, a, &k, &cn, &err), OSDM_OK);
    /* t_{v,1} of corner 0 of face t at v1 + v2 - v0 (face t's frame), beyond edge v1 v2 */
    const double *c = a->corner + 6 * t;
    const double X[2] = {c[2] + c[4] - c[0], c[3] + c[5] - c[1]};
    const double dx = X[0] - c[0], dy = X[1] - c[1], rc = k.rot[2 * h], rs = k.rot[2 * h + 1];
    const int v = m->tri[h];
    k.offset[2 * ((size_t)v * n)] = rc * dx + rs * dy; /* R^T (X - v0) */
    k.offset[2 * ((size_t)v * n) + 1] = -rs * dx + rc * dy;
    assert_int_equal(osdm_knots_validate(m, a, &k, &err), OSDM_OK);
    print_message("reversed knot of vertex %d: %d violations, min margin %.3f at face %d\n", v, k.violations,
                  k.min_margin, k.min_face);
    assert_true(k.violations > 0);
    assert_true(k.min_margin < -0.1);
    assert_true(!face_knots_positive(m, a, &k, t));

    osdm_patch_options po = {0, 1, 0, NULL, 0};
    osdm_patch_table pt;
    assert_int_equal(osdm_patch_table_create(m, a, &k, &cn, &po, &pt, &err), OSDM_OK);
    unsigned char *bad = calloc((size_t)m->nf, 1);
    assert_non_null(bad);
    int nbad = 0, nreason = 0;
    for (int f = 0; f < m->nf; ++f) nbad += bad[f] = (unsigned char)!face_knots_positive(m, a, &k, f);
    for (int f = 0; f < m->nf; ++f) {
        /* the ring of f: the faces sharing a vertex with it */
        int want = 0;
        for (int q = 0; q < 3 && !want; ++q) {
            int h0 = m->vert_he[m->tri[3 * f + q]], hh = h0;
            do {
                want |= bad[hh / 3];
                hh = osdm_he_rotate_ccw(m, hh);
            } while (hh >= 0 && hh != h0);
        }
        assert_int_equal(pt.reason[f], want ? OSDM_PATCH_INVALID_KNOTS : OSDM_PATCH_OK);
        assert_int_equal(pt.patch_of_face[f] < 0, want);
        nreason += want;
    }
    print_message("%d faces with reversed knot triangles, %d of %d faces not evaluable: %s\n", nbad, nreason, m->nf,
                  osdm_patch_reason_text(OSDM_PATCH_INVALID_KNOTS));
    assert_true(nbad > 0 && nreason > nbad && nreason < m->nf);
    assert_true(pt.reason[t] == OSDM_PATCH_INVALID_KNOTS);
    assert_non_null(strstr(osdm_patch_reason_text(pt.reason[t]), "degenerate knot triangles"));
    free(bad);
    osdm_patch_table_free(&pt);
    osdm_controlnet_free(&cn);
    osdm_knots_free(&k);
    pipeline_free(&p);
    tm_free(&tor);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torus), cmocka_unit_test(test_knot), cmocka_unit_test(test_rocker),
        cmocka_unit_test(test_eight), cmocka_unit_test(test_threads), cmocka_unit_test(test_fraction_overrides),
        cmocka_unit_test(test_invalid_knots),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
