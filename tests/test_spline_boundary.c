/* test_spline_boundary.c: the spline on meshes with boundary (issue 8): the flat
 * cone-metric atlas with the boundary's own curvature and the phantom strip
 * (core/phantom.h). Linear precision on flat meshes rigidly placed in 3-D (every
 * point, boundary faces included, is its face's barycentric point; Du and Dv are
 * the face's edge vectors), partition of unity up to the boundary and continuity
 * across the edges of boundary faces on face.off, and the torus through the cone
 * atlas. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "spline_testutil.h"
#include "test_meshes.h"

/* A rigid motion of the plane z = 0 into 3-D: rotation about an oblique axis, then a shift. */
static void place_rigidly(test_mesh *t)
{
    const double ax[3] = {0.48, -0.6, 0.64}, an = 0.9; /* unit axis, angle */
    const double c = cos(an), s = sin(an), shift[3] = {3.5, -1.25, 7};
    for (int v = 0; v < t->nv; ++v) {
        double *p = t->pos + 3 * v, q[3];
        const double d = ax[0] * p[0] + ax[1] * p[1] + ax[2] * p[2];
        const double x[3] = {ax[1] * p[2] - ax[2] * p[1], ax[2] * p[0] - ax[0] * p[2], ax[0] * p[1] - ax[1] * p[0]};
        for (int k = 0; k < 3; ++k) q[k] = c * p[k] + s * x[k] + (1 - c) * d * ax[k] + shift[k];
        memcpy(p, q, sizeof q);
    }
}

/* Moves interior vertices of a flat mesh in the plane (still flat, no longer regular). */
static void jitter_interior(test_mesh *t, const osdm_mesh *m, double amount, uint64_t seed)
{
    st_rng r = {seed};
    for (int v = 0; v < t->nv; ++v) {
        int h = m->vert_he[v];
        if (h < 0 || m->twin[h] < 0) continue; /* boundary vertices stay */
        t->pos[3 * v] += amount * (st_rnd(&r) - 0.5);
        t->pos[3 * v + 1] += amount * (st_rnd(&r) - 0.5);
    }
}

static void linear_precision(test_mesh t, double jitter, const char *name, osdm_control_kind control)
{
    osdm_error err;
    osdm_mesh *m0 = tm_build(&t, &err);
    assert_non_null(m0);
    if (jitter > 0) jitter_interior(&t, m0, jitter, 7);
    osdm_mesh_destroy(m0);
    place_rigidly(&t);
    osdm_mesh *m = tm_build(&t, &err);
    assert_non_null(m);
    st_spline c;
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    o.singular_refinement = 0;
    o.control_points = control;
    assert_int_equal(st_build_opts(&c, m, &o), 0);
    osdm_spline_info in;
    osdm_spline_get_info(c.s, &in);
    assert_int_equal(in.control_kind, (int)control);
    if (control == OSDM_CONTROL_FIT) assert_true(in.control_fitted > 0);
    assert_int_equal(in.cone_components, 1);
    assert_int_equal(in.holomorphic_components, 0);
    assert_true(in.phantom_faces > 0);
    assert_int_equal(in.boundary_weak_vertices, 0);
    assert_int_equal(osdm_spline_num_singular_points(c.s), 0);
    const double *p = osdm_mesh_positions(m);
    double worst_p = 0, worst_d = 0;
    int boundary_faces = 0;
    st_rng r = {11};
    for (int f = 0; f < m->nf; ++f) {
        assert_true(osdm_spline_face_evaluable(c.s, f)); /* boundary faces too */
        int on_boundary = 0;
        for (int k = 0; k < 3; ++k) on_boundary |= m->twin[m->vert_he[m->tri[3 * f + k]]] < 0;
        boundary_faces += on_boundary;
        const double *q0 = p + 3 * m->tri[3 * f], *q1 = p + 3 * m->tri[3 * f + 1], *q2 = p + 3 * m->tri[3 * f + 2];
        for (int i = 0; i < 12; ++i) {
            double u, v;
            if (i < 3) { /* corners */
                u = i == 1;
                v = i == 2;
            } else if (i < 6) { /* edge points */
                double s = st_rnd(&r);
                u = i == 3 ? s : (i == 4 ? 1 - s : 0);
                v = i == 3 ? 0 : (i == 4 ? s : 1 - s);
            } else {
                st_rnd_uv(&r, 0, &u, &v);
            }
            double e[18];
            assert_int_equal(st_eval(&c, f, u, v, 0, e), 0);
            for (int k = 0; k < 3; ++k) {
                double want = (1 - u - v) * q0[k] + u * q1[k] + v * q2[k];
                worst_p = fmax(worst_p, fabs(e[k] - want) / c.diag);
                worst_d = fmax(worst_d, fabs(e[3 + k] - (q1[k] - q0[k])) / c.diag);
                worst_d = fmax(worst_d, fabs(e[6 + k] - (q2[k] - q0[k])) / c.diag);
            }
        }
    }
    print_message("%s (%s control points): %d faces (%d at the boundary), %d phantom faces: |P - barycentric "
                  "point| <= %.2e, |D - edge vector| <= %.2e of the diagonal\n",
                  name, control == OSDM_CONTROL_FIT ? "fitted" : "Greville", m->nf, boundary_faces, in.phantom_faces,
                  worst_p, worst_d);
    assert_true(boundary_faces > 0);
    assert_true(worst_p <= 1e-9);
    assert_true(worst_d <= 1e-9);
    st_free(&c);
    osdm_mesh_destroy(m);
    tm_free(&t);
}

static void test_flat_disk_linear_precision(void **state)
{
    (void)state;
    for (int k = OSDM_CONTROL_GREVILLE; k <= OSDM_CONTROL_FIT; ++k) {
        linear_precision(tm_disk(5, 12), 0, "disk", (osdm_control_kind)k);
        linear_precision(tm_disk(6, 10), 0.02, "jittered disk", (osdm_control_kind)k);
    }
}

/* tm_grid(8) without two blocks of 2 x 2 squares: three boundary loops, Euler characteristic
 * -1 (fitted control points there come from the tangent-plane fit, controlnet.h). */
static test_mesh grid_with_two_holes(void)
{
    const int n = 8;
    test_mesh t = tm_grid(n);
    int k = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const int hole = i >= 3 && i < 5 && ((j >= 1 && j < 3) || (j >= 5 && j < 7));
            for (int q = 0; q < 2 && !hole; ++q, ++k)
                memmove(t.tri + 3 * k, t.tri + 3 * (2 * (i * n + j) + q), sizeof(int) * 3);
        }
    t.nf = k;
    return t;
}

static void test_flat_grid_and_annulus_linear_precision(void **state)
{
    (void)state;
    for (int k = OSDM_CONTROL_GREVILLE; k <= OSDM_CONTROL_FIT; ++k) {
        linear_precision(tm_grid(6), 0.3, "grid (corners of pi/2)", (osdm_control_kind)k);
        linear_precision(tm_annulus(4, 16), 0, "annulus (two boundary loops)", (osdm_control_kind)k);
        linear_precision(grid_with_two_holes(), 0.2, "grid with two holes (Euler characteristic -1)",
                         (osdm_control_kind)k);
    }
}

/* Partition of unity at random points of every evaluable face, weights of P summing to 1 and of
 * each derivative to 0. */
static double partition_of_unity(st_spline *c, int faces_lo, int faces_hi, int per_face, int *boundary_checked)
{
    const osdm_mesh *m = c->m;
    int maxcv = osdm_spline_max_patch_size(c->s);
    double *w = malloc(sizeof(double) * 6 * (size_t)maxcv);
    st_rng r = {5};
    double worst = 0;
    *boundary_checked = 0;
    for (int f = faces_lo; f < faces_hi; ++f) {
        if (!osdm_spline_face_evaluable(c->s, f)) continue;
        int on_boundary = 0;
        for (int k = 0; k < 3; ++k) on_boundary |= m->twin[m->vert_he[m->tri[3 * f + k]]] < 0;
        *boundary_checked += on_boundary;
        const int ncv = osdm_spline_patch_vertices(c->s, f, NULL);
        for (int i = 0; i < per_face; ++i) {
            double u, v;
            st_rnd_uv(&r, 0, &u, &v);
            osdm_error err;
            assert_int_equal(osdm_spline_evaluate_basis(c->s, f, u, v, w, w + ncv, w + 2 * ncv, w + 3 * ncv,
                                                        w + 4 * ncv, w + 5 * ncv, NULL, &err),
                             OSDM_OK);
            for (int d = 0; d < 6; ++d) {
                double sum = 0, mag = 0;
                for (int j = 0; j < ncv; ++j) {
                    sum += w[d * ncv + j];
                    mag += fabs(w[d * ncv + j]);
                }
                worst = fmax(worst, d == 0 ? fabs(sum - 1) : fabs(sum) / fmax(mag, 1));
            }
        }
    }
    free(w);
    return worst;
}

static void test_face_off_reaches_the_boundary(void **state)
{
    (void)state;
    osdm_mesh *m = st_load_shared("face.off");
    assert_non_null(m);
    st_spline c;
    assert_int_equal(st_build(&c, m, 3, 0), 0);
    osdm_spline_info in;
    osdm_spline_get_info(c.s, &in);
    assert_int_equal(in.cone_components, 1);
    assert_true(in.cone_metric_residual <= 1e-10);
    /* faces not evaluable: only those with a corner at a boundary vertex the strip could not extend */
    int bad = 0, boundary = 0;
    for (int f = 0; f < m->nf; ++f) {
        int on_boundary = 0;
        for (int k = 0; k < 3; ++k) on_boundary |= m->twin[m->vert_he[m->tri[3 * f + k]]] < 0;
        boundary += on_boundary;
        if (osdm_spline_face_evaluable(c.s, f)) continue;
        ++bad;
        assert_int_equal(c.pt->reason[f], OSDM_PATCH_BOUNDARY);
    }
    int checked;
    double pu = partition_of_unity(&c, 0, m->nf, 6, &checked);
    print_message("face.off: %d faces, %d at the boundary (%d of them evaluated), %d not evaluable "
                  "(%d weak boundary vertices), %d phantom faces; partition of unity %.2e; "
                  "flat metric residual %.2e in %d Newton steps\n",
                  m->nf, boundary, checked, bad, in.boundary_weak_vertices, in.phantom_faces, pu,
                  in.cone_metric_residual, in.cone_metric_iterations);
    assert_true(pu <= 1e-12);
    assert_true(checked >= boundary - 3 * in.boundary_weak_vertices);
    assert_true(bad <= 3 * in.boundary_weak_vertices);

    /* continuity across the interior edges of boundary faces: a point on the edge through both faces
     * (position, normal, mean and Gaussian curvature: the frames of a rigid atlas differ by rotations) */
    double dp = 0, dn = 0, dh = 0, dk = 0, hscale = 0;
    st_rng r = {3};
    int pairs = 0;
    for (int h = 0; h < 3 * m->nf; ++h) {
        int g = m->twin[h];
        if (g < 0 || g < h) continue;
        int fa = h / 3, fb = g / 3, touch = 0;
        if (!osdm_spline_face_evaluable(c.s, fa) || !osdm_spline_face_evaluable(c.s, fb)) continue;
        for (int k = 0; k < 3; ++k)
            touch |= m->twin[m->vert_he[m->tri[3 * fa + k]]] < 0 || m->twin[m->vert_he[m->tri[3 * fb + k]]] < 0;
        if (!touch) continue;
        double s = st_rnd(&r), la[3] = {0, 0, 0}, lb[3] = {0, 0, 0};
        la[h % 3] = 1 - s; /* origin(h) = dest(g) */
        la[(h % 3 + 1) % 3] = s;
        lb[(g % 3 + 1) % 3] = 1 - s;
        lb[g % 3] = s;
        double ea[18], eb[18], na[3], nb[3], Ha, Ka, Hb, Kb;
        assert_int_equal(st_eval(&c, fa, la[1], la[2], 0, ea), 0);
        assert_int_equal(st_eval(&c, fb, lb[1], lb[2], 0, eb), 0);
        st_curvature(ea, na, &Ha, &Ka);
        st_curvature(eb, nb, &Hb, &Kb);
        dp = fmax(dp, st_maxdiff(ea, eb, 3) / c.diag);
        dn = fmax(dn, st_angle(na, nb));
        dh = fmax(dh, fabs(Ha - Hb));
        dk = fmax(dk, fabs(Ka - Kb));
        hscale = fmax(hscale, fmax(fabs(Ha), fabs(Hb)));
        ++pairs;
    }
    print_message("face.off: %d shared edges of boundary faces, one point each through both faces: position "
                  "%.2e (diagonal), normal %.2e rad, |H| %.2e and |K| %.2e x diag^2 (max |H| x diag %.3g)\n",
                  pairs, dp, dn, dh * c.diag, dk * c.diag * c.diag, hscale * c.diag);
    assert_true(pairs > 100);
    assert_true(dp <= 1e-12);
    assert_true(dn <= 1e-9);
    assert_true(dh <= 1e-6 * hscale);
    assert_true(dk <= 1e-6 * hscale * hscale);
    st_free(&c);
    osdm_mesh_destroy(m);
}

static void test_torus_cone_atlas(void **state)
{
    (void)state;
    osdm_mesh *m = st_load_shared("torus.off");
    assert_non_null(m);
    st_spline c;
    assert_int_equal(st_build_atlas(&c, m, 3, 0, OSDM_ATLAS_CONE), 0);
    osdm_spline_info in;
    osdm_spline_get_info(c.s, &in);
    assert_int_equal(in.cone_components, 1);
    assert_int_equal(in.holomorphic_components, 0);
    assert_int_equal(in.phantom_faces, 0);
    assert_int_equal(in.patches, m->nf);
    assert_int_equal(osdm_spline_num_singular_points(c.s), 0);
    int checked;
    double pu = partition_of_unity(&c, 0, m->nf, 4, &checked);
    print_message("torus.off through the flat metric: partition of unity %.2e, residual %.2e\n", pu,
                  in.cone_metric_residual);
    assert_true(pu <= 1e-12);
    assert_true(in.cone_metric_residual <= 1e-10);
    st_free(&c);
    osdm_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_disk_linear_precision),
        cmocka_unit_test(test_flat_grid_and_annulus_linear_precision),
        cmocka_unit_test(test_face_off_reaches_the_boundary),
        cmocka_unit_test(test_torus_cone_atlas),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
