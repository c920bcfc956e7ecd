/* test_conemetric.c: flat cone metrics (core/conemetric.h) and the metric atlas
 * (osdm_atlas_from_metric, core/atlas.h): the Lobachevsky function, energy
 * gradient and Hessian against finite differences (also across degenerate
 * triangles), flat tori, one cone 2 pi (2g - 1) on the genus 2, 3 and 4 shared
 * meshes (3 and 4 after osdm_conemetric_split_star; 4 after the existence condition
 * osdm_conemetric_cone_slack is restored too), Dirichlet boundaries and
 * removed regions, Gauss-Bonnet refusal, the non-convergence error, frames and
 * transitions of the atlas, and osdm_atlas_from_cone_metric.
 *
 * Not a timed test. `test_conemetric --bench MESH [ROUNDS]` prints the figures and wall
 * time of osdm_atlas_from_cone_metric on one mesh (the 80k-face benchmark), after ROUNDS
 * rounds of osdm_conemetric_split_star around the cone vertex when given. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "conemetric.h"
#include "forms.h"
#include "osdm/osdm_io.h"
#include "refine.h"
#include "test_meshes.h"

#define PI 3.14159265358979323846

#define ASSERT_LE(a, b)                                                                   \
    do {                                                                                  \
        double a_ = (a), b_ = (b);                                                        \
        if (!(a_ <= b_)) fail_msg("%s = %.6g, expected <= %.6g", #a, a_, b_);             \
    } while (0)
#define ASSERT_NEAR(a, b, tol)                                                            \
    do {                                                                                  \
        double a_ = (a), b_ = (b);                                                        \
        if (!(fabs(a_ - b_) <= (tol))) fail_msg("%s = %.17g, expected %.17g", #a, a_, b_); \
    } while (0)

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static double urand(void) /* [0, 1) */
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static osdm_mesh *load_path(const char *path)
{
    osdm_mesh_arrays a;
    osdm_error err = {0, ""};
    osdm_status st = strstr(path, ".obj") ? osdm_read_obj(path, NULL, &a, &err) : osdm_read_off(path, NULL, &a, &err);
    if (st) fail_msg("%s: %s", path, err.message);
    osdm_mesh_desc d = {a.num_vertices, a.positions, a.num_faces, a.face_sizes, a.face_vertices};
    osdm_mesh *m = NULL;
    if (osdm_mesh_create(&d, &m, &err)) fail_msg("%s: %s", path, err.message);
    osdm_mesh_arrays_free(&a);
    return m;
}

static osdm_mesh *load_shared(const char *name)
{
    char path[1024];
    return load_path(tm_shared_path(name, path, sizeof path));
}

static osdm_mesh *build(test_mesh *t)
{
    osdm_error err = {0, ""};
    osdm_mesh *m = tm_build(t, &err);
    if (!m) fail_msg("%s", err.message);
    return m;
}

/* Frame checks shared by the atlas tests: each domain face's corners follow osdm_atlas_from_metric's
 * convention and reproduce the edge lengths (len; NULL: neither is checked),
 * each to_face takes the shared edge's endpoints onto the other face's (relative 1e-12), rotations are
 * unit (faces flagged flipped are skipped), faces are positively oriented unless flagged. Returns the
 * number of flipped faces. */
static int check_frames(const osdm_mesh *m, const osdm_atlas *a, const double *len)
{
    assert_int_equal(a->translation_only, 0);
    int flipped = 0;
    for (int t = 0; t < m->nf; ++t) {
        if (!a->in_domain[t]) continue;
        const double *c = a->corner + 6 * t;
        if (len) assert_true(c[0] == 0 && c[1] == 0 && c[3] == 0 && c[2] > 0);
        if (a->flipped[t]) {
            ++flipped;
            continue;
        }
        assert_true((c[2] - c[0]) * (c[5] - c[1]) - (c[3] - c[1]) * (c[4] - c[0]) > 0);
        for (int k = 0; k < 3 && len; ++k) {
            const double *p = c + 2 * k, *q = c + 2 * ((k + 1) % 3);
            double l = len[m->he_edge[3 * t + k]];
            ASSERT_LE(fabs(hypot(q[0] - p[0], q[1] - p[1]) - l), 1e-12 * l);
        }
    }
    for (int h = 0; h < 3 * m->nf; ++h) {
        int g = m->twin[h];
        if (g < 0 || !a->in_domain[h / 3] || !a->in_domain[g / 3] || a->flipped[h / 3] || a->flipped[g / 3]) continue;
        const osdm_rigid2 *r = &a->to_face[h];
        ASSERT_LE(fabs(r->c * r->c + r->s * r->s - 1), 1e-15);
        const double *p0 = a->corner + 6 * (h / 3) + 2 * (h % 3), *p1 = a->corner + 6 * (h / 3) + 2 * ((h % 3 + 1) % 3);
        const double *q0 = a->corner + 6 * (g / 3) + 2 * ((g % 3 + 1) % 3), *q1 = a->corner + 6 * (g / 3) + 2 * (g % 3);
        double y0[2], y1[2], l = len ? len[m->he_edge[h]] : hypot(p1[0] - p0[0], p1[1] - p0[1]);
        osdm_rigid2_apply(r, q0, y0);
        osdm_rigid2_apply(r, q1, y1);
        ASSERT_LE(hypot(y0[0] - p0[0], y0[1] - p0[1]), 1e-12 * l);
        ASSERT_LE(hypot(y1[0] - p1[0], y1[1] - p1[1]), 1e-12 * l);
    }
    return flipped;
}

/* ---- Lobachevsky function ------------------------------------------------------ */

static void test_lobachevsky(void **s)
{
    (void)s;
    /* Lob(pi/4) = G/2, G Catalan's constant. */
    ASSERT_NEAR(osdm_lobachevsky(PI / 4), 0.4579827970886095075, 2e-16);
    ASSERT_NEAR(osdm_lobachevsky(0), 0, 0);
    ASSERT_NEAR(osdm_lobachevsky(PI / 2), 0, 1e-16);
    ASSERT_NEAR(osdm_lobachevsky(PI), 0, 1e-16);
    /* Maximum at pi/6: Lob(pi/6) = Cl2(pi/3) / 2 = (3/2) Lob(pi/3) */
    ASSERT_NEAR(osdm_lobachevsky(PI / 6), 0.50747080320482681, 1e-15);
    ASSERT_NEAR(osdm_lobachevsky(PI / 6), 1.5 * osdm_lobachevsky(PI / 3), 1e-15);
    for (int i = 0; i < 200; ++i) {
        double x = -4 + 8 * urand();
        /* odd, pi-periodic, duplication Lob(2x) = 2 Lob(x) + 2 Lob(x + pi/2) */
        ASSERT_NEAR(osdm_lobachevsky(-x), -osdm_lobachevsky(x), 1e-15);
        ASSERT_NEAR(osdm_lobachevsky(x + PI), osdm_lobachevsky(x), 1e-14);
        ASSERT_NEAR(osdm_lobachevsky(2 * x), 2 * osdm_lobachevsky(x) + 2 * osdm_lobachevsky(x + PI / 2), 1e-14);
        /* Lob' = -log|2 sin x| */
        if (fabs(sin(x)) > 0.2) {
            double h = 1e-5;
            double fd = (osdm_lobachevsky(x + h) - osdm_lobachevsky(x - h)) / (2 * h);
            ASSERT_NEAR(fd, -log(fabs(2 * sin(x))), 1e-8);
        }
    }
}

/* ---- energy derivatives ---------------------------------------------------------- */

static void check_derivatives(double amplitude, double tol_g, double tol_h, int want_degenerate)
{
    test_mesh t = tm_torus(9, 7, 2.0, 0.8);
    osdm_mesh *m = build(&t);
    const int nv = m->nv;
    double *u = malloc(nv * sizeof *u), *th = malloc(nv * sizeof *th), *g = malloc(nv * sizeof *g);
    double *g1 = malloc(nv * sizeof *g1), *g2 = malloc(nv * sizeof *g2), *x = malloc(nv * sizeof *x);
    double *hx = malloc(nv * sizeof *hx), *w = malloc(nv * sizeof *w);
    for (int v = 0; v < nv; ++v) {
        u[v] = amplitude * (2 * urand() - 1);
        th[v] = 2 * PI * (0.8 + 0.4 * urand());
        x[v] = 2 * urand() - 1;
    }
    osdm_error err = {0, ""};
    double E, E1, E2;
    int nd = 0;
    assert_int_equal(osdm_conemetric_energy(m, NULL, NULL, th, u, &E, g, x, hx, &nd, &err), OSDM_OK);
    print_message("amplitude %.2f: E = %.6f, %d degenerate triangles\n", amplitude, E, nd);
    if (want_degenerate)
        assert_true(nd > 0);
    else
        assert_int_equal(nd, 0);
    const double h = 1e-5;
    double maxg = 0, maxh = 0;
    for (int v = 0; v < nv; ++v) {
        memcpy(w, u, nv * sizeof *w);
        w[v] = u[v] + h;
        assert_int_equal(osdm_conemetric_energy(m, NULL, NULL, th, w, &E1, NULL, NULL, NULL, NULL, &err), OSDM_OK);
        w[v] = u[v] - h;
        assert_int_equal(osdm_conemetric_energy(m, NULL, NULL, th, w, &E2, NULL, NULL, NULL, NULL, &err), OSDM_OK);
        maxg = fmax(maxg, fabs((E1 - E2) / (2 * h) - g[v]));
    }
    /* H x against the directional difference of the gradient */
    for (int v = 0; v < nv; ++v) w[v] = u[v] + h * x[v];
    assert_int_equal(osdm_conemetric_energy(m, NULL, NULL, th, w, &E1, g1, NULL, NULL, NULL, &err), OSDM_OK);
    for (int v = 0; v < nv; ++v) w[v] = u[v] - h * x[v];
    assert_int_equal(osdm_conemetric_energy(m, NULL, NULL, th, w, &E2, g2, NULL, NULL, NULL, &err), OSDM_OK);
    double xhx = 0;
    for (int v = 0; v < nv; ++v) {
        maxh = fmax(maxh, fabs((g1[v] - g2[v]) / (2 * h) - hx[v]));
        xhx += x[v] * hx[v];
    }
    print_message("  |grad - FD| %.3g, |H x - FD| %.3g, x'Hx %.4f\n", maxg, maxh, xhx);
    ASSERT_LE(maxg, tol_g);
    ASSERT_LE(maxh, tol_h);
    assert_true(xhx > 0); /* positive semidefinite, and x is not constant */
    /* convexity along a random line */
    for (int k = 0; k < 5; ++k) {
        double a = urand();
        for (int v = 0; v < nv; ++v) w[v] = u[v] + (a - 0.5) * x[v];
        double Ea, Eb, Ec;
        assert_int_equal(osdm_conemetric_energy(m, NULL, NULL, th, w, &Ea, NULL, NULL, NULL, NULL, &err), OSDM_OK);
        for (int v = 0; v < nv; ++v) w[v] = u[v] + (a + 0.5) * x[v];
        assert_int_equal(osdm_conemetric_energy(m, NULL, NULL, th, w, &Eb, NULL, NULL, NULL, NULL, &err), OSDM_OK);
        for (int v = 0; v < nv; ++v) w[v] = u[v] + a * x[v];
        assert_int_equal(osdm_conemetric_energy(m, NULL, NULL, th, w, &Ec, NULL, NULL, NULL, NULL, &err), OSDM_OK);
        ASSERT_LE(Ec, 0.5 * (Ea + Eb) + 1e-12 * fabs(Ec));
    }
    free(u), free(th), free(g), free(g1), free(g2), free(x), free(hx), free(w);
    osdm_mesh_destroy(m);
    tm_free(&t);
}

static void test_derivatives(void **s)
{
    (void)s;
    /* smooth region: central differences, errors O(h^2) + roundoff */
    check_derivatives(0.2, 1e-8, 1e-6, 0);
    /* with degenerate triangles: E is C^1 (gradient exact), H jumps across the degeneracy (O(h) near it) */
    check_derivatives(3.0, 1e-7, 1e-3, 1);
}

/* ---- solves ------------------------------------------------------------------------- */

/* Flat torus: every angle sum 2 pi, every face positive, no cone. */
static void test_flat_torus(void **s)
{
    (void)s;
    const char *names[] = {"torus.off", "knot.obj", "rocker_arm.off"};
    for (int i = 0; i < 3; ++i) {
        osdm_mesh *m = load_shared(names[i]);
        osdm_conemetric_result r;
        osdm_error err = {0, ""};
        if (osdm_conemetric_solve(m, NULL, NULL, &r, &err)) fail_msg("%s: %s", names[i], err.message);
        print_message("%-16s flat torus: %d Newton steps, residual %.3g, %d halvings, %d degenerate, %.3f s\n",
                      names[i], r.iterations, r.residual, r.line_search_halvings, r.degenerate_faces, r.seconds);
        ASSERT_LE(r.residual, 1e-10);
        assert_int_equal(r.pinned_vertices, 1);
        assert_int_equal(r.fixed_vertices, 0);
        assert_int_equal(r.degenerate_faces, 0);
        osdm_atlas a;
        assert_int_equal(osdm_atlas_from_metric(m, r.length, NULL, NULL, &a, &err), OSDM_OK);
        assert_int_equal(check_frames(m, &a, r.length), 0);
        for (int v = 0; v < m->nv; ++v) {
            ASSERT_NEAR(a.angle_sum[v], 2 * PI, 1e-10);
            assert_int_equal(a.vertex_order[v], 0);
        }
        osdm_atlas_free(&a);
        osdm_conemetric_result_free(&r);
        osdm_mesh_destroy(m);
    }
}

/* Splits the star of p (rounds times) and builds the refined mesh; checks the parent map. */
static osdm_mesh *split_mesh(const osdm_mesh *m, int p, int rounds)
{
    int nv2, nf2, *tri2, *parent;
    double *pos2, *bary;
    osdm_error err = {0, ""};
    assert_int_equal(osdm_conemetric_split_star(m->nv, m->pos, m->nf, m->tri, p, rounds, &nv2, &pos2, &nf2, &tri2,
                                                &parent, &bary, &err),
                     OSDM_OK);
    int val = 0;
    for (int i = 0; i < 3 * m->nf; ++i) val += m->tri[i] == p;
    assert_int_equal(nv2, m->nv + val * ((1 << rounds) - 1));
    assert_int_equal(nf2, m->nf + 2 * val * ((1 << rounds) - 1));
    /* every output corner is its parent's barycentric point; the areas add up */
    double *area = calloc(m->nf, sizeof *area);
    for (int t = 0; t < nf2; ++t) {
        const int *pc = m->tri + 3 * parent[t];
        for (int k = 0; k < 3; ++k) {
            double bs = 0;
            for (int j = 0; j < 3; ++j) bs += bary[9 * t + 3 * k + j];
            ASSERT_NEAR(bs, 1, 1e-15);
            for (int q = 0; q < 3; ++q) {
                double x = 0;
                for (int j = 0; j < 3; ++j) x += bary[9 * t + 3 * k + j] * m->pos[3 * pc[j] + q];
                ASSERT_NEAR(x, pos2[3 * tri2[3 * t + k] + q], 1e-12);
            }
        }
        const double *b = bary + 9 * t;
        area[parent[t]] += (b[3] - b[0]) * (b[7] - b[1]) - (b[4] - b[1]) * (b[6] - b[0]); /* in (b1, b2) coordinates */
    }
    for (int t = 0; t < m->nf; ++t) ASSERT_NEAR(area[t], 1, 1e-14);
    free(area);
    osdm_mesh_desc d = {nv2, pos2, nf2, NULL, tri2};
    osdm_mesh *m2 = NULL;
    if (osdm_mesh_create(&d, &m2, &err)) fail_msg("split: %s", err.message);
    assert_int_equal(m2->nreoriented, 0);
    assert_int_equal(m2->ncomp, m->ncomp);
    assert_int_equal(m2->comp[0].genus, m->comp[0].genus);
    free(tri2), free(pos2), free(parent), free(bary);
    return m2;
}

/* Checks a cone atlas of a closed component: one vertex of order 2g - 2 with angle 2 pi (2g - 1) to
 * 1e-8, every other vertex 2 pi to 1e-10, valid frames. */
static void check_one_cone(const osdm_mesh *m, const osdm_atlas *a, const osdm_cone_report *rep, int g)
{
    assert_int_equal(rep->ncones, 1);
    int p = rep->cone_vertex[0];
    ASSERT_NEAR(rep->cone_angle[0], 2 * PI * (2 * g - 1), 1e-12);
    ASSERT_LE(rep->max_cone_error, 1e-8);
    ASSERT_LE(rep->solve.residual, 1e-10);
    int ncone = 0;
    for (int v = 0; v < m->nv; ++v) {
        if (a->vertex_order[v]) {
            ++ncone;
            assert_int_equal(v, p);
            assert_int_equal(a->vertex_order[v], 2 * g - 2);
            ASSERT_NEAR(a->angle_sum[v], 2 * PI * (2 * g - 1), 1e-8);
        } else {
            ASSERT_NEAR(a->angle_sum[v], 2 * PI, 1e-10);
        }
    }
    assert_int_equal(ncone, 1);
    for (int t = 0; t < m->nf; ++t) {
        assert_true(a->in_domain[t]);
        assert_false(a->flipped[t]);
        assert_true(a->corner[6 * t + 5] > 0);
    }
}

/* One cone 2 pi (2g - 1) on the genus-2 mesh: on the mesh itself the solve converges but leaves
 * degenerate triangles in the cone's star (8 faces for 6 pi: no flat triangulation of this star
 * exists), which the atlas entry refuses; one round of osdm_conemetric_split_star (valence 16) fixes it. */
static void test_one_cone_eight(void **s)
{
    (void)s;
    osdm_mesh *m = load_shared("eight.off");
    assert_int_equal(m->comp[0].genus, 2);
    int val = 0, p = osdm_conemetric_choose_cone(m, 0, NULL, &val);
    assert_true(p >= 0);
    assert_int_equal(val, 8); /* the largest valence of eight.off */
    assert_int_equal(osdm_conemetric_split_rounds(val, 2), 1);
    double *th = malloc(m->nv * sizeof *th);
    for (int v = 0; v < m->nv; ++v) th[v] = 2 * PI;
    th[p] = 6 * PI;
    osdm_conemetric_options o;
    osdm_conemetric_options_default(&o);
    o.target = th;
    osdm_conemetric_result r;
    osdm_error err = {0, ""};
    if (osdm_conemetric_solve(m, NULL, &o, &r, &err)) fail_msg("%s", err.message);
    print_message("eight.off cone at %d (valence %d): %d Newton steps, residual %.3g, %d degenerate, %.3f s\n", p, val,
                  r.iterations, r.residual, r.degenerate_faces, r.seconds);
    ASSERT_LE(r.residual, 1e-10);
    ASSERT_NEAR(r.angle_sum[p], 6 * PI, 1e-10);
    assert_true(r.degenerate_faces > 0);
    osdm_atlas a;
    assert_int_equal(osdm_atlas_from_metric(m, r.length, NULL, NULL, &a, &err), OSDM_OK);
    assert_int_equal(check_frames(m, &a, r.length), r.degenerate_faces);
    for (int t = 0; t < m->nf; ++t)
        if (a.flipped[t]) assert_true(m->tri[3 * t] == p || m->tri[3 * t + 1] == p || m->tri[3 * t + 2] == p);
    osdm_atlas_free(&a);
    osdm_conemetric_result_free(&r);
    free(th);
    /* the atlas entry refuses it with the documented message */
    osdm_cone_report rep;
    assert_int_equal(osdm_atlas_from_cone_metric(m, NULL, NULL, &a, &rep, &err), OSDM_ERR_NUMERICAL);
    print_message("eight.off: %s\n", err.message);
    assert_non_null(strstr(err.message, "flat metric: triangle inequality fails at face "));
    assert_non_null(strstr(err.message, " after convergence"));
    assert_null(a.corner);
    osdm_cone_report_free(&rep);
    /* or hands the atlas back with those faces flipped, when asked */
    osdm_conemetric_options_default(&o);
    o.allow_degenerate = 1;
    assert_int_equal(osdm_atlas_from_cone_metric(m, NULL, &o, &a, &rep, &err), OSDM_OK);
    assert_int_equal(rep.ncones, 1);
    assert_int_equal(rep.cone_vertex[0], p);
    assert_true(rep.solve.degenerate_faces > 0);
    int nfl = 0;
    for (int t = 0; t < m->nf; ++t)
        if (a.flipped[t]) {
            ++nfl;
            assert_true(m->tri[3 * t] == p || m->tri[3 * t + 1] == p || m->tri[3 * t + 2] == p);
        }
    assert_int_equal(nfl, rep.solve.degenerate_faces);
    assert_int_equal(a.vertex_order[p], 2);
    osdm_atlas_free(&a);
    osdm_cone_report_free(&rep);
    /* refined star */
    osdm_mesh *m2 = split_mesh(m, p, 1);
    int val2 = 0;
    assert_int_equal(osdm_conemetric_choose_cone(m2, 0, NULL, &val2), p);
    assert_int_equal(val2, 16);
    if (osdm_atlas_from_cone_metric(m2, NULL, NULL, &a, &rep, &err)) fail_msg("eight split: %s", err.message);
    print_message("eight.off split (valence 16): %d Newton steps, residual %.3g, cone error %.3g, %.3f s\n",
                  rep.solve.iterations, rep.solve.residual, rep.max_cone_error, rep.solve.seconds);
    check_one_cone(m2, &a, &rep, 2);
    osdm_atlas_free(&a);
    osdm_cone_report_free(&rep);
    osdm_mesh_destroy(m2);
    osdm_mesh_destroy(m);
}

/* Genus 3 and 4: no vertex has the valence 4g - 1 that a 2 pi (2g - 1) cone needs (refused, naming
 * it). 3holes: one round of osdm_conemetric_split_star around the rule's vertex, then one cone to 1e-8.
 * fertility (14 pi): the split star is not enough; the solve stops with the documented divergence
 * error instead of looping. The cause (osdm_conemetric_cone_slack): a set of vertices around the cone
 * with Theta(V1) > pi |F(V1)| (14 vertices on ring 2); the remedy: the boundary edges of that set's
 * faces halved until the slack is >= 2, then the solve converges (degenerate faces left for the
 * spline's refinement, see test_spline_cone). */
static void test_one_cone_split(void **s)
{
    (void)s;
    const char *names[] = {"3holes.off", "fertility.off"};
    const int genus[] = {3, 4};
    for (int i = 0; i < 2; ++i) {
        osdm_mesh *m = load_shared(names[i]);
        int g = genus[i];
        assert_int_equal(m->comp[0].genus, g);
        osdm_atlas a;
        osdm_error err = {0, ""};
        osdm_cone_report rep;
        assert_int_equal(osdm_atlas_from_cone_metric(m, NULL, NULL, &a, &rep, &err), OSDM_ERR_UNSUPPORTED);
        print_message("%s: %s\n", names[i], err.message);
        assert_non_null(strstr(err.message, "valence"));
        osdm_cone_report_free(&rep);
        int val = 0, p = osdm_conemetric_choose_cone(m, 0, NULL, &val);
        assert_true(val < 4 * g - 1);
        osdm_mesh *m2 = split_mesh(m, p, 1);
        int val2 = 0;
        assert_int_equal(osdm_conemetric_choose_cone(m2, 0, NULL, &val2), p);
        assert_int_equal(val2, 2 * val);
        osdm_status st = osdm_atlas_from_cone_metric(m2, NULL, NULL, &a, &rep, &err);
        print_message("%-16s split (valence %d -> %d): %s; %d Newton steps, residual %.3g, cone error %.3g, %.3f s\n",
                      names[i], val, val2, st ? err.message : "ok", rep.solve.iterations, rep.solve.residual,
                      rep.max_cone_error, rep.solve.seconds);
        osdm_cone_obstruction ob;
        assert_int_equal(osdm_conemetric_cone_slack(m2->nv, m2->nf, m2->tri, p, 2 * (2 * g - 1), 16, &ob, &err),
                         OSDM_OK);
        print_message("%-16s split: existence slack %d pi (worst set: %d vertices, %d faces, %d boundary edges)\n",
                      names[i], ob.slack, ob.set_size, ob.set_faces, ob.nedges);
        if (g == 3) {
            assert_int_equal(st, OSDM_OK);
            assert_int_equal(rep.cone_vertex[0], p);
            check_one_cone(m2, &a, &rep, g);
            osdm_atlas_free(&a);
            assert_true(ob.slack > 0);
        } else {
            assert_int_equal(st, OSDM_ERR_NUMERICAL);
            assert_non_null(strstr(err.message, "flat metric diverges"));
            assert_true(rep.solve.iterations < 200);
            assert_null(a.corner);
            assert_true(ob.slack <= 0);
            assert_true(ob.nedges > 0);
            /* the remedy */
            osdm_refinement r;
            assert_int_equal(osdm_refinement_init(m2, &r, &err), OSDM_OK);
            int rounds = 0, splits = 0;
            while (ob.slack < 2) {
                assert_true(++rounds <= 16);
                for (int e = 0; e < ob.nedges; ++e) splits += osdm_refinement_split(&r, ob.edge[2 * e], ob.edge[2 * e + 1], &err) >= 0;
                osdm_cone_obstruction_free(&ob);
                assert_int_equal(osdm_conemetric_cone_slack(r.nv, r.nf, r.tri, p, 2 * (2 * g - 1), 16, &ob, &err),
                                 OSDM_OK);
            }
            osdm_mesh *m3 = NULL;
            assert_int_equal(osdm_refinement_mesh(&r, &m3, &err), OSDM_OK);
            osdm_refinement_free(&r);
            osdm_cone_report_free(&rep);
            osdm_conemetric_options o;
            osdm_conemetric_options_default(&o);
            o.allow_degenerate = 1;
            st = osdm_atlas_from_cone_metric(m3, NULL, &o, &a, &rep, &err);
            print_message("%-16s %d edges halved in %d rounds: slack %d pi; %s; %d Newton steps, residual %.3g, %d "
                          "degenerate faces, %.3f s\n",
                          names[i], splits, rounds, ob.slack, st ? err.message : "ok", rep.solve.iterations,
                          rep.solve.residual, rep.solve.degenerate_faces, rep.solve.seconds);
            assert_int_equal(st, OSDM_OK);
            assert_true(rep.solve.residual <= 1e-10);
            assert_int_equal(rep.cone_vertex[0], p);
            osdm_atlas_free(&a);
            osdm_mesh_destroy(m3);
        }
        osdm_cone_obstruction_free(&ob);
        osdm_cone_report_free(&rep);
        osdm_mesh_destroy(m2);
        osdm_mesh_destroy(m);
    }
}

static void test_gauss_bonnet_refused(void **s)
{
    (void)s;
    osdm_mesh *m = load_shared("torus.off");
    double *th = malloc(m->nv * sizeof *th);
    for (int v = 0; v < m->nv; ++v) th[v] = 2 * PI;
    th[17] = 4 * PI; /* one cone on a torus: curvature sum -2 pi != 2 pi chi = 0 */
    osdm_conemetric_options o;
    osdm_conemetric_options_default(&o);
    o.target = th;
    osdm_conemetric_result r;
    osdm_error err = {0, ""};
    assert_int_equal(osdm_conemetric_solve(m, NULL, &o, &r, &err), OSDM_ERR_INVALID_ARGUMENT);
    print_message("%s\n", err.message);
    assert_non_null(strstr(err.message, "Gauss-Bonnet"));
    assert_null(r.u);
    /* a non-positive target is refused too */
    th[17] = -1;
    assert_int_equal(osdm_conemetric_solve(m, NULL, &o, &r, &err), OSDM_ERR_INVALID_ARGUMENT);
    /* a fixed vertex lifts the Gauss-Bonnet condition: one 2.5 pi cone, and the fixed vertex takes
     * the rest of the curvature (angle 1.5 pi) */
    th[17] = 2.5 * PI;
    th[600] = NAN;
    assert_int_equal(osdm_conemetric_solve(m, NULL, &o, &r, &err), OSDM_OK);
    ASSERT_LE(r.residual, 1e-10);
    assert_int_equal(r.fixed_vertices, 1);
    assert_int_equal(r.pinned_vertices, 0);
    ASSERT_NEAR(r.u[600], 0, 0);
    osdm_conemetric_result_free(&r);
    free(th);
    osdm_mesh_destroy(m);
}

static void test_not_converged(void **s)
{
    (void)s;
    osdm_mesh *m = load_shared("eight.off");
    int p = osdm_conemetric_choose_cone(m, 0, NULL, NULL);
    double *th = malloc(m->nv * sizeof *th);
    for (int v = 0; v < m->nv; ++v) th[v] = 2 * PI;
    th[p] = 6 * PI;
    osdm_conemetric_options o;
    osdm_conemetric_options_default(&o);
    o.target = th;
    o.max_iterations = 1;
    osdm_conemetric_result r;
    osdm_error err = {0, ""};
    assert_int_equal(osdm_conemetric_solve(m, NULL, &o, &r, &err), OSDM_ERR_NUMERICAL);
    print_message("%s\n", err.message);
    assert_non_null(strstr(err.message, "flat metric did not converge: residual "));
    assert_non_null(strstr(err.message, " after 1 Newton steps"));
    assert_int_equal(r.iterations, 1);
    assert_true(r.residual > 1e-10);
    assert_null(r.u);
    /* the atlas entry fails the same way */
    osdm_atlas a;
    osdm_cone_report rep;
    assert_int_equal(osdm_atlas_from_cone_metric(m, NULL, &o, &a, &rep, &err), OSDM_ERR_NUMERICAL);
    assert_non_null(strstr(err.message, "did not converge"));
    assert_null(a.corner);
    osdm_cone_report_free(&rep);
    free(th);
    osdm_mesh_destroy(m);
}

/* Boundaries: Dirichlet u = 0 on the boundary, 2 pi inside (default targets). A flat mesh keeps its
 * own metric exactly (u = 0 is the solution: linear precision of the chart). */
static void check_dirichlet(osdm_mesh *m, const char *name, int flat)
{
    osdm_conemetric_result r;
    osdm_error err = {0, ""};
    if (osdm_conemetric_solve(m, NULL, NULL, &r, &err)) fail_msg("%s: %s", name, err.message);
    print_message("%-16s Dirichlet: %d free, %d fixed, %d Newton steps, residual %.3g, %d degenerate\n", name,
                  r.free_vertices, r.fixed_vertices, r.iterations, r.residual, r.degenerate_faces);
    ASSERT_LE(r.residual, 1e-10);
    assert_int_equal(r.pinned_vertices, 0);
    assert_true(r.fixed_vertices > 0);
    assert_int_equal(r.degenerate_faces, 0);
    osdm_atlas a;
    assert_int_equal(osdm_atlas_from_metric(m, r.length, NULL, NULL, &a, &err), OSDM_OK);
    assert_int_equal(check_frames(m, &a, r.length), 0);
    unsigned char *bnd = calloc(m->nv, 1);
    for (int h = 0; h < 3 * m->nf; ++h)
        if (m->twin[h] < 0) bnd[m->tri[h]] = 1;
    for (int v = 0; v < m->nv; ++v) {
        assert_int_equal(a.vertex_order[v], 0);
        if (bnd[v])
            ASSERT_NEAR(r.u[v], 0, 0);
        else
            ASSERT_NEAR(a.angle_sum[v], 2 * PI, 1e-10);
        if (flat) ASSERT_NEAR(r.u[v], 0, 1e-12);
    }
    for (int h = 0; h < 3 * m->nf; ++h) {
        double l0 = osdm_mesh_he_length(m, h);
        if (m->twin[h] < 0 || flat) ASSERT_NEAR(r.length[m->he_edge[h]], l0, 1e-12 * l0);
    }
    free(bnd);
    osdm_atlas_free(&a);
    osdm_conemetric_result_free(&r);
}

static void test_dirichlet_boundary(void **s)
{
    (void)s;
    osdm_mesh *m = load_shared("face.off");
    check_dirichlet(m, "face.off", 0);
    osdm_mesh_destroy(m);
    test_mesh t = tm_annulus(5, 24);
    m = build(&t);
    check_dirichlet(m, "flat annulus", 1);
    osdm_mesh_destroy(m);
    tm_free(&t);
    t = tm_disk(6, 10);
    m = build(&t);
    check_dirichlet(m, "flat disk", 1);
    osdm_mesh_destroy(m);
    tm_free(&t);
}

/* A removed region: a closed genus-0 mesh without the star of a vertex is a disk (Dirichlet u = 0 on
 * the rim). */
static void test_removed_region(void **s)
{
    (void)s;
    osdm_mesh *m = load_shared("spot.obj");
    osdm_atlas a;
    osdm_cone_report rep;
    osdm_error err = {0, ""};
    /* nothing removed: a closed genus-0 surface is not covered */
    assert_int_equal(osdm_atlas_from_cone_metric(m, NULL, NULL, &a, &rep, &err), OSDM_ERR_TOPOLOGY);
    assert_int_equal(rep.uncovered_components, 1);
    osdm_cone_report_free(&rep);
    unsigned char *dom = malloc(m->nf);
    memset(dom, 1, m->nf);
    int p = 0, h0 = m->vert_he[p], h = h0, removed = 0;
    do {
        dom[h / 3] = 0;
        ++removed;
        h = osdm_he_rotate_ccw(m, h);
    } while (h != h0);
    if (osdm_atlas_from_cone_metric(m, dom, NULL, &a, &rep, &err)) fail_msg("%s", err.message);
    print_message("spot.obj without the star of %d (%d faces): %d Newton steps, residual %.3g\n", p, removed,
                  rep.solve.iterations, rep.solve.residual);
    assert_int_equal(rep.ncones, 0);
    assert_int_equal(rep.uncovered_components, 0);
    ASSERT_LE(rep.solve.residual, 1e-10);
    /* the same solve directly, to see u and the lengths */
    osdm_conemetric_options o;
    osdm_conemetric_options_default(&o);
    o.in_domain = dom;
    osdm_conemetric_result r;
    assert_int_equal(osdm_conemetric_solve(m, NULL, &o, &r, &err), OSDM_OK);
    assert_int_equal(check_frames(m, &a, r.length), 0);
    for (int v = 0; v < m->nv; ++v) {
        int rim = 0, hh = m->vert_he[v], g = hh;
        do {
            if (!dom[g / 3]) rim = 1;
            g = osdm_he_rotate_ccw(m, g);
        } while (g != hh);
        if (v == p) {
            ASSERT_NEAR(a.angle_sum[v], 0, 0);
        } else if (rim) {
            ASSERT_NEAR(r.u[v], 0, 0);
        } else {
            ASSERT_NEAR(a.angle_sum[v], 2 * PI, 1e-10);
        }
        assert_int_equal(a.vertex_order[v], 0);
    }
    for (int t = 0; t < m->nf; ++t) assert_int_equal(a.in_domain[t], dom[t]);
    osdm_conemetric_result_free(&r);
    osdm_atlas_free(&a);
    osdm_cone_report_free(&rep);
    free(dom);
    osdm_mesh_destroy(m);
}

/* ---- the metric atlas ------------------------------------------------------------ */

static void test_atlas_from_metric(void **s)
{
    (void)s;
    /* the mesh's own (curved) metric: frames still reproduce every length; angle sums are the mesh's */
    osdm_mesh *m = load_shared("eight.off");
    double *len = malloc(m->ne * sizeof *len);
    for (int e = 0; e < m->ne; ++e) len[e] = osdm_mesh_he_length(m, m->edge_he[e]);
    osdm_atlas a;
    osdm_error err = {0, ""};
    assert_int_equal(osdm_atlas_from_metric(m, len, NULL, NULL, &a, &err), OSDM_OK);
    assert_int_equal(check_frames(m, &a, len), 0);
    double total = 0;
    for (int v = 0; v < m->nv; ++v) total += 2 * PI - a.angle_sum[v];
    ASSERT_NEAR(total, 2 * PI * (2 - 2 * 2), 1e-9); /* Gauss-Bonnet of the polyhedral metric */
    /* to_face of the two halves of an edge are inverse maps */
    for (int h = 0; h < 3 * m->nf; ++h) {
        osdm_rigid2 c = osdm_rigid2_compose(&a.to_face[h], &a.to_face[m->twin[h]]);
        ASSERT_NEAR(c.c, 1, 1e-14);
        ASSERT_NEAR(c.s, 0, 1e-14);
        ASSERT_LE(hypot(c.tx, c.ty), 1e-13);
    }
    osdm_atlas_free(&a);
    /* explicit vertex orders are copied; a domain mask leaves the other faces out */
    int *ord = calloc(m->nv, sizeof *ord);
    ord[5] = 3;
    unsigned char *dom = malloc(m->nf);
    for (int t = 0; t < m->nf; ++t) dom[t] = t % 2;
    assert_int_equal(osdm_atlas_from_metric(m, len, dom, ord, &a, &err), OSDM_OK);
    assert_int_equal(a.vertex_order[5], 3);
    for (int t = 0; t < m->nf; ++t) assert_int_equal(a.in_domain[t], t % 2);
    for (int h = 0; h < 3 * m->nf; ++h) {
        const osdm_rigid2 *r = &a.to_face[h];
        if (!dom[h / 3] || !dom[m->twin[h] / 3]) assert_true(r->c == 1 && r->s == 0 && r->tx == 0 && r->ty == 0);
    }
    check_frames(m, &a, len);
    osdm_atlas_free(&a);
    /* a length that violates the triangle inequality flags both faces of its edge */
    int e = 40;
    len[e] = 1e3;
    assert_int_equal(osdm_atlas_from_metric(m, len, NULL, NULL, &a, &err), OSDM_OK);
    int nfl = 0;
    for (int t = 0; t < m->nf; ++t) nfl += a.flipped[t];
    assert_int_equal(nfl, 2);
    assert_true(a.flipped[m->edge_he[e] / 3] && a.flipped[m->twin[m->edge_he[e]] / 3]);
    osdm_atlas_free(&a);
    /* non-positive lengths are refused */
    len[e] = 0;
    assert_int_equal(osdm_atlas_from_metric(m, len, NULL, NULL, &a, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_null(a.corner);
    free(dom);
    free(ord);
    free(len);
    osdm_mesh_destroy(m);
}

/* ---- osdm_atlas_from_cone_metric ---------------------------------------------------- */

static void test_cone_atlas(void **s)
{
    (void)s;
    /* torus.off: a flat torus, no cone */
    osdm_mesh *m = load_shared("torus.off");
    osdm_atlas a;
    osdm_cone_report rep;
    osdm_error err = {0, ""};
    if (osdm_atlas_from_cone_metric(m, NULL, NULL, &a, &rep, &err)) fail_msg("torus.off: %s", err.message);
    print_message("torus.off        cone atlas: %d cones, %d Newton steps, residual %.3g, %.3f s\n", rep.ncones,
                  rep.solve.iterations, rep.solve.residual, rep.solve.seconds);
    assert_int_equal(a.translation_only, 0);
    assert_int_equal(rep.ncones, 0);
    assert_int_equal(rep.uncovered_components, 0);
    ASSERT_LE(rep.solve.residual, 1e-10);
    for (int v = 0; v < m->nv; ++v) {
        assert_int_equal(a.vertex_order[v], 0);
        ASSERT_NEAR(a.angle_sum[v], 2 * PI, 1e-10);
    }
    for (int t = 0; t < m->nf; ++t) assert_true(a.in_domain[t] && !a.flipped[t] && a.corner[6 * t + 5] > 0);
    osdm_atlas_free(&a);
    osdm_cone_report_free(&rep);
    osdm_mesh_destroy(m);
    /* eight.off with its cone's star split once: exactly one vertex of order 2 (6 pi) */
    osdm_mesh *m0 = load_shared("eight.off");
    int val = 0, p = osdm_conemetric_choose_cone(m0, 0, NULL, &val);
    m = split_mesh(m0, p, osdm_conemetric_split_rounds(val, 2));
    if (osdm_atlas_from_cone_metric(m, NULL, NULL, &a, &rep, &err)) fail_msg("eight.off split: %s", err.message);
    assert_int_equal(a.translation_only, 0);
    assert_int_equal(rep.cone_vertex[0], p);
    assert_int_equal(rep.cone_component[0], 0);
    check_one_cone(m, &a, &rep, 2);
    int n2 = 0;
    for (int v = 0; v < m->nv; ++v) n2 += a.vertex_order[v] == 2;
    assert_int_equal(n2, 1);
    check_frames(m, &a, NULL);
    osdm_atlas_free(&a);
    osdm_cone_report_free(&rep);
    osdm_mesh_destroy(m);
    osdm_mesh_destroy(m0);
}

/* Two components at once: a generated torus (flat) and a flat disk (Dirichlet: stays as it is). */
static void test_two_components(void **s)
{
    (void)s;
    test_mesh t1 = tm_torus(16, 10, 2.0, 0.7), t2 = tm_disk(4, 12);
    test_mesh t = tm_union(&t1, &t2, 10.0);
    osdm_mesh *m = build(&t);
    assert_int_equal(m->ncomp, 2);
    osdm_atlas a;
    osdm_cone_report rep;
    osdm_error err = {0, ""};
    if (osdm_atlas_from_cone_metric(m, NULL, NULL, &a, &rep, &err)) fail_msg("%s", err.message);
    assert_int_equal(rep.ncones, 0);
    assert_int_equal(rep.solve.domain_components, 2);
    assert_int_equal(rep.solve.pinned_vertices, 1);
    ASSERT_LE(rep.solve.residual, 1e-10);
    for (int v = 0; v < m->nv; ++v) assert_int_equal(a.vertex_order[v], 0);
    /* the flat disk keeps its own metric: each frame is congruent to the face */
    for (int f = 0; f < m->nf; ++f) {
        if (m->tri_comp[f] != m->tri_comp[m->nf - 1]) continue;
        for (int k = 0; k < 3; ++k) {
            const double *p = a.corner + 6 * f + 2 * k, *q = a.corner + 6 * f + 2 * ((k + 1) % 3);
            ASSERT_NEAR(hypot(q[0] - p[0], q[1] - p[1]), osdm_mesh_he_length(m, 3 * f + k), 1e-12);
        }
    }
    osdm_atlas_free(&a);
    osdm_cone_report_free(&rep);
    osdm_mesh_destroy(m);
    tm_free(&t);
    tm_free(&t1);
    tm_free(&t2);
}

/* OSDM_ATLAS_AUTO on a mixed mesh: the holomorphic atlas of the torus, the cone atlas of the disk
 * (in_domain = the faces the holomorphic atlas leaves out), merged. */
static void test_merge_components(void **s)
{
    (void)s;
    test_mesh t1 = tm_torus(16, 10, 2.0, 0.7), t2 = tm_disk(4, 12);
    test_mesh t = tm_union(&t1, &t2, 10.0);
    osdm_mesh *m = build(&t);
    osdm_error err = {0, ""};
    osdm_homology hb;
    osdm_holomorphic h;
    assert_int_equal(osdm_homology_compute(m, &hb, &err), OSDM_OK);
    assert_int_equal(osdm_holomorphic_compute(m, &hb, NULL, &h, &err), OSDM_OK);
    osdm_atlas ah, ac;
    assert_int_equal(osdm_atlas_from_holomorphic(m, &h, &ah, &err), OSDM_OK);
    unsigned char *dom = malloc(m->nf);
    int nrest = 0;
    for (int f = 0; f < m->nf; ++f) nrest += dom[f] = !ah.in_domain[f];
    assert_int_equal(nrest, t2.nf);
    osdm_cone_report rep;
    assert_int_equal(osdm_atlas_from_cone_metric(m, dom, NULL, &ac, &rep, &err), OSDM_OK);
    for (int f = 0; f < m->nf; ++f) assert_int_equal(ac.in_domain[f], dom[f]);
    /* overlapping atlases are refused */
    assert_int_equal(osdm_atlas_merge_components(&ah, &ah, m, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_int_equal(ah.translation_only, 1);
    assert_int_equal(osdm_atlas_merge_components(&ah, &ac, m, &err), OSDM_OK);
    assert_int_equal(ah.translation_only, 0);
    for (int f = 0; f < m->nf; ++f) assert_true(ah.in_domain[f]);
    assert_int_equal(check_frames(m, &ah, NULL), 0);
    for (int v = 0; v < m->nv; ++v) assert_int_equal(ah.vertex_order[v], 0);
    osdm_cone_report_free(&rep);
    osdm_atlas_free(&ac);
    osdm_atlas_free(&ah);
    osdm_holomorphic_free(&h);
    osdm_homology_free(&hb);
    free(dom);
    osdm_mesh_destroy(m);
    tm_free(&t);
    tm_free(&t1);
    tm_free(&t2);
}

static int bench(const char *path, int rounds)
{
    osdm_mesh_arrays ar;
    osdm_error err = {0, ""};
    osdm_status st = strstr(path, ".obj") ? osdm_read_obj(path, NULL, &ar, &err) : osdm_read_off(path, NULL, &ar, &err);
    if (st) {
        fprintf(stderr, "%s: %s\n", path, err.message);
        return 2;
    }
    osdm_mesh_desc d = {ar.num_vertices, ar.positions, ar.num_faces, ar.face_sizes, ar.face_vertices};
    osdm_mesh *m = NULL;
    if (osdm_mesh_create(&d, &m, &err)) {
        fprintf(stderr, "%s: %s\n", path, err.message);
        osdm_mesh_arrays_free(&ar);
        return 2;
    }
    osdm_mesh_arrays_free(&ar);
    if (rounds > 0) { /* refine around the cone of component 0 first (not timed) */
        int val = 0, p = osdm_conemetric_choose_cone(m, 0, NULL, &val);
        int nv2, nf2, *tri2, *parent;
        double *pos2, *bary;
        if (p < 0 || osdm_conemetric_split_star(m->nv, m->pos, m->nf, m->tri, p, rounds, &nv2, &pos2, &nf2, &tri2,
                                                &parent, &bary, &err)) {
            fprintf(stderr, "%s: split: %s\n", path, p < 0 ? "no vertex" : err.message);
            osdm_mesh_destroy(m);
            return 2;
        }
        osdm_mesh_destroy(m);
        osdm_mesh_desc d2 = {nv2, pos2, nf2, NULL, tri2};
        st = osdm_mesh_create(&d2, &m, &err);
        free(tri2), free(pos2), free(parent), free(bary);
        if (st) {
            fprintf(stderr, "%s: split: %s\n", path, err.message);
            return 2;
        }
    }
    struct timespec t0, t1;
    timespec_get(&t0, TIME_UTC);
    osdm_atlas a;
    osdm_cone_report rep;
    st = osdm_atlas_from_cone_metric(m, NULL, NULL, &a, &rep, &err);
    timespec_get(&t1, TIME_UTC);
    double sec = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    printf("%s: %d faces, %d vertices: %s; %d cones, %d Newton steps, residual %.3g, cone error %.3g, "
           "%d halvings, solve %.3f s, total (solve + atlas) %.3f s\n",
           path, m->nf, m->nv, st ? err.message : "ok", rep.ncones, rep.solve.iterations, rep.solve.residual,
           rep.max_cone_error, rep.solve.line_search_halvings, rep.solve.seconds, sec);
    osdm_atlas_free(&a);
    osdm_cone_report_free(&rep);
    osdm_mesh_destroy(m);
    return st ? 3 : 0;
}

int main(int argc, char **argv)
{
    if ((argc == 3 || argc == 4) && strcmp(argv[1], "--bench") == 0)
        return bench(argv[2], argc == 4 ? atoi(argv[3]) : 0);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lobachevsky),
        cmocka_unit_test(test_derivatives),
        cmocka_unit_test(test_flat_torus),
        cmocka_unit_test(test_one_cone_eight),
        cmocka_unit_test(test_one_cone_split),
        cmocka_unit_test(test_gauss_bonnet_refused),
        cmocka_unit_test(test_not_converged),
        cmocka_unit_test(test_dirichlet_boundary),
        cmocka_unit_test(test_removed_region),
        cmocka_unit_test(test_atlas_from_metric),
        cmocka_unit_test(test_cone_atlas),
        cmocka_unit_test(test_two_components),
        cmocka_unit_test(test_merge_components),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
