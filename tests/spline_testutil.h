/* spline_testutil.h: helpers shared by the test_spline_*.c programs: loading a
 * mesh, building a spline with control data from the base positions,
 * evaluating one point with all derivatives, curvature, frames, a small RNG. */
#ifndef OSDM_SPLINE_TESTUTIL_H
#define OSDM_SPLINE_TESTUTIL_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "osdm/osdm_io.h"
#include "osdm/osdm_spline.h"
#include "patch.h"
#include "test_meshes.h"

typedef struct st_rng {
    uint64_t s;
} st_rng;

static inline double st_rnd(st_rng *r) /* uniform [0,1) */
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return (double)((r->s * 2685821657736338717ull) >> 11) * 0x1p-53;
}
static inline int st_rndi(st_rng *r, int n) { return (int)(st_rnd(r) * n) % n; }

/* A point uniformly in the triangle, away from its edges by `margin` in barycentric terms. */
static inline void st_rnd_uv(st_rng *r, double margin, double *u, double *v)
{
    double a = st_rnd(r), b = st_rnd(r);
    if (a + b > 1) {
        a = 1 - a;
        b = 1 - b;
    }
    double s = 1 - 3 * margin;
    *u = margin + s * a;
    *v = margin + s * b;
}

static inline osdm_mesh *st_load_shared(const char *name)
{
    osdm_error err = {OSDM_OK, ""};
    osdm_mesh *m = tm_load_shared(name, &err);
    if (!m) fprintf(stderr, "%s: %s\n", name, err.message);
    return m;
}

typedef struct st_spline {
    osdm_mesh *m;
    osdm_spline *s;
    const osdm_patch_table *pt;
    osdm_patch_ws *ws;
    double *ctrl; /* 3 per control point: the base positions through the stencils */
    double diag;  /* bounding-box diagonal of the base mesh */
} st_spline;

/* The spline of m with options o, its patch workspace, control points of the mesh's positions
 * and bounding-box diagonal. */
static inline int st_build_opts(st_spline *c, osdm_mesh *m, const osdm_spline_options *o)
{
    memset(c, 0, sizeof *c);
    c->m = m;
    osdm_error err = {OSDM_OK, ""};
    if (osdm_spline_create(m, o, &c->s, &err)) {
        fprintf(stderr, "spline: %s\n", err.message);
        return -1;
    }
    c->pt = osdm_spline_patch_table(c->s);
    if (osdm_patch_ws_create(c->pt, &c->ws, &err)) return -1;
    int ncp = osdm_spline_num_control_points(c->s);
    c->ctrl = malloc(sizeof(double) * 3 * (size_t)(ncp > 0 ? ncp : 1));
    if (osdm_spline_control_values(c->s, osdm_mesh_positions(m), 3, c->ctrl, &err)) return -1;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    const double *p = osdm_mesh_positions(m);
    for (int v = 0; v < osdm_mesh_num_vertices(m); ++v)
        for (int k = 0; k < 3; ++k) {
            lo[k] = fmin(lo[k], p[3 * v + k]);
            hi[k] = fmax(hi[k], p[3 * v + k]);
        }
    c->diag = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
    return 0;
}

static inline int st_build_atlas(st_spline *c, osdm_mesh *m, int degree, int chart_faces, osdm_atlas_kind atlas)
{
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    o.degree = degree;
    o.chart_faces = chart_faces;
    o.atlas = atlas;
    o.singular_refinement = 0; /* internals by input face ids: the unrefined domain (test_spline_refined: the default) */
    return st_build_opts(c, m, &o);
}

static inline int st_build(st_spline *c, osdm_mesh *m, int degree, int chart_faces)
{
    return st_build_atlas(c, m, degree, chart_faces, OSDM_ATLAS_AUTO);
}

static inline void st_free(st_spline *c)
{
    osdm_patch_ws_destroy(c->ws);
    osdm_spline_destroy(c->s);
    free(c->ctrl);
    memset(c, 0, sizeof *c);
}

/* out[d * 3 + k]: d = P, Du, Dv, Duu, Duv, Dvv; k = x, y, z. Returns 0, or -1 if not evaluable. */
static inline int st_eval(st_spline *c, int face, double u, double v, int force_full, double out[18])
{
    int p = c->pt->patch_of_face[face];
    if (p < 0) return -1;
    osdm_error err;
    if (osdm_patch_eval(c->pt, p, u, v, 2, force_full, c->ctrl, 3, NULL, out, NULL, c->ws, &err)) return -1;
    return 0;
}

static inline double st_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void st_cross(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}
static inline double st_norm(const double *a) { return sqrt(st_dot(a, a)); }

/* Unit normal, mean and Gaussian curvature from an evaluation. */
static inline void st_curvature(const double e[18], double nrm[3], double *H, double *K)
{
    const double *Du = e + 3, *Dv = e + 6, *Duu = e + 9, *Duv = e + 12, *Dvv = e + 15;
    double n[3];
    st_cross(Du, Dv, n);
    double ln = st_norm(n);
    for (int k = 0; k < 3; ++k) nrm[k] = n[k] / ln;
    double E = st_dot(Du, Du), F = st_dot(Du, Dv), G = st_dot(Dv, Dv);
    double L = st_dot(Duu, nrm), M = st_dot(Duv, nrm), N = st_dot(Dvv, nrm);
    double det = E * G - F * F;
    *H = (E * N - 2 * F * M + G * L) / (2 * det);
    *K = (L * N - M * M) / det;
}

static inline double st_angle(const double *a, const double *b)
{
    double c[3];
    st_cross(a, b, c);
    return atan2(st_norm(c), st_dot(a, b));
}

/* (u, v) of face f for barycentric coordinates l over its corners. */
static inline void st_uv_from_bary(const double l[3], double *u, double *v)
{
    *u = l[1];
    *v = l[2];
}

/* Barycentric coordinates of x in the atlas frame of face f. */
static inline void st_bary_in_face(const osdm_atlas *a, int f, const double x[2], double l[3])
{
    const double *q = a->corner + 6 * f;
    double a0 = (q[2] - x[0]) * (q[5] - x[1]) - (q[3] - x[1]) * (q[4] - x[0]);
    double a1 = (q[4] - x[0]) * (q[1] - x[1]) - (q[5] - x[1]) * (q[0] - x[0]);
    double a2 = (q[0] - x[0]) * (q[3] - x[1]) - (q[1] - x[1]) * (q[2] - x[0]);
    double s = a0 + a1 + a2;
    l[0] = a0 / s;
    l[1] = a1 / s;
    l[2] = a2 / s;
}

/* Chart gradient (2 x 3, rows d/dx, d/dy) and Hessian (xx, xy, yy, each 3) of an evaluation of face f,
 * from its (u, v) derivatives and the face's atlas frame. */
static inline void st_to_chart(const osdm_atlas *a, int f, const double e[18], double g[6], double hs[9])
{
    const double *q = a->corner + 6 * f;
    double ax = q[2] - q[0], ay = q[3] - q[1], bx = q[4] - q[0], by = q[5] - q[1];
    double det = ax * by - ay * bx;
    /* [Du; Dv] = E^T grad, E = [[ax, bx], [ay, by]]: grad = E^-T [Du; Dv] */
    double i00 = by / det, i01 = -ay / det, i10 = -bx / det, i11 = ax / det; /* E^-T */
    for (int k = 0; k < 3; ++k) {
        double du = e[3 + k], dv = e[6 + k];
        g[k] = i00 * du + i01 * dv;
        g[3 + k] = i10 * du + i11 * dv;
        /* H = E^-T Huv E^-1 */
        double uu = e[9 + k], uv = e[12 + k], vv = e[15 + k];
        double t00 = i00 * uu + i01 * uv, t01 = i00 * uv + i01 * vv;
        double t10 = i10 * uu + i11 * uv, t11 = i10 * uv + i11 * vv;
        hs[k] = t00 * i00 + t01 * i01;
        hs[3 + k] = t00 * i10 + t01 * i11;
        hs[6 + k] = t10 * i10 + t11 * i11;
    }
}

/* Condition-aware scales of an evaluation of face f at (u, v) in the chart frame: the sums of
 * absolute contributions sum_i |w_i| |c_i - c_0| (c_0 the face's first control point) of the
 * chart gradient (sc[0], max over rows and components) and the chart Hessian (sc[1]). Errors of
 * derivatives are measured against these: they are what rounding in the weights multiplies. */
static inline void st_chart_scales(st_spline *c, int face, double u, double v, double sc[2])
{
    const osdm_patch_table *pt = c->pt;
    const osdm_atlas *a = osdm_spline_atlas(c->s);
    int p = pt->patch_of_face[face];
    const int ncv = pt->patch[p].ncv, *cv = pt->cv + pt->patch[p].cv_off;
    double *w = malloc(sizeof(double) * 6 * (size_t)ncv);
    osdm_error err;
    sc[0] = sc[1] = 0;
    if (osdm_patch_eval_basis(pt, p, u, v, 2, 0, w, NULL, c->ws, &err)) {
        free(w);
        return;
    }
    double acc[5] = {0, 0, 0, 0, 0};
    for (int i = 0; i < ncv; ++i) {
        double e[18] = {0}, g[6], hs[9];
        for (int d = 0; d < 6; ++d) e[3 * d] = w[d * ncv + i];
        st_to_chart(a, face, e, g, hs);
        double dist = 0;
        for (int k = 0; k < 3; ++k) dist = fmax(dist, fabs(c->ctrl[3 * cv[i] + k] - c->ctrl[3 * cv[0] + k]));
        acc[0] += fabs(g[0]) * dist;
        acc[1] += fabs(g[3]) * dist;
        acc[2] += fabs(hs[0]) * dist;
        acc[3] += fabs(hs[3]) * dist;
        acc[4] += fabs(hs[6]) * dist;
    }
    sc[0] = fmax(acc[0], acc[1]);
    sc[1] = fmax(acc[2], fmax(acc[3], acc[4]));
    free(w);
}

static inline double st_maxabs(const double *a, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) m = fmax(m, fabs(a[i]));
    return m;
}
static inline double st_maxdiff(const double *a, const double *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

typedef struct cmp_figures {
    double p, g, h;   /* position (relative to the bounding-box diagonal), chart gradient and Hessian
                         (relative to their sums of absolute contributions, st_chart_scales) */
    double gr, hr;    /* gradient and Hessian relative to their own magnitude */
} cmp_figures;

/* Compares two evaluations of one point through faces fa and fb (each in its own (u, v)). */
static inline void compare_chart(st_spline *c, int fa, double ua, double va, int fb, double ub, double vb, int second,
                          cmp_figures *w)
{
    const osdm_atlas *a = osdm_spline_atlas(c->s);
    double ea[18], eb[18], ga[6], gb[6], ha[9], hb[9], sa[2], sb[2];
    assert_int_equal(st_eval(c, fa, ua, va, 0, ea), 0);
    assert_int_equal(st_eval(c, fb, ub, vb, 0, eb), 0);
    st_to_chart(a, fa, ea, ga, ha);
    st_to_chart(a, fb, eb, gb, hb);
    st_chart_scales(c, fa, ua, va, sa);
    st_chart_scales(c, fb, ub, vb, sb);
    double dg = st_maxdiff(ga, gb, 6), dh = st_maxdiff(ha, hb, 9);
    w->p = fmax(w->p, st_maxdiff(ea, eb, 3) / c->diag);
    w->g = fmax(w->g, dg / fmax(sa[0], sb[0]));
    w->gr = fmax(w->gr, dg / fmax(st_maxabs(ga, 6), st_maxabs(gb, 6)));
    if (second) {
        w->h = fmax(w->h, dh / fmax(sa[1], sb[1]));
        w->hr = fmax(w->hr, dh / fmax(st_maxabs(ha, 9), st_maxabs(hb, 9)));
    }
}

/* Chart independence on a spline: a point near a shared vertex or edge, inside face fb,
 * evaluated through fb and through fa's development (outside fa, in fa's (u, v)); a point on a
 * shared edge through either face (second derivatives compared for cubics only). Counts the
 * pairs whose faces lie in different charts. */
static inline void st_chart_independence(st_spline *c, int n, int iters, uint64_t seed, cmp_figures *vert,
                                         cmp_figures *edge, cmp_figures *on, int *cross_out, int *total_out)
{
    const osdm_mesh *m = c->m;
    const osdm_atlas *a = osdm_spline_atlas(c->s);
    const osdm_knots *kn = osdm_spline_knots(c->s);
    st_rng r = {seed};
    int cross = 0, total = 0;
        for (int k = 0; k < iters; ++k) {
            /* near a vertex w: faces fa, fb of w's star */
            int h0 = m->vert_he[st_rndi(&r, m->nv)], deg = 0;
            for (int h = h0;;) {
                ++deg;
                h = osdm_he_rotate_ccw(m, h);
                if (h == h0) break;
            }
            int ha = h0, hb = h0, sa = st_rndi(&r, deg), sb = 1 + st_rndi(&r, deg - 1);
            for (int s = 0; s < sa; ++s) ha = osdm_he_rotate_ccw(m, ha);
            hb = ha;
            for (int s = 0; s < sb; ++s) hb = osdm_he_rotate_ccw(m, hb);
            int fa = ha / 3, fb = hb / 3, w = m->tri[ha];
            const double *qa = a->corner + 6 * fa, *qb = a->corner + 6 * fb;
            double edgelen = hypot(qb[2 * ((hb % 3 + 1) % 3)] - qb[2 * (hb % 3)], qb[2 * ((hb % 3 + 1) % 3) + 1] - qb[2 * (hb % 3) + 1]);
            double delta = 0.6 * kn->rho[w] / edgelen * st_rnd(&r);
            double lb[3];
            double t = st_rnd(&r);
            lb[hb % 3] = 1 - delta;
            lb[(hb % 3 + 1) % 3] = delta * t;
            lb[(hb % 3 + 2) % 3] = delta * (1 - t);
            double x[2] = {0, 0};
            for (int q = 0; q < 3; ++q) {
                x[0] += lb[q] * qb[2 * q];
                x[1] += lb[q] * qb[2 * q + 1];
            }
            /* into fa's frame through the shared vertex (translation-only atlas) */
            x[0] += qa[2 * (ha % 3)] - qb[2 * (hb % 3)];
            x[1] += qa[2 * (ha % 3) + 1] - qb[2 * (hb % 3) + 1];
            double la[3];
            st_bary_in_face(a, fa, x, la);
            compare_chart(c, fa, la[1], la[2], fb, lb[1], lb[2], 1, vert);
            cross += c->pt->patch[c->pt->patch_of_face[fa]].chart != c->pt->patch[c->pt->patch_of_face[fb]].chart;
            ++total;

            /* near and on a shared edge: face fa, its neighbour fb across edge (A, B) */
            int e = st_rndi(&r, m->ne), h = m->edge_he[e], g = m->twin[h];
            fa = h / 3;
            fb = g / 3;
            qa = a->corner + 6 * fa;
            qb = a->corner + 6 * fb;
            double s = st_rnd(&r), d = 0.3 * st_rnd(&r) * fmax(kn->rho[m->tri[h]], kn->rho[m->tri[g]]);
            /* in fb: (A, B) = (dest(g), origin(g)) */
            double A[2] = {qb[2 * ((g % 3 + 1) % 3)], qb[2 * ((g % 3 + 1) % 3) + 1]};
            double B[2] = {qb[2 * (g % 3)], qb[2 * (g % 3) + 1]};
            double tx = B[0] - A[0], ty = B[1] - A[1], tl = hypot(tx, ty);
            /* fb lies to the right of A->B (it is on the left of B->A) */
            double y[2] = {A[0] + s * tx + d * ty / tl, A[1] + s * ty - d * tx / tl};
            st_bary_in_face(a, fb, y, lb);
            if (lb[0] < 0 || lb[1] < 0 || lb[2] < 0) continue;
            y[0] += qa[2 * (h % 3)] - A[0];
            y[1] += qa[2 * (h % 3) + 1] - A[1];
            st_bary_in_face(a, fa, y, la);
            compare_chart(c, fa, la[1], la[2], fb, lb[1], lb[2], 1, edge);
            cross += c->pt->patch[c->pt->patch_of_face[fa]].chart != c->pt->patch[c->pt->patch_of_face[fb]].chart;
            ++total;

            /* exactly on the edge: parameter s from origin(h) in fa, from dest(g) in fb; quadratics'
             * second derivatives jump across the edge, so they are compared for cubics only */
            double l2a[3] = {0, 0, 0}, l2b[3] = {0, 0, 0};
            l2a[h % 3] = 1 - s;
            l2a[(h % 3 + 1) % 3] = s;
            l2b[(g % 3 + 1) % 3] = 1 - s;
            l2b[g % 3] = s;
            compare_chart(c, fa, l2a[1], l2a[2], fb, l2b[1], l2b[2], n == 3, on);
        }
    *cross_out = cross;
    *total_out = total;
}

#endif
