/* fuzz_spline.c: libFuzzer harness for the whole refiner: a small arbitrary mesh
 * (format in fuzz_arrays.h, at most 128 vertices and 256 faces) that validates goes
 * through osdm_spline_create with options from the header bytes, on one thread:
 *
 *   opt[0] bit 0: degree 2 (else 3); bits 1-2: atlas 0 auto, 1 holomorphic, 2 cone,
 *          3 auto; bits 3-5: chart_faces
 *   opt[1] knot fraction: 0 default, else opt[1] / 256 * 0.55 (>= 0.5 must be refused
 *          with OSDM_ERR_INVALID_ARGUMENT)
 *   opt[2] bits 0-3: number of evaluation points; bit 4: build the spline a second
 *          time, which must evaluate bit-identically (determinism)
 *   then per point: u16 face (modulo the triangles), u8 a, u8 b: (u, v) = (a, b) / 255,
 *   or (255 - a, 255 - b) / 255 when a + b > 255
 *
 * A refusal must carry an input or numerical status and a one-line message. A
 * spline must be consistent: counts, patches of evaluable faces only, stencils
 * (indices in range, finite weights summing to 1), singular points (order sum
 * 2g - 2 on every closed component of genus >= 1), basis weights summing to 1
 * (derivatives to 0) and batched evaluation equal to the basis weights applied to
 * the control points; a non-evaluable face gives NaN and OSDM_ERR_NOT_EVALUABLE.
 * Any violation aborts.
 *
 * Bugs found this way (inputs in regressions/spline/): splines built around a
 * (nearly) degenerate face image of the holomorphic form evaluated wrongly (fixed
 * in core/forms.c by classifying such faces as flipped); the patches of faces next to a
 * cone whose star could not all be filled were left in the patch table after those faces
 * became not evaluable, so osdm_spline_num_patches counted them (fixed in core/patch.c:
 * drop_lost_patches).
 */
#include <math.h>

#include "fuzz_arrays.h"
#include "fuzz_common.h"
#include "osdm/osdm_spline.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { MAX_POINTS = 15 };

typedef struct points {
    int n;
    int face[MAX_POINTS];
    double uv[2 * MAX_POINTS];
    int on_edge[MAX_POINTS]; /* on the triangle's boundary (a knot line) */
} points;

static void check_structure(const osdm_spline *s, const osdm_mesh *m, const osdm_spline_options *o)
{
    FUZZ_CHECK(osdm_spline_degree(s) == o->degree);
    FUZZ_CHECK(osdm_spline_num_faces(s) == m->nf && osdm_spline_num_base_vertices(s) == m->nv);
    const int ncp = osdm_spline_num_control_points(s), maxp = osdm_spline_max_patch_size(s);
    FUZZ_CHECK(ncp >= 0 && maxp >= 0);
    int npatch = 0;
    for (int f = 0; f < m->nf; ++f) {
        const int *cvs = NULL;
        int n = osdm_spline_patch_vertices(s, f, &cvs);
        FUZZ_CHECK(n >= 0 && n <= maxp);
        if (!osdm_spline_face_evaluable(s, f)) {
            FUZZ_CHECK(n == 0);
            continue;
        }
        ++npatch;
        FUZZ_CHECK(n > 0 && cvs);
        for (int k = 0; k < n; ++k) FUZZ_CHECKF(cvs[k] >= 0 && cvs[k] < ncp, "face %d cv %d: %d", f, k, cvs[k]);
    }
    FUZZ_CHECK(!osdm_spline_face_evaluable(s, -1) && !osdm_spline_face_evaluable(s, m->nf));
    FUZZ_CHECK(npatch == osdm_spline_num_patches(s));
    const int *off, *idx;
    const double *w;
    osdm_spline_control_stencils(s, &off, &idx, &w);
    FUZZ_CHECK(ncp == 0 || (off && off[0] == 0));
    for (int i = 0; i < ncp; ++i) {
        FUZZ_CHECK(off[i + 1] > off[i]);
        double sum = 0, abs = 0;
        for (int k = off[i]; k < off[i + 1]; ++k) {
            FUZZ_CHECK(idx[k] >= 0 && idx[k] < m->nv && m->vert_he[idx[k]] >= 0);
            FUZZ_CHECK(isfinite(w[k]));
            sum += w[k];
            abs += fabs(w[k]);
        }
        FUZZ_CHECKF(fabs(sum - 1) <= 1e-9 * (1 + abs), "stencil of control point %d sums to %.17g", i, sum);
    }
    /* Singular points: zeros of the holomorphic form or cones, 2g - 2 with multiplicity per closed
     * component of genus g >= 1; a closed genus-0 component's pole (order -2, cone angle -2 pi), or
     * nothing if it is not covered. */
    int *order = calloc((size_t)m->ncomp, sizeof *order);
    FUZZ_CHECK(order);
    const int ns = osdm_spline_num_singular_points(s);
    for (int i = 0; i < ns; ++i) {
        osdm_spline_singular_point sp = osdm_spline_singular_point_at(s, i);
        FUZZ_CHECK(sp.vertex >= 0 && sp.vertex < m->nv && sp.component >= 0 && sp.component < m->ncomp);
        FUZZ_CHECK(m->vert_comp[sp.vertex] == sp.component);
        const osdm_component_info *ci = &m->comp[sp.component];
        const int pole = sp.order == -2 && ci->genus == 0 && ci->boundary_loops == 0 &&
                         fabs(sp.cone_angle + 2 * 3.14159265358979323846) < 1e-12;
        FUZZ_CHECKF(sp.order >= 1 || pole, "singular point at vertex %d of order %d", sp.vertex, sp.order);
        order[sp.component] += sp.order;
    }
    for (int c = 0; c < m->ncomp; ++c) {
        if (m->comp[c].boundary_loops == 0 && m->comp[c].genus >= 1)
            FUZZ_CHECKF(order[c] == 2 * m->comp[c].genus - 2, "component %d of genus %d: singular orders sum to %d",
                        c, m->comp[c].genus, order[c]);
        if (m->comp[c].boundary_loops == 0 && m->comp[c].genus == 0)
            FUZZ_CHECKF(order[c] == -2 || order[c] == 0, "genus-0 component %d: singular orders sum to %d", c,
                        order[c]);
        if (m->comp[c].boundary_loops > 0) FUZZ_CHECKF(order[c] == 0, "open component %d: orders sum to %d", c, order[c]);
    }
    free(order);
    osdm_spline_info info;
    osdm_spline_get_info(s, &info);
    FUZZ_CHECK(info.degree == o->degree && info.control_points == ncp && info.patches == npatch &&
               info.max_patch_size == maxp);
}

/* Evaluates the points on the control points of base values; fills out (18 per
 * point: P, Du, Dv, Duu, Duv, Dvv, xyz each) and checks it against the basis. */
static void evaluate(const osdm_spline *s, const osdm_mesh *m, const points *pts, double *out)
{
    const int ncp = osdm_spline_num_control_points(s), maxp = osdm_spline_max_patch_size(s);
    double *base = malloc(sizeof(double) * 3 * ((size_t)m->nv + 1));
    double *control = malloc(sizeof(double) * 3 * ((size_t)ncp + 1));
    double *wts = malloc(sizeof(double) * 6 * ((size_t)maxp + 1));
    FUZZ_CHECK(base && control && wts);
    for (int v = 0; v < m->nv; ++v)
        for (int k = 0; k < 3; ++k) base[3 * v + k] = m->pos ? m->pos[3 * v + k] : (double)((v * (k + 3)) % 7);
    osdm_error err;
    memset(&err, 0, sizeof err);
    FUZZ_CHECK(osdm_spline_control_values(s, base, 3, control, &err) == OSDM_OK);
    double *D[6];
    for (int d = 0; d < 6; ++d) D[d] = out + (size_t)d * 3 * pts->n;
    osdm_eval_output eo = {D[0], D[1], D[2], D[3], D[4], D[5]};
    int any_bad = 0;
    for (int i = 0; i < pts->n; ++i) any_bad |= !osdm_spline_face_evaluable(s, pts->face[i]);
    osdm_status st = osdm_spline_evaluate(s, pts->n, pts->face, pts->uv, control, 3, &eo, 1, &err);
    FUZZ_CHECKF(st == (any_bad ? OSDM_ERR_NOT_EVALUABLE : OSDM_OK), "evaluate: %s", err.message);
    if (st) fuzz_check_error(st, &err, 0);
    for (int i = 0; i < pts->n; ++i) {
        const int f = pts->face[i];
        const double u = pts->uv[2 * i], v = pts->uv[2 * i + 1];
        if (!osdm_spline_face_evaluable(s, f)) {
            for (int d = 0; d < 6; ++d)
                for (int k = 0; k < 3; ++k) FUZZ_CHECK(isnan(D[d][3 * i + k]));
            continue;
        }
        const int *cvs;
        const int n = osdm_spline_patch_vertices(s, f, &cvs);
        double *w[6];
        for (int d = 0; d < 6; ++d) w[d] = wts + (size_t)d * (size_t)maxp;
        st = osdm_spline_evaluate_basis(s, f, u, v, w[0], w[1], w[2], w[3], w[4], w[5], NULL, &err);
        FUZZ_CHECKF(st == OSDM_OK, "basis of face %d at (%g, %g): %s", f, u, v, err.message);
        /* Relative tolerances per derivative order, against the largest weight sum
         * |w| of that order: on poorly shaped meshes derivatives lose digits (seen:
         * second derivative weights of 7e6 along an edge, their sums off by 3e-4,
         * a mixed one with |w| = 21 off by 2e-4); the bugs looked for are O(1). */
        static const double tol[6] = {1e-9, 1e-8, 1e-8, 1e-6, 1e-6, 1e-6};
        static const int order[6] = {0, 1, 1, 2, 2, 2};
        double sum[6], abs[6], group[3] = {0, 0, 0};
        for (int d = 0; d < 6; ++d) {
            sum[d] = abs[d] = 0;
            for (int k = 0; k < n; ++k) {
                FUZZ_CHECK(isfinite(w[d][k]));
                sum[d] += w[d][k];
                abs[d] += fabs(w[d][k]);
            }
            group[order[d]] = fmax(group[order[d]], abs[d]);
        }
        for (int d = 0; d < 6; ++d) {
            const double want = d == 0 ? 1 : 0, g = group[order[d]] / (abs[d] > 0 ? abs[d] : 1);
            FUZZ_CHECKF(fabs(sum[d] - want) <= tol[d] * (1 + group[order[d]]), "face %d (%g, %g): weights %d sum to %.17g",
                        f, u, v, d, sum[d]);
            /* Degree 2 is C^1: its second derivatives jump across knot lines, and on
             * one (a triangle edge) the basis takes the limit from dms.h's fixed
             * side, batched evaluation possibly the other. */
            if (d >= 3 && pts->on_edge[i] && osdm_spline_degree(s) <= 2) continue;
            for (int c = 0; c < 3; ++c) {
                double x = 0, scale = 0;
                for (int k = 0; k < n; ++k) {
                    x += w[d][k] * control[3 * cvs[k] + c];
                    scale += fabs(w[d][k] * control[3 * cvs[k] + c]);
                }
                const double got = D[d][3 * i + c];
                FUZZ_CHECKF(isfinite(got) && fabs(got - x) <= tol[d] * (1 + scale * fmax(g, 1)),
                            "face %d (%g, %g): output %d.%d is %.17g, the basis gives %.17g", f, u, v, d, c, got, x);
            }
        }
    }
    free(base);
    free(control);
    free(wts);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_reader r = {data, size, 0};
    fuzz_mesh fm;
    if (!fuzz_mesh_decode(&r, 128, 256, &fm)) {
        fuzz_mesh_free(&fm);
        return 0;
    }
    osdm_mesh *m = NULL;
    osdm_error err;
    memset(&err, 0, sizeof err);
    osdm_status st = osdm_mesh_create(&fm.desc, &m, &err);
    fuzz_note("mesh", st, &err);
    fuzz_check_error(st, &err, 2);
    if (st) {
        fuzz_mesh_free(&fm);
        return 0;
    }
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    o.degree = fm.opt[0] & 1 ? 2 : 3;
    const osdm_atlas_kind kinds[4] = {OSDM_ATLAS_AUTO, OSDM_ATLAS_HOLOMORPHIC, OSDM_ATLAS_CONE, OSDM_ATLAS_AUTO};
    o.atlas = kinds[(fm.opt[0] >> 1) & 3];
    o.chart_faces = (int)((fm.opt[0] >> 3) & 7);
    o.knot_fraction = fm.opt[1] ? fm.opt[1] / 256.0 * 0.55 : 0;
    o.threads = 1;
    const int twice = (fm.opt[2] >> 4) & 1;
    points pts;
    pts.n = (int)(fm.opt[2] & 15);
    for (int i = 0; i < pts.n; ++i) {
        pts.face[i] = (int)(fuzz_u16(&r) % (unsigned)m->nf);
        unsigned a = fuzz_u8(&r), b = fuzz_u8(&r);
        if (a + b > 255) {
            a = 255 - a;
            b = 255 - b;
        }
        pts.uv[2 * i] = a / 255.0;
        pts.uv[2 * i + 1] = b / 255.0;
        pts.on_edge[i] = a == 0 || b == 0 || a + b == 255;
    }

    osdm_spline *s = NULL;
    memset(&err, 0, sizeof err);
    st = osdm_spline_create(m, &o, &s, &err);
    fuzz_note("spline", st, &err);
    FUZZ_CHECK((st == OSDM_OK) == (s != NULL));
    if (o.knot_fraction >= 0.5) {
        FUZZ_CHECKF(st == OSDM_ERR_INVALID_ARGUMENT, "knot fraction %g: %s", o.knot_fraction, err.message);
    } else if (st) {
        fuzz_check_error(st, &err, 0);
    } else {
        check_structure(s, m, &o);
        double *out1 = malloc(sizeof(double) * 18 * (size_t)(pts.n + 1));
        FUZZ_CHECK(out1);
        evaluate(s, m, &pts, out1);
        if (twice) {
            osdm_spline *s2 = NULL;
            FUZZ_CHECK(osdm_spline_create(m, &o, &s2, &err) == OSDM_OK);
            double *out2 = malloc(sizeof(double) * 18 * (size_t)(pts.n + 1));
            FUZZ_CHECK(out2);
            evaluate(s2, m, &pts, out2);
            FUZZ_CHECK(memcmp(out1, out2, sizeof(double) * 18 * (size_t)pts.n) == 0);
            const int ncp = osdm_spline_num_control_points(s);
            FUZZ_CHECK(ncp == osdm_spline_num_control_points(s2));
            const int *o1, *i1, *o2, *i2;
            const double *w1, *w2;
            osdm_spline_control_stencils(s, &o1, &i1, &w1);
            osdm_spline_control_stencils(s2, &o2, &i2, &w2);
            if (ncp > 0) {
                FUZZ_CHECK(memcmp(o1, o2, sizeof(int) * ((size_t)ncp + 1)) == 0);
                FUZZ_CHECK(memcmp(i1, i2, sizeof(int) * (size_t)o1[ncp]) == 0);
                FUZZ_CHECK(memcmp(w1, w2, sizeof(double) * (size_t)o1[ncp]) == 0);
            }
            free(out2);
            osdm_spline_destroy(s2);
        }
        free(out1);
    }
    osdm_spline_destroy(s);
    osdm_mesh_destroy(m);
    fuzz_mesh_free(&fm);
    return 0;
}
