/* test_spline_control_fit.c: fitted control points (OSDM_CONTROL_FIT, core/controlnet_fit.c)
 * against the Greville ones. On the closed genus-1 dev meshes the fitted spline (chart fit)
 * has no curvature spikes along the mesh edges (the Greville spline's 99th percentile and
 * maximum of |H| fall by large factors, the maximum stays within a small factor of the 99th
 * percentile) and stays near the mesh; on eight.off and 3holes.off (zeros of the form: the
 * tangent-plane fit) the same, less strictly; every stencil sums to 1; components with a
 * cone of the flat metric keep the Greville stencils exactly, a pole's within 5 edge lengths
 * of it; a saved spline keeps its kind and stencils. (Linear precision with fitted points: test_spline_boundary.) */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "osdm/osdm_spline_io.h"
#include "spline_testutil.h"

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

typedef struct curv_figures {
    double p99, max; /* of |H| x diagonal over a grid of every face */
} curv_figures;

/* on a lattice of G (G + 1) / 2 points per face */
static curv_figures curvature(st_spline *c, int G)
{
    const int nf = c->m->nf;
    double *hs = malloc(sizeof(double) * (size_t)nf * G * G);
    int n = 0;
    for (int f = 0; f < nf; ++f)
        for (int a = 0; a < G; ++a)
            for (int b = 0; a + b < G; ++b) {
                double e[18], nrm[3], H, K;
                assert_int_equal(st_eval(c, f, (a + 1.0 / 3) / G, (b + 1.0 / 3) / G, 0, e), 0);
                st_curvature(e, nrm, &H, &K);
                assert_true(isfinite(H));
                hs[n++] = fabs(H) * c->diag;
            }
    qsort(hs, (size_t)n, sizeof *hs, cmp_double);
    curv_figures r = {hs[(int)(0.99 * (n - 1))], hs[n - 1]};
    free(hs);
    return r;
}

static void build(st_spline *c, osdm_mesh *m, osdm_atlas_kind atlas, osdm_control_kind kind)
{
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    o.atlas = atlas;
    o.control_points = kind;
    assert_int_equal(st_build_opts(c, m, &o), 0);
}

static void check_sums(const osdm_spline *s)
{
    const int *off, *idx;
    const double *w;
    osdm_spline_control_stencils(s, &off, &idx, &w);
    double worst = 0;
    for (int i = 0; i < osdm_spline_num_control_points(s); ++i) {
        double sum = 0;
        for (int k = off[i]; k < off[i + 1]; ++k) sum += w[k];
        worst = fmax(worst, fabs(sum - 1));
    }
    assert_true(worst <= 1e-12);
}

/* The two splines' control-point stencil tables are equal entry for entry. */
static void assert_same_stencils(const osdm_spline *a, const osdm_spline *b)
{
    const int *oa, *ia, *ob, *ib;
    const double *wa, *wb;
    osdm_spline_control_stencils(a, &oa, &ia, &wa);
    osdm_spline_control_stencils(b, &ob, &ib, &wb);
    const int ncp = osdm_spline_num_control_points(a);
    assert_int_equal(osdm_spline_num_control_points(b), ncp);
    assert_memory_equal(oa, ob, sizeof(int) * (size_t)(ncp + 1));
    assert_memory_equal(ia, ib, sizeof(int) * (size_t)oa[ncp]);
    assert_memory_equal(wa, wb, sizeof(double) * (size_t)oa[ncp]);
}

/* p99 and max: the fitted spline's |H| against the Greville one's, at most these fractions;
 * peak: its maximum against its own 99th percentile, at most this; G: curvature's lattice. */
static void check_fair(const char *name, double p99, double max, double peak, int G)
{
    osdm_mesh *m = st_load_shared(name);
    assert_non_null(m);
    st_spline g, f;
    build(&g, m, OSDM_ATLAS_AUTO, OSDM_CONTROL_GREVILLE);
    build(&f, m, OSDM_ATLAS_AUTO, OSDM_CONTROL_FIT);
    osdm_spline_info in;
    osdm_spline_get_info(f.s, &in);
    assert_int_equal(in.control_kind, OSDM_CONTROL_FIT);
    assert_int_equal(in.control_fitted, in.control_points); /* every row fitted */
    check_sums(f.s);
    const curv_figures cg = curvature(&g, G), cf = curvature(&f, G);
    /* the fitted surface stays near the Greville one (which follows the mesh to ~1e-3) */
    double dmax = 0;
    st_rng r = {5};
    for (int i = 0; i < 4000; ++i) {
        const int face = st_rndi(&r, m->nf);
        double u, v, eg[18], ef[18];
        st_rnd_uv(&r, 0, &u, &v);
        assert_int_equal(st_eval(&g, face, u, v, 0, eg), 0);
        assert_int_equal(st_eval(&f, face, u, v, 0, ef), 0);
        dmax = fmax(dmax, st_maxdiff(eg, ef, 3) / g.diag);
    }
    print_message("%s: |H| x diagonal, Greville p99 %.1f max %.1f; fitted p99 %.1f max %.1f; the surfaces %.2e "
                  "of the diagonal apart\n",
                  name, cg.p99, cg.max, cf.p99, cf.max, dmax);
    assert_true(cf.p99 < p99 * cg.p99);
    assert_true(cf.max < max * cg.max);
    assert_true(cf.max < peak * cf.p99);
    assert_true(dmax < 1e-2);
    st_free(&g);
    st_free(&f);
    osdm_mesh_destroy(m);
}

static void test_torus_is_fair(void **state)
{
    (void)state;
    check_fair("torus.off", 0.3, 0.3, 3, 6);
}

static void test_knot_is_fair(void **state)
{
    (void)state;
    check_fair("knot.obj", 0.3, 0.3, 3, 6);
}

/* eight.off: two zeros of the form, the tangent-plane fit (measured: p99 102 -> 21, max 210 -> 51) */
static void test_eight_is_fair(void **state)
{
    (void)state;
    check_fair("eight.off", 0.4, 0.5, 3, 6);
}

/* 3holes.off: four zeros, and a place where the surface folds back within three rings of
 * vertices (a fit that took the other sheet's vertices made |H| x diag 3.6e4 there). The
 * fitted spline's largest |H| sits at that fold, about 18 x its 99th percentile (Loop's
 * largest is 2 x its own there, 29 against the fit's 300): the bounds are regression bounds
 * (measured 0.28, 0.47, 18.6). */
static void test_3holes_is_fair(void **state)
{
    (void)state;
    check_fair("3holes.off", 0.35, 0.6, 25, 4);
}

/* A component with a cone of the flat metric keeps the Greville stencils, entry for entry. */
static void test_cones_keep_greville(void **state)
{
    (void)state;
    osdm_mesh *m = st_load_shared("eight.off");
    assert_non_null(m);
    st_spline g, f;
    build(&g, m, OSDM_ATLAS_CONE, OSDM_CONTROL_GREVILLE); /* one cone of 6 pi */
    build(&f, m, OSDM_ATLAS_CONE, OSDM_CONTROL_FIT);
    osdm_spline_info in;
    osdm_spline_get_info(f.s, &in);
    assert_int_equal(in.control_kind, OSDM_CONTROL_FIT);
    assert_int_equal(in.control_fitted, 0);
    assert_same_stencils(g.s, f.s);
    st_free(&g);
    st_free(&f);
    osdm_mesh_destroy(m);
}

/* A genus-0 component's pole: within 5 mean edge lengths (of the pole's star) of the pole the
 * rows are the Greville rows, entry for entry; farther out they are the tangent-plane fit's
 * (blended in up to 10 edge lengths), so some differ; every row sums to 1. */
static void test_pole_keeps_greville_near_it(void **state)
{
    (void)state;
    osdm_mesh *m = st_load_shared("decimated-knight.off");
    assert_non_null(m);
    st_spline g, f;
    build(&g, m, OSDM_ATLAS_AUTO, OSDM_CONTROL_GREVILLE);
    build(&f, m, OSDM_ATLAS_AUTO, OSDM_CONTROL_FIT);
    check_sums(f.s);
    const int pv = osdm_spline_singular_point_at(f.s, 0).vertex;
    const double *pos = osdm_mesh_positions(m), *z = pos + 3 * (size_t)pv;
    double L = 0;
    int nl = 0;
    for (int h = m->vert_he[pv], h0 = h; h >= 0;) {
        L += osdm_mesh_he_length(m, h);
        ++nl;
        h = osdm_he_rotate_ccw(m, h);
        if (h == h0) break;
    }
    L /= nl;
    const int *og, *ig, *of, *iff;
    const double *wg, *wf;
    osdm_spline_control_stencils(g.s, &og, &ig, &wg);
    osdm_spline_control_stencils(f.s, &of, &iff, &wf);
    const int ncp = osdm_spline_num_control_points(g.s);
    assert_int_equal(osdm_spline_num_control_points(f.s), ncp);
    int near = 0, differ = 0;
    for (int i = 0; i < ncp; ++i) {
        double site[3] = {0, 0, 0};
        for (int k = og[i]; k < og[i + 1]; ++k)
            for (int c = 0; c < 3; ++c) site[c] += wg[k] * pos[3 * (size_t)ig[k] + c];
        const double d = sqrt((site[0] - z[0]) * (site[0] - z[0]) + (site[1] - z[1]) * (site[1] - z[1]) +
                              (site[2] - z[2]) * (site[2] - z[2])) / L;
        const int same = of[i + 1] - of[i] == og[i + 1] - og[i] &&
                         !memcmp(iff + of[i], ig + og[i], sizeof(int) * (size_t)(og[i + 1] - og[i])) &&
                         !memcmp(wf + of[i], wg + og[i], sizeof(double) * (size_t)(og[i + 1] - og[i]));
        if (d < 4.9) {
            ++near;
            assert_true(same);
        }
        differ += !same;
    }
    osdm_spline_info in;
    osdm_spline_get_info(f.s, &in);
    print_message("decimated-knight.off: %d of %d rows fitted (blended), %d rows within 5 edge lengths of the pole "
                  "kept\n", differ, ncp, near);
    assert_true(near > 0);
    assert_true(differ > ncp / 4); /* 2,009 of 5,065: the knight is small against its pole star's edges */
    assert_int_equal(in.control_fitted, differ);
    st_free(&g);
    st_free(&f);
    osdm_mesh_destroy(m);
}

/* A saved spline keeps the kind (OPTS) and the fitted stencils. */
static void test_saved_keeps_kind(void **state)
{
    (void)state;
    osdm_mesh *m = st_load_shared("torus.off");
    assert_non_null(m);
    st_spline f;
    build(&f, m, OSDM_ATLAS_AUTO, OSDM_CONTROL_FIT);
    void *buf = NULL;
    size_t size = 0;
    osdm_error err;
    assert_int_equal(osdm_spline_save(f.s, &buf, &size, &err), OSDM_OK);
    osdm_spline *l = NULL;
    assert_int_equal(osdm_spline_load(buf, size, &l, &err), OSDM_OK);
    osdm_spline_info in;
    osdm_spline_get_info(l, &in);
    assert_int_equal(in.control_kind, OSDM_CONTROL_FIT);
    assert_same_stencils(f.s, l);
    osdm_spline_destroy(l);
    free(buf);
    st_free(&f);
    osdm_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torus_is_fair),
        cmocka_unit_test(test_knot_is_fair),
        cmocka_unit_test(test_eight_is_fair),
        cmocka_unit_test(test_3holes_is_fair),
        cmocka_unit_test(test_cones_keep_greville),
        cmocka_unit_test(test_pole_keeps_greville_near_it),
        cmocka_unit_test(test_saved_keeps_kind),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
