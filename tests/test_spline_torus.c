/* test_spline_torus.c: the manifold spline on the genus-1 torus.off (no singular
 * point: every face is a patch), cubic and quadratic: partition of unity,
 * chart independence (a point through two faces' developments, points on shared
 * edges, one development per face against shared charts), derivatives against
 * central differences, fast path against the full recurrence, reproduction of
 * chart-linear data, thread-count independence. Tolerances: DESIGN section 7. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "spline_testutil.h"

typedef struct fixture {
    osdm_mesh *m;
    st_spline sp[2]; /* [0]: n = 3, [1]: n = 2 */
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    f->m = st_load_shared("torus.off");
    if (!f->m) return -1;
    if (st_build(&f->sp[0], f->m, 3, 0) || st_build(&f->sp[1], f->m, 2, 0)) return -1;
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    st_free(&f->sp[0]);
    st_free(&f->sp[1]);
    osdm_mesh_destroy(f->m);
    free(f);
    return 0;
}

/* Every face of a torus is a patch. */
static void test_all_faces_evaluable(void **state)
{
    fixture *f = *state;
    for (int i = 0; i < 2; ++i) {
        osdm_spline_info in;
        osdm_spline_get_info(f->sp[i].s, &in);
        assert_int_equal(in.patches, osdm_mesh_num_triangles(f->m));
        const int n = 3 - i, V = osdm_mesh_num_vertices(f->m), E = osdm_mesh_num_edges(f->m), F = osdm_mesh_num_triangles(f->m);
        assert_int_equal(in.control_points, V + (n - 1) * E + (n - 1) * (n - 2) / 2 * F);
        assert_int_equal(osdm_spline_num_singular_points(f->sp[i].s), 0);
        assert_int_equal(in.knot_violations, 0);
        assert_true(in.knot_min_margin > 0);
        print_message("torus.off n=%d: %d control points, %d patches, %d charts, max patch %d, core area %.3f, "
                      "memory %.1f KB/face (graph %.1f)\n",
                      in.degree, in.control_points, in.patches, in.charts, in.max_patch_size, in.core_area_fraction,
                      in.memory_bytes / 1e3 / in.patches, in.memory_bytes_graph / 1e3 / in.patches);
    }
}

/* Basis weights sum to 1, derivative weights to 0, at random points, on edges and at corners;
 * scalar data 1 through the control net evaluates to 1. */
static void test_partition_of_unity(void **state)
{
    fixture *f = *state;
    for (int i = 0; i < 2; ++i) {
        const osdm_spline *s = f->sp[i].s;
        const int mx = osdm_spline_max_patch_size(s), nf = osdm_mesh_num_triangles(f->m);
        double *w = malloc(sizeof(double) * 6 * (size_t)mx);
        osdm_spline_workspace *ws;
        osdm_error err;
        assert_int_equal(osdm_spline_workspace_create(s, &ws, &err), OSDM_OK);
        st_rng r = {99 + (uint64_t)i};
        double worst[6] = {0};
        for (int k = 0; k < 3000; ++k) {
            int face = st_rndi(&r, nf);
            double u, v;
            st_rnd_uv(&r, 0, &u, &v);
            if (k % 6 == 1) v = 0;              /* edge 01 */
            if (k % 6 == 2) v = 1 - u;          /* edge 12 */
            if (k % 6 == 3) u = 0;              /* edge 20 */
            if (k % 6 == 4) u = (k / 6) % 2, v = 0; /* corners */
            int ncv = osdm_spline_patch_vertices(s, face, NULL);
            assert_true(ncv > 0);
            assert_int_equal(osdm_spline_evaluate_basis(s, face, u, v, w, w + mx, w + 2 * mx, w + 3 * mx, w + 4 * mx,
                                                        w + 5 * mx, ws, &err),
                             OSDM_OK);
            for (int d = 0; d < 6; ++d) {
                double sum = 0, abs = 0;
                for (int c = 0; c < ncv; ++c) {
                    sum += w[d * mx + c];
                    abs += fabs(w[d * mx + c]);
                }
                double e = d == 0 ? fabs(sum - 1) : fabs(sum) / abs;
                worst[d] = fmax(worst[d], e);
            }
        }
        print_message("n=%d partition of unity: |sum w - 1| %.2e, derivative weights |sum| / sum |w|: "
                      "%.2e %.2e %.2e %.2e %.2e\n",
                      3 - i, worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]);
        for (int d = 0; d < 6; ++d) assert_true(worst[d] <= 1e-12);
        osdm_spline_workspace_destroy(ws);
        free(w);

        /* scalar 1 everywhere */
        const int nv = osdm_mesh_num_vertices(f->m), ncp = osdm_spline_num_control_points(s);
        double *one = malloc(sizeof(double) * (size_t)nv), *cp = malloc(sizeof(double) * (size_t)ncp);
        for (int v = 0; v < nv; ++v) one[v] = 1;
        assert_int_equal(osdm_spline_control_values(s, one, 1, cp, &err), OSDM_OK);
        enum { NP = 2000 };
        int *faces = malloc(sizeof(int) * NP);
        double *uv = malloc(sizeof(double) * 2 * NP), *out = malloc(sizeof(double) * 6 * NP);
        for (int k = 0; k < NP; ++k) {
            faces[k] = st_rndi(&r, nf);
            st_rnd_uv(&r, 0, &uv[2 * k], &uv[2 * k + 1]);
        }
        osdm_eval_output o = {out, out + NP, out + 2 * NP, out + 3 * NP, out + 4 * NP, out + 5 * NP};
        assert_int_equal(osdm_spline_evaluate(s, NP, faces, uv, cp, 1, &o, 0, &err), OSDM_OK);
        double e0 = 0, e1 = 0;
        for (int k = 0; k < NP; ++k) {
            e0 = fmax(e0, fabs(out[k] - 1));
            for (int d = 1; d < 6; ++d) e1 = fmax(e1, fabs(out[d * NP + k]));
        }
        print_message("n=%d scalar 1: |F - 1| %.2e, |derivatives| %.2e\n", 3 - i, e0, e1);
        assert_true(e0 <= 1e-12);
        assert_true(e1 <= 1e-10);
        free(one);
        free(cp);
        free(faces);
        free(uv);
        free(out);
    }
}

/* A point near a shared vertex or edge, inside face fb, evaluated through fb and through fa's
 * development (outside fa, in fa's (u, v)); a point on a shared edge through either face. */
static void test_chart_independence(void **state)
{
    fixture *f = *state;
    for (int i = 0; i < 2; ++i) {
        st_spline *c = &f->sp[i];
        cmp_figures vert = {0}, edge = {0}, on = {0};
        int cross = 0, total = 0;
        st_chart_independence(c, 3 - i, 1000, 7 + (uint64_t)i, &vert, &edge, &on, &cross, &total);
        print_message("n=%d chart independence, %d pairs (%d in different charts): position / gradient / Hessian "
                      "(conditioned) [gradient / Hessian plain relative]:\n"
                      "    near vertices %.1e %.1e %.1e [%.1e %.1e], near edges %.1e %.1e %.1e [%.1e %.1e], "
                      "on edges %.1e %.1e %.1e [%.1e %.1e]\n",
                      3 - i, total, cross, vert.p, vert.g, vert.h, vert.gr, vert.hr, edge.p, edge.g, edge.h, edge.gr,
                      edge.hr, on.p, on.g, on.h, on.gr, on.hr);
        assert_true(cross > 0);
        cmp_figures *all[3] = {&vert, &edge, &on};
        for (int q = 0; q < 3; ++q) {
            assert_true(all[q]->p <= 1e-12 && all[q]->g <= 1e-12 && all[q]->h <= 1e-12);
            assert_true(all[q]->gr <= 1e-12 && all[q]->hr <= 1e-9);
        }
    }
}

/* One development per face (the ring alone) against the shared charts: the same
 * spline up to rounding, on a generated torus (one domain per face is memory-hungry). */
static void test_per_face_developments(void **state)
{
    (void)state;
    test_mesh t = tm_torus(20, 10, 2, 0.7);
    osdm_error err;
    osdm_mesh *m = tm_build(&t, &err);
    assert_non_null(m);
    for (int n = 2; n <= 3; ++n) {
        st_spline a, b;
        assert_int_equal(st_build(&a, m, n, 0), 0);
        assert_int_equal(st_build(&b, m, n, 1), 0);
        assert_int_equal(b.pt->ncharts, osdm_mesh_num_triangles(m));
        assert_true(a.pt->ncharts < b.pt->ncharts);
        st_rng r = {5};
        double wp = 0, wd = 0, w2 = 0, wrow[6] = {0, 0, 0, 0, 0, 0};
        double *wa = malloc(sizeof(double) * 6 * (size_t)a.pt->max_cv), *wb = malloc(sizeof(double) * 6 * (size_t)a.pt->max_cv);
        for (int k = 0; k < 2000; ++k) {
            int face = st_rndi(&r, osdm_mesh_num_triangles(m));
            double u, v, ea[18], eb[18], sc[2];
            st_rnd_uv(&r, 0, &u, &v);
            assert_int_equal(st_eval(&a, face, u, v, 1, ea), 0);
            assert_int_equal(st_eval(&b, face, u, v, 1, eb), 0);
            st_chart_scales(&a, face, u, v, sc);
            const osdm_atlas *at = osdm_spline_atlas(a.s);
            double ga[6], gb[6], ha[9], hb[9];
            st_to_chart(at, face, ea, ga, ha);
            st_to_chart(at, face, eb, gb, hb);
            wp = fmax(wp, st_maxdiff(ea, eb, 3) / a.diag);
            wd = fmax(wd, st_maxdiff(ga, gb, 6) / sc[0]);
            w2 = fmax(w2, st_maxdiff(ha, hb, 9) / sc[1]);
            /* the same control points in the same order: compare the basis weights themselves */
            int pa = a.pt->patch_of_face[face], pb = b.pt->patch_of_face[face], ncv = a.pt->patch[pa].ncv;
            assert_int_equal(ncv, b.pt->patch[pb].ncv);
            assert_memory_equal(a.pt->cv + a.pt->patch[pa].cv_off, b.pt->cv + b.pt->patch[pb].cv_off, sizeof(int) * (size_t)ncv);
            osdm_error err;
            assert_int_equal(osdm_patch_eval_basis(a.pt, pa, u, v, 2, 1, wa, NULL, a.ws, &err), OSDM_OK);
            assert_int_equal(osdm_patch_eval_basis(b.pt, pb, u, v, 2, 1, wb, NULL, b.ws, &err), OSDM_OK);
            for (int d = 0; d < 6; ++d)
                wrow[d] = fmax(wrow[d], st_maxdiff(wa + d * ncv, wb + d * ncv, ncv) / st_maxabs(wa + d * ncv, ncv));
        }
        free(wa);
        free(wb);
        print_message("n=%d one development per face vs %d charts: basis weights (relative to the row's largest) "
                      "%.1e, first derivatives %.1e %.1e, second %.1e %.1e %.1e; data: position %.1e, "
                      "gradient %.1e, Hessian %.1e (conditioned)\n",
                      n, a.pt->ncharts, wrow[0], wrow[1], wrow[2], wrow[3], wrow[4], wrow[5], wp, wd, w2);
        /* Values to 1e-12; derivative weights are as sensitive to the rounding of the knots as the
         * knot triangles are thin (the data they give is compared, conditioned, below). */
        assert_true(wrow[0] <= 1e-12);
        for (int d = 1; d < 6; ++d) assert_true(wrow[d] <= 1e-10);
        assert_true(wp <= 1e-12 && wd <= 1e-12 && w2 <= 1e-12);
        st_free(&a);
        st_free(&b);
    }
    osdm_mesh_destroy(m);
    tm_free(&t);
}

/* Derivatives against central differences in (u, v). */
static void test_derivatives(void **state)
{
    fixture *f = *state;
    for (int i = 0; i < 2; ++i) {
        st_spline *c = &f->sp[i];
        st_rng r = {11 + (uint64_t)i};
        const double h = 1e-6;
        double w1 = 0, w2 = 0;
        for (int k = 0; k < 1500; ++k) {
            int face = st_rndi(&r, osdm_mesh_num_triangles(f->m));
            double u, v, e[18], pu[18], mu[18], pv[18], mv[18];
            st_rnd_uv(&r, 0.01, &u, &v);
            assert_int_equal(st_eval(c, face, u, v, 0, e), 0);
            assert_int_equal(st_eval(c, face, u + h, v, 0, pu), 0);
            assert_int_equal(st_eval(c, face, u - h, v, 0, mu), 0);
            assert_int_equal(st_eval(c, face, u, v + h, 0, pv), 0);
            assert_int_equal(st_eval(c, face, u, v - h, 0, mv), 0);
            double s1 = st_maxabs(e + 3, 6), s2 = st_maxabs(e + 9, 9);
            for (int q = 0; q < 3; ++q) {
                w1 = fmax(w1, fabs((pu[q] - mu[q]) / (2 * h) - e[3 + q]) / s1);
                w1 = fmax(w1, fabs((pv[q] - mv[q]) / (2 * h) - e[6 + q]) / s1);
                w2 = fmax(w2, fabs((pu[3 + q] - mu[3 + q]) / (2 * h) - e[9 + q]) / s2);
                w2 = fmax(w2, fabs((pv[3 + q] - mv[3 + q]) / (2 * h) - e[12 + q]) / s2);
                w2 = fmax(w2, fabs((pu[6 + q] - mu[6 + q]) / (2 * h) - e[12 + q]) / s2);
                w2 = fmax(w2, fabs((pv[6 + q] - mv[6 + q]) / (2 * h) - e[15 + q]) / s2);
            }
        }
        print_message("n=%d derivatives vs central differences (h = %g, relative): first %.1e, second %.1e\n", 3 - i, h,
                      w1, w2);
        assert_true(w1 <= 1e-7);
        assert_true(w2 <= 1e-5);
    }
}

/* The core fast path against the full recurrence forced on the same points. */
static void test_fast_path(void **state)
{
    fixture *f = *state;
    for (int i = 0; i < 2; ++i) {
        st_spline *c = &f->sp[i];
        const osdm_patch_table *pt = c->pt;
        const int mx = pt->max_cv;
        double *wf = malloc(sizeof(double) * 6 * (size_t)mx), *wr = malloc(sizeof(double) * 6 * (size_t)mx);
        st_rng r = {21 + (uint64_t)i};
        int ncore = 0, npts = 0;
        double wb = 0, wdat = 0;
        osdm_error err;
        for (int k = 0; k < 4000; ++k) {
            int face = st_rndi(&r, osdm_mesh_num_triangles(f->m)), p = pt->patch_of_face[face];
            double u, v;
            st_rnd_uv(&r, 0, &u, &v);
            ++npts;
            if (!osdm_patch_in_core(pt, p, u, v)) continue;
            ++ncore;
            int fast = -1;
            assert_int_equal(osdm_patch_eval_basis(pt, p, u, v, 2, 0, wf, &fast, c->ws, &err), OSDM_OK);
            assert_int_equal(fast, 1);
            assert_int_equal(osdm_patch_eval_basis(pt, p, u, v, 2, 1, wr, &fast, c->ws, &err), OSDM_OK);
            assert_int_equal(fast, 0);
            const int ncv = pt->patch[p].ncv;
            for (int d = 0; d < 6; ++d)
                wb = fmax(wb, st_maxdiff(wf + d * ncv, wr + d * ncv, ncv) / st_maxabs(wr + d * ncv, ncv));
            double ea[18], eb[18], ga[6], gb[6], ha[9], hb[9], sc[2];
            assert_int_equal(st_eval(c, face, u, v, 0, ea), 0);
            assert_int_equal(st_eval(c, face, u, v, 1, eb), 0);
            st_chart_scales(c, face, u, v, sc);
            st_to_chart(osdm_spline_atlas(c->s), face, ea, ga, ha);
            st_to_chart(osdm_spline_atlas(c->s), face, eb, gb, hb);
            wdat = fmax(wdat, st_maxdiff(ea, eb, 3) / c->diag);
            wdat = fmax(wdat, st_maxdiff(ga, gb, 6) / sc[0]);
            wdat = fmax(wdat, st_maxdiff(ha, hb, 9) / sc[1]);
        }
        osdm_spline_info in;
        osdm_spline_get_info(c->s, &in);
        print_message("n=%d fast path: %d of %d random points in cores (core area %.3f), fast vs full: weights %.1e, "
                      "data %.1e (position / diagonal, derivatives conditioned)\n",
                      3 - i, ncore, npts, in.core_area_fraction, wb, wdat);
        assert_true(ncore > npts / 20);
        assert_true(wb <= 1e-12);
        assert_true(wdat <= 1e-12);
        free(wf);
        free(wr);
    }
}

/* Chart-linear data (the developed atlas coordinates around a face) is reproduced exactly,
 * on the faces whose control points' stencils all lie in the development (10 rings: the
 * default, fitted stencils reach a few rings). */
static void test_chart_linear_reproduction(void **state)
{
    fixture *f = *state;
    const osdm_mesh *m = f->m;
    for (int i = 0; i < 2; ++i) {
        st_spline *c = &f->sp[i];
        const osdm_atlas *a = osdm_spline_atlas(c->s);
        const int nf = m->nf, nv = m->nv, D = 10;
        int *depth = malloc(sizeof(int) * (size_t)nf), *queue = malloc(sizeof(int) * (size_t)nf);
        osdm_rigid2 *map = malloc(sizeof *map * (size_t)nf);
        double *data = calloc((size_t)nv * 2, sizeof(double));
        unsigned char *have = calloc((size_t)nv, 1);
        for (int t = 0; t < nf; ++t) depth[t] = -1;
        int f0 = nf / 3, head = 0, tail = 0;
        depth[f0] = 0;
        map[f0] = osdm_rigid2_identity();
        queue[tail++] = f0;
        while (head < tail) {
            int t = queue[head++];
            for (int q = 0; q < 3; ++q) {
                int v = m->tri[3 * t + q];
                double p[2];
                osdm_rigid2_apply(&map[t], a->corner + 6 * t + 2 * q, p);
                if (!have[v]) {
                    have[v] = 1;
                    data[2 * v] = p[0];
                    data[2 * v + 1] = p[1];
                } else {
                    assert_true(hypot(p[0] - data[2 * v], p[1] - data[2 * v + 1]) < 1e-12);
                }
            }
            if (depth[t] == D) continue;
            for (int q = 0; q < 3; ++q) {
                int g = m->twin[3 * t + q];
                if (depth[g / 3] >= 0) continue;
                depth[g / 3] = depth[t] + 1;
                map[g / 3] = osdm_rigid2_compose(&map[t], &a->to_face[3 * t + q]);
                queue[tail++] = g / 3;
            }
        }
        const osdm_spline *s = c->s;
        const int ncp = osdm_spline_num_control_points(s);
        double *cp = malloc(sizeof(double) * 2 * (size_t)ncp);
        osdm_error err;
        assert_int_equal(osdm_spline_control_values(s, data, 2, cp, &err), OSDM_OK);
        const int *off, *idx;
        const double *wts;
        osdm_spline_control_stencils(s, &off, &idx, &wts);
        enum { NP = 400 };
        int faces[NP], np = 0;
        double uv[2 * NP], expect[6 * NP];
        st_rng r = {31};
        for (int k = 0; k < 20 * NP && np < NP; ++k) {
            int t = queue[st_rndi(&r, tail)];
            const int *cvs;
            int ncv = osdm_spline_patch_vertices(s, t, &cvs), inside = 1;
            for (int j = 0; j < ncv && inside; ++j)
                for (int q = off[cvs[j]]; q < off[cvs[j] + 1]; ++q) inside &= have[idx[q]];
            if (!inside) continue;
            double u, v;
            st_rnd_uv(&r, 0, &u, &v);
            const double *q = a->corner + 6 * t;
            double x[2] = {(1 - u - v) * q[0] + u * q[2] + v * q[4], (1 - u - v) * q[1] + u * q[3] + v * q[5]}, y[2];
            osdm_rigid2_apply(&map[t], x, y);
            double e1[2] = {q[2] - q[0], q[3] - q[1]}, e2[2] = {q[4] - q[0], q[5] - q[1]}, r1[2], r2[2];
            osdm_rigid2_rotate(&map[t], e1, r1);
            osdm_rigid2_rotate(&map[t], e2, r2);
            faces[np] = t;
            uv[2 * np] = u;
            uv[2 * np + 1] = v;
            double *ex = expect + 6 * np;
            ex[0] = y[0], ex[1] = y[1], ex[2] = r1[0], ex[3] = r1[1], ex[4] = r2[0], ex[5] = r2[1];
            ++np;
        }
        assert_true(np > NP / 2);
        double P[2 * NP], Du[2 * NP], Dv[2 * NP], Duu[2 * NP], Duv[2 * NP], Dvv[2 * NP];
        osdm_eval_output o = {P, Du, Dv, Duu, Duv, Dvv};
        assert_int_equal(osdm_spline_evaluate(s, np, faces, uv, cp, 2, &o, 0, &err), OSDM_OK);
        double ext = 0, wp = 0, wd = 0, w2 = 0;
        for (int k = 0; k < np; ++k) {
            const double *ex = expect + 6 * k;
            ext = fmax(ext, hypot(ex[0], ex[1]));
            wp = fmax(wp, fmax(fabs(P[2 * k] - ex[0]), fabs(P[2 * k + 1] - ex[1])));
            double sc = fmax(hypot(ex[2], ex[3]), hypot(ex[4], ex[5]));
            wd = fmax(wd, fmax(fmax(fabs(Du[2 * k] - ex[2]), fabs(Du[2 * k + 1] - ex[3])),
                               fmax(fabs(Dv[2 * k] - ex[4]), fabs(Dv[2 * k + 1] - ex[5]))) / sc);
            w2 = fmax(w2, fmax(fmax(fabs(Duu[2 * k]), fabs(Duv[2 * k])), fabs(Dvv[2 * k])) / sc);
            w2 = fmax(w2, fmax(fmax(fabs(Duu[2 * k + 1]), fabs(Duv[2 * k + 1])), fabs(Dvv[2 * k + 1])) / sc);
        }
        wp /= ext;
        print_message("n=%d chart-linear data over %d faces: %d points, position %.1e (relative to %.3g), first "
                      "derivatives %.1e, second %.1e\n",
                      3 - i, tail, np, wp, ext, wd, w2);
        assert_true(wp <= 1e-10 && wd <= 1e-10 && w2 <= 1e-8);
        free(depth);
        free(queue);
        free(map);
        free(data);
        free(have);
        free(cp);
    }
}

/* The same points on 1 and 2 threads give bit-identical results. */
static void test_threads(void **state)
{
    fixture *f = *state;
    const osdm_spline *s = f->sp[0].s;
    const int nf = osdm_mesh_num_triangles(f->m), R = 4, per = (R + 1) * (R + 2) / 2, np = nf * per;
    int *faces = malloc(sizeof(int) * (size_t)np);
    double *uv = malloc(sizeof(double) * 2 * (size_t)np);
    int k = 0;
    for (int t = 0; t < nf; ++t)
        for (int j = 0; j <= R; ++j)
            for (int i = 0; i + j <= R; ++i, ++k) {
                faces[k] = t;
                uv[2 * k] = (double)i / R;
                uv[2 * k + 1] = (double)j / R;
            }
    double *o1 = malloc(sizeof(double) * 18 * (size_t)np), *o2 = malloc(sizeof(double) * 18 * (size_t)np);
    osdm_eval_output a = {o1, o1 + 3 * np, o1 + 6 * np, o1 + 9 * np, o1 + 12 * np, o1 + 15 * np};
    osdm_eval_output b = {o2, o2 + 3 * np, o2 + 6 * np, o2 + 9 * np, o2 + 12 * np, o2 + 15 * np};
    osdm_error err;
    assert_int_equal(osdm_spline_evaluate(s, np, faces, uv, f->sp[0].ctrl, 3, &a, 1, &err), OSDM_OK);
    assert_int_equal(osdm_spline_evaluate(s, np, faces, uv, f->sp[0].ctrl, 3, &b, 2, &err), OSDM_OK);
    assert_memory_equal(o1, o2, sizeof(double) * 18 * (size_t)np);
    /* and equal to one-point evaluation */
    for (int i = 0; i < np; i += 97) {
        double e[18];
        assert_int_equal(st_eval(&f->sp[0], faces[i], uv[2 * i], uv[2 * i + 1], 0, e), 0);
        for (int q = 0; q < 3; ++q) assert_true(fabs(e[q] - o1[3 * i + q]) <= 1e-14 * f->sp[0].diag);
    }
    free(faces);
    free(uv);
    free(o1);
    free(o2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_all_faces_evaluable),
        cmocka_unit_test(test_partition_of_unity),
        cmocka_unit_test(test_chart_independence),
        cmocka_unit_test(test_per_face_developments),
        cmocka_unit_test(test_derivatives),
        cmocka_unit_test(test_fast_path),
        cmocka_unit_test(test_chart_linear_reproduction),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
