/* test_spline_meshes.c: the manifold spline over several meshes: the reduced
 * control net's size formula and Greville stencils on every mesh (generated and
 * shared, genus 1 and 2, a union with a sphere), chart independence and
 * partition of unity on knot.obj and rocker_arm.off, non-evaluable faces near
 * singular points (NaN + OSDM_ERR_NOT_EVALUABLE), and refusals (genus 0, bad
 * options). Tolerances: DESIGN section 7. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "forms.h"
#include "spline_testutil.h"

/* V + (n-1) E + (n-1)(n-2)/2 F over the components the holomorphic atlas covers. */
static int expected_control_points(const osdm_mesh *m, int n)
{
    int count = 0;
    for (int c = 0; c < osdm_mesh_num_components(m); ++c) {
        if (!osdm_holomorphic_eligible(m, c)) continue;
        osdm_component_info ci = osdm_mesh_component(m, c);
        count += ci.vertices + (n - 1) * ci.edges + (n - 1) * (n - 2) / 2 * ci.faces;
    }
    return count;
}

/* Size formula, key counts, stencil weights; patches = faces without singular trouble. */
static void check_net(osdm_mesh *m, const char *name, int n)
{
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    o.degree = n;
    o.atlas = OSDM_ATLAS_HOLOMORPHIC; /* the count formula below is over the form's components */
    o.singular_refinement = 0;        /* and over the input's vertices, edges and faces */
    osdm_spline *s;
    osdm_error err;
    if (osdm_spline_create(m, &o, &s, &err)) fail_msg("%s: %s", name, err.message);
    const int ncp = osdm_spline_num_control_points(s);
    assert_int_equal(ncp, expected_control_points(m, n));
    const osdm_controlnet *cn = osdm_spline_controlnet(s);
    int nv = 0, ne = 0, nfc = 0;
    for (int c = 0; c < osdm_mesh_num_components(m); ++c) {
        if (!osdm_holomorphic_eligible(m, c)) continue;
        osdm_component_info ci = osdm_mesh_component(m, c);
        nv += ci.vertices;
        ne += ci.edges;
        nfc += ci.faces;
    }
    assert_int_equal(cn->nvert, nv);
    assert_int_equal(cn->nedge, (n - 1) * ne);
    assert_int_equal(cn->nface, (n - 1) * (n - 2) / 2 * nfc);
    const int *off, *idx;
    const double *w;
    osdm_spline_control_stencils(s, &off, &idx, &w);
    double worst = 0;
    for (int i = 0; i < ncp; ++i) {
        double sum = 0;
        assert_true(off[i + 1] > off[i]);
        for (int k = off[i]; k < off[i + 1]; ++k) {
            assert_true(idx[k] >= 0 && idx[k] < osdm_mesh_num_vertices(m));
            sum += w[k];
        }
        worst = fmax(worst, fabs(sum - 1));
    }
    assert_true(worst <= 1e-12);
    /* every (face, beta) of a covered face has a control point, every key is reached */
    unsigned char *seen = calloc((size_t)ncp, 1);
    const int nc = osdm_dms_num_coefs(n);
    for (int t = 0; t < m->nf; ++t) {
        if (!osdm_holomorphic_eligible(m, m->tri_comp[t])) continue;
        for (int b = 0; b < nc; ++b) {
            int beta[3];
            osdm_dms_beta_from_index(n, b, beta);
            int cp = osdm_controlnet_index(cn, m, t, beta);
            assert_true(cp >= 0 && cp < ncp);
            seen[cp] = 1;
        }
    }
    for (int i = 0; i < ncp; ++i) assert_true(seen[i]);
    free(seen);
    osdm_spline_info in;
    osdm_spline_get_info(s, &in);
    int order_sum = 0;
    for (int i = 0; i < osdm_spline_num_singular_points(s); ++i) order_sum += osdm_spline_singular_point_at(s, i).order;
    print_message("%-18s n=%d: %5d control points (formula %d), Greville |sum w - 1| %.1e, %4d of %4d faces are "
                  "patches, %d singular points (order sum %d), %d charts, %.1f KB/patch\n",
                  name, n, ncp, expected_control_points(m, n), worst, in.patches, m->nf,
                  osdm_spline_num_singular_points(s), order_sum, in.charts,
                  in.patches ? in.memory_bytes / 1e3 / in.patches : 0.0);
    osdm_spline_destroy(s);
}

static void test_control_net(void **state)
{
    (void)state;
    test_mesh gen[3] = {tm_torus(24, 12, 2, 0.7), tm_torus_chain(2, 24, 12), {0, 0, NULL, NULL}};
    test_mesh oct = tm_octahedron();
    gen[2] = tm_union(&gen[0], &oct, 10);
    const char *gname[3] = {"torus 24x12", "double torus", "torus + octahedron"};
    for (int i = 0; i < 3; ++i) {
        osdm_error err;
        osdm_mesh *m = tm_build(&gen[i], &err);
        assert_non_null(m);
        for (int n = 2; n <= 3; ++n) check_net(m, gname[i], n);
        osdm_mesh_destroy(m);
        tm_free(&gen[i]);
    }
    tm_free(&oct);
    /* a shared mesh, quadratic: the net alone (the cubic nets of the shared meshes are checked
     * where their splines are built: below, and in test_spline_torus) */
    osdm_mesh *m = st_load_shared("rocker_arm.off");
    assert_non_null(m);
    osdm_homology hb;
    osdm_holomorphic h;
    osdm_atlas at;
    osdm_knots kn;
    osdm_controlnet cn;
    osdm_error err;
    assert_int_equal(osdm_homology_compute(m, &hb, &err), OSDM_OK);
    assert_int_equal(osdm_holomorphic_compute(m, &hb, NULL, &h, &err), OSDM_OK);
    assert_int_equal(osdm_atlas_from_holomorphic(m, &h, &at, &err), OSDM_OK);
    assert_int_equal(osdm_knots_create(m, &at, 2, 0, NULL, &kn, &err), OSDM_OK);
    assert_int_equal(osdm_controlnet_create(m, &at, &kn, &cn, &err), OSDM_OK);
    assert_int_equal(cn.ncp, expected_control_points(m, 2));
    double worst = 0;
    for (int q = 0; q < cn.ncp; ++q) {
        double sum = 0;
        for (int k = cn.stencil_offset[q]; k < cn.stencil_offset[q + 1]; ++k) sum += cn.stencil_weight[k];
        worst = fmax(worst, fabs(sum - 1));
    }
    print_message("%-18s n=2: %5d control points (formula %d), Greville |sum w - 1| %.1e\n", "rocker_arm.off", cn.ncp,
                  expected_control_points(m, 2), worst);
    assert_true(worst <= 1e-12);
    osdm_controlnet_free(&cn);
    osdm_knots_free(&kn);
    osdm_atlas_free(&at);
    osdm_holomorphic_free(&h);
    osdm_homology_free(&hb);
    osdm_mesh_destroy(m);
}

/* The net of a built spline: size formula and stencil weights. */
static void check_built_net(const st_spline *c, const char *name, int n)
{
    const int ncp = osdm_spline_num_control_points(c->s);
    assert_int_equal(ncp, expected_control_points(c->m, n));
    const int *off, *idx;
    const double *w;
    osdm_spline_control_stencils(c->s, &off, &idx, &w);
    double worst = 0;
    for (int i = 0; i < ncp; ++i) {
        double sum = 0;
        for (int k = off[i]; k < off[i + 1]; ++k) sum += w[k];
        worst = fmax(worst, fabs(sum - 1));
    }
    print_message("%-18s n=%d: %5d control points (formula %d), Greville |sum w - 1| %.1e\n", name, n, ncp,
                  expected_control_points(c->m, n), worst);
    assert_true(worst <= 1e-12);
}

/* Chart independence and partition of unity away from torus.off. */
static void test_chart_independence(void **state)
{
    (void)state;
    const char *names[] = {"knot.obj", "rocker_arm.off"};
    for (int i = 0; i < 2; ++i) {
        osdm_mesh *m = st_load_shared(names[i]);
        assert_non_null(m);
        st_spline c;
        assert_int_equal(st_build(&c, m, 3, 0), 0);
        assert_int_equal(c.pt->npatches, m->nf);
        check_built_net(&c, names[i], 3);
        cmp_figures vert = {0}, edge = {0}, on = {0};
        int cross = 0, total = 0;
        st_chart_independence(&c, 3, 600, 17, &vert, &edge, &on, &cross, &total);
        print_message("%s n=3 chart independence, %d pairs (%d across charts), position / gradient / Hessian "
                      "(conditioned) [plain relative]:\n    near vertices %.1e %.1e %.1e [%.1e %.1e], near edges "
                      "%.1e %.1e %.1e [%.1e %.1e], on edges %.1e %.1e %.1e [%.1e %.1e]\n",
                      names[i], total, cross, vert.p, vert.g, vert.h, vert.gr, vert.hr, edge.p, edge.g, edge.h,
                      edge.gr, edge.hr, on.p, on.g, on.h, on.gr, on.hr);
        assert_true(cross > 0);
        cmp_figures *all[3] = {&vert, &edge, &on};
        for (int q = 0; q < 3; ++q) {
            assert_true(all[q]->p <= 1e-12 && all[q]->g <= 1e-12 && all[q]->h <= 1e-12);
            assert_true(all[q]->gr <= 1e-12 && all[q]->hr <= 1e-9);
        }
        /* partition of unity */
        const int mx = c.pt->max_cv;
        double *w = malloc(sizeof(double) * 6 * (size_t)mx), worst[6] = {0};
        st_rng r = {3};
        osdm_error err;
        for (int k = 0; k < 1000; ++k) {
            int face = st_rndi(&r, m->nf), p = c.pt->patch_of_face[face];
            double u, v;
            st_rnd_uv(&r, 0, &u, &v);
            if (k % 4 == 1) v = 0;
            assert_int_equal(osdm_patch_eval_basis(c.pt, p, u, v, 2, 0, w, NULL, c.ws, &err), OSDM_OK);
            const int ncv = c.pt->patch[p].ncv;
            for (int d = 0; d < 6; ++d) {
                double sum = 0, abs = 0;
                for (int q = 0; q < ncv; ++q) {
                    sum += w[d * ncv + q];
                    abs += fabs(w[d * ncv + q]);
                }
                worst[d] = fmax(worst[d], d == 0 ? fabs(sum - 1) : fabs(sum) / abs);
            }
        }
        print_message("%s n=3 partition of unity %.1e, derivative weights %.1e %.1e %.1e %.1e %.1e\n", names[i],
                      worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]);
        for (int d = 0; d < 6; ++d) assert_true(worst[d] <= 1e-12);
        free(w);
        st_free(&c);
        osdm_mesh_destroy(m);
    }
}

/* torus.off and, as a second component, an octahedron (genus 0: no atlas covers it). */
static osdm_mesh *torus_and_octahedron(void)
{
    char path[1024];
    tm_shared_path("torus.off", path, sizeof path);
    osdm_mesh_arrays a;
    osdm_error err = {OSDM_OK, ""};
    if (osdm_read_off(path, NULL, &a, &err)) return NULL;
    static const double ov[18] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
    static const int of[24] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    const int nv = a.num_vertices + 6, nf = a.num_faces + 8;
    int nidx = 0;
    for (int f = 0; f < a.num_faces; ++f) nidx += a.face_sizes[f];
    double *pos = malloc(sizeof(double) * 3 * (size_t)nv);
    int *sizes = malloc(sizeof(int) * (size_t)nf), *idx = malloc(sizeof(int) * (size_t)(nidx + 24));
    memcpy(pos, a.positions, sizeof(double) * 3 * (size_t)a.num_vertices);
    for (int i = 0; i < 18; ++i) pos[3 * a.num_vertices + i] = 10 + ov[i]; /* away from the torus */
    memcpy(sizes, a.face_sizes, sizeof(int) * (size_t)a.num_faces);
    memcpy(idx, a.face_vertices, sizeof(int) * (size_t)nidx);
    for (int i = 0; i < 8; ++i) sizes[a.num_faces + i] = 3;
    for (int i = 0; i < 24; ++i) idx[nidx + i] = a.num_vertices + of[i];
    osdm_mesh_desc d = {nv, pos, nf, sizes, idx};
    osdm_mesh *m = NULL;
    osdm_status st = osdm_mesh_create(&d, &m, &err);
    osdm_mesh_arrays_free(&a);
    free(pos);
    free(sizes);
    free(idx);
    return st ? NULL : m;
}

/* Faces the spline does not cover (here a genus-0 component; also faces at singular points
 * the core could not clean) are not patches; evaluating them gives NaN and
 * OSDM_ERR_NOT_EVALUABLE naming the first, while the other points are evaluated. The
 * evaluable faces keep partition of unity. */
static void test_singular_faces(void **state)
{
    (void)state;
    osdm_mesh *m = torus_and_octahedron();
    assert_non_null(m);
    st_spline c; /* the holomorphic atlas: the octahedron stays uncovered */
    assert_int_equal(st_build_atlas(&c, m, 3, 0, OSDM_ATLAS_HOLOMORPHIC), 0);
    const osdm_spline *s = c.s;
    const osdm_atlas *a = osdm_spline_atlas(s);
    int nbad = 0, first_bad = -1, first_good = -1;
    for (int t = 0; t < m->nf; ++t) {
        int ev = osdm_spline_face_evaluable(s, t);
        int singular_corner = 0;
        for (int k = 0; k < 3; ++k) {
            int v = m->tri[3 * t + k];
            singular_corner |= a->vertex_order[v] != 0 && c.pt->cones.cone_of_vertex[v] < 0;
        }
        if (singular_corner) assert_false(ev);
        if (!ev) {
            ++nbad;
            if (first_bad < 0) first_bad = t;
            assert_int_equal(osdm_spline_patch_vertices(s, t, NULL), 0);
        } else if (first_good < 0) {
            first_good = t;
        }
    }
    assert_int_equal(nbad, 8);
    assert_true(first_good >= 0);
    int faces[3] = {first_good, first_bad, first_good};
    double uv[6] = {0.2, 0.3, 0.3, 0.3, 0.5, 0.1}, P[9];
    osdm_eval_output o = {P, NULL, NULL, NULL, NULL, NULL};
    osdm_error err;
    assert_int_equal(osdm_spline_evaluate(s, 3, faces, uv, c.ctrl, 3, &o, 0, &err), OSDM_ERR_NOT_EVALUABLE);
    char expect[64];
    snprintf(expect, sizeof expect, "face %d", first_bad);
    assert_non_null(strstr(err.message, expect));
    assert_true(isnan(P[3]) && isnan(P[4]) && isnan(P[5]));
    assert_true(isfinite(P[0]) && isfinite(P[6]));
    double w[8];
    assert_int_equal(osdm_spline_evaluate_basis(s, first_bad, 0.3, 0.3, w, NULL, NULL, NULL, NULL, NULL, NULL, &err),
                     OSDM_ERR_NOT_EVALUABLE);
    /* partition of unity on every evaluable face, including those whose ring holds a singular vertex */
    const int mx = c.pt->max_cv;
    double *wb = malloc(sizeof(double) * 6 * (size_t)mx), worst = 0, worst_d = 0;
    st_rng r = {8};
    for (int t = 0; t < m->nf; ++t) {
        int p = c.pt->patch_of_face[t];
        if (p < 0) continue;
        double u, v;
        st_rnd_uv(&r, 0, &u, &v);
        assert_int_equal(osdm_patch_eval_basis(c.pt, p, u, v, 1, 0, wb, NULL, c.ws, &err), OSDM_OK);
        const int ncv = c.pt->patch[p].ncv;
        double sum = 0, su = 0, abs = 0;
        for (int q = 0; q < ncv; ++q) {
            sum += wb[q];
            su += wb[ncv + q];
            abs += fabs(wb[ncv + q]);
        }
        worst = fmax(worst, fabs(sum - 1));
        worst_d = fmax(worst_d, fabs(su) / abs);
    }
    print_message("torus + octahedron n=3: %d of %d faces not evaluable; partition of unity on the others %.1e "
                  "(derivative %.1e)\n", nbad, m->nf, worst, worst_d);
    assert_true(worst <= 1e-12 && worst_d <= 1e-12);
    free(wb);
    st_free(&c);
    osdm_mesh_destroy(m);
}

static void test_refusals(void **state)
{
    (void)state;
    test_mesh t = tm_octahedron(), d = tm_disk(3, 8);
    osdm_error err;
    for (int i = 0; i < 2; ++i) {
        /* genus 0 and a disk have no holomorphic atlas (the default, auto, takes the cone metric) */
        osdm_mesh *m = tm_build(i ? &d : &t, &err);
        assert_non_null(m);
        osdm_spline_options o;
        osdm_spline_options_default(&o);
        o.atlas = OSDM_ATLAS_HOLOMORPHIC;
        osdm_spline *s = (osdm_spline *)&err; /* must be reset */
        assert_int_equal(osdm_spline_create(m, &o, &s, &err), OSDM_ERR_TOPOLOGY);
        assert_null(s);
        assert_non_null(strstr(err.message, "holomorphic atlas needs a closed surface of genus >= 1"));
        osdm_mesh_destroy(m);
    }
    tm_free(&t);
    tm_free(&d);
    test_mesh tor = tm_torus(12, 6, 2, 0.7);
    osdm_mesh *m = tm_build(&tor, &err);
    osdm_spline *s = NULL;
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    o.degree = 42;
    assert_int_equal(osdm_spline_create(m, &o, &s, &err), OSDM_ERR_INVALID_ARGUMENT);
    osdm_spline_options_default(&o);
    o.knot_fraction = 0.7;
    assert_int_equal(osdm_spline_create(m, &o, &s, &err), OSDM_ERR_INVALID_ARGUMENT);
    osdm_spline_options_default(&o);
    o.atlas = (osdm_atlas_kind)7;
    assert_int_equal(osdm_spline_create(m, &o, &s, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_int_equal(osdm_spline_create(m, NULL, &s, &err), OSDM_OK);
    assert_int_equal(osdm_spline_degree(s), 3);
    double w[64], uv[2] = {0.1, 0.1}, ctrl[3] = {0, 0, 0}, P[3];
    int face = osdm_mesh_num_triangles(m);
    assert_int_equal(osdm_spline_evaluate_basis(s, face, 0.1, 0.1, w, NULL, NULL, NULL, NULL, NULL, NULL, &err),
                     OSDM_ERR_INDEX_RANGE);
    assert_int_equal(osdm_spline_evaluate_basis(s, 0, NAN, 0.1, w, NULL, NULL, NULL, NULL, NULL, NULL, &err),
                     OSDM_ERR_NONFINITE);
    osdm_eval_output out = {P, NULL, NULL, NULL, NULL, NULL};
    assert_int_equal(osdm_spline_evaluate(s, 1, &face, uv, ctrl, 3, &out, 1, &err), OSDM_ERR_INDEX_RANGE);
    assert_int_equal(osdm_spline_evaluate(s, 1, &face, uv, ctrl, 0, &out, 1, &err), OSDM_ERR_INVALID_ARGUMENT);
    osdm_spline_destroy(s);
    osdm_mesh_destroy(m);
    tm_free(&tor);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_control_net),
        cmocka_unit_test(test_chart_independence),
        cmocka_unit_test(test_singular_faces),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
