/* test_spline_io.c: saved splines (osdm_spline_io.h). Round trips on data/torus.off
 * and data/eight.off give the same mesh, control stencils, patches, figures and
 * bit-identical osdm_spline_evaluate / _evaluate_basis results at random points and
 * on every fill patch (eight.off: points in the fill and in the blend band), and
 * saving the loaded spline gives the same bytes; a loaded spline compiles no chart
 * at load, none for points in face cores, one for a point off the core, all for a
 * full evaluation, with the same results on 1 or 4 threads whichever thread compiles
 * a chart; every truncation in a sampled set of lengths and single-byte flips at many
 * offsets (every header byte, every section header, spread over the payload, the
 * patch-table section) are refused with a one-line message on both meshes; wrong
 * magic, version (1, the format before the PTBL section, included), byte order and
 * type sizes give the documented statuses and messages; corruption behind a
 * recomputed checksum is caught by validation (each section, the PTBL's charts and
 * fills among them); limits; files. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "osdm/osdm_spline_io.h"
#include "spline_testutil.h"

#define DATA_DIR OSDM_TEST_DATA "/../../data/"

typedef struct saved_case {
    osdm_mesh *m;
    osdm_spline *s;
    void *buf;
    size_t size;
} saved_case;

static saved_case torus, eight, face, knight;

static osdm_mesh *load_off(const char *name)
{
    char path[1024];
    if (name[0] == '/') snprintf(path, sizeof path, "%s", name);
    else snprintf(path, sizeof path, "%s%s", DATA_DIR, name);
    osdm_mesh_arrays a;
    osdm_error err = {OSDM_OK, ""};
    if (osdm_read_off(path, NULL, &a, &err)) {
        fprintf(stderr, "%s: %s\n", path, err.message);
        return NULL;
    }
    osdm_mesh_desc d = {a.num_vertices, a.positions, a.num_faces, a.face_sizes, a.face_vertices};
    osdm_mesh *m = NULL;
    if (osdm_mesh_create(&d, &m, &err)) fprintf(stderr, "%s: %s\n", path, err.message);
    osdm_mesh_arrays_free(&a);
    return m;
}

static int make_case(saved_case *c, const char *name)
{
    memset(c, 0, sizeof *c);
    osdm_error err = {OSDM_OK, ""};
    if (!(c->m = load_off(name))) return -1;
    osdm_spline_options o; /* the unrefined domain: the checks below read fill patches by face id */
    osdm_spline_options_default(&o);
    o.singular_refinement = 0;
    if (osdm_spline_create(c->m, &o, &c->s, &err) || osdm_spline_save(c->s, &c->buf, &c->size, &err)) {
        fprintf(stderr, "%s: %s\n", name, err.message);
        return -1;
    }
    return 0;
}

static void free_case(saved_case *c)
{
    osdm_spline_buffer_free(c->buf);
    osdm_spline_destroy(c->s);
    osdm_mesh_destroy(c->m);
    memset(c, 0, sizeof *c);
}

static int setup(void **state)
{
    (void)state;
    return make_case(&torus, "torus.off") || make_case(&eight, "eight.off") ||
                   make_case(&face, OSDM_SHARED_MESHES "/face.off") ||
                   make_case(&knight, OSDM_SHARED_MESHES "/decimated-knight.off")
               ? -1
               : 0;
}

static int teardown(void **state)
{
    (void)state;
    free_case(&torus);
    free_case(&eight);
    free_case(&face);
    free_case(&knight);
    return 0;
}

#define NSEC 8 /* sections of the format (osdm_spline_io.h) */

static void assert_one_line(const osdm_error *err)
{
    assert_true(err->message[0] != '\0');
    assert_null(strchr(err->message, '\n'));
}

/* ---- round trips ---------------------------------------------------------- */

/* base: the control data's base positions (the mesh's own when it has them). */
static void compare_splines(const saved_case *c, const osdm_spline *l, const double *base)
{
    const osdm_spline *s = c->s;
    const osdm_mesh *m = c->m, *lm = osdm_spline_base_mesh(l);
    assert_non_null(lm);
    assert_ptr_not_equal(lm, m);
    assert_ptr_equal(osdm_spline_base_mesh(s), m);
    /* the mesh */
    const int nv = osdm_mesh_num_vertices(m), nf = osdm_mesh_num_triangles(m);
    assert_int_equal(osdm_mesh_num_vertices(lm), nv);
    assert_int_equal(osdm_mesh_num_triangles(lm), nf);
    assert_int_equal(osdm_mesh_num_edges(lm), osdm_mesh_num_edges(m));
    assert_int_equal(osdm_mesh_num_input_faces(lm), osdm_mesh_num_input_faces(m));
    assert_int_equal(osdm_mesh_num_reoriented_faces(lm), osdm_mesh_num_reoriented_faces(m));
    assert_int_equal(osdm_mesh_num_components(lm), osdm_mesh_num_components(m));
    if (osdm_mesh_positions(m))
        assert_memory_equal(osdm_mesh_positions(lm), osdm_mesh_positions(m), sizeof(double) * 3 * (size_t)nv);
    else
        assert_null(osdm_mesh_positions(lm));
    assert_int_equal(osdm_mesh_num_used_vertices(lm), osdm_mesh_num_used_vertices(m));
    for (int i = 0; i < osdm_mesh_num_components(m); ++i) {
        osdm_component_info a = osdm_mesh_component(m, i), b = osdm_mesh_component(lm, i);
        assert_memory_equal(&a, &b, sizeof a);
    }
    assert_memory_equal(osdm_mesh_triangles(lm), osdm_mesh_triangles(m), sizeof(int) * 3 * (size_t)nf);
    assert_memory_equal(osdm_mesh_triangle_faces(lm), osdm_mesh_triangle_faces(m), sizeof(int) * (size_t)nf);
    /* control stencils */
    const int ncp = osdm_spline_num_control_points(s);
    assert_int_equal(osdm_spline_num_control_points(l), ncp);
    assert_int_equal(osdm_spline_degree(l), osdm_spline_degree(s));
    const int *o1, *i1, *o2, *i2;
    const double *w1, *w2;
    osdm_spline_control_stencils(s, &o1, &i1, &w1);
    osdm_spline_control_stencils(l, &o2, &i2, &w2);
    assert_memory_equal(o1, o2, sizeof(int) * ((size_t)ncp + 1));
    assert_memory_equal(i1, i2, sizeof(int) * (size_t)o1[ncp]);
    assert_memory_equal(w1, w2, sizeof(double) * (size_t)o1[ncp]);
    /* patches, singular points, figures */
    assert_int_equal(osdm_spline_num_patches(l), osdm_spline_num_patches(s));
    assert_int_equal(osdm_spline_max_patch_size(l), osdm_spline_max_patch_size(s));
    for (int f = 0; f < nf; ++f) {
        const int *c1, *c2;
        int n1 = osdm_spline_patch_vertices(s, f, &c1), n2 = osdm_spline_patch_vertices(l, f, &c2);
        assert_int_equal(n1, n2);
        if (n1) assert_memory_equal(c1, c2, sizeof(int) * (size_t)n1);
        assert_int_equal(osdm_spline_patch_type(l, f), osdm_spline_patch_type(s, f));
    }
    assert_int_equal(osdm_spline_num_singular_points(l), osdm_spline_num_singular_points(s));
    for (int i = 0; i < osdm_spline_num_singular_points(s); ++i) {
        osdm_spline_singular_point a = osdm_spline_singular_point_at(s, i), b = osdm_spline_singular_point_at(l, i);
        assert_memory_equal(&a, &b, sizeof a);
    }
    osdm_spline_info a, b;
    osdm_spline_get_info(s, &a);
    osdm_spline_get_info(l, &b);
    a.seconds_homology = a.seconds_conformal = a.seconds_atlas = a.seconds_knots = a.seconds_control_net =
        a.seconds_patches = 0;
    b.seconds_patches = 0;
    a.control_fitted = 0; /* a loaded spline does not know how many of its stencils were fitted */
    assert_int_equal(b.control_fitted, 0);
    assert_memory_equal(&a, &b, sizeof a);
    /* evaluation at random points, all derivatives, bit for bit */
    double *ctrl1 = malloc(sizeof(double) * 3 * (size_t)ncp), *ctrl2 = malloc(sizeof(double) * 3 * (size_t)ncp);
    osdm_error err = {OSDM_OK, ""};
    if (!base) base = osdm_mesh_positions(m);
    assert_int_equal(osdm_spline_control_values(s, base, 3, ctrl1, &err), OSDM_OK);
    assert_int_equal(osdm_spline_control_values(l, osdm_mesh_positions(lm) ? osdm_mesh_positions(lm) : base, 3,
                                                 ctrl2, &err),
                     OSDM_OK);
    assert_memory_equal(ctrl1, ctrl2, sizeof(double) * 3 * (size_t)ncp);
    enum { NP = 3000 };
    int *faces = malloc(sizeof(int) * NP);
    double *uv = malloc(sizeof(double) * 2 * NP), *r1 = malloc(sizeof(double) * 18 * NP),
           *r2 = malloc(sizeof(double) * 18 * NP);
    st_rng rng = {0x9e3779b97f4a7c15ull ^ (uint64_t)nf};
    for (int i = 0; i < NP; ++i) {
        faces[i] = st_rndi(&rng, nf);
        st_rnd_uv(&rng, i % 7 == 0 ? 0 : 0.01, &uv[2 * i], &uv[2 * i + 1]);
    }
    const size_t n3 = 3 * (size_t)NP;
    osdm_eval_output e1 = {r1, r1 + n3, r1 + 2 * n3, r1 + 3 * n3, r1 + 4 * n3, r1 + 5 * n3};
    osdm_eval_output e2 = {r2, r2 + n3, r2 + 2 * n3, r2 + 3 * n3, r2 + 4 * n3, r2 + 5 * n3};
    osdm_status st1 = osdm_spline_evaluate(s, NP, faces, uv, ctrl1, 3, &e1, 0, &err);
    osdm_status st2 = osdm_spline_evaluate(l, NP, faces, uv, ctrl2, 3, &e2, 0, &err);
    assert_int_equal(st1, st2);
    assert_memory_equal(r1, r2, sizeof(double) * 18 * NP);
    /* basis weights of a few faces */
    const int mx = osdm_spline_max_patch_size(s);
    double *b1 = malloc(sizeof(double) * 6 * (size_t)mx), *b2 = malloc(sizeof(double) * 6 * (size_t)mx);
    for (int i = 0; i < 50; ++i) {
        int f = faces[i];
        if (!osdm_spline_face_evaluable(s, f)) continue;
        int k = osdm_spline_patch_vertices(s, f, NULL);
        double u = uv[2 * i], v = uv[2 * i + 1];
        assert_int_equal(osdm_spline_evaluate_basis(s, f, u, v, b1, b1 + k, b1 + 2 * k, b1 + 3 * k, b1 + 4 * k,
                                                    b1 + 5 * k, NULL, &err),
                         OSDM_OK);
        assert_int_equal(osdm_spline_evaluate_basis(l, f, u, v, b2, b2 + k, b2 + 2 * k, b2 + 3 * k, b2 + 4 * k,
                                                    b2 + 5 * k, NULL, &err),
                         OSDM_OK);
        assert_memory_equal(b1, b2, sizeof(double) * 6 * (size_t)k);
    }
    /* every fill patch: points in the fill, the blend band and beyond, bit for bit */
    const osdm_patch_table *pt = osdm_spline_patch_table(s);
    const int nfp = pt->nfillpatches, per = 12;
    int *ff = malloc(sizeof(int) * (size_t)(nfp * per + 1)), region[3] = {0, 0, 0};
    double *fuv = malloc(sizeof(double) * 2 * (size_t)(nfp * per + 1));
    double *q1 = malloc(sizeof(double) * 18 * (size_t)(nfp * per + 1)), *q2 = malloc(sizeof(double) * 18 * (size_t)(nfp * per + 1));
    for (int i = 0; i < nfp; ++i) {
        const osdm_patch *P = &pt->patch[pt->fillpatch[i].patch];
        for (int j = 0; j < per; ++j) {
            const int k = i * per + j;
            ff[k] = P->face;
            st_rnd_uv(&rng, 0, &fuv[2 * k], &fuv[2 * k + 1]);
            const double u = fuv[2 * k], v = fuv[2 * k + 1], l0 = 1 - u - v;
            const double x[2] = {l0 * P->q[0] + u * P->q[2] + v * P->q[4], l0 * P->q[1] + u * P->q[3] + v * P->q[5]};
            region[osdm_fill_region(&pt->fillpatch[i].g, x)]++;
        }
    }
    const size_t m3 = 3 * (size_t)nfp * per;
    osdm_eval_output g1 = {q1, q1 + m3, q1 + 2 * m3, q1 + 3 * m3, q1 + 4 * m3, q1 + 5 * m3};
    osdm_eval_output g2 = {q2, q2 + m3, q2 + 2 * m3, q2 + 3 * m3, q2 + 4 * m3, q2 + 5 * m3};
    assert_int_equal(osdm_spline_evaluate(s, nfp * per, ff, fuv, ctrl1, 3, &g1, 0, &err), OSDM_OK);
    assert_int_equal(osdm_spline_evaluate(l, nfp * per, ff, fuv, ctrl2, 3, &g2, 0, &err), OSDM_OK);
    assert_memory_equal(q1, q2, sizeof(double) * 18 * (size_t)nfp * per);
    if (nfp > 0) {
        /* the points reach the fill itself, the blend band and the spline beyond */
        assert_true(region[0] > 0 && region[1] > 0 && region[2] > 0);
    }
    free(ff);
    free(fuv);
    free(q1);
    free(q2);
    free(b1);
    free(b2);
    free(faces);
    free(uv);
    free(r1);
    free(r2);
    free(ctrl1);
    free(ctrl2);
}

static void round_trip(const saved_case *c, int threads, const double *base)
{
    osdm_spline *l = NULL;
    osdm_error err = {OSDM_OK, ""};
    osdm_spline_load_options lo = {threads, NULL};
    osdm_status st = osdm_spline_load_ex(c->buf, c->size, &lo, &l, &err);
    if (st) fail_msg("load: %s", err.message);
    compare_splines(c, l, base);
    /* saving the loaded spline gives the same bytes */
    void *buf2;
    size_t size2;
    assert_int_equal(osdm_spline_save(l, &buf2, &size2, &err), OSDM_OK);
    assert_int_equal(size2, c->size);
    assert_memory_equal(buf2, c->buf, c->size);
    osdm_spline_buffer_free(buf2);
    osdm_spline_destroy(l);
}

static void test_round_trip_torus(void **state)
{
    (void)state;
    round_trip(&torus, 1, NULL);
}

static void test_round_trip_eight(void **state)
{
    (void)state;
    /* genus 2: cones, whose fills the load takes from the file instead of fitting them */
    const osdm_patch_table *pt = osdm_spline_patch_table(eight.s);
    assert_true(pt->nfills >= 2 && pt->nfillpatches > 10);
    round_trip(&eight, 0, NULL);
}

static void test_round_trip_boundary(void **state)
{
    (void)state;
    /* a phantom strip: the domain mesh is the input plus phantom faces */
    osdm_spline_info in;
    osdm_spline_get_info(face.s, &in);
    assert_true(in.phantom_faces > 0 && in.cone_components == 1);
    round_trip(&face, 0, NULL);
}

static void test_round_trip_genus0(void **state)
{
    (void)state;
    /* a pole: refined domain (its star split 1-to-4), cut star, phantom strip, fill */
    assert_int_equal(osdm_spline_num_singular_points(knight.s), 1);
    assert_int_equal(osdm_spline_singular_point_at(knight.s, 0).order, -2);
    round_trip(&knight, 0, NULL);
}

/* Charts compile on first use: none at load, none for points in face cores, the face's own
 * chart for a point off its core, all for a full evaluation; the results are the built
 * spline's whichever thread count compiles them (4 threads racing for the same charts). */
static void test_lazy_charts(void **state)
{
    (void)state;
    const saved_case *cases[2] = {&torus, &eight};
    for (int ci = 0; ci < 2; ++ci) {
        const saved_case *c = cases[ci];
        const osdm_patch_table *bt = osdm_spline_patch_table(c->s);
        assert_int_equal(osdm_patch_num_compiled_charts(bt), bt->ncharts);
        osdm_spline *l = NULL;
        osdm_error err = {OSDM_OK, ""};
        assert_int_equal(osdm_spline_load(c->buf, c->size, &l, &err), OSDM_OK);
        const osdm_patch_table *lt = osdm_spline_patch_table(l);
        assert_int_equal(lt->ncharts, bt->ncharts);
        assert_true(lt->ncharts > 1);
        assert_int_equal(osdm_patch_num_compiled_charts(lt), 0);
        const int nf = osdm_mesh_num_triangles(c->m), ncp = osdm_spline_num_control_points(l);
        double *ctrl = malloc(sizeof(double) * 3 * (size_t)ncp);
        assert_int_equal(osdm_spline_control_values(l, osdm_mesh_positions(c->m), 3, ctrl, &err), OSDM_OK);
        /* the centroid of every face with a core: the fast path, no chart */
        int *faces = malloc(sizeof(int) * 3 * (size_t)nf), n = 0, f0 = -1;
        double *uv = malloc(sizeof(double) * 6 * (size_t)nf), *out = malloc(sizeof(double) * 18 * (size_t)nf);
        for (int f = 0; f < nf; ++f) {
            const int p = lt->patch_of_face[f];
            /* (the core proper, core_lo: points of the compiled core cells around it need the chart) */
            const osdm_patch *P = p >= 0 ? &lt->patch[p] : NULL;
            if (!P || P->fillp >= 0 || P->bez_off < 0 || !(1.0 / 3 > P->core_lo[0] && 1.0 / 3 > P->core_lo[1] &&
                                                         1.0 / 3 > P->core_lo[2]))
                continue;
            faces[n] = f;
            uv[2 * n] = uv[2 * n + 1] = 1.0 / 3;
            ++n;
            if (f0 < 0) f0 = f;
        }
        assert_true(n > nf / 2);
        osdm_eval_output o = {out, out + 3 * (size_t)nf, out + 6 * (size_t)nf, NULL, NULL, NULL};
        assert_int_equal(osdm_spline_evaluate(l, n, faces, uv, ctrl, 3, &o, 0, &err), OSDM_OK);
        assert_int_equal(osdm_patch_num_compiled_charts(lt), 0);
        /* a point on an edge of f0: its chart alone */
        faces[0] = f0;
        uv[0] = 0.5;
        uv[1] = 0;
        assert_int_equal(osdm_spline_evaluate(l, 1, faces, uv, ctrl, 3, &o, 0, &err), OSDM_OK);
        assert_int_equal(osdm_patch_num_compiled_charts(lt), 1);
        const int ch0 = lt->patch[lt->patch_of_face[f0]].chart;
        const osdm_dms_domain *dom = NULL;
        assert_int_equal(osdm_patch_chart_domain(lt, ch0, &dom, &err), OSDM_OK);
        assert_non_null(dom);
        assert_int_equal(osdm_dms_num_nodes(dom), bt->chart[ch0].nodes);
        assert_int_equal(osdm_dms_graph_bytes(dom), bt->chart[ch0].graph_bytes);
        osdm_spline_destroy(l);
        /* a fresh load evaluated on 4 threads (charts compiled by whichever thread comes
         * first) and on 1: three points on every face, the built spline's results */
        for (int threads = 4; threads >= 1; threads -= 3) {
            assert_int_equal(osdm_spline_load(c->buf, c->size, &l, &err), OSDM_OK);
            double *ref = malloc(sizeof(double) * 18 * 3 * (size_t)nf), *got = malloc(sizeof(double) * 18 * 3 * (size_t)nf);
            int *fa = malloc(sizeof(int) * 3 * (size_t)nf);
            double *fu = malloc(sizeof(double) * 6 * (size_t)nf);
            for (int f = 0; f < nf; ++f) {
                static const double pts[3][2] = {{0.2, 0.3}, {0.5, 0.5}, {0.01, 0.6}};
                for (int j = 0; j < 3; ++j) {
                    fa[3 * f + j] = f;
                    fu[6 * f + 2 * j] = pts[j][0];
                    fu[6 * f + 2 * j + 1] = pts[j][1];
                }
            }
            const size_t n3 = 9 * (size_t)nf;
            osdm_eval_output e1 = {ref, ref + n3, ref + 2 * n3, ref + 3 * n3, ref + 4 * n3, ref + 5 * n3};
            osdm_eval_output e2 = {got, got + n3, got + 2 * n3, got + 3 * n3, got + 4 * n3, got + 5 * n3};
            osdm_status s1 = osdm_spline_evaluate(c->s, 3 * nf, fa, fu, ctrl, 3, &e1, 1, &err);
            osdm_status s2 = osdm_spline_evaluate(l, 3 * nf, fa, fu, ctrl, 3, &e2, threads, &err);
            assert_int_equal(s1, s2);
            assert_memory_equal(ref, got, sizeof(double) * 18 * 3 * (size_t)nf);
            /* every chart but (eight.off) those of cone faces whose points all lie in the fill
             * proper, which evaluates no spline */
            const int compiled = osdm_patch_num_compiled_charts(osdm_spline_patch_table(l));
            if (bt->nfills == 0) assert_int_equal(compiled, bt->ncharts);
            else assert_true(compiled > bt->ncharts / 2 && compiled < bt->ncharts);
            /* the figures, which counted the graphs before they existed, are the built ones */
            osdm_spline_info a, b;
            osdm_spline_get_info(c->s, &a);
            osdm_spline_get_info(l, &b);
            assert_true(a.memory_bytes == b.memory_bytes && a.memory_bytes_graph == b.memory_bytes_graph &&
                        a.workspace_bytes == b.workspace_bytes);
            size_t gb = 0;
            for (int k = 0; k < bt->ncharts; ++k) {
                assert_int_equal(osdm_patch_chart_domain(osdm_spline_patch_table(l), k, &dom, &err), OSDM_OK);
                gb += osdm_dms_graph_bytes(dom);
            }
            assert_true((double)gb == b.memory_bytes_graph);
            assert_int_equal(osdm_patch_num_compiled_charts(osdm_spline_patch_table(l)), bt->ncharts);
            free(ref);
            free(got);
            free(fa);
            free(fu);
            osdm_spline_destroy(l);
        }
        free(ctrl);
        free(faces);
        free(uv);
        free(out);
    }
}

/* A quad torus with some quads given reversed (fan-triangulated, re-oriented) next to an
 * octahedron the atlas does not cover, with and without positions. */
static void test_round_trip_polygons(void **state)
{
    (void)state;
    enum { NU = 12, NV = 6, NQ = NU * NV, NVT = NQ + 6 };
    double pos[3 * NVT];
    int sizes[NQ + 8], fv[4 * NQ + 24], k = 0;
    for (int i = 0; i < NU; ++i)
        for (int j = 0; j < NV; ++j) {
            double a = 2 * 3.14159265358979323846 * i / NU, b = 2 * 3.14159265358979323846 * j / NV, *p = pos + 3 * (i * NV + j);
            p[0] = (2 + 0.7 * cos(b)) * cos(a);
            p[1] = (2 + 0.7 * cos(b)) * sin(a);
            p[2] = 0.7 * sin(b);
            int A = i * NV + j, B = (i + 1) % NU * NV + j, C = (i + 1) % NU * NV + (j + 1) % NV,
                D = i * NV + (j + 1) % NV, q = i * NV + j;
            sizes[q] = 4;
            int quad[4] = {A, B, C, D}, rev[4] = {A, D, C, B};
            memcpy(fv + k, q % 5 == 0 ? rev : quad, sizeof quad);
            k += 4;
        }
    static const double op[18] = {11, 0, 0, 9, 0, 0, 10, 1, 0, 10, -1, 0, 10, 0, 1, 10, 0, -1};
    static const int ot[24] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    memcpy(pos + 3 * NQ, op, sizeof op);
    for (int t = 0; t < 8; ++t) {
        sizes[NQ + t] = 3;
        for (int c = 0; c < 3; ++c) fv[k++] = NQ + ot[3 * t + c];
    }
    for (int with_pos = 1; with_pos >= 0; --with_pos) {
        saved_case c;
        memset(&c, 0, sizeof c);
        osdm_mesh_desc d = {NVT, with_pos ? pos : NULL, NQ + 8, sizes, fv};
        osdm_error err = {OSDM_OK, ""};
        if (osdm_mesh_create(&d, &c.m, &err)) fail_msg("mesh: %s", err.message);
        assert_true(osdm_mesh_num_reoriented_faces(c.m) > 0);
        assert_int_equal(osdm_mesh_num_input_faces(c.m), NQ + 8);
        osdm_spline_options o;
        osdm_spline_options_default(&o);
        o.degree = 2;
        o.chart_faces = 40;
        o.atlas = OSDM_ATLAS_HOLOMORPHIC; /* (saving the cone-metric atlas is not supported yet) */
        if (osdm_spline_create(c.m, &o, &c.s, &err)) fail_msg("spline: %s", err.message);
        assert_int_equal(osdm_spline_save(c.s, &c.buf, &c.size, &err), OSDM_OK);
        round_trip(&c, 0, pos);
        free_case(&c);
    }
}

/* ---- refusals --------------------------------------------------------------- */

static osdm_status try_load(const void *buf, size_t size, osdm_error *err)
{
    osdm_spline *l = (osdm_spline *)(uintptr_t)1;
    osdm_status st = osdm_spline_load(buf, size, &l, err);
    if (st == OSDM_OK) {
        osdm_spline_destroy(l);
        return OSDM_OK;
    }
    assert_null(l);
    assert_int_equal(err->status, st);
    assert_one_line(err);
    return st;
}

/* Offsets of the section headers. */
static int section_offsets(const unsigned char *p, size_t size, size_t off[NSEC])
{
    size_t at = OSDM_SPLINE_HEADER_SIZE;
    for (int i = 0; i < NSEC; ++i) {
        if (at + 16 > size) return -1;
        off[i] = at;
        uint64_t n;
        memcpy(&n, p + at + 8, 8);
        at += 16 + (size_t)n;
    }
    return at == size ? 0 : -1;
}

static void truncated(const saved_case *c)
{
    unsigned char *cut = malloc(c->size);
    size_t off[NSEC];
    assert_int_equal(section_offsets(c->buf, c->size, off), 0);
    size_t lens[700];
    int n = 0;
    for (size_t k = 0; k <= 2 * OSDM_SPLINE_HEADER_SIZE; ++k) lens[n++] = k;
    for (int i = 0; i < NSEC; ++i)
        for (int d = -2; d <= 18; d += 4) lens[n++] = off[i] + (size_t)d;
    for (int i = 1; i < 300; ++i) lens[n++] = c->size * (size_t)i / 300;
    /* within the patch-table section, the last */
    for (int i = 1; i < 40; ++i) lens[n++] = off[NSEC - 1] + (c->size - off[NSEC - 1]) * (size_t)i / 40;
    lens[n++] = c->size - 1;
    osdm_error err;
    for (int i = 0; i < n; ++i) {
        size_t len = lens[i];
        if (len >= c->size) continue;
        memcpy(cut, c->buf, len);
        osdm_status st = try_load(len ? cut : NULL, len, &err);
        if (st != OSDM_ERR_PARSE) fail_msg("truncated to %zu bytes: status %d (%s)", len, (int)st, err.message);
        if (len > 0 && !strstr(err.message, "truncated")) fail_msg("truncated to %zu bytes: '%s'", len, err.message);
    }
    /* too long is refused as well */
    unsigned char *longer = malloc(c->size + 8);
    memcpy(longer, c->buf, c->size);
    memset(longer + c->size, 0, 8);
    assert_int_equal(try_load(longer, c->size + 8, &err), OSDM_ERR_PARSE);
    assert_non_null(strstr(err.message, "after its end"));
    free(longer);
    free(cut);
}

static void test_truncated(void **state)
{
    (void)state;
    truncated(&torus);
    truncated(&eight);
}

static void flipped_bytes(const saved_case *c)
{
    unsigned char *p = malloc(c->size);
    memcpy(p, c->buf, c->size);
    size_t off[NSEC];
    assert_int_equal(section_offsets(c->buf, c->size, off), 0);
    size_t at[900];
    int n = 0;
    for (size_t k = 0; k < OSDM_SPLINE_HEADER_SIZE; ++k) at[n++] = k;
    for (int i = 0; i < NSEC; ++i)
        for (size_t k = 0; k < 16; ++k) at[n++] = off[i] + k;
    st_rng rng = {12345};
    for (int i = 0; i < 400; ++i) at[n++] = OSDM_SPLINE_HEADER_SIZE + (size_t)(st_rnd(&rng) * (double)(c->size - 64));
    /* the patch-table section's body */
    for (int i = 0; i < 100; ++i)
        at[n++] = off[NSEC - 1] + 16 + (size_t)(st_rnd(&rng) * (double)(c->size - off[NSEC - 1] - 16));
    at[n++] = c->size - 1;
    osdm_error err;
    int checksum = 0;
    for (int i = 0; i < n; ++i) {
        const unsigned char mask = (unsigned char)(i % 3 == 0 ? 0x01 : (i % 3 == 1 ? 0x80 : 0xff));
        p[at[i]] ^= mask;
        osdm_status st = try_load(p, c->size, &err);
        p[at[i]] ^= mask;
        if (st == OSDM_OK) fail_msg("byte %zu flipped (0x%02x) was accepted", at[i], mask);
        if (at[i] >= OSDM_SPLINE_HEADER_SIZE) assert_int_equal(st, OSDM_ERR_CHECKSUM);
        checksum += st == OSDM_ERR_CHECKSUM;
    }
    assert_true(checksum > 500);
    assert_memory_equal(p, c->buf, c->size);
    free(p);
}

static void test_flipped_bytes(void **state)
{
    (void)state;
    flipped_bytes(&torus);
    flipped_bytes(&eight);
}

static void test_magic_and_version(void **state)
{
    (void)state;
    const saved_case *c = &torus;
    unsigned char *p = malloc(c->size);
    osdm_error err;
    /* wrong magic */
    memcpy(p, c->buf, c->size);
    p[0] = 'X';
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_PARSE);
    assert_string_equal(err.message, "not a saved spline (no OSDM-SPL magic)");
    assert_false(osdm_spline_is_saved(p, c->size));
    assert_true(osdm_spline_is_saved(c->buf, c->size));
    assert_int_equal(try_load("OFF\n3 1 0\n", 10, &err), OSDM_ERR_PARSE);
    assert_string_equal(err.message, "not a saved spline (no OSDM-SPL magic)");
    /* wrong version: the next one, 2 (before the domain section) and 1 (before the patch-table one) */
    assert_int_equal(OSDM_SPLINE_FORMAT_VERSION, 3);
    memcpy(p, c->buf, c->size);
    uint32_t v = 4;
    memcpy(p + 8, &v, 4);
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_VERSION);
    assert_string_equal(err.message, "saved spline of format version 4: this build reads version 3");
    v = 2;
    memcpy(p + 8, &v, 4);
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_VERSION);
    assert_string_equal(err.message, "saved spline of format version 2: this build reads version 3");
    v = 1;
    memcpy(p + 8, &v, 4);
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_VERSION);
    assert_string_equal(err.message, "saved spline of format version 1: this build reads version 3");
    /* the other byte order */
    memcpy(p, c->buf, c->size);
    for (int k = 0; k < 2; ++k) {
        unsigned char *f = p + 8 + 4 * k, t;
        t = f[0], f[0] = f[3], f[3] = t;
        t = f[1], f[1] = f[2], f[2] = t;
    }
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_VERSION);
    assert_non_null(strstr(err.message, "other byte order (format version 3)"));
    /* other type sizes */
    memcpy(p, c->buf, c->size);
    p[16] = 8;
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_VERSION);
    assert_non_null(strstr(err.message, "other type sizes"));
    /* checksum */
    memcpy(p, c->buf, c->size);
    p[48] ^= 1;
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_CHECKSUM);
    assert_non_null(strstr(err.message, "saved spline corrupted: checksum"));
    assert_string_equal(osdm_status_name(OSDM_ERR_CHECKSUM), "checksum");
    assert_string_equal(osdm_status_name(OSDM_ERR_VERSION), "version");
    assert_int_equal(osdm_status_class(OSDM_ERR_CHECKSUM), 2);
    free(p);
}

static uint64_t fnv(const unsigned char *p, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

static void reseal(unsigned char *p, size_t size)
{
    uint64_t payload = size - OSDM_SPLINE_HEADER_SIZE, h = fnv(p + OSDM_SPLINE_HEADER_SIZE, payload);
    memcpy(p + 32, &payload, 8);
    memcpy(p + 48, &h, 8);
}

/* Corruption that keeps the checksum right (a forged file) is caught by validation. */
static void test_validation(void **state)
{
    (void)state;
    const saved_case *c = &torus;
    unsigned char *p = malloc(c->size);
    size_t off[NSEC];
    assert_int_equal(section_offsets(c->buf, c->size, off), 0);
    osdm_error err;
    const int nv = osdm_mesh_num_vertices(c->m), nf = osdm_mesh_num_triangles(c->m);
    const int ncp = osdm_spline_num_control_points(c->s);
    const osdm_patch_table *pt = osdm_spline_patch_table(c->s);
    const int ncharts = pt->ncharts;
    assert_true(ncharts > 1);
    struct {
        size_t at;   /* byte offset of an int32 to overwrite */
        int value;
        const char *msg;
    } cases[] = {
        {off[0] + 16, 9, "degree 9"},                          /* OPTS degree */
        {off[1] + 16, nv + 1, "section MESH has"},             /* MESH vertex count: sizes no longer agree */
        {off[1] + 16 + 4, -5, "mesh counts"},                  /* negative triangle count */
        {off[1] + 16 + 24 + 24 * (size_t)nv, nv, "its mesh is invalid"}, /* a triangle index out of range */
        {off[1] + 16 + 24 + 24 * (size_t)nv + 4, osdm_mesh_triangles(c->m)[2], "its mesh is invalid"}, /* degenerate */
        {off[1] + 16 + 24 + 24 * (size_t)nv + 12 * (size_t)nf + 4, 5, "input face of triangle 1"},
        {off[2] + 16 + 8, nv + 1, "form counts"},              /* FORM nsing */
        {off[3] + 16, 2, "atlas flags"},                       /* ATLS translation_only */
        {off[4] + 16, 2, "knot figures"},                      /* KNOT degree */
        {off[5] + 16 + 4, ncp + 1, "control net counts"},      /* CNET ncp */
        {off[5] + 16 + 24 + 4, 7, "key of control point 0"},   /* key 0's id */
        {off[5] + 16 + 24 + 20 * (size_t)ncp + 4 * ((size_t)ncp + 1), nv, "control stencil index 0"},
        {off[5] + 16 + 24 + 20 * (size_t)ncp + 4, -7, "control stencil offsets"},
        {off[6] + 16, nf + 1, "patch table counts"},           /* PTBL ncharts */
        {off[6] + 16, ncharts - 1, "section PTBL has"},        /* one chart less: the sizes disagree */
        {off[6] + 16 + 4, -1, "patch table counts"},           /* PTBL nfills */
        {off[6] + 16 + 12, 1, "patch table counts"},           /* PTBL reserved */
        {off[6] + 16 + 16, 0, "chart 0: 0 faces"},             /* chart 0's faces */
        {off[6] + 16 + 16 + 24, pt->chart[1].nfaces + 1, "chart 1 has"}, /* in range, not the rebuilt table's */
        {off[6] + 16 + 16 + 4, pt->chart[0].nfaces - 1, "graph nodes"}, /* fewer nodes than faces */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        memcpy(p, c->buf, c->size);
        memcpy(p + cases[i].at, &cases[i].value, 4);
        reseal(p, c->size);
        osdm_status st = try_load(p, c->size, &err);
        if (st != OSDM_ERR_PARSE || !strstr(err.message, "saved spline corrupted: ") ||
            !strstr(err.message, cases[i].msg))
            fail_msg("case %zu: status %d, '%s' (expected '%s')", i, (int)st, err.message, cases[i].msg);
    }
    /* a non-finite stencil weight */
    memcpy(p, c->buf, c->size);
    const double nan = NAN;
    const int *so;
    osdm_spline_control_stencils(c->s, &so, NULL, NULL);
    memcpy(p + off[5] + 16 + 24 + 24 * (size_t)ncp + 4 + 4 * (size_t)so[ncp] + 8 * 5, &nan, 8); /* weight 5 */
    reseal(p, c->size);
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_PARSE);
    assert_non_null(strstr(err.message, "control stencil weights are not finite"));
    /* fills of another number of monomials: another build's format */
    memcpy(p, c->buf, c->size);
    memcpy(p + off[6] + 16 + 8, &(int){OSDM_FILL_NMONO + 1}, 4);
    reseal(p, c->size);
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_VERSION);
    assert_non_null(strstr(err.message, "fills of"));
    /* a chart's graph size that is not the one it compiles to: loads (the size is only a
     * figure until then), and the first evaluation needing that chart fails, one line */
    memcpy(p, c->buf, c->size);
    uint64_t gb = (uint64_t)pt->chart[0].graph_bytes + 8;
    memcpy(p + off[6] + 16 + 16 + 8, &gb, 8);
    reseal(p, c->size);
    osdm_spline *ls = NULL;
    assert_int_equal(osdm_spline_load(p, c->size, &ls, &err), OSDM_OK);
    {
        const osdm_patch_table *lt = osdm_spline_patch_table(ls);
        int face = lt->chart[0].faces[0];
        while (lt->patch_of_face[face] < 0 || lt->patch[lt->patch_of_face[face]].chart != 0) ++face;
        double *ctrl = malloc(sizeof(double) * 3 * (size_t)ncp), P[3], uv[2] = {0.5, 0};
        assert_int_equal(osdm_spline_control_values(ls, osdm_mesh_positions(c->m), 3, ctrl, &err), OSDM_OK);
        osdm_eval_output o = {P, NULL, NULL, NULL, NULL, NULL};
        assert_int_equal(osdm_spline_evaluate(ls, 1, &face, uv, ctrl, 3, &o, 1, &err), OSDM_ERR_PARSE);
        assert_one_line(&err);
        assert_non_null(strstr(err.message, "saved spline corrupted or of a build with other DMS graphs: chart 0 "
                                            "compiles to"));
        assert_int_equal(osdm_patch_num_compiled_charts(lt), 0);
        free(ctrl);
    }
    osdm_spline_destroy(ls);
    /* fills (eight.off): a fill's cone not the rebuilt table's, a non-finite coefficient,
     * no fills at all */
    {
        const saved_case *e = &eight;
        const osdm_patch_table *et = osdm_spline_patch_table(e->s);
        size_t eo[NSEC];
        assert_int_equal(section_offsets(e->buf, e->size, eo), 0);
        unsigned char *q = malloc(e->size);
        const size_t fills = eo[6] + 16 + 16 + 24 * (size_t)et->ncharts;
        memcpy(q, e->buf, e->size);
        memcpy(q + fills, &(int){et->fill[0].cone + 1}, 4);
        reseal(q, e->size);
        assert_int_equal(try_load(q, e->size, &err), OSDM_ERR_PARSE);
        assert_non_null(strstr(err.message, "saved spline corrupted: fill 0 is of cone"));
        memcpy(q, e->buf, e->size);
        memcpy(q + fills + 8 * (size_t)et->nfills + 8 * 3, &nan, 8);
        reseal(q, e->size);
        assert_int_equal(try_load(q, e->size, &err), OSDM_ERR_PARSE);
        assert_non_null(strstr(err.message, "fill coefficients are not finite"));
        memcpy(q, e->buf, e->size);
        memcpy(q + eo[6] + 16 + 4, &(int){0}, 4);
        reseal(q, e->size);
        assert_int_equal(try_load(q, e->size, &err), OSDM_ERR_PARSE);
        assert_non_null(strstr(err.message, "section PTBL has"));
        free(q);
    }
    /* sections in another order */
    memcpy(p, c->buf, c->size);
    memcpy(p + off[0], "OPTZ", 4);
    reseal(p, c->size);
    assert_int_equal(try_load(p, c->size, &err), OSDM_ERR_PARSE);
    assert_non_null(strstr(err.message, "section OPTS expected"));
    /* limits, before anything of the mesh's size is allocated */
    osdm_read_limits lim = {nv - 1, 0};
    osdm_spline_load_options lo = {1, &lim};
    osdm_spline *l = NULL;
    assert_int_equal(osdm_spline_load_ex(c->buf, c->size, &lo, &l, &err), OSDM_ERR_LIMIT);
    assert_null(l);
    /* arguments */
    assert_int_equal(osdm_spline_load(c->buf, c->size, NULL, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_int_equal(osdm_spline_load(NULL, 100, &l, &err), OSDM_ERR_INVALID_ARGUMENT);
    void *b;
    size_t n;
    assert_int_equal(osdm_spline_save(NULL, &b, &n, &err), OSDM_ERR_INVALID_ARGUMENT);
    free(p);
}

static void test_files(void **state)
{
    (void)state;
    char path[1024], mesh[1024];
    snprintf(path, sizeof path, "%s/test_spline_io.osdm", OSDM_BINARY_DIR);
    snprintf(mesh, sizeof mesh, "%storus.off", DATA_DIR);
    osdm_error err;
    assert_int_equal(osdm_spline_save_file(torus.s, path, &err), OSDM_OK);
    assert_true(osdm_spline_file_is_saved(path));
    assert_false(osdm_spline_file_is_saved(mesh));
    assert_false(osdm_spline_file_is_saved("/nonexistent/x.osdm"));
    /* the file holds exactly the saved bytes */
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    unsigned char *p = malloc(torus.size + 1);
    assert_int_equal(fread(p, 1, torus.size + 1, f), torus.size);
    fclose(f);
    assert_memory_equal(p, torus.buf, torus.size);
    free(p);
    /* a mesh is not a saved spline; a missing file is an I/O error; messages name the file */
    osdm_spline *l = NULL;
    assert_int_equal(osdm_spline_load_file(mesh, &l, &err), OSDM_ERR_PARSE);
    assert_non_null(strstr(err.message, "torus.off: not a saved spline"));
    assert_int_equal(osdm_spline_load_file("/nonexistent/x.osdm", &l, &err), OSDM_ERR_IO);
    assert_non_null(strstr(err.message, "/nonexistent/x.osdm"));
    assert_int_equal(osdm_spline_save_file(torus.s, "/nonexistent/x.osdm", &err), OSDM_ERR_IO);
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_torus), cmocka_unit_test(test_round_trip_eight),
        cmocka_unit_test(test_round_trip_polygons), cmocka_unit_test(test_round_trip_boundary),
        cmocka_unit_test(test_round_trip_genus0),   cmocka_unit_test(test_lazy_charts),
        cmocka_unit_test(test_truncated),        cmocka_unit_test(test_flipped_bytes),
        cmocka_unit_test(test_magic_and_version), cmocka_unit_test(test_validation),
        cmocka_unit_test(test_files),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
