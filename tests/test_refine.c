/* test_refine.c: the local refinement around singular vertices (core/refine.h) on a fan of
 * six faces round a vertex z and six more across its link edges: osdm_refinement_flip
 * (the pair's corners and barycentric coordinates), osdm_refinement_split_star (a red
 * 1-to-4 split: the children of the star faces similar to them, checked in 3-D against
 * the angles of the plain bisections, which lose half their smallest angle a round), and
 * osdm_atlas_zeta_midpoints on a translation atlas in which the fan spans 4 pi round z
 * (a simple zero of the form: w = zeta^2): the refined vertices at the squares of their
 * edges' zeta-midpoints, computed here from the fan's own zeta, and the star's rim kept
 * where moving it would flip the faces across it. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "refine.h"

#define PI 3.14159265358979323846

/* z = 0, v_i = 1..6 on the unit circle (60 degrees apart), u_i = 7..12 at radius `outer` on
 * the bisectors, across the link edges. */
static osdm_mesh *fan_at(double outer)
{
    double pos[3 * 13] = {0};
    int tri[3 * 12];
    for (int i = 0; i < 6; ++i) {
        pos[3 * (1 + i)] = cos(PI / 3 * i);
        pos[3 * (1 + i) + 1] = sin(PI / 3 * i);
        pos[3 * (7 + i)] = outer * cos(PI / 3 * (i + 0.5));
        pos[3 * (7 + i) + 1] = outer * sin(PI / 3 * (i + 0.5));
        const int a = 1 + i, b = 1 + (i + 1) % 6;
        tri[3 * i] = 0, tri[3 * i + 1] = a, tri[3 * i + 2] = b;
        tri[18 + 3 * i] = b, tri[18 + 3 * i + 1] = a, tri[18 + 3 * i + 2] = 7 + i;
    }
    osdm_mesh_desc d = {13, pos, 12, NULL, tri};
    osdm_mesh *m = NULL;
    osdm_error err;
    assert_int_equal(osdm_mesh_create(&d, &m, &err), OSDM_OK);
    return m;
}

static osdm_mesh *fan(void) { return fan_at(1.8); }

/* The angles of refined face t in 3-D, sorted. */
static void angles3(const osdm_refinement *r, int t, double ang[3])
{
    for (int c = 0; c < 3; ++c) {
        const double *p = r->pos + 3 * r->tri[3 * t + c], *q = r->pos + 3 * r->tri[3 * t + (c + 1) % 3],
                     *s = r->pos + 3 * r->tri[3 * t + (c + 2) % 3];
        double x[3], y[3], dot = 0, lx = 0, ly = 0;
        for (int k = 0; k < 3; ++k) {
            x[k] = q[k] - p[k];
            y[k] = s[k] - p[k];
            dot += x[k] * y[k];
            lx += x[k] * x[k];
            ly += y[k] * y[k];
        }
        ang[c] = acos(dot / sqrt(lx * ly));
    }
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (ang[j] < ang[i]) {
                const double x = ang[i];
                ang[i] = ang[j];
                ang[j] = x;
            }
}

/* Smallest 3-D angle over the children of the star faces (input faces 0..5). */
static double star_min_angle(const osdm_refinement *r)
{
    double mn = INFINITY;
    for (int t = 0; t < r->nf; ++t) {
        if (r->parent[t] >= 6) continue;
        double a[3];
        angles3(r, t, a);
        mn = fmin(mn, a[0]);
    }
    return mn;
}

static void test_flip(void **state)
{
    (void)state;
    osdm_mesh *m = fan();
    osdm_refinement r;
    osdm_error err;
    assert_int_equal(osdm_refinement_init(m, &r, &err), OSDM_OK);
    const int mv = osdm_refinement_split(&r, 1, 2, &err); /* the link edge v_0 v_1: faces 0 and 6 halved */
    assert_int_equal(mv, 13);
    assert_int_equal(osdm_refinement_flip(&r, 1, 2), -1);  /* no longer an edge */
    assert_int_equal(osdm_refinement_flip(&r, 1, mv), -1); /* between children of faces 0 and 6 */
    /* face 0's children (1, 13, 0) and (13, 2, 0) share 0 - 13: its flip gives (0, 1, 2) and (1, 13, 2) */
    assert_int_equal(osdm_refinement_flip(&r, 0, mv), 0);
    int whole = 0, sliver = 0;
    for (int t = 0; t < r.nf; ++t) {
        if (r.parent[t] != 0) continue;
        int has0 = 0, has13 = 0;
        for (int c = 0; c < 3; ++c) {
            const int v = r.tri[3 * t + c];
            has0 |= v == 0;
            has13 |= v == mv;
            const double *b = r.bary + 9 * t + 3 * c; /* over face 0's corners (0, 1, 2) */
            const double want[3] = {v == 0, v == 1 ? 1 : v == mv ? 0.5 : 0, v == 2 ? 1 : v == mv ? 0.5 : 0};
            for (int k = 0; k < 3; ++k) assert_true(fabs(b[k] - want[k]) < 1e-15);
        }
        whole += has0 && !has13;
        sliver += has13 && !has0;
    }
    assert_int_equal(whole, 1);
    assert_int_equal(sliver, 1);
    osdm_refinement_free(&r);
    osdm_mesh_destroy(m);
}

static void test_split_star_red(void **state)
{
    (void)state;
    osdm_mesh *m = fan();
    osdm_refinement r, b;
    osdm_error err;
    assert_int_equal(osdm_refinement_init(m, &r, &err), OSDM_OK);
    assert_int_equal(osdm_refinement_init(m, &b, &err), OSDM_OK);
    for (int round = 0; round < 2; ++round) {
        assert_int_equal(osdm_refinement_split_star(&r, 0, 1, &err), 0);
        assert_int_equal(osdm_refinement_split_star(&b, 0, 0, &err), 0); /* the bisections alone */
    }
    /* z keeps valence 6; every child of a star face is equilateral (the star is a regular
     * hexagon) but the halves of the round-1 middle children across the round-2 link edges,
     * 30-60-90; the bisections alone go down to a smaller angle */
    int nb[16], ln[32], nl;
    assert_int_equal(osdm_refinement_star(&r, 0, nb, ln, 16, &nl), 6);
    int equilateral = 0, halves = 0;
    for (int t = 0; t < r.nf; ++t) {
        if (r.parent[t] >= 6) continue;
        double a[3];
        angles3(&r, t, a);
        if (fabs(a[0] - PI / 3) < 1e-12 && fabs(a[2] - PI / 3) < 1e-12) ++equilateral;
        else if (fabs(a[0] - PI / 6) < 1e-12 && fabs(a[1] - PI / 3) < 1e-12 && fabs(a[2] - PI / 2) < 1e-12) ++halves;
        else fail_msg("child %d of star face %d: angles %.6f %.6f %.6f", t, r.parent[t], a[0], a[1], a[2]);
    }
    /* per star face: round 1's two side children and its corner child's four from round 2
     * equilateral, round 1's middle child halved */
    assert_int_equal(equilateral, 6 * (2 + 4));
    assert_int_equal(halves, 6 * 2);
    const double red = star_min_angle(&r), bis = star_min_angle(&b);
    print_message("smallest angle of the star faces' children after two rounds: red %.2f deg, bisection %.2f deg\n",
                  red * 180 / PI, bis * 180 / PI);
    assert_true(fabs(red - PI / 6) < 1e-12);
    assert_true(bis < red - 0.1);
    osdm_refinement_free(&r);
    osdm_refinement_free(&b);
    osdm_mesh_destroy(m);
}

/* The fan's translation atlas of a simple zero at z: w = zeta^2, zeta the 3-D plane's
 * coordinate (so the star's faces span 120 degrees of w each, 4 pi in all). */
static void zero_atlas(const osdm_mesh *m, osdm_atlas *a)
{
    memset(a, 0, sizeof *a);
    a->nf = m->nf;
    a->nv = m->nv;
    a->translation_only = 1;
    a->corner = malloc(sizeof(double) * 6 * (size_t)m->nf);
    a->to_face = malloc(sizeof(osdm_rigid2) * 3 * (size_t)m->nf);
    a->in_domain = malloc((size_t)m->nf);
    a->flipped = calloc((size_t)m->nf, 1);
    a->vertex_order = calloc((size_t)m->nv, sizeof(int));
    a->angle_sum = calloc((size_t)m->nv, sizeof(double));
    assert_non_null(a->corner && a->to_face && a->in_domain && a->flipped && a->vertex_order && a->angle_sum);
    /* one plane for every frame: w single-valued; the outer faces' w continue the star's
     * sheet across their link edge (w of u_i from zeta on the star face's branch) */
    for (int t = 0; t < m->nf; ++t) {
        for (int c = 0; c < 3; ++c) {
            const double *p = m->pos + 3 * m->tri[3 * t + c];
            a->corner[6 * t + 2 * c] = p[0] * p[0] - p[1] * p[1];
            a->corner[6 * t + 2 * c + 1] = 2 * p[0] * p[1];
        }
        a->in_domain[t] = 1;
    }
    for (int h = 0; h < 3 * m->nf; ++h) a->to_face[h] = osdm_rigid2_identity();
    a->vertex_order[0] = 1;
    osdm_atlas_angle_sums(m, a);
}

/* w of refined vertex v: its corner in a face holding it (one plane here). */
static void w_of(const osdm_mesh *rm, const osdm_atlas *a, int v, double w[2])
{
    w[0] = w[1] = NAN;
    for (int t = 0; t < rm->nf; ++t)
        for (int c = 0; c < 3; ++c)
            if (rm->tri[3 * t + c] == v) {
                w[0] = a->corner[6 * t + 2 * c];
                w[1] = a->corner[6 * t + 2 * c + 1];
                return;
            }
    fail_msg("vertex %d in no face", v);
}

/* The fan refined twice, its zero's vertices placed: with the u_i at `outer`, the rim
 * midpoints move (rim_moved) or, where that would flip the faces across the rim, stay. */
static void check_zeta(double outer, int rim_moved)
{
    osdm_mesh *m = fan_at(outer);
    osdm_atlas a, ra;
    zero_atlas(m, &a);
    assert_true(fabs(a.angle_sum[0] - 4 * PI) < 1e-12);
    osdm_refinement r;
    osdm_error err;
    assert_int_equal(osdm_refinement_init(m, &r, &err), OSDM_OK);
    for (int round = 0; round < 2; ++round) assert_int_equal(osdm_refinement_split_star(&r, 0, 1, &err), 0);
    osdm_mesh *rm = NULL;
    assert_int_equal(osdm_refinement_mesh(&r, &rm, &err), OSDM_OK);
    assert_int_equal(osdm_atlas_refine(&r, rm, &a, &ra, &err), OSDM_OK);
    const int zero = 0;
    int placed = -1;
    assert_int_equal(osdm_atlas_zeta_midpoints(&r, rm, &ra, &zero, 1, &placed, &err), OSDM_OK);
    assert_int_equal(placed, 1);
    /* a refined vertex belongs at the square of its 3-D position (zeta is the plane's
     * coordinate and the refinement's positions are 3-D midpoints); a kept rim midpoint at
     * its chord's midpoint in w */
    double worst = 0, worst_rim = 0;
    int nchecked = 0, nrim = 0;
    for (int v = r.nv_in; v < r.nv; ++v) {
        const int ea = r.vedge[2 * (v - r.nv_in)], eb = r.vedge[2 * (v - r.nv_in) + 1];
        double w[2], want[2];
        w_of(rm, &ra, v, w);
        if (!rim_moved && ea < r.nv_in && eb < r.nv_in && ea != 0 && eb != 0) {
            double wa[2], wb[2];
            w_of(rm, &ra, ea, wa);
            w_of(rm, &ra, eb, wb);
            worst_rim = fmax(worst_rim, hypot(w[0] - 0.5 * (wa[0] + wb[0]), w[1] - 0.5 * (wa[1] + wb[1])));
            ++nrim;
            continue;
        }
        const double *p = r.pos + 3 * v;
        want[0] = p[0] * p[0] - p[1] * p[1];
        want[1] = 2 * p[0] * p[1];
        worst = fmax(worst, hypot(w[0] - want[0], w[1] - want[1]));
        ++nchecked;
    }
    print_message("outer vertices at %.1f: %d refined vertices at their zeta-midpoints to %.1e, %d rim midpoints "
                  "kept at the chord's to %.1e\n", outer, nchecked, worst, nrim, worst_rim);
    assert_int_equal(nrim, rim_moved ? 0 : 6);
    assert_int_equal(nchecked, rim_moved ? 24 : 18);
    assert_true(worst < 1e-14);
    assert_true(worst_rim < 1e-15);
    /* a spoke's midpoint sits at a quarter of it in w (a half in zeta) */
    double w1[2], wm[2];
    w_of(rm, &ra, 1, w1);
    for (int v = r.nv_in; v < r.nv; ++v)
        if (r.vedge[2 * (v - r.nv_in)] == 0 && r.vedge[2 * (v - r.nv_in) + 1] == 1) {
            w_of(rm, &ra, v, wm);
            assert_true(hypot(wm[0] - 0.25 * w1[0], wm[1] - 0.25 * w1[1]) < 1e-15);
        }
    /* every refined face positive, the translations still match the shared vertices */
    for (int t = 0; t < rm->nf; ++t) {
        const double *q = ra.corner + 6 * t;
        assert_true((q[2] - q[0]) * (q[5] - q[1]) - (q[3] - q[1]) * (q[4] - q[0]) > 0);
    }
    for (int h = 0; h < 3 * rm->nf; ++h) {
        const int g = rm->twin[h];
        if (g < 0) continue;
        double x[2];
        osdm_rigid2_apply(&ra.to_face[h], ra.corner + 6 * (g / 3) + 2 * ((g % 3 + 1) % 3), x);
        const double *p = ra.corner + 6 * (h / 3) + 2 * (h % 3);
        assert_true(hypot(x[0] - p[0], x[1] - p[1]) < 1e-15);
    }
    assert_true(fabs(ra.angle_sum[0] - 4 * PI) < 1e-12);
    osdm_atlas_free(&ra);
    osdm_atlas_free(&a);
    osdm_mesh_destroy(rm);
    osdm_refinement_free(&r);
    osdm_mesh_destroy(m);
}

/* u_i at 1.8: the rim's zeta-midpoints (0.75 of the way out in w) stay inside the faces
 * across the rim (u_i at 3.24 in w) */
static void test_zeta_midpoints(void **state)
{
    (void)state;
    check_zeta(1.8, 1);
}

/* u_i at 0.8 (0.64 in w, still beyond the chord's 0.5): the rim's zeta-midpoints would flip
 * the faces across the rim, so the rim stays and the star's inside is placed */
static void test_zeta_midpoints_rim_kept(void **state)
{
    (void)state;
    check_zeta(0.8, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flip),
        cmocka_unit_test(test_split_star_red),
        cmocka_unit_test(test_zeta_midpoints),
        cmocka_unit_test(test_zeta_midpoints_rim_kept),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
