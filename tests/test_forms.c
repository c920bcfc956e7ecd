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
            if (h.sing[k].component == c->component) {
                ssum += h.sing[k].order;
                assert_true(h.sing[k].order >= 1);
            }
        print_message("%-16s comp %d genus %d: closed %.1e coclosed %.1e |J^2+I| %.3g det %.3g angle mean %.4f "
                      "max %.3f uniformity %.3f flipped %d zeros %d neg.weights %d\n",
                      name, c->component, c->genus, c->closed_residual, c->coclosed_residual, c->star_deviation,
                      c->period_det, c->angle_distortion_mean, c->angle_distortion_max, c->uniformity,
                      c->flipped_faces, sum, c->negative_weights);
        assert_true(c->closed_residual < 1e-12);
        assert_true(c->coclosed_residual < 1e-9);
        assert_true(fabs(c->period_det - 1) < 1e-9);
        /* J^2 = -I up to discretisation (measured <= 0.015 here; a broken star is O(1)). */
        assert_true(c->star_deviation < 0.05);
        /* A flipped image is a zero inside a face: it carries index +1 (forms.c). */
        assert_int_equal(sum + c->flipped_faces, 2 * c->genus - 2);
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

/* A torus of revolution has no zeros, and its integrated form is conformal up to
 * discretisation. Bound, derived: the exact map to the flat torus has conformal
 * factor 1 / (R + r cos theta), whose log varies along the surface at most at rate
 * |sin theta| / (R + r cos theta) <= 1 / sqrt(R^2 - r^2) per unit length; an affine
 * map on a triangle of diameter h that interpolates it distorts angles by at most
 * about h times that rate. So mean |angle - original| <= h_max / sqrt(R^2 - r^2),
 * and the error must shrink like h: halving h at least scales it by 0.7. */
static double torus_distortion(int nu, int nv, double R, double r)
{
    test_mesh t = tm_torus(nu, nv, R, r);
    osdm_error err;
    osdm_mesh *m = tm_build(&t, &err);
    figures f = check_structure(m, "torus");
    assert_int_equal(f.nsing, 0);
    double h = 2 * 3.141592653589793 * (R + r) / nu, k = 2 * 3.141592653589793 * r / nv;
    double hmax = sqrt(h * h + k * k);
    print_message("torus %dx%d: mean angle distortion %.4f, bound %.4f, |J^2+I| %.3g\n", nu, nv, f.angle_mean,
                  hmax / sqrt(R * R - r * r), f.star);
    assert_true(f.angle_mean < hmax / sqrt(R * R - r * r));
    osdm_mesh_destroy(m);
    tm_free(&t);
    return f.angle_mean;
}

static void test_torus_of_revolution(void **s)
{
    (void)s;
    double coarse = torus_distortion(48, 24, 2, 0.7), fine = torus_distortion(96, 48, 2, 0.7);
    assert_true(fine < 0.7 * coarse);
}

static void test_two_components(void **s)
{
    (void)s;
    test_mesh a = tm_torus(48, 24, 2, 0.7), b = tm_torus_chain(2, 32, 16), c = tm_octahedron();
    test_mesh ab = tm_union(&a, &b, 10), abc = tm_union(&ab, &c, -10);
    osdm_error err;
    osdm_mesh *m = tm_build(&abc, &err);
    assert_int_equal(osdm_mesh_num_components(m), 3);
    osdm_homology hb;
    osdm_holomorphic h;
    assert_int_equal(osdm_homology_compute(m, &hb, &err), OSDM_OK);
    assert_int_equal(osdm_holomorphic_compute(m, &hb, NULL, &h, &err), OSDM_OK);
    assert_int_equal(h.ncomp, 2); /* the octahedron (genus 0) takes no part */
    assert_int_equal(h.stats[0].genus, 1);
    assert_int_equal(h.stats[1].genus, 2);
    /* Each component on its own gives the same figures as in the union. */
    osdm_mesh *mb = tm_build(&b, &err);
    osdm_homology hbb;
    osdm_holomorphic hh;
    assert_int_equal(osdm_homology_compute(mb, &hbb, &err), OSDM_OK);
    assert_int_equal(osdm_holomorphic_compute(mb, &hbb, NULL, &hh, &err), OSDM_OK);
    assert_int_equal(hh.stats[0].flipped_faces, h.stats[1].flipped_faces);
    assert_true(fabs(hh.stats[0].star_deviation - h.stats[1].star_deviation) < 1e-9);
    assert_true(fabs(hh.stats[0].uniformity - h.stats[1].uniformity) < 1e-6);
    check_structure(m, "torus+2torus+oct");
    osdm_holomorphic_free(&hh);
    osdm_homology_free(&hbb);
    osdm_mesh_destroy(mb);
    osdm_holomorphic_free(&h);
    osdm_homology_free(&hb);
    osdm_mesh_destroy(m);
    tm_free(&a); tm_free(&b); tm_free(&c); tm_free(&ab); tm_free(&abc);
}

static void test_genus0_refused(void **s)
{
    (void)s;
    test_mesh t = tm_octahedron(), d = tm_disk(4, 12);
    osdm_error err;
    for (int i = 0; i < 2; ++i) {
        osdm_mesh *m = tm_build(i ? &d : &t, &err);
        osdm_homology hb;
        osdm_holomorphic h;
        assert_int_equal(osdm_homology_compute(m, &hb, &err), OSDM_OK);
        assert_int_equal(osdm_holomorphic_compute(m, &hb, NULL, &h, &err), OSDM_ERR_TOPOLOGY);
        assert_non_null(strstr(err.message, "closed surface of genus >= 1"));
        osdm_homology_free(&hb);
        osdm_mesh_destroy(m);
    }
    tm_free(&t);
    tm_free(&d);
}

/* Explicit coefficients select w = sum c_i (h_i + i *h_i) exactly. */
static void test_explicit_coefficients(void **s)
{
    (void)s;
    test_mesh t = tm_torus(24, 12, 2, 0.7);
    osdm_error err;
    osdm_mesh *m = tm_build(&t, &err);
    osdm_homology hb;
    osdm_holomorphic h;
    double c[2] = {0.6, -0.8};
    osdm_holomorphic_options opt = {OSDM_LAPLACIAN_AUTO, c, 2, 0};
    assert_int_equal(osdm_homology_compute(m, &hb, &err), OSDM_OK);
    assert_int_equal(osdm_holomorphic_compute(m, &hb, &opt, &h, &err), OSDM_OK);
    for (int e = 0; e < m->ne; ++e) {
        double re = c[0] * h.basis[0][e] + c[1] * h.basis[0][m->ne + e];
        double im = c[0] * h.conjugate[0][e] + c[1] * h.conjugate[0][m->ne + e];
        assert_true(fabs(h.omega[2 * e] - re) < 1e-15 && fabs(h.omega[2 * e + 1] - im) < 1e-15);
    }
    osdm_holomorphic_free(&h);
    opt.num_coefficients = 3;
    assert_int_equal(osdm_holomorphic_compute(m, &hb, &opt, &h, &err), OSDM_ERR_INVALID_ARGUMENT);
    osdm_homology_free(&hb);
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

/* A mesh of ../shared/meshes (.obj or .off). */
static osdm_mesh *load_shared(const char *name)
{
    osdm_error err = {0, ""};
    osdm_mesh *m = tm_load_shared(name, &err);
    if (!m) fail_msg("%s: %s", name, err.message);
    return m;
}

static void test_shared_meshes(void **s)
{
    (void)s;
    const char *names[] = {"torus.off", "knot.obj", "rocker_arm.off", "eight.off", "3holes.off", "fertility.off"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        osdm_mesh *m = load_shared(names[i]);
        check_structure(m, names[i]);
        osdm_mesh_destroy(m);
    }
}

static int cmp_dbl(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The bend at each edge (dihedral angle / smaller height onto it) over its 95th percentile,
 * computed here independently of zero_sites.c, and the worst over the zero sites of h (vertices
 * of nonzero order, corners of flipped faces) of the largest bend in the site's star. */
static double worst_site_bend(const osdm_mesh *m, const osdm_holomorphic *h)
{
    const int nh = 3 * m->nf;
    double *bend = calloc((size_t)nh, sizeof *bend), *sorted = malloc(sizeof(double) * (size_t)nh);
    int ns = 0;
    for (int x = 0; x < nh; ++x) {
        const int y = m->twin[x];
        if (y < 0) continue;
        double n[2][3], area[2];
        for (int k = 0; k < 2; ++k) {
            const int t = (k ? y : x) / 3;
            const double *p = m->pos + 3 * m->tri[3 * t], *q = m->pos + 3 * m->tri[3 * t + 1], *r = m->pos + 3 * m->tri[3 * t + 2];
            const double a[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, b[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
            const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
            const double l = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
            area[k] = l / 2;
            for (int i = 0; i < 3; ++i) n[k][i] = c[i] / l;
        }
        const double *p = m->pos + 3 * m->tri[x], *q = m->pos + 3 * m->tri[3 * (x / 3) + (x % 3 + 1) % 3];
        const double len = sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
        const double dot = n[0][0] * n[1][0] + n[0][1] * n[1][1] + n[0][2] * n[1][2];
        bend[x] = acos(fmax(-1.0, fmin(1.0, dot))) / (2 * fmin(area[0], area[1]) / len);
        if (x < y) sorted[ns++] = bend[x];
    }
    qsort(sorted, (size_t)ns, sizeof *sorted, cmp_dbl);
    const double p95 = sorted[(int)(0.95 * (ns - 1))];
    double worst = 0;
    for (int v = 0; v < m->nv; ++v) {
        int site = h->vertex_order[v] != 0;
        double star = 0;
        for (int t = 0; t < m->nf; ++t) {
            if (m->tri[3 * t] != v && m->tri[3 * t + 1] != v && m->tri[3 * t + 2] != v) continue;
            site |= h->face_flipped[t];
            for (int c = 0; c < 3; ++c) star = fmax(star, bend[3 * t + c]);
        }
        if (site) worst = fmax(worst, star / p95);
    }
    free(bend);
    free(sorted);
    return worst;
}

/* Graph distance between vertices a and b (BFS), up to `cap`. */
static int vertex_distance(const osdm_mesh *m, int a, int b, int cap)
{
    int *d = malloc(sizeof(int) * (size_t)m->nv), *q = malloc(sizeof(int) * (size_t)m->nv), head = 0, tail = 0;
    for (int v = 0; v < m->nv; ++v) d[v] = -1;
    d[a] = 0;
    q[tail++] = a;
    while (head < tail && d[b] < 0) {
        const int v = q[head++];
        if (d[v] >= cap) break;
        for (int x = 0; x < 3 * m->nf; ++x)
            if (m->tri[x] == v) {
                const int u = m->tri[3 * (x / 3) + (x % 3 + 1) % 3];
                if (d[u] < 0) {
                    d[u] = d[v] + 1;
                    q[tail++] = u;
                }
            }
    }
    const int r = d[b] < 0 ? cap + 1 : d[b];
    free(d);
    free(q);
    return r;
}

/* Zero placement (forms.h): on 3holes.off the most uniform form puts a zero on a sharp bend
 * (worst zero site > 1, here 5.5 x the 95th percentile edge), so another form is taken whose
 * zeros bend at most half as much and lie at least 4 edges apart; eight.off's uniform form
 * (0.26) is kept. Checked against an independent computation of the bend scores; the choice
 * is deterministic and uniform_only restores the uniform form. */
static void test_zero_placement(void **s)
{
    (void)s;
    const char *names[] = {"3holes.off", "eight.off"};
    for (int k = 0; k < 2; ++k) {
        osdm_mesh *m = load_shared(names[k]);
        osdm_homology hb;
        osdm_error err = {0, ""};
        assert_int_equal(osdm_homology_compute(m, &hb, &err), OSDM_OK);
        osdm_holomorphic hu, hp, hp2;
        osdm_holomorphic_options uo = {OSDM_LAPLACIAN_AUTO, NULL, 0, 1};
        assert_int_equal(osdm_holomorphic_compute(m, &hb, &uo, &hu, &err), OSDM_OK);
        assert_int_equal(osdm_holomorphic_compute(m, &hb, NULL, &hp, &err), OSDM_OK);
        assert_int_equal(osdm_holomorphic_compute(m, &hb, NULL, &hp2, &err), OSDM_OK);
        const double bu = worst_site_bend(m, &hu), bp = worst_site_bend(m, &hp);
        print_message("%s: uniform form's worst zero site %.3f (uniformity %.3f); chosen %s: %.3f (uniformity %.3f)\n",
                      names[k], bu, hu.stats[0].uniformity, hp.stats[0].zeros_placed ? "placed" : "uniform", bp,
                      hp.stats[0].uniformity);
        assert_int_equal(hu.stats[0].zeros_placed, 0);
        assert_memory_equal(hp.coefficients, hp2.coefficients, sizeof(double) * (size_t)hp.ncoef);
        assert_true(fabs(hp.stats[0].zero_site_score - bp) <= 1e-9 * bp);
        int sum = 0;
        for (int i = 0; i < hp.nsing; ++i) sum += hp.sing[i].order;
        assert_int_equal(sum, 2 * m->comp[0].genus - 2);
        if (k == 0) {
            assert_true(bu > 1);
            assert_int_equal(hp.stats[0].zeros_placed, 1);
            assert_true(bp <= 0.5 * bu);
            for (int i = 0; i < hp.nsing; ++i)
                for (int j = i + 1; j < hp.nsing; ++j)
                    assert_true(vertex_distance(m, hp.sing[i].vertex, hp.sing[j].vertex, 4) >= 4);
        } else {
            assert_true(bu <= 1);
            assert_int_equal(hp.stats[0].zeros_placed, 0);
            assert_memory_equal(hp.coefficients, hu.coefficients, sizeof(double) * (size_t)hp.ncoef);
        }
        osdm_holomorphic_free(&hu);
        osdm_holomorphic_free(&hp);
        osdm_holomorphic_free(&hp2);
        osdm_homology_free(&hb);
        osdm_mesh_destroy(m);
    }
}

/* The remedy for obtuse triangles: the intrinsic Delaunay Laplacian (forms carried
 * through the flips) against the mesh's own cotangent weights on the same mesh. */
static void test_laplacian_choice(void **s)
{
    (void)s;
    osdm_error err = {0, ""};
    osdm_mesh *m = load_shared("torus.off");
    osdm_homology hb;
    assert_int_equal(osdm_homology_compute(m, &hb, &err), OSDM_OK);
    osdm_holomorphic hc, hd, ha;
    osdm_holomorphic_options oc = {OSDM_LAPLACIAN_COTAN, NULL, 0, 0}, od = {OSDM_LAPLACIAN_INTRINSIC_DELAUNAY, NULL, 0, 0};
    assert_int_equal(osdm_holomorphic_compute(m, &hb, &oc, &hc, &err), OSDM_OK);
    assert_int_equal(osdm_holomorphic_compute(m, &hb, &od, &hd, &err), OSDM_OK);
    assert_int_equal(osdm_holomorphic_compute(m, &hb, NULL, &ha, &err), OSDM_OK);
    const osdm_conformal_stats *c = &hc.stats[0], *dl = &hd.stats[0];
    print_message("cotangent: %d negative weights, |J^2+I| %.3g, angle %.4f; intrinsic Delaunay: %d flips, "
                  "|J^2+I| %.3g, angle %.4f\n", c->negative_weights, c->star_deviation, c->angle_distortion_mean,
                  dl->delaunay_flips, dl->star_deviation, dl->angle_distortion_mean);
    assert_int_equal(c->laplacian, OSDM_LAPLACIAN_COTAN);
    assert_int_equal(dl->laplacian, OSDM_LAPLACIAN_INTRINSIC_DELAUNAY);
    assert_int_equal(ha.stats[0].laplacian, OSDM_LAPLACIAN_INTRINSIC_DELAUNAY); /* auto: negative weights here */
    assert_true(c->negative_weights > 0 && dl->delaunay_flips > 0);
    /* Both are discretisations of the same structure: close figures, harmonic on their own triangulation. */
    assert_true(dl->coclosed_residual < 1e-9 && dl->star_deviation < 0.05);
    assert_true(fabs(dl->angle_distortion_mean - c->angle_distortion_mean) < 0.25 * c->angle_distortion_mean);
    osdm_holomorphic_free(&hc);
    osdm_holomorphic_free(&hd);
    osdm_holomorphic_free(&ha);
    osdm_homology_free(&hb);
    osdm_mesh_destroy(m);
}

/* Without positions the domain metric is equilateral. A valence-6 torus is then a
 * flat torus tiled by equilateral triangles: the holomorphic form maps every face to
 * an equilateral triangle (angle distortion at rounding level) and has no zeros. */
static void test_equilateral_metric(void **s)
{
    (void)s;
    test_mesh t = tm_torus(24, 12, 2, 0.7);
    osdm_mesh_desc d = {t.nv, NULL, t.nf, NULL, t.tri};
    osdm_mesh *m = NULL;
    osdm_error err;
    assert_int_equal(osdm_mesh_create(&d, &m, &err), OSDM_OK);
    assert_null(osdm_mesh_positions(m));
    figures f = check_structure(m, "equilateral");
    print_message("equilateral torus: angle distortion max %.2e, |J^2+I| %.2e\n", f.angle_max, f.star);
    assert_int_equal(f.nsing, 0);
    assert_true(f.angle_max < 1e-9);
    assert_true(f.star < 1e-9);
    osdm_mesh_destroy(m);
    /* A genus-2 surface works too, with its 2g - 2 = 2 zeros. */
    test_mesh c = tm_torus_chain(2, 16, 8);
    osdm_mesh_desc dc = {c.nv, NULL, c.nf, NULL, c.tri};
    assert_int_equal(osdm_mesh_create(&dc, &m, &err), OSDM_OK);
    check_structure(m, "equilateral 2-torus");
    osdm_mesh_destroy(m);
    tm_free(&c);
    tm_free(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torus_of_revolution),
        cmocka_unit_test(test_torus_chain),
        cmocka_unit_test(test_shared_meshes),
        cmocka_unit_test(test_two_components),
        cmocka_unit_test(test_genus0_refused),
        cmocka_unit_test(test_explicit_coefficients),
        cmocka_unit_test(test_zero_placement),
        cmocka_unit_test(test_laplacian_choice),
        cmocka_unit_test(test_equilateral_metric),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
