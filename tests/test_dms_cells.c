/* test_dms_cells.c: the compiled per-cell evaluation (core/dms_cells.h, used by
 * osdm_patch_eval / osdm_patch_eval_basis) against the plain DMS graph walk
 * (force_full = 2), on every patch of torus.off and of eight.off (whose fill
 * patches near the singular points must keep working): random points of every
 * face, points of a lattice (on edges, corners and knot-free lines, where the
 * half-open rule decides), basis weights and values with derivatives up to
 * second order, each of nderiv 0, 1, 2. The compiled program computes the
 * graph walk's arithmetic, so the agreement asked for (1e-12) is loose; the
 * fast path (the core polynomial, now also on compiled core cells) is held to
 * the same bound. Also: every patch is compiled, and most points go through
 * the compiled cells; and a patch on a face tiny against its coordinates, built
 * straight on a DMS domain (test_small_far_face). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "dms_cells.h"
#include "spline_testutil.h"

#define TOL 1e-12

typedef struct counts {
    long points, compiled, core, checked;
    double worst, worst_compiled;
} counts;

/* Relative difference of two weight/value blocks of `len` doubles: max |a - b| / max(1, max |b|). */
static double rel_diff(const double *a, const double *b, int len)
{
    double mx = 1.0, md = 0.0;
    for (int i = 0; i < len; ++i) {
        if (fabs(b[i]) > mx) mx = fabs(b[i]);
        double d = fabs(a[i] - b[i]);
        if (!(d <= md)) md = d; /* NaN propagates */
    }
    return md / mx;
}

static void check_point(st_spline *c, int p, double u, double v, counts *cnt)
{
    const osdm_patch_table *pt = c->pt;
    const int ncv = pt->patch[p].ncv;
    double *w0 = malloc(sizeof(double) * 6 * (size_t)ncv), *w1 = malloc(sizeof(double) * 6 * (size_t)ncv);
    double *w2 = malloc(sizeof(double) * 6 * (size_t)ncv);
    assert_non_null(w0);
    assert_non_null(w1);
    assert_non_null(w2);
    osdm_error err = {OSDM_OK, ""};
    int kind = -1;
    if (pt->cells && pt->cells[p]) {
        int leaf = osdm_dms_cells_locate(pt->cells[p], u, v, &kind);
        if (leaf >= 0) cnt->compiled++;
        if (kind == OSDM_DMS_CELL_CORE) cnt->core++;
    }
    cnt->points++;
    for (int nd = 0; nd <= 2; ++nd) {
        const int rows = nd == 0 ? 1 : (nd == 1 ? 3 : 6);
        /* basis weights: compiled recurrence (1), fastest (0), plain walk (2) */
        assert_int_equal(osdm_patch_eval_basis(pt, p, u, v, nd, 2, w2, NULL, c->ws, &err), OSDM_OK);
        assert_int_equal(osdm_patch_eval_basis(pt, p, u, v, nd, 1, w1, NULL, c->ws, &err), OSDM_OK);
        assert_int_equal(osdm_patch_eval_basis(pt, p, u, v, nd, 0, w0, NULL, c->ws, &err), OSDM_OK);
        for (int d = 0; d < rows; ++d) {
            double e1 = rel_diff(w1 + (size_t)d * ncv, w2 + (size_t)d * ncv, ncv);
            double e0 = rel_diff(w0 + (size_t)d * ncv, w2 + (size_t)d * ncv, ncv);
            if (e1 > cnt->worst_compiled) cnt->worst_compiled = e1;
            if (e1 > cnt->worst) cnt->worst = e1;
            if (e0 > cnt->worst) cnt->worst = e0;
            if (e1 > TOL || e0 > TOL)
                fail_msg("patch %d (u, v) = (%.17g, %.17g) nderiv %d row %d: compiled %.3g, fast %.3g vs the graph walk", p,
                         u, v, nd, d, e1, e0);
        }
        /* values on control data */
        double o0[18], o1[18], o2[18];
        assert_int_equal(osdm_patch_eval(pt, p, u, v, nd, 2, c->ctrl, 3, NULL, o2, NULL, c->ws, &err), OSDM_OK);
        assert_int_equal(osdm_patch_eval(pt, p, u, v, nd, 1, c->ctrl, 3, NULL, o1, NULL, c->ws, &err), OSDM_OK);
        assert_int_equal(osdm_patch_eval(pt, p, u, v, nd, 0, c->ctrl, 3, NULL, o0, NULL, c->ws, &err), OSDM_OK);
        double e1 = rel_diff(o1, o2, 3 * rows), e0 = rel_diff(o0, o2, 3 * rows);
        if (e1 > cnt->worst_compiled) cnt->worst_compiled = e1;
        if (e1 > cnt->worst) cnt->worst = e1;
        if (e0 > cnt->worst) cnt->worst = e0;
        if (e1 > TOL || e0 > TOL)
            fail_msg("patch %d (u, v) = (%.17g, %.17g) nderiv %d: values compiled %.3g, fast %.3g vs the graph walk", p, u,
                     v, nd, e1, e0);
        cnt->checked++;
    }
    free(w0);
    free(w1);
    free(w2);
}

static void check_mesh(const char *name, int random_per_face, int lattice)
{
    osdm_mesh *m = st_load_shared(name);
    assert_non_null(m);
    st_spline c;
    assert_int_equal(st_build(&c, m, 3, 0), 0);
    const osdm_patch_table *pt = c.pt;
    assert_true(pt->npatches > 0);
    assert_non_null(pt->cells);
    int nfill = 0;
    for (int p = 0; p < pt->npatches; ++p) {
        assert_non_null(pt->cells[p]);
        assert_true(osdm_dms_cells_num_leaves(pt->cells[p]) >= 1);
        nfill += pt->patch[p].fillp >= 0;
    }
    counts cnt = {0, 0, 0, 0, 0.0, 0.0};
    st_rng r = {12345};
    for (int p = 0; p < pt->npatches; ++p) {
        for (int i = 0; i < random_per_face; ++i) {
            double u, v;
            st_rnd_uv(&r, 0.0, &u, &v);
            check_point(&c, p, u, v, &cnt);
        }
        for (int j = 0; j <= lattice; ++j)
            for (int i = 0; i + j <= lattice; ++i) check_point(&c, p, (double)i / lattice, (double)j / lattice, &cnt);
    }
    print_message("%s: %d patches (%d fill), %ld points, %.1f %% compiled, %.1f %% core cells, worst relative "
                  "difference %.3g (compiled recurrence alone %.3g)\n",
                  name, pt->npatches, nfill, cnt.points, 100.0 * cnt.compiled / cnt.points, 100.0 * cnt.core / cnt.points,
                  cnt.worst, cnt.worst_compiled);
    assert_true(cnt.compiled > cnt.points * 9 / 10);
    if (!strcmp(name, "eight.off")) assert_true(nfill > 0);
    st_free(&c);
    osdm_mesh_destroy(m);
}

static void test_torus(void **state)
{
    (void)state;
    check_mesh("torus.off", 6, 5);
}

static void test_eight(void **state)
{
    (void)state;
    check_mesh("eight.off", 6, 5);
}

/* osdm_spline_options.compact: no cells at all, the same surface to rounding (eight.off, fills
 * included), through the public batched evaluation. */
static void test_compact(void **state)
{
    (void)state;
    osdm_mesh *m = st_load_shared("eight.off");
    assert_non_null(m);
    st_spline c;
    assert_int_equal(st_build(&c, m, 3, 0), 0);
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    o.compact = 1;
    o.singular_refinement = 0; /* as st_build */
    osdm_spline *k = NULL;
    osdm_error err;
    assert_int_equal(osdm_spline_create(m, &o, &k, &err), OSDM_OK);
    assert_null(osdm_spline_patch_table(k)->cells);
    osdm_spline_info a, b;
    osdm_spline_get_info(c.s, &a);
    osdm_spline_get_info(k, &b);
    assert_true(b.memory_bytes < 0.7 * a.memory_bytes);
    const int nf = osdm_mesh_num_triangles(m), n = 4 * nf;
    int *faces = malloc(sizeof(int) * (size_t)n);
    double *uv = malloc(sizeof(double) * 2 * (size_t)n), *r1 = malloc(sizeof(double) * 9 * (size_t)n),
           *r2 = malloc(sizeof(double) * 9 * (size_t)n);
    st_rng r = {77};
    for (int i = 0; i < n; ++i) {
        faces[i] = i / 4;
        st_rnd_uv(&r, 0.0, &uv[2 * i], &uv[2 * i + 1]);
    }
    osdm_eval_output o1 = {r1, r1 + 3 * (size_t)n, r1 + 6 * (size_t)n, NULL, NULL, NULL};
    osdm_eval_output o2 = {r2, r2 + 3 * (size_t)n, r2 + 6 * (size_t)n, NULL, NULL, NULL};
    assert_int_equal(osdm_spline_evaluate(c.s, n, faces, uv, c.ctrl, 3, &o1, 0, &err), OSDM_OK);
    assert_int_equal(osdm_spline_evaluate(k, n, faces, uv, c.ctrl, 3, &o2, 0, &err), OSDM_OK);
    double worst = 0, scale = 0;
    for (int i = 0; i < 9 * n; ++i) {
        worst = fmax(worst, fabs(r1[i] - r2[i]));
        scale = fmax(scale, fabs(r1[i]));
    }
    print_message("eight.off compact: memory %.1f -> %.1f MB, P Du Dv agree to %.2g of their largest value\n",
                  a.memory_bytes / 1e6, b.memory_bytes / 1e6, worst / scale);
    assert_true(worst <= 1e-12 * scale);
    free(faces);
    free(uv);
    free(r1);
    free(r2);
    osdm_spline_destroy(k);
    st_free(&c);
    osdm_mesh_destroy(m);
}

/* A patch whose face is tiny against its coordinates (side 1e-3 at (7, 7): fertility's faces
 * next to its 14 pi cone are 500 times smaller than theirs) and thin (height 0.09 of the
 * side), built straight on a DMS domain (a jittered triangular grid squashed in y, generic
 * knot clouds of radius 0.15 of the height): the compiled cells of every interior face's
 * ring against the graph walk, at random points and at points near u + v = 1 and the
 * corners (where a cell clipped at u + v = 1 + 1e-12 has sliver edges, whose direction
 * once came from the rounding of their ends and dropped live nodes: differences up to
 * 0.75 here). */
static void test_small_far_face(void **state)
{
    (void)state;
    enum { G = 7, NV = G * G, N = 3 };
    const double h = 1e-3, ox = 7.0, oy = 7.0, SQ = 0.1; /* thin faces, as fertility's */
    double verts[2 * NV], knots[2 * NV * N];
    st_rng r = {99};
    for (int j = 0; j < G; ++j)
        for (int i = 0; i < G; ++i) {
            const int v = j * G + i;
            double a, b;
            st_rnd_uv(&r, 0.0, &a, &b);
            verts[2 * v] = ox + h * (i + 0.5 * j + 0.1 * (a - 0.25));
            verts[2 * v + 1] = oy + SQ * h * (0.8660254037844386 * j + 0.1 * (b - 0.25));
            for (int k = 0; k < N; ++k) {
                const double th = 0.37 + 2.0943951023931953 * k + 0.61 * v;
                knots[2 * (v * N + k)] = verts[2 * v] + 0.15 * SQ * h * cos(th);
                knots[2 * (v * N + k) + 1] = verts[2 * v + 1] + 0.15 * SQ * h * sin(th);
            }
        }
    int tri[6 * (G - 1) * (G - 1)], nf = 0;
    for (int j = 0; j + 1 < G; ++j)
        for (int i = 0; i + 1 < G; ++i) {
            const int a = j * G + i, b = a + 1, c = a + G, d = c + 1;
            tri[3 * nf] = a, tri[3 * nf + 1] = b, tri[3 * nf + 2] = c, ++nf;
            tri[3 * nf] = b, tri[3 * nf + 1] = d, tri[3 * nf + 2] = c, ++nf;
        }
    osdm_dms_desc desc = {N, NV, verts, nf, tri, knots};
    osdm_dms_domain *d = NULL;
    osdm_dms_workspace *ws = NULL;
    osdm_dms_cells_scratch *sc = NULL;
    osdm_error err;
    assert_int_equal(osdm_dms_domain_create(&desc, &d, &err), OSDM_OK);
    assert_int_equal(osdm_dms_workspace_create(d, &ws, &err), OSDM_OK);
    assert_int_equal(osdm_dms_cells_scratch_create(osdm_dms_num_nodes(d), &sc, &err), OSDM_OK);
    const int nc = osdm_dms_num_coefs(N);
    double *walk = malloc(sizeof(double) * 6 * (size_t)nf * nc), *vals = malloc(sizeof(double) * 6 * (size_t)nf * nc);
    assert_non_null(walk);
    assert_non_null(vals);
    double worst = 0;
    long points = 0;
    int faces_checked = 0;
    for (int f = 0; f < nf; ++f) {
        int ring[64], nr = 0, interior = 1;
        for (int k = 0; k < 3; ++k) {
            const int v = tri[3 * f + k], i = v % G, j = v / G;
            interior &= i > 0 && j > 0 && i + 1 < G && j + 1 < G;
        }
        if (!interior) continue;
        ring[nr++] = f;
        for (int g = 0; g < nf; ++g) {
            int shares = 0;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) shares |= tri[3 * g + a] == tri[3 * f + b];
            if (shares && g != f) ring[nr++] = g;
        }
        double q[6];
        for (int k = 0; k < 3; ++k) {
            q[2 * k] = verts[2 * tri[3 * f + k]];
            q[2 * k + 1] = verts[2 * tri[3 * f + k] + 1];
        }
        osdm_dms_cells *c = NULL;
        assert_int_equal(osdm_dms_cells_create(d, nr, ring, q, NULL, NULL, sc, &c, &err), OSDM_OK);
        assert_non_null(c);
        ++faces_checked;
        for (int i = 0; i < 400; ++i) {
            double u, v;
            st_rnd_uv(&r, 0.0, &u, &v);
            if (i % 4 == 1) { /* within 1e-9 of u + v = 1 */
                const double t = u + v > 0 ? u / (u + v) : 0.5;
                u = t * (1 - 1e-9 * v);
                v = (1 - t) * (1 - 1e-9 * v);
            } else if (i % 4 == 2) { /* near corner 1 or 2 */
                if (i % 8 == 2) u = 1 - 0.05 * u - 0.05 * v, v *= 0.05 * (1 - u);
                else v = 1 - 0.05 * u - 0.05 * v, u *= 0.05 * (1 - v);
            }
            int kind;
            const int leaf = osdm_dms_cells_locate(c, u, v, &kind);
            if (leaf < 0) continue;
            const double l0 = 1 - u - v, x[2] = {l0 * q[0] + u * q[2] + v * q[4], l0 * q[1] + u * q[3] + v * q[5]};
            assert_int_equal(osdm_dms_eval_faces(d, nr, ring, x, 0, walk, ws, &err), OSDM_OK);
            const uint16_t *top;
            int ntop;
            osdm_dms_cells_eval(d, c, leaf, x, 0, vals, &top, &ntop, ws);
            double mx = 1;
            for (int k = 0; k < nr * nc; ++k) mx = fmax(mx, fabs(walk[6 * k]));
            for (int k = 0; k < ntop; ++k) { /* listed: as the walk; then cleared */
                const int ib = (top[k] >> 6) * nc + (top[k] & 63);
                worst = fmax(worst, fabs(vals[6 * k] - walk[6 * ib]) / mx);
                walk[6 * ib] = 0;
            }
            for (int k = 0; k < nr * nc; ++k) worst = fmax(worst, fabs(walk[6 * k]) / mx); /* unlisted: 0 */
            ++points;
        }
        osdm_dms_cells_destroy(c);
    }
    print_message("small far faces: %d patches, %ld points, cells vs graph walk %.3g\n", faces_checked, points, worst);
    assert_true(faces_checked > 20 && points > 8000);
    assert_true(worst <= TOL);
    free(walk);
    free(vals);
    osdm_dms_cells_scratch_destroy(sc);
    osdm_dms_workspace_destroy(ws);
    osdm_dms_domain_destroy(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torus),
        cmocka_unit_test(test_eight),
        cmocka_unit_test(test_compact),
        cmocka_unit_test(test_small_far_face),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
