/* spline_fillcheck.h: the figures of a spline's fills (singular disks of cones and
 * poles) measured through the public API, shared by test_spline_pole.c and
 * test_spline_refined.c: partition of unity on every face (fills included),
 * derivatives against central differences on the fill faces, continuity across every
 * edge of a fill face (a point on the edge through both faces: position, normal), the
 * largest |H| inside the singular disks against the 95th percentile over the surface
 * and the spline's own largest elsewhere, and the singular area. The largest |H| is
 * measured twice: on the coarse grid that also gives the percentile (21 points per
 * face), and on a fine grid (496 points per face, fewer on many faces) over the faces that reach a disk and
 * two rings of faces around them, where the coarse grid misses narrow peaks (5-100x
 * higher on the genus >= 2 dev meshes). */
#ifndef OSDM_SPLINE_FILLCHECK_H
#define OSDM_SPLINE_FILLCHECK_H

#include "spline_face.h"
#include "spline_testutil.h"

typedef struct fill_figures {
    double pu, pud;          /* |sum w - 1| of P; |sum w| / sum |w| of the derivatives */
    double dworst, d2worst;  /* first / second derivatives vs central differences (relative) */
    double dp, dn;           /* across fill faces' edges: position (diagonal), normal (rad) */
    int pairs;
    double hmax_fill, hmax, p95; /* |H|: in the disks, everywhere, 95th percentile (coarse grid) */
    double hfine_disk, hfine_near; /* |H| on the fine grid: in the disks; on those faces and two rings
                                      around them outside the disks */
    int hmax_at;
    double hmax_u, hmax_v;
    double area;             /* osdm_spline_singular_area_fraction */
} fill_figures;

static inline void fc_eval(st_spline *c, int f, double u, double v, double e[18])
{
    osdm_eval_output o = {e, e + 3, e + 6, e + 9, e + 12, e + 15};
    double uv[2] = {u, v};
    osdm_error err;
    assert_int_equal(osdm_spline_evaluate(c->s, 1, &f, uv, c->ctrl, 3, &o, 1, &err), OSDM_OK);
}

/* n points of face f in one call (a fill's polynomial is set up once per call, and a 4-ring
 * cone fill has thousands of control points): e[18 * i ..] as fc_eval's. n <= FC_BATCH. */
#define FC_BATCH 512
static inline void fc_eval_face(st_spline *c, int f, int n, const double *uv, double *e)
{
    int faces[FC_BATCH] = {0};
    double d[6][3 * FC_BATCH];
    for (int i = 0; i < n; ++i) faces[i] = f;
    osdm_eval_output o = {d[0], d[1], d[2], d[3], d[4], d[5]};
    osdm_error err;
    assert_int_equal(osdm_spline_evaluate(c->s, n, faces, uv, c->ctrl, 3, &o, 1, &err), OSDM_OK);
    for (int i = 0; i < n; ++i)
        for (int r = 0; r < 6; ++r)
            for (int k = 0; k < 3; ++k) e[18 * i + 3 * r + k] = d[r][3 * i + k];
}

/* The points ((a + off) / (k + 1), (b + off) / (k + 1)), a + b <= k, into uv; returns their count. */
static inline int fc_lattice(int k, double off, double *uv)
{
    int n = 0;
    for (int a = 0; a <= k; ++a)
        for (int b = 0; a + b <= k; ++b, ++n) {
            uv[2 * n] = (a + off) / (k + 1);
            uv[2 * n + 1] = (b + off) / (k + 1);
        }
    return n;
}

static inline int fc_cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

static inline int fc_on_fill(const st_spline *c, int f) { return osdm_spline_patch_type(c->s, f) == OSDM_PATCH_FILL; }

/* Every face must be evaluable. */
static inline fill_figures fill_check(st_spline *c)
{
    fill_figures F;
    memset(&F, 0, sizeof F);
    const osdm_mesh *m = c->m;
    for (int f = 0; f < m->nf; ++f) assert_true(osdm_spline_face_evaluable(c->s, f));
    /* partition of unity everywhere, fill faces included */
    const int mx = osdm_spline_max_patch_size(c->s);
    double *w = malloc(sizeof(double) * 6 * (size_t)mx), pu = 0, pud = 0;
    st_rng r = {21};
    osdm_error err;
    for (int f = 0; f < m->nf; ++f) {
        const int ncv = osdm_spline_patch_vertices(c->s, f, NULL);
        /* (fewer on the faces of a fill with thousands of control points: a 4-ring cone fill) */
        for (int i = 0; i < (fc_on_fill(c, f) ? (ncv > 1000 ? 4 : 20) : 2); ++i) {
            double u, v;
            st_rnd_uv(&r, 0, &u, &v);
            if (i == 0 && fc_on_fill(c, f)) u = v = 0; /* corner 0 (the pole itself on some star faces) */
            assert_int_equal(osdm_spline_evaluate_basis(c->s, f, u, v, w, w + ncv, w + 2 * ncv, w + 3 * ncv,
                                                        w + 4 * ncv, w + 5 * ncv, NULL, &err),
                             OSDM_OK);
            for (int d = 0; d < 6; ++d) {
                double s = 0, a = 0;
                for (int j = 0; j < ncv; ++j) {
                    assert_true(isfinite(w[d * ncv + j]));
                    s += w[d * ncv + j];
                    a += fabs(w[d * ncv + j]);
                }
                if (d == 0) pu = fmax(pu, fabs(s - 1));
                else pud = fmax(pud, fabs(s) / fmax(a, 1));
            }
        }
    }
    free(w);

    /* derivatives against central differences on the fill's faces (first: h = 1e-6, second: 1e-4) */
    double dworst = 0, d2worst = 0;
    for (int f = 0; f < m->nf; ++f) {
        if (!fc_on_fill(c, f)) continue;
        const int nd = osdm_spline_patch_vertices(c->s, f, NULL) > 1000 ? 1 : 4;
        for (int i = 0; i < nd; ++i) {
            double u, v, e[18], a[18], b[18];
            st_rnd_uv(&r, 0.05, &u, &v);
            fc_eval(c, f, u, v, e);
            const double h = 1e-6, h2 = 1e-5;
            double scale = fmax(st_norm(e + 3), st_norm(e + 6));
            for (int dir = 0; dir < 2; ++dir) {
                fc_eval(c, f, u + (dir == 0) * h, v + (dir == 1) * h, a);
                fc_eval(c, f, u - (dir == 0) * h, v - (dir == 1) * h, b);
                for (int k = 0; k < 3; ++k)
                    dworst = fmax(dworst, fabs((a[k] - b[k]) / (2 * h) - e[3 + 3 * dir + k]) / scale);
                fc_eval(c, f, u + (dir == 0) * h2, v + (dir == 1) * h2, a);
                fc_eval(c, f, u - (dir == 0) * h2, v - (dir == 1) * h2, b);
                double s2 = fmax(fmax(st_norm(e + 9), st_norm(e + 15)), st_norm(e + 12)) + scale;
                for (int k = 0; k < 3; ++k) {
                    /* d/du of Du gives Duu (dir 0) and d/dv of Dv gives Dvv (dir 1); d/du of Dv gives Duv */
                    double fd = (a[3 + 3 * dir + k] - b[3 + 3 * dir + k]) / (2 * h2);
                    d2worst = fmax(d2worst, fabs(fd - e[(dir ? 15 : 9) + k]) / s2);
                    if (dir == 0) d2worst = fmax(d2worst, fabs((a[6 + k] - b[6 + k]) / (2 * h2) - e[12 + k]) / s2);
                }
            }
        }
    }

    /* continuity across every edge of a fill face: a point on the edge through both faces */
    double dp = 0, dn = 0;
    int pairs = 0;
    for (int h = 0; h < 3 * m->nf; ++h) {
        const int g = m->twin[h], fa = h / 3, fb = g / 3;
        if (g < h || (!fc_on_fill(c, fa) && !fc_on_fill(c, fb))) continue;
        for (int i = 0; i < 5; ++i) {
            double s = (i + 0.5) / 5, la[3] = {0, 0, 0}, lb[3] = {0, 0, 0}, ea[18], eb[18], na[3], nb[3], H, K;
            la[h % 3] = 1 - s;
            la[(h % 3 + 1) % 3] = s;
            lb[(g % 3 + 1) % 3] = 1 - s;
            lb[g % 3] = s;
            fc_eval(c, fa, la[1], la[2], ea);
            fc_eval(c, fb, lb[1], lb[2], eb);
            st_curvature(ea, na, &H, &K);
            st_curvature(eb, nb, &H, &K);
            dp = fmax(dp, st_maxdiff(ea, eb, 3) / c->diag);
            dn = fmax(dn, st_angle(na, nb));
            ++pairs;
        }
    }

    /* curvature: max |H| on the fill's faces against the 95th percentile over the surface */
    const int G = 6;
    double *hs = malloc(sizeof(double) * (size_t)m->nf * G * G), hmax_fill = 0, hmax = 0, hmax_u = 0, hmax_v = 0;
    int hmax_at = -1;
    int nh = 0;
    double *guv = malloc(sizeof(double) * 2 * FC_BATCH), *ge = malloc(sizeof(double) * 18 * FC_BATCH);
    /* near: the faces that reach a disk (a coarse point in it, or a fill patch), for the fine grid */
    unsigned char *near = calloc((size_t)m->nf, 1), *grow = malloc((size_t)m->nf);
    const int ng = fc_lattice(G - 1, 1.0 / 3, guv);
    for (int f = 0; f < m->nf; ++f) {
        near[f] = (unsigned char)fc_on_fill(c, f);
        fc_eval_face(c, f, ng, guv, ge);
        for (int i = 0; i < ng; ++i) {
            double n[3], H, K;
            st_curvature(ge + 18 * i, n, &H, &K);
            const double u = guv[2 * i], v = guv[2 * i + 1];
            hs[nh++] = fabs(H);
            hmax = fmax(hmax, fabs(H));
            if (!osdm_spline_face_in_disk(c->s, f, u, v)) continue;
            near[f] = 1;
            if (fabs(H) > hmax_fill) {
                hmax_fill = fabs(H);
                hmax_at = f;
                hmax_u = u;
                hmax_v = v;
            }
        }
    }
    qsort(hs, (size_t)nh, sizeof *hs, fc_cmp_double);
    const double p95 = hs[(int)(0.95 * (nh - 1))];
    free(hs);
    /* the fine grid on those faces and two rings of faces around them */
    for (int ring = 0; ring < 2; ++ring) {
        memcpy(grow, near, (size_t)m->nf);
        for (int h = 0; h < 3 * m->nf; ++h)
            if (near[h / 3] && m->twin[h] >= 0) grow[m->twin[h] / 3] = 1;
        memcpy(near, grow, (size_t)m->nf);
    }
    /* 30 per side (496 points per face), fewer when the faces are many (a 4-ring cone fill: the
     * fine points stay under about 150,000) */
    int nnear = 0;
    for (int f = 0; f < m->nf; ++f) nnear += near[f];
    int GF = 30;
    while (GF > 8 && (long)nnear * (GF + 1) * (GF + 2) / 2 > 150000) --GF;
    double hfine_disk = 0, hfine_near = 0;
    const int ngf = fc_lattice(GF, 0.3, guv);
    for (int f = 0; f < m->nf; ++f) {
        if (!near[f]) continue;
        fc_eval_face(c, f, ngf, guv, ge);
        for (int i = 0; i < ngf; ++i) {
            double n[3], H, K;
            st_curvature(ge + 18 * i, n, &H, &K);
            if (osdm_spline_face_in_disk(c->s, f, guv[2 * i], guv[2 * i + 1])) hfine_disk = fmax(hfine_disk, fabs(H));
            else hfine_near = fmax(hfine_near, fabs(H));
        }
    }
    free(near);
    free(grow);
    free(guv);
    free(ge);
    double area;
    assert_int_equal(osdm_spline_singular_area_fraction(c->s, &area, &err), OSDM_OK);
    F.pu = pu;
    F.pud = pud;
    F.dworst = dworst;
    F.d2worst = d2worst;
    F.dp = dp;
    F.dn = dn;
    F.pairs = pairs;
    F.hmax_fill = hmax_fill;
    F.hmax = hmax;
    F.p95 = p95;
    F.hmax_at = hmax_at;
    F.hmax_u = hmax_u;
    F.hmax_v = hmax_v;
    F.hfine_disk = hfine_disk;
    F.hfine_near = hfine_near;
    F.area = area;
    return F;
}

#endif
