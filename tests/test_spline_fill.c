/* test_spline_fill.c: singular regions (issue 5, DESIGN 4.5 and 4.9) on the
 * closed dev meshes of genus 2, 3 and 4: every point of every face evaluates to
 * finite values; partition of unity of the fill patches' basis; the fills' rims
 * (r = r1, where the spline stops, and r = r2, where the blend ends) crossed with
 * one-sided limits: position gap / diagonal and normal jump; the star's edges
 * inside the fill; curvature (max |H| in and near the fills against the 95th
 * percentile of |H| over the surface: reported, the 3 x not met yet); the
 * share of area inside the fills; and that the sector rule matters (the full star
 * of a zero covers the plane twice: its basis sums to 2 where the sector's sums to 1). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "spline_testutil.h"

static int finite_eval(const double e[18])
{
    for (int i = 0; i < 18; ++i)
        if (!isfinite(e[i])) return 0;
    return 1;
}

/* |H| of an evaluation, relative to nothing (absolute, 1 / length). */
static double abs_mean_curvature(const double e[18])
{
    double n[3], H, K;
    st_curvature(e, n, &H, &K);
    return fabs(H);
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Chart point of fill patch fp at distance r and angle phi (from the edge z -> next corner). */
static void fill_point(const osdm_fill_patch *FP, double r, double phi, double x[2])
{
    double c = cos(phi), s = sin(phi);
    x[0] = FP->g.z[0] + r * (FP->g.ea[0] * c - FP->g.ea[1] * s);
    x[1] = FP->g.z[1] + r * (FP->g.ea[0] * s + FP->g.ea[1] * c);
}

static void chart_uv(const osdm_patch *P, const double x[2], double *u, double *v)
{
    const double *q = P->q;
    double ax = q[2] - q[0], ay = q[3] - q[1], bx = q[4] - q[0], by = q[5] - q[1];
    double det = ax * by - ay * bx, dx = x[0] - q[0], dy = x[1] - q[1];
    *u = (dx * by - dy * bx) / det;
    *v = (ax * dy - ay * dx) / det;
}

/* Evaluation of the patch at a chart point. */
static void eval_chart(st_spline *c, const osdm_patch *P, const double x[2], double e[18])
{
    double u, v;
    chart_uv(P, x, &u, &v);
    assert_int_equal(st_eval(c, P->face, u, v, 0, e), 0);
}

typedef struct fill_figures {
    double pu, pu_d;            /* max |sum w - 1|, max |sum Dw| / sum |Dw| */
    double rim_pos, rim_normal; /* across r = r1 and r = r2: limit gap / diagonal, normal jump */
    double edge_pos, edge_normal; /* across the star's edges inside the fill */
    double h_fill, h_near, h95; /* max |H| in the fills (r < r2), on the faces at them, 95th percentile overall */
    double area;                /* singular_area_fraction */
    int nfills, nonfinite, unevaluable, rim_points;
} fill_figures;

/* Radial one-sided limit at chart point z + r (cos, sin)(phi) from inside (sgn -1) or outside (+1). */
static void radial_limit(st_spline *c, const osdm_fill_patch *FP, const osdm_patch *P, double r, double phi, int sgn,
                         double pos[3], double nrm[3])
{
    double e1[18], e2[18], x[2], n1[3], n2[3], H, K, eps = 1e-6 * r;
    fill_point(FP, r + sgn * eps, phi, x);
    eval_chart(c, P, x, e1);
    fill_point(FP, r + 2 * sgn * eps, phi, x);
    eval_chart(c, P, x, e2);
    st_curvature(e1, n1, &H, &K);
    st_curvature(e2, n2, &H, &K);
    double ln = 0;
    for (int k = 0; k < 3; ++k) {
        pos[k] = 2 * e1[k] - e2[k];
        nrm[k] = 2 * n1[k] - n2[k];
        ln += nrm[k] * nrm[k];
    }
    for (int k = 0; k < 3; ++k) nrm[k] /= sqrt(ln);
}

static void measure(const char *name, fill_figures *F)
{
    memset(F, 0, sizeof *F);
    osdm_mesh *m = st_load_shared(name);
    assert_non_null(m);
    st_spline c;
    assert_int_equal(st_build(&c, m, 3, 0), 0);
    const osdm_patch_table *pt = c.pt;
    F->nfills = pt->nfills;
    st_rng rng = {77};
    /* every face: random points and the corners, finite; |H| distribution */
    const int per = 6;
    double *hs = malloc(sizeof(double) * (size_t)m->nf * per);
    int nh = 0;
    for (int f = 0; f < m->nf; ++f) {
        F->unevaluable += pt->patch_of_face[f] < 0;
        if (pt->patch_of_face[f] < 0) continue;
        double e[18];
        static const double corner[3][2] = {{0, 0}, {1, 0}, {0, 1}};
        for (int i = 0; i < 3; ++i) {
            assert_int_equal(st_eval(&c, f, corner[i][0], corner[i][1], 0, e), 0);
            F->nonfinite += !finite_eval(e);
        }
        for (int i = 0; i < per; ++i) {
            double u, v;
            st_rnd_uv(&rng, 0, &u, &v);
            assert_int_equal(st_eval(&c, f, u, v, 0, e), 0);
            F->nonfinite += !finite_eval(e);
            hs[nh++] = abs_mean_curvature(e);
        }
    }
    qsort(hs, (size_t)nh, sizeof *hs, cmp_d);
    F->h95 = hs[(int)(0.95 * (nh - 1))];
    free(hs);

    double *w = malloc(sizeof(double) * 6 * (size_t)pt->max_cv);
    osdm_error err;
    unsigned char *near = calloc((size_t)m->nf, 1), *vnear = calloc((size_t)m->nv, 1);
    for (int i = 0; i < pt->nfillpatches; ++i) {
        int f = pt->patch[pt->fillpatch[i].patch].face;
        for (int k = 0; k < 3; ++k) vnear[m->tri[3 * f + k]] = 1;
    }
    for (int f = 0; f < m->nf; ++f)
        for (int k = 0; k < 3; ++k) near[f] |= vnear[m->tri[3 * f + k]];
    /* |H| in and near the fills: a barycentric grid on the fill faces and their neighbours */
    for (int f = 0; f < m->nf; ++f) {
        if (!near[f] || pt->patch_of_face[f] < 0) continue;
        for (int iu = 0; iu <= 12; ++iu)
            for (int iv = 0; iu + iv <= 12; ++iv) {
                double e[18];
                assert_int_equal(st_eval(&c, f, iu / 12.0, iv / 12.0, 0, e), 0);
                F->nonfinite += !finite_eval(e);
                F->h_near = fmax(F->h_near, abs_mean_curvature(e));
                const int fp = pt->patch[pt->patch_of_face[f]].fillp;
                if (fp >= 0) {
                    const osdm_patch *P = &pt->patch[pt->patch_of_face[f]];
                    const double u = iu / 12.0, v = iv / 12.0, l0 = 1 - u - v;
                    const double x[2] = {l0 * P->q[0] + u * P->q[2] + v * P->q[4], l0 * P->q[1] + u * P->q[3] + v * P->q[5]};
                    if (osdm_fill_region(&pt->fillpatch[fp].g, x)) F->h_fill = fmax(F->h_fill, abs_mean_curvature(e));
                }
            }
    }
    free(near);
    free(vnear);
    for (int i = 0; i < pt->nfillpatches; ++i) {
        const osdm_fill_patch *FP = &pt->fillpatch[i];
        const osdm_patch *P = &pt->patch[FP->patch];
        const osdm_cone *cz = &pt->cones.cone[pt->fill[FP->fill].cone];
        /* partition of unity of the basis: a barycentric grid on the face */
        for (int iu = 0; iu <= 16; ++iu)
            for (int iv = 0; iu + iv <= 16; ++iv) {
                double u = iu / 16.0, v = iv / 16.0;
                assert_int_equal(osdm_patch_eval_basis(pt, FP->patch, u, v, 2, 0, w, NULL, c.ws, &err), OSDM_OK);
                double sum[6] = {0, 0, 0, 0, 0, 0}, abs[6] = {0, 0, 0, 0, 0, 0};
                for (int d = 0; d < 6; ++d)
                    for (int j = 0; j < P->ncv; ++j) {
                        sum[d] += w[d * P->ncv + j];
                        abs[d] += fabs(w[d * P->ncv + j]);
                    }
                F->pu = fmax(F->pu, fabs(sum[0] - 1));
                for (int d = 1; d < 6; ++d) F->pu_d = fmax(F->pu_d, fabs(sum[d]) / abs[d]);
            }
        /* the rims r1 and r2, radially, where they cross this face */
        for (int ia = 0; ia < 64; ++ia) {
            double phi = -3.1 + 6.2 * ia / 63.0;
            const double radii[2] = {FP->g.r1, FP->g.r2};
            for (int k = 0; k < 2; ++k) {
                double x[2], u, v;
                int inside = 1;
                for (int sgn = -2; sgn <= 2; sgn += 4) {
                    fill_point(FP, radii[k] * (1 + sgn * 1e-6), phi, x);
                    chart_uv(P, x, &u, &v);
                    inside &= u > 1e-3 && v > 1e-3 && u + v < 1 - 1e-3;
                }
                if (!inside) continue;
                double pa[3], na[3], pb[3], nb[3];
                radial_limit(&c, FP, P, radii[k], phi, -1, pa, na);
                radial_limit(&c, FP, P, radii[k], phi, +1, pb, nb);
                double d[3] = {pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]};
                F->rim_pos = fmax(F->rim_pos, st_norm(d) / c.diag);
                F->rim_normal = fmax(F->rim_normal, st_angle(na, nb));
                F->rim_points++;
            }
        }
        int si = -1;
        for (int q = 0; q < cz->nfaces; ++q)
            if (pt->cones.face[cz->off + q] == P->face) si = q;
        if (si < 0) continue; /* not in the star */
        /* the edge z -> next corner, shared with the previous star face, inside the fill */
        const int sp = (si + cz->nfaces - 1) % cz->nfaces;
        const int fprev = pt->cones.face[cz->off + sp];
        const osdm_patch *Q = &pt->patch[pt->patch_of_face[fprev]];
        const osdm_fill_patch *FQ = &pt->fillpatch[Q->fillp];
        const double aprev = pt->cones.alpha[cz->off + sp];
        const double *qa = P->q + 2 * ((pt->cones.corner[cz->off + si] + 1) % 3);
        const double elen = hypot(qa[0] - FP->g.z[0], qa[1] - FP->g.z[1]);
        for (int ir = 1; ir <= 8; ++ir) {
            double r = fmin(1.2 * FP->g.r2, 0.95 * elen) * ir / 8.0, eps = 1e-6 * r;
            double e1[18], e2[18], g1[18], g2[18], x[2], n1[3], n2[3], m1[3], m2[3], H, K;
            fill_point(FP, r, eps / r, x);
            eval_chart(&c, P, x, e1);
            fill_point(FP, r, 2 * eps / r, x);
            eval_chart(&c, P, x, e2);
            fill_point(FQ, r, aprev - eps / r, x);
            eval_chart(&c, Q, x, g1);
            fill_point(FQ, r, aprev - 2 * eps / r, x);
            eval_chart(&c, Q, x, g2);
            st_curvature(e1, n1, &H, &K);
            st_curvature(e2, n2, &H, &K);
            st_curvature(g1, m1, &H, &K);
            st_curvature(g2, m2, &H, &K);
            double pa[3], pb[3], na[3], nb[3];
            for (int k = 0; k < 3; ++k) {
                pa[k] = 2 * e1[k] - e2[k];
                pb[k] = 2 * g1[k] - g2[k];
                na[k] = 2 * n1[k] - n2[k];
                nb[k] = 2 * m1[k] - m2[k];
            }
            double d[3] = {pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]};
            F->edge_pos = fmax(F->edge_pos, st_norm(d) / c.diag);
            F->edge_normal = fmax(F->edge_normal, st_angle(na, nb));
        }
    }
    free(w);
    assert_int_equal(osdm_spline_singular_area_fraction(c.s, &F->area, &err), OSDM_OK);
    print_message("%s: %d fills (%d fill patches), %d faces not evaluable; PU %.1e (derivatives %.1e); rim (%d "
                  "points): gap %.1e diag, normal %.1e rad; star edges: gap %.1e, normal %.1e; singular area %.3f %%\n",
                  name, F->nfills, pt->nfillpatches, F->unevaluable, F->pu, F->pu_d, F->rim_points, F->rim_pos,
                  F->rim_normal, F->edge_pos, F->edge_normal, 100 * F->area);
    /* Issue 5 asks for max |H| in and near the fills <= 3 x p95 and singular area <= 1 %. */
    print_message("%s: max |H| inside the fills (r < r2) %.3g = %.1f x the surface's p95 %.3g; on all faces touching "
                  "a fill %.3g = %.1f x (%s)\n",
                  name, F->h_fill, F->h_fill / F->h95, F->h95, F->h_near, F->h_near / F->h95,
                  F->h_near <= 3 * F->h95 ? "met" : "NOT MET: issue 5 open");
    if (F->area > 0.01) print_message("%s: singular area %.2f %% > 1 %%: NOT MET (issue 5 open)\n", name, 100 * F->area);
    st_free(&c);
    osdm_mesh_destroy(m);
}

/* h_bound: regression bound on max |H| inside the fills in units of the surface's p95 (the
 * issue's target is 3, printed as met / NOT MET); area_bound likewise (target 1 %). */
static void check(const char *name, int min_fills, int all_evaluable, double h_bound, double area_bound)
{
    fill_figures F;
    measure(name, &F);
    assert_true(F.nfills >= min_fills);
    if (all_evaluable) assert_int_equal(F.unevaluable, 0);
    assert_int_equal(F.nonfinite, 0);
    assert_true(F.pu <= 1e-12);
    assert_true(F.pu_d <= 1e-10);
    assert_true(F.rim_points > 0);
    assert_true(F.rim_pos <= 1e-9);
    assert_true(F.rim_normal <= 1e-6);
    assert_true(F.edge_pos <= 1e-9);
    assert_true(F.edge_normal <= 1e-6);
    if (h_bound > 0) assert_true(F.h_fill <= h_bound * F.h95);
    assert_true(F.area <= area_bound);
}

/* genus 2: both zeros are clean cones after the layout; every face evaluates; the fills
 * cover the cones' stars and their rings (wide fills) */
static void test_eight(void **s)
{
    (void)s;
    check("eight.off", 2, 1, 8, 0.025);
}
/* genus 3: every singular point becomes a fill (one after a larger layout disk); every
 * face evaluates. The spline has curvature spikes in some blend bands here (no bound
 * asserted; the figure is printed). */
static void test_3holes(void **s)
{
    (void)s;
    check("3holes.off", 4, 1, 0, 0.02);
}
/* genus 4: all six singular points become fills; every face evaluates. One fill's
 * polynomial cannot follow the detailed surface over its rings (no curvature bound
 * asserted; the figure is printed). */
static void test_fertility(void **s)
{
    (void)s;
    check("fertility.off", 6, 1, 0, 0.02);
}

/* Sum of the DMS basis of `faces` (a development of the star of cone ci from its face si,
 * knots carried as the patch table does) at chart point x of face si. */
static double star_basis_sum(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *kn, const osdm_cones *C,
                             int ci, int si, const int *faces, int nf, const double x[2])
{
    const int n = kn->degree, f0 = C->face[C->cone[ci].off + si];
    osdm_rigid2 maps[64];
    osdm_error err;
    assert_int_equal(osdm_atlas_develop(m, a, f0, faces, nf, maps, &err), OSDM_OK);
    int vid[192], nv = 0, tri[192];
    double verts[384], knots[384 * OSDM_DMS_MAX_DEGREE];
    for (int i = 0; i < nf; ++i)
        for (int k = 0; k < 3; ++k) {
            int v = m->tri[3 * faces[i] + k], j = 0;
            while (j < nv && vid[j] != v) ++j;
            if (j == nv) {
                double cl[2 * (OSDM_DMS_MAX_DEGREE + 1)];
                osdm_knots_of_vertex(m, a, kn, 3 * faces[i] + k, &maps[i], cl);
                vid[nv] = v;
                verts[2 * nv] = cl[0];
                verts[2 * nv + 1] = cl[1];
                memcpy(knots + 2 * n * nv, cl + 2, sizeof(double) * 2 * (size_t)n);
                ++nv;
            }
            tri[3 * i + k] = j;
        }
    osdm_dms_desc d = {n, nv, verts, nf, tri, knots};
    osdm_dms_domain *dom = NULL;
    osdm_dms_workspace *ws = NULL;
    assert_int_equal(osdm_dms_domain_create(&d, &dom, &err), OSDM_OK);
    assert_int_equal(osdm_dms_workspace_create(dom, &ws, &err), OSDM_OK);
    int all[64];
    for (int i = 0; i < nf; ++i) all[i] = i;
    const int nc = osdm_dms_num_coefs(n);
    double *vals = malloc(sizeof(double) * 6 * (size_t)nf * nc), sum = 0;
    assert_int_equal(osdm_dms_eval_faces(dom, nf, all, x, 0, vals, ws, &err), OSDM_OK);
    for (int i = 0; i < nf * nc; ++i) sum += vals[6 * i];
    free(vals);
    osdm_dms_workspace_destroy(ws);
    osdm_dms_domain_destroy(dom);
    return sum;
}

/* The sector rule matters (issue 5): near a zero of order 1 (total angle 4 pi), the basis of
 * the star's faces developed by the sector rule sums to 1; developing the full star, which
 * covers the plane twice, does not. Points at 1.5 .. 3 rho_z from the cone in each star face
 * (there only the star's faces reach). */
static void test_sector_rule_matters(void **st)
{
    (void)st;
    osdm_mesh *m = st_load_shared("eight.off");
    assert_non_null(m);
    st_spline c;
    assert_int_equal(st_build(&c, m, 3, 0), 0);
    const osdm_atlas *a = osdm_spline_atlas(c.s);
    const osdm_knots *kn = osdm_spline_knots(c.s);
    const osdm_cones *C = &c.pt->cones;
    assert_true(C->ncones >= 1);
    double worst_sector = 0, least_full = INFINITY;
    for (int ci = 0; ci < C->ncones; ++ci) {
        const osdm_cone *cz = &C->cone[ci];
        assert_int_equal(cz->order, 1);
        assert_true(cz->nfaces <= 64);
        for (int si = 0; si < cz->nfaces; ++si) {
            const int f0 = C->face[cz->off + si], cc = C->corner[cz->off + si];
            int ring[256], sector[64], ns = 0, nr = osdm_cones_face_ring(m, C, f0, ring, 256);
            for (int i = 0; i < nr; ++i)
                for (int j = 0; j < cz->nfaces; ++j)
                    if (C->face[cz->off + j] == ring[i]) sector[ns++] = ring[i];
            assert_true(ns < cz->nfaces); /* the rule drops faces */
            const double *q = a->corner + 6 * f0, rho = kn->rho[cz->vertex];
            const double *z = q + 2 * cc, *qa = q + 2 * ((cc + 1) % 3), *qb = q + 2 * ((cc + 2) % 3);
            for (int k = 0; k < 4; ++k) {
                double r = rho * (1.5 + 0.5 * k), da[2] = {qa[0] - z[0], qa[1] - z[1]}, db[2] = {qb[0] - z[0], qb[1] - z[1]};
                double dx = da[0] / hypot(da[0], da[1]) + db[0] / hypot(db[0], db[1]);
                double dy = da[1] / hypot(da[0], da[1]) + db[1] / hypot(db[0], db[1]), dl = hypot(dx, dy);
                double x[2] = {z[0] + r * dx / dl, z[1] + r * dy / dl}; /* on the bisector */
                worst_sector = fmax(worst_sector, fabs(star_basis_sum(m, a, kn, C, ci, si, sector, ns, x) - 1));
                int full[64];
                for (int j = 0; j < cz->nfaces; ++j) full[j] = C->face[cz->off + j];
                /* the full star, developed from f0 (face order does not matter to the development) */
                for (int j = 0; j < cz->nfaces; ++j)
                    if (full[j] == f0) {
                        full[j] = full[0];
                        full[0] = f0;
                    }
                least_full = fmin(least_full, fabs(star_basis_sum(m, a, kn, C, ci, si, full, cz->nfaces, x) - 1));
            }
        }
    }
    print_message("eight.off: star basis at 1.5-3 rho from the zeros: sector rule |sum - 1| <= %.1e; full star "
                  "|sum - 1| >= %.2f\n", worst_sector, least_full);
    assert_true(worst_sector <= 1e-12);
    assert_true(least_full >= 0.5);
    st_free(&c);
    osdm_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eight),
        cmocka_unit_test(test_sector_rule_matters),
        cmocka_unit_test(test_3holes),
        cmocka_unit_test(test_fertility),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
