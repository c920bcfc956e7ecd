/* test_spline_smooth.c: smoothness of the manifold spline measured with
 * one-sided limits, on torus.off and rocker_arm.off (genus 1). Points at
 * distance eps and 2 eps (eps = 1e-6 of the edge length) on either side of a
 * shared edge, each expressed in its own face's (u, v), and on either side of
 * knot lines inside a face; limits by Richardson extrapolation (2 Q(eps) -
 * Q(2 eps)). Cubics (C^2): positions O(eps) apart and equal in the limit,
 * normals within 1e-6 rad, mean and Gaussian curvature within 1e-4 of the
 * curvature magnitude (k1^2 + k2^2). Quadratics (C^1): positions and normals
 * the same, and the curvature test must see the jump. DESIGN section 7. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "spline_testutil.h"

typedef struct side {
    double P[3], N[3], H, K, g; /* limit position, normal, curvatures; gradient scale */
    double Praw[3];             /* position at eps */
} side;

/* One-sided limit at chart point x + t d, t -> 0+, through face f (atlas frame of f). */
static void limit_side(st_spline *c, int f, const double x[2], const double d[2], double eps, side *out)
{
    const osdm_atlas *a = osdm_spline_atlas(c->s);
    double e1[18], e2[18];
    for (int k = 1; k <= 2; ++k) {
        double y[2] = {x[0] + k * eps * d[0], x[1] + k * eps * d[1]}, l[3];
        st_bary_in_face(a, f, y, l);
        assert_int_equal(st_eval(c, f, l[1], l[2], 0, k == 1 ? e1 : e2), 0);
    }
    double n1[3], n2[3], H1, H2, K1, K2;
    st_curvature(e1, n1, &H1, &K1);
    st_curvature(e2, n2, &H2, &K2);
    double ln = 0;
    for (int k = 0; k < 3; ++k) {
        out->P[k] = 2 * e1[k] - e2[k];
        out->Praw[k] = e1[k];
        out->N[k] = 2 * n1[k] - n2[k];
        ln += out->N[k] * out->N[k];
    }
    for (int k = 0; k < 3; ++k) out->N[k] /= sqrt(ln);
    out->H = 2 * H1 - H2;
    out->K = 2 * K1 - K2;
    double g[6], hs[9];
    st_to_chart(a, f, e1, g, hs);
    out->g = st_maxabs(g, 6);
}

typedef struct jumps {
    double pos_raw;  /* |P(+eps) - P(-eps)| / (eps * gradient scale) */
    double pos;      /* limit gap / diagonal */
    double normal;   /* radians */
    double H, K;     /* relative to the curvature magnitude */
    int n;
} jumps;

static void compare_sides(const side *a, const side *b, double eps, double diag, jumps *j)
{
    double d[3] = {a->Praw[0] - b->Praw[0], a->Praw[1] - b->Praw[1], a->Praw[2] - b->Praw[2]};
    j->pos_raw = fmax(j->pos_raw, st_norm(d) / (eps * fmax(a->g, b->g)));
    double e[3] = {a->P[0] - b->P[0], a->P[1] - b->P[1], a->P[2] - b->P[2]};
    j->pos = fmax(j->pos, st_norm(e) / diag);
    j->normal = fmax(j->normal, st_angle(a->N, b->N));
    /* k1^2 + k2^2 = 4 H^2 - 2 K */
    double mag = fmax(4 * a->H * a->H - 2 * a->K, 4 * b->H * b->H - 2 * b->K);
    j->H = fmax(j->H, fabs(a->H - b->H) / sqrt(mag / 2));
    j->K = fmax(j->K, fabs(a->K - b->K) / mag);
    j->n++;
}

static void measure(const char *name, int n, jumps *edges, jumps *lines)
{
    osdm_mesh *m = st_load_shared(name);
    assert_non_null(m);
    st_spline c;
    assert_int_equal(st_build(&c, m, n, 0), 0);
    const osdm_atlas *a = osdm_spline_atlas(c.s);
    const osdm_knots *kn = osdm_spline_knots(c.s);
    memset(edges, 0, sizeof *edges);
    memset(lines, 0, sizeof *lines);
    st_rng r = {1234 + (uint64_t)n};
    for (int it = 0; it < 400; ++it) {
        /* across a shared edge A->B of face fa (left) and fb (right) */
        int e = st_rndi(&r, m->ne), h = m->edge_he[e], g = m->twin[h], fa = h / 3, fb = g / 3;
        const double *qa = a->corner + 6 * fa, *qb = a->corner + 6 * fb;
        const double *A = qa + 2 * (h % 3), *B = qa + 2 * ((h % 3 + 1) % 3);
        const double *Ab = qb + 2 * ((g % 3 + 1) % 3);
        double s = 0.05 + 0.9 * st_rnd(&r), tx = B[0] - A[0], ty = B[1] - A[1], tl = hypot(tx, ty);
        double xa[2] = {A[0] + s * tx, A[1] + s * ty};
        double xb[2] = {xa[0] - A[0] + Ab[0], xa[1] - A[1] + Ab[1]}; /* the same point in fb's frame */
        double na[2] = {-ty / tl, tx / tl}, nb[2] = {ty / tl, -tx / tl};
        double eps = 1e-6 * tl;
        side sa, sb;
        limit_side(&c, fa, xa, na, eps, &sa);
        limit_side(&c, fb, xb, nb, eps, &sb);
        compare_sides(&sa, &sb, eps, c.diag, edges);

        /* across a knot line inside a face: the segment t_{a,j} t_{b,k} of two corners' clouds */
        int f = st_rndi(&r, m->nf), ca = st_rndi(&r, 3), cb = (ca + 1 + st_rndi(&r, 2)) % 3;
        double cla[2 * (OSDM_DMS_MAX_DEGREE + 1)], clb[2 * (OSDM_DMS_MAX_DEGREE + 1)];
        osdm_rigid2 id = osdm_rigid2_identity();
        osdm_knots_of_vertex(m, a, kn, 3 * f + ca, &id, cla);
        osdm_knots_of_vertex(m, a, kn, 3 * f + cb, &id, clb);
        int ja = st_rndi(&r, n + 1), jb = 1 + st_rndi(&r, n); /* not both 0: that is the edge */
        if (st_rnd(&r) < 0.5) {
            int x = ja;
            ja = jb;
            jb = x;
        }
        const double *K0 = cla + 2 * ja, *K1 = clb + 2 * jb;
        double ux = K1[0] - K0[0], uy = K1[1] - K0[1], ul = hypot(ux, uy), t = 0.3 + 0.4 * st_rnd(&r);
        double x[2] = {K0[0] + t * ux, K0[1] + t * uy}, d1[2] = {-uy / ul, ux / ul}, d2[2] = {uy / ul, -ux / ul};
        eps = 1e-6 * ul;
        limit_side(&c, f, x, d1, eps, &sa);
        limit_side(&c, f, x, d2, eps, &sb);
        compare_sides(&sa, &sb, eps, c.diag, lines);
    }
    const char *fmt = "%s n=%d %-10s (%d): position at eps %.2f eps|grad|, limit %.1e diag; normal %.1e rad; "
                      "curvature H %.1e K %.1e\n";
    print_message(fmt, name, n, "edges", edges->n, edges->pos_raw, edges->pos, edges->normal, edges->H, edges->K);
    print_message(fmt, name, n, "knot lines", lines->n, lines->pos_raw, lines->pos, lines->normal, lines->H, lines->K);
    st_free(&c);
    osdm_mesh_destroy(m);
}

static void check_cubic(const char *name)
{
    jumps e, l;
    measure(name, 3, &e, &l);
    const jumps *all[2] = {&e, &l};
    for (int i = 0; i < 2; ++i) {
        assert_true(all[i]->pos_raw <= 4);      /* O(eps): a Lipschitz function's gap over 2 eps */
        assert_true(all[i]->pos <= 1e-12);
        assert_true(all[i]->normal <= 1e-6);
        assert_true(all[i]->H <= 1e-4);
        assert_true(all[i]->K <= 1e-4);
    }
}

static void check_quadratic(const char *name)
{
    jumps e, l;
    measure(name, 2, &e, &l);
    const jumps *all[2] = {&e, &l};
    for (int i = 0; i < 2; ++i) {
        assert_true(all[i]->pos_raw <= 4);
        /* the extrapolation leaves O(eps^2) times the second derivative, which jumps */
        assert_true(all[i]->pos <= 1e-10);
        assert_true(all[i]->normal <= 1e-6);
    }
    /* C^1 only: the same test that cubics pass sees the curvature jump across edges and knot
     * lines. (Not across every knot line: t_{a,j} t_{b,k} with j, k >= 1 is, for n = 2, a knot
     * line only of the two faces' basis functions of one edge control point, whose jumps cancel;
     * the lines sampled include vertex knots, j = 0 or k = 0.) */
    assert_true(e.H > 1e-2 && e.K > 1e-2);
    assert_true(l.H > 1e-2);
}

static void test_torus_cubic(void **s)
{
    (void)s;
    check_cubic("torus.off");
}
static void test_torus_quadratic(void **s)
{
    (void)s;
    check_quadratic("torus.off");
}
static void test_rocker_arm_cubic(void **s)
{
    (void)s;
    check_cubic("rocker_arm.off");
}
static void test_rocker_arm_quadratic(void **s)
{
    (void)s;
    check_quadratic("rocker_arm.off");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torus_cubic),
        cmocka_unit_test(test_torus_quadratic),
        cmocka_unit_test(test_rocker_arm_cubic),
        cmocka_unit_test(test_rocker_arm_quadratic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
