/* harmonic.c: harmonic projection of closed 1-forms (one factorisation of the
 * pinned cotangent Laplacian for all forms), co-closedness residual, and the
 * wedge and inner products of the results (see harmonic.h). */
#include "harmonic.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "laplacian.h"
#include "solver.h"

/* A triangulation of one component's vertices with per-half-edge data: the mesh's
 * own, or an intrinsic one. Half-edge h = 3t + k runs corner k -> k+1 of triangle t. */
typedef struct tri_view {
    int nt;
    const int *tri;   /* 3 nt global vertex ids */
    const int *twin;  /* 3 nt, -1 on the boundary */
    double *cot;      /* 3 nt: cotangent of the angle opposite half-edge h */
    double *form;     /* n * 3 nt: value of form i along half-edge h */
} tri_view;

void osdm_harmonic_result_free(osdm_harmonic_result *r) { (void)r; }

/* Factorises the pinned Laplacian of the view, solves for all forms, and replaces
 * view->form by the harmonic representatives; f gets the potentials (n * nv). */
static osdm_status project_on_view(const osdm_mesh *m, int comp, tri_view *v, int n, double *f,
                                   osdm_harmonic_result *out, osdm_error *err)
{
    const int nv = m->nv, nh = 3 * v->nt;
    int *local = malloc(sizeof *local * (size_t)nv);
    if (!local) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    int nl = 0, pinned = -1;
    for (int i = 0; i < nv; ++i) {
        local[i] = -1;
        if (m->vert_comp[i] != comp) continue;
        if (pinned < 0) pinned = i;
        else local[i] = nl++;
    }
    size_t cap = (size_t)2 * nh + (size_t)nl + 1, nnz = 0;
    int *row = malloc(sizeof *row * cap), *col = malloc(sizeof *col * cap);
    double *val = malloc(sizeof *val * cap), *b = calloc((size_t)nl * n + 1, sizeof *b);
    osdm_spd_solver *s = NULL;
    osdm_status st = OSDM_OK;
    if (!row || !col || !val || !b) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int h = 0; h < nh; ++h) {
        int g = v->twin[h];
        if (g >= 0 && g < h) continue;
        double w = 0.5 * (v->cot[h] + (g >= 0 ? v->cot[g] : 0));
        int i = v->tri[h], j = v->tri[h - h % 3 + (h % 3 + 1) % 3];
        int li = local[i], lj = local[j];
        if (li >= 0) { row[nnz] = li; col[nnz] = li; val[nnz++] = w; }
        if (lj >= 0) { row[nnz] = lj; col[nnz] = lj; val[nnz++] = w; }
        if (li >= 0 && lj >= 0 && li != lj) { row[nnz] = li > lj ? li : lj; col[nnz] = li > lj ? lj : li; val[nnz++] = -w; }
        for (int q = 0; q < n; ++q) {
            double x = w * v->form[(size_t)q * nh + h];
            if (li >= 0) b[(size_t)q * nl + li] += x;
            if (lj >= 0) b[(size_t)q * nl + lj] -= x;
        }
    }
    if (nl > 0) {
        if ((st = osdm_spd_solver_create(nl, nnz, row, col, val, NULL, &s, err))) goto done;
        if ((st = osdm_spd_solver_solve(s, n, b, b, err))) goto done;
    }
    for (int q = 0; q < n; ++q)
        for (int i = 0; i < nv; ++i) f[(size_t)q * nv + i] = local[i] >= 0 ? b[(size_t)q * nl + local[i]] : 0;
    /* h = w + df on the view. */
    for (int q = 0; q < n; ++q)
        for (int h = 0; h < nh; ++h) {
            int i = v->tri[h], j = v->tri[h - h % 3 + (h % 3 + 1) % 3];
            v->form[(size_t)q * nh + h] += f[(size_t)q * nv + j] - f[(size_t)q * nv + i];
        }
    /* Co-closedness residual per form. */
    {
        double *r = calloc((size_t)nv, sizeof *r), *a = calloc((size_t)nv, sizeof *a);
        if (!r || !a) {
            free(r); free(a);
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            goto done;
        }
        out->coclosed_residual = 0;
        for (int q = 0; q < n; ++q) {
            memset(r, 0, sizeof *r * (size_t)nv);
            memset(a, 0, sizeof *a * (size_t)nv);
            for (int h = 0; h < nh; ++h) {
                int g = v->twin[h];
                if (g >= 0 && g < h) continue;
                double w = 0.5 * (v->cot[h] + (g >= 0 ? v->cot[g] : 0));
                double x = w * v->form[(size_t)q * nh + h];
                int i = v->tri[h], j = v->tri[h - h % 3 + (h % 3 + 1) % 3];
                r[i] += x; r[j] -= x;
                a[i] += fabs(x); a[j] += fabs(x);
            }
            double rn = 0, an = 0;
            for (int i = 0; i < nv; ++i) { rn += r[i] * r[i]; an += a[i] * a[i]; }
            double rel = an > 0 ? sqrt(rn / an) : 0;
            if (rel > out->coclosed_residual) out->coclosed_residual = rel;
        }
        free(r);
        free(a);
    }
    /* Wedge and inner products, face by face. */
    memset(out->wedge, 0, sizeof out->wedge);
    memset(out->inner, 0, sizeof out->inner);
    for (int t = 0; t < v->nt; ++t)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                const double *a = v->form + (size_t)j * nh + 3 * t, *c = v->form + (size_t)k * nh + 3 * t;
                out->wedge[j * n + k] += 0.5 * (a[0] * c[1] - a[1] * c[0]);
                out->inner[j * n + k] +=
                    0.5 * (v->cot[3 * t] * a[0] * c[0] + v->cot[3 * t + 1] * a[1] * c[1] + v->cot[3 * t + 2] * a[2] * c[2]);
            }
done:
    osdm_spd_solver_destroy(s);
    free(local);
    free(row);
    free(col);
    free(val);
    free(b);
    return st;
}

osdm_status osdm_harmonic_project(const osdm_mesh *m, int comp, osdm_laplacian_kind kind, double *forms,
                                  int n, osdm_harmonic_result *out, osdm_error *err)
{
    memset(out, 0, sizeof *out);
    out->n = n;
    if (n > 16) return osdm_fail(err, OSDM_ERR_UNSUPPORTED, "more than 16 forms");
    /* The component's triangles as a view. */
    int nt = 0;
    for (int t = 0; t < m->nf; ++t) nt += m->tri_comp[t] == comp;
    int *tri = malloc(sizeof *tri * 3 * (size_t)nt), *twin = malloc(sizeof *twin * 3 * (size_t)nt);
    int *tmap = malloc(sizeof *tmap * (size_t)m->nf);
    double *cot = malloc(sizeof *cot * 3 * (size_t)nt), *form = malloc(sizeof *form * 3 * (size_t)nt * n);
    double *f = malloc(sizeof *f * (size_t)m->nv * n);
    osdm_status st = OSDM_OK;
    if (!tri || !twin || !tmap || !cot || !form || !f) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int t = 0, k = 0; t < m->nf; ++t) tmap[t] = m->tri_comp[t] == comp ? k++ : -1;
    for (int t = 0; t < m->nf; ++t) {
        int lt = tmap[t];
        if (lt < 0) continue;
        for (int c = 0; c < 3; ++c) {
            int h = 3 * t + c, g = m->twin[h];
            tri[3 * lt + c] = m->tri[h];
            twin[3 * lt + c] = g >= 0 ? 3 * tmap[osdm_he_face(g)] + g % 3 : -1;
            for (int q = 0; q < n; ++q) {
                int e = m->he_edge[h];
                form[(size_t)q * 3 * nt + 3 * lt + c] = (m->edge_he[e] == h ? 1 : -1) * forms[(size_t)q * m->ne + e];
            }
        }
    }
    if (m->pos) st = osdm_cotangents_from_positions(m->nv, m->pos, nt, tri, cot, NULL, err);
    else
        for (int h = 0; h < 3 * nt; ++h) cot[h] = 1 / sqrt(3.0); /* equilateral metric */
    if (st) goto done;
    for (int h = 0; h < 3 * nt; ++h) {
        int g = twin[h];
        if (g >= 0 && g < h) continue;
        if (cot[h] + (g >= 0 ? cot[g] : 0) < 0) out->negative_weights++;
    }
    out->laplacian = OSDM_LAPLACIAN_COTAN;
    if (kind == OSDM_LAPLACIAN_INTRINSIC_DELAUNAY || (kind == OSDM_LAPLACIAN_AUTO && out->negative_weights > 0)) {
        /* Same metric, Delaunay connectivity; the forms ride along through the flips. */
        double *len = malloc(sizeof *len * 3 * (size_t)nt);
        if (!len) {
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            goto done;
        }
        if (m->pos) st = osdm_edge_lengths_from_positions(m->nv, m->pos, nt, tri, len, err);
        else
            for (int h = 0; h < 3 * nt; ++h) len[h] = 1;
        osdm_delaunay_options dopt;
        osdm_delaunay_options_default(&dopt);
        dopt.nforms = n;
        dopt.forms = form;
        osdm_intrinsic_delaunay D;
        memset(&D, 0, sizeof D);
        if (!st) st = osdm_intrinsic_delaunay_build(m->nv, nt, tri, twin, len, &dopt, &D, err);
        free(len);
        if (st) goto done;
        out->laplacian = OSDM_LAPLACIAN_INTRINSIC_DELAUNAY;
        out->flips = (int)D.nflips;
        tri_view view = {nt, D.tri, D.twin, D.cot, form};
        st = project_on_view(m, comp, &view, n, f, out, err);
        osdm_intrinsic_delaunay_free(&D);
        if (st) goto done;
    } else {
        tri_view view = {nt, tri, twin, cot, form};
        if ((st = project_on_view(m, comp, &view, n, f, out, err))) goto done;
    }
    /* Transfer h = w + df back to the mesh's edges. */
    for (int q = 0; q < n; ++q)
        for (int e = 0; e < m->ne; ++e) {
            int h = m->edge_he[e];
            if (m->tri_comp[osdm_he_face(h)] != comp) continue;
            forms[(size_t)q * m->ne + e] += f[(size_t)q * m->nv + osdm_he_dest(m, h)] - f[(size_t)q * m->nv + osdm_he_origin(m, h)];
        }
done:
    free(tri);
    free(twin);
    free(tmap);
    free(cot);
    free(form);
    free(f);
    return st;
}
