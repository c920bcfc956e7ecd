/* controlnet_fit.c: fitted control points (osdm_controlnet_fit, controlnet.h): each
 * control point's stencil from a moving-least-squares polynomial fitted to the data
 * vertices around its home face (developed into one sheet of its frame), taken at the
 * key's knots by its blossom; a control point without a fit takes its Greville site on
 * the fitted vertex positions. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "controlnet.h"
#include "dms.h"
#include "error.h"
#include "fill.h"

#define FIT_MAX_RING 1024
#define FIT_MAX_PTS 512
#define FIT_MAX_MONO 10 /* degree <= 3 */
#define FIT_RADIUS 1.5 /* MLS support radius / the distance to the 2K-th nearest sample */
#define FIT_TWO_PI 6.28318530717958647692

/* Exponents (i, j) of the monomials s^i t^j of degree <= 3, by increasing degree. */
static const int fit_i[FIT_MAX_MONO] = {0, 1, 0, 2, 1, 0, 3, 2, 1, 0};
static const int fit_j[FIT_MAX_MONO] = {0, 0, 1, 0, 1, 2, 0, 1, 2, 3};

/* The blossom of degree n of s^i t^j at the n points X (local coordinates): the mean over
 * the ways of giving i of the arguments to s and j others to t of the products. */
static double blossom_monomial(int n, int i, int j, const double *X)
{
    int total = 1;
    for (int q = 0; q < n; ++q) total *= 3;
    double sum = 0.0;
    int count = 0;
    for (int code = 0; code < total; ++code) {
        int c = code, ni = 0, nj = 0;
        double prod = 1.0;
        for (int q = 0; q < n; ++q, c /= 3) {
            const int d = c % 3;
            if (d == 1) {
                prod *= X[2 * q];
                ++ni;
            } else if (d == 2) {
                prod *= X[2 * q + 1];
                ++nj;
            }
        }
        if (ni == i && nj == j) {
            sum += prod;
            ++count;
        }
    }
    return count ? sum / count : 0.0;
}

/* Moving least squares: the polynomial of degree min(n, 3) (K terms) fitted to samples sxy
 * (ns of them) with the weights (1 - r)^4 (4 r + 1), r = |x - x0| / R, its terms of degree >= 2
 * damped by 1e-3 of the normal matrix's mean diagonal (affine data is fitted exactly), taken
 * as its blossom of degree n at the nx points X (or as its value at x0 when X is NULL): w[q]
 * for each sample, 0 beyond R. 0 where fewer than K + 2 samples lie within R or the normal
 * matrix is not safely definite. */
static int mls_weights(const double *sxy, int ns, const unsigned char *use, const double x0[2], double R, int n, int K,
                       const double *X, int nx, double *w)
{
    double G[FIT_MAX_MONO * FIT_MAX_MONO] = {0}, B[FIT_MAX_MONO * FIT_MAX_PTS];
    int inside = 0;
    int usable = 0;
    for (int q = 0; q < ns; ++q) usable += !use || use[q];
    if (usable < 2 * K) return 0;
    { /* R: a multiple of the distance to the 2K-th nearest sample */
        double d[FIT_MAX_PTS];
        for (int q = 0; q < ns; ++q) d[q] = use && !use[q] ? INFINITY : hypot(sxy[2 * q] - x0[0], sxy[2 * q + 1] - x0[1]);
        for (int a = 0; a < 2 * K; ++a) { /* partial selection sort */
            int b = a;
            for (int q = a + 1; q < ns; ++q)
                if (d[q] < d[b]) b = q;
            const double x = d[a];
            d[a] = d[b];
            d[b] = x;
        }
        R *= d[2 * K - 1];
    }
    for (int q = 0; q < ns; ++q) {
        const double dx = sxy[2 * q] - x0[0], dy = sxy[2 * q + 1] - x0[1], r = hypot(dx, dy) / R;
        const double wt = r < 1 && !(use && !use[q]) ? (1 - r) * (1 - r) * (1 - r) * (1 - r) * (4 * r + 1) : 0.0;
        inside += wt > 0;
        if (wt == 0) {
            for (int r0 = 0; r0 < K; ++r0) B[r0 * ns + q] = 0;
            continue;
        }
        const double px[4] = {1, dx, dx * dx, dx * dx * dx}, py[4] = {1, dy, dy * dy, dy * dy * dy};
        double phi[FIT_MAX_MONO];
        for (int k = 0; k < K; ++k) phi[k] = px[fit_i[k]] * py[fit_j[k]];
        for (int r0 = 0; r0 < K; ++r0) {
            B[r0 * ns + q] = wt * phi[r0];
            for (int c = 0; c < K; ++c) G[r0 * K + c] += wt * phi[r0] * phi[c];
        }
    }
    if (inside < K + 2) return 0;
    double tr = 0;
    for (int r0 = 0; r0 < K; ++r0) tr += G[r0 * K + r0];
    for (int r0 = 3; r0 < K; ++r0) G[r0 * K + r0] += 1e-3 * tr / K;
    if (osdm_fill_spd_solve(G, K, B, ns)) return 0;
    double bl[FIT_MAX_MONO] = {1.0};
    if (X) {
        double Xc[2 * (OSDM_DMS_MAX_DEGREE + 1)];
        for (int j = 0; j < nx; ++j) {
            Xc[2 * j] = X[2 * j] - x0[0];
            Xc[2 * j + 1] = X[2 * j + 1] - x0[1];
        }
        for (int k = 0; k < K; ++k) bl[k] = blossom_monomial(n, fit_i[k], fit_j[k], Xc);
    }
    for (int q = 0; q < ns; ++q) {
        double s = 0;
        for (int k = 0; k < K; ++k) s += bl[k] * B[k * ns + q];
        w[q] = s;
    }
    return 1;
}

/* mls_weights on the samples consistent with the surface around x0: where the mesh has
 * positions, a sample whose position lies farther from p0 (x0's position) than 3 times its
 * chart distance (times `scale`, 3-D length per chart unit) plus a quarter of `scale` comes
 * from another sheet of a development that overlaps itself (around a boundary that turns
 * more than once) and is left out (weight 0). */
static int fit_at(const osdm_mesh *m, const double *sxy, const int *svid, int ns, const double x0[2],
                  const double p0[3], double scale, int n, int K, const double *X, int nx, double *w)
{
    if (!m->pos || !p0) return mls_weights(sxy, ns, NULL, x0, FIT_RADIUS, n, K, X, nx, w);
    unsigned char use[FIT_MAX_PTS];
    for (int q = 0; q < ns; ++q) {
        const double *p = m->pos + 3 * (size_t)svid[q];
        const double d3 = sqrt((p[0] - p0[0]) * (p[0] - p0[0]) + (p[1] - p0[1]) * (p[1] - p0[1]) +
                               (p[2] - p0[2]) * (p[2] - p0[2]));
        const double d2 = hypot(sxy[2 * q] - x0[0], sxy[2 * q + 1] - x0[1]);
        use[q] = d3 <= scale * (3 * d2 + 0.25);
    }
    return mls_weights(sxy, ns, use, x0, FIT_RADIUS, n, K, X, nx, w);
}

/* The home face of control point key `key` and the key's beta over that face's corners. */
static int home_of(const osdm_mesh *m, int n, const osdm_cp_key *key, int beta[3])
{
    beta[0] = beta[1] = beta[2] = 0;
    if (key->kind == OSDM_CP_VERTEX) {
        const int h = m->vert_he[key->id];
        beta[h % 3] = n;
        return h / 3;
    }
    if (key->kind == OSDM_CP_EDGE) {
        const int h = m->edge_he[key->id], oc = h % 3;
        beta[oc] = key->beta[0];
        beta[(oc + 1) % 3] = n - key->beta[0];
        return h / 3;
    }
    memcpy(beta, key->beta, sizeof(int) * 3);
    return key->id;
}

typedef struct fit_row {
    int n;
    int *idx;
    double *w;
} fit_row;

osdm_status osdm_controlnet_fit(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                                const unsigned char *is_data, const unsigned char *fit_face, osdm_controlnet *cn,
                                int *nfitted, osdm_error *err)
{
    const int n = cn->degree, d = n < 3 ? n : 3, K = (d + 1) * (d + 2) / 2;
    *nfitted = 0;
    if (n < 1) return OSDM_OK;
    fit_row *rows = calloc((size_t)(cn->ncp > 0 ? cn->ncp : 1), sizeof *rows);
    fit_row *vrow = calloc((size_t)(m->nv > 0 ? m->nv : 1), sizeof *vrow); /* fitted vertex positions */
    double *vbest = malloc(sizeof(double) * (size_t)(m->nv > 0 ? m->nv : 1));
    int *first = malloc(sizeof(int) * (size_t)(m->nf + 1)), *order = malloc(sizeof(int) * (size_t)(cn->ncp + 1));
    int *fill = malloc(sizeof(int) * (size_t)(m->nf + 1));
    unsigned *fstamp = calloc((size_t)(m->nf + 1), sizeof *fstamp), *vstamp = calloc((size_t)(m->nv + 1), sizeof *vstamp);
    double *angle = malloc(sizeof(double) * (size_t)(m->nv + 1)); /* per vertex, valid where vstamp == cur */
    unsigned char *need = calloc((size_t)(m->nv + 1), 1);
    osdm_status st = OSDM_OK;
    if (!rows || !vrow || !vbest || !first || !order || !fill || !fstamp || !vstamp || !angle || !need) {
        free(rows);
        free(vrow);
        free(vbest);
        free(first);
        free(order);
        free(fill);
        free(fstamp);
        free(vstamp);
        free(angle);
        free(need);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    for (int v = 0; v < m->nv; ++v) vbest[v] = INFINITY;
    /* control points grouped by home face (one development per face) */
    for (int t = 0; t <= m->nf; ++t) first[t] = 0;
    for (int i = 0; i < cn->ncp; ++i) {
        int beta[3];
        ++first[home_of(m, n, &cn->key[i], beta) + 1];
    }
    for (int t = 0; t < m->nf; ++t) first[t + 1] += first[t];
    memcpy(fill, first, sizeof(int) * (size_t)(m->nf + 1));
    for (int i = 0; i < cn->ncp; ++i) {
        int beta[3];
        order[fill[home_of(m, n, &cn->key[i], beta)]++] = i;
    }
    free(fill);
    unsigned cur = 0;
    int ring[FIT_MAX_RING], vid[FIT_MAX_PTS], svid[FIT_MAX_PTS];
    osdm_rigid2 maps[FIT_MAX_RING];
    double xy[2 * FIT_MAX_PTS], sxy[2 * FIT_MAX_PTS], wq[FIT_MAX_PTS];
    const osdm_rigid2 id = osdm_rigid2_identity();
    /* pass 0 fits the control points; pass 1 the positions of the vertices that the rows left
     * without a fit need (their Greville sites' corners) */
    for (int pass = 0; pass < 2 && !st; ++pass) {
        if (pass == 1) {
            int any = 0;
            for (int i = 0; i < cn->ncp; ++i) {
                if (rows[i].n) continue;
                for (int q = cn->stencil_offset[i]; q < cn->stencil_offset[i + 1]; ++q)
                    if (cn->stencil_index[q] < m->nv) any = need[cn->stencil_index[q]] = 1;
            }
            if (!any) break;
        }
        for (int t = 0; t < m->nf && !st; ++t) {
            if ((pass == 0 && first[t] == first[t + 1]) || (fit_face && !fit_face[t])) continue;
            /* the faces sharing a vertex with t, grown ring by ring until they hold enough data
             * vertices (a refined region's midpoints carry no data of their own) */
            int nr = osdm_atlas_face_ring(m, t, ring, FIT_MAX_RING);
            if (nr > FIT_MAX_RING) continue;
            for (int round = 0; round < 8; ++round) {
                int ndata = 0;
                ++cur;
                for (int r = 0; r < nr; ++r)
                    for (int c = 0; c < 3; ++c) {
                        const int v = m->tri[3 * ring[r] + c];
                        if (is_data[v] && vstamp[v] != cur) {
                            vstamp[v] = cur;
                            ++ndata;
                        }
                    }
                if (round > 0 && ndata >= 4 * K) break;
                ++cur;
                for (int r = 0; r < nr; ++r) fstamp[ring[r]] = cur;
                const int nr0 = nr;
                int grown[FIT_MAX_RING];
                for (int r = 0; r < nr0 && nr < FIT_MAX_RING; ++r) {
                    const int ng = osdm_atlas_face_ring(m, ring[r], grown, FIT_MAX_RING);
                    for (int g = 0; g < ng && g < FIT_MAX_RING && nr < FIT_MAX_RING; ++g)
                        if (fstamp[grown[g]] != cur) {
                            fstamp[grown[g]] = cur;
                            ring[nr++] = grown[g];
                        }
                }
                if (nr == nr0) break;
            }
            /* one sheet: a face joins only while the angle the kept faces cover around each of its
             * corners stays within 2 pi (around a cone or a zero of the form the ring would
             * develop onto itself) */
            ++cur;
            int kept = 0;
            for (int r = 0; r < nr; ++r) {
                int fits = 1;
                for (int c = 0; c < 3; ++c) {
                    const int v = m->tri[3 * ring[r] + c];
                    if (vstamp[v] != cur) {
                        vstamp[v] = cur;
                        angle[v] = 0;
                    }
                    if (angle[v] + fabs(osdm_atlas_corner_angle(a->corner + 6 * ring[r], c)) > FIT_TWO_PI + 1e-6) fits = 0;
                }
                if (!fits) continue;
                for (int c = 0; c < 3; ++c) angle[m->tri[3 * ring[r] + c]] += fabs(osdm_atlas_corner_angle(a->corner + 6 * ring[r], c));
                ring[kept++] = ring[r];
            }
            nr = kept;
            osdm_error e2;
            if (osdm_atlas_develop(m, a, t, ring, nr, maps, &e2)) continue; /* Greville rows stay */
            /* the ring's vertices, once each; a vertex met at two places means the ring wraps
             * around a cone: Greville rows stay */
            const double *c0 = a->corner + 6 * t;
            double cx = (c0[0] + c0[2] + c0[4]) / 3, cy = (c0[1] + c0[3] + c0[5]) / 3, h = 0;
            for (int c = 0; c < 3; ++c)
                h = fmax(h, hypot(c0[2 * c] - c0[2 * ((c + 1) % 3)], c0[2 * c + 1] - c0[2 * ((c + 1) % 3) + 1]));
            double scale = 0; /* 3-D length per chart unit of t's frame, times h */
            if (m->pos) {
                double l3 = 0, l2 = 0;
                for (int c = 0; c < 3; ++c) {
                    const double *p = m->pos + 3 * (size_t)m->tri[3 * t + c];
                    const double *q = m->pos + 3 * (size_t)m->tri[3 * t + (c + 1) % 3];
                    l3 += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
                    l2 += hypot(c0[2 * c] - c0[2 * ((c + 1) % 3)], c0[2 * c + 1] - c0[2 * ((c + 1) % 3) + 1]);
                }
                scale = l2 > 0 ? l3 / l2 * h : 0;
            }
            int np = 0, wraps = 0;
            for (int r = 0; r < nr && !wraps; ++r)
                for (int c = 0; c < 3 && !wraps; ++c) {
                    double p[2];
                    osdm_rigid2_apply(&maps[r], a->corner + 6 * ring[r] + 2 * c, p);
                    const int v = m->tri[3 * ring[r] + c];
                    int q = 0;
                    while (q < np && vid[q] != v) ++q;
                    if (q < np) {
                        if (hypot(p[0] - cx - h * xy[2 * q], p[1] - cy - h * xy[2 * q + 1]) > 1e-9 * h) wraps = 1;
                        continue;
                    }
                    if (np == FIT_MAX_PTS) {
                        wraps = 1;
                        break;
                    }
                    vid[np] = v;
                    xy[2 * np] = (p[0] - cx) / h;
                    xy[2 * np + 1] = (p[1] - cy) / h;
                    ++np;
                }
            if (wraps) continue;
            /* the samples: the data vertices among them */
            int ns = 0;
            for (int q = 0; q < np; ++q)
                if (is_data[vid[q]]) {
                    svid[ns] = vid[q];
                    sxy[2 * ns] = xy[2 * q];
                    sxy[2 * ns + 1] = xy[2 * q + 1];
                    ++ns;
                }
            if (ns < K + 2) continue;
            /* the smoothed positions of the ring's vertices (the fit centred at each), each from the
             * ring centred nearest to it */
            for (int q = 0; pass == 1 && q < np && !st; ++q) {
                const int v = vid[q];
                if (!need[v]) continue;
                const double r2 = (xy[2 * q] * xy[2 * q] + xy[2 * q + 1] * xy[2 * q + 1]) * h * h;
                if (!(r2 < vbest[v])) continue;
                if (!fit_at(m, sxy, svid, ns, xy + 2 * q, m->pos ? m->pos + 3 * (size_t)v : NULL, scale, n, K, NULL, 0,
                            wq))
                    continue;
                vbest[v] = r2;
                if (!vrow[v].idx) {
                    vrow[v].idx = malloc(sizeof(int) * FIT_MAX_PTS);
                    vrow[v].w = malloc(sizeof(double) * FIT_MAX_PTS);
                    if (!vrow[v].idx || !vrow[v].w) {
                        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                        break;
                    }
                }
                vrow[v].n = 0;
                for (int l = 0; l < ns; ++l)
                    if (wq[l] != 0) {
                        vrow[v].idx[vrow[v].n] = svid[l];
                        vrow[v].w[vrow[v].n++] = wq[l];
                    }
            }
            double cloud[3][2 * (OSDM_DMS_MAX_DEGREE + 1)];
            for (int c = 0; c < 3; ++c) osdm_knots_of_vertex(m, a, k, 3 * t + c, &id, cloud[c]);
            for (int s = first[t]; pass == 0 && s < first[t + 1] && !st; ++s) {
                const int i = order[s];
                int beta[3];
                home_of(m, n, &cn->key[i], beta);
                double X[2 * (OSDM_DMS_MAX_DEGREE + 1)], site[2] = {0, 0};
                int nx = 0;
                for (int c = 0; c < 3; ++c)
                    for (int j = 0; j < beta[c]; ++j, ++nx) {
                        X[2 * nx] = (cloud[c][2 * j] - cx) / h;
                        X[2 * nx + 1] = (cloud[c][2 * j + 1] - cy) / h;
                        site[0] += X[2 * nx] / n;
                        site[1] += X[2 * nx + 1] / n;
                    }
                double p0[3] = {0, 0, 0};
                for (int q = cn->stencil_offset[i]; m->pos && q < cn->stencil_offset[i + 1]; ++q)
                    for (int c = 0; c < 3; ++c) p0[c] += cn->stencil_weight[q] * m->pos[3 * (size_t)cn->stencil_index[q] + c];
                if (!fit_at(m, sxy, svid, ns, site, p0, scale, n, K, X, nx, wq)) continue;
                int cnt = 0;
                for (int q = 0; q < ns; ++q) cnt += wq[q] != 0;
                rows[i].idx = malloc(sizeof(int) * (size_t)(cnt + 1));
                rows[i].w = malloc(sizeof(double) * (size_t)(cnt + 1));
                if (!rows[i].idx || !rows[i].w) {
                    st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                    break;
                }
                for (int q = 0; q < ns; ++q)
                    if (wq[q] != 0) {
                        rows[i].idx[rows[i].n] = svid[q];
                        rows[i].w[rows[i].n++] = wq[q];
                    }
                ++*nfitted;
            }
        }
    }
    free(need);
    /* a control point homed where the ring wraps (a cone's star): its Greville site on the
     * smoothed vertex positions, so that it lies on the fitted surfaces around it */
    for (int i = 0; i < cn->ncp && !st; ++i) {
        if (rows[i].n) continue;
        int cap = 0;
        for (int q = cn->stencil_offset[i]; q < cn->stencil_offset[i + 1]; ++q) {
            const int v = cn->stencil_index[q];
            cap += v < m->nv && vrow[v].n ? vrow[v].n : 1;
        }
        rows[i].idx = malloc(sizeof(int) * (size_t)(cap + 1));
        rows[i].w = malloc(sizeof(double) * (size_t)(cap + 1));
        if (!rows[i].idx || !rows[i].w) {
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            break;
        }
        for (int q = cn->stencil_offset[i]; q < cn->stencil_offset[i + 1]; ++q) {
            const int v = cn->stencil_index[q];
            const double wq = cn->stencil_weight[q];
            const int has = v < m->nv && vrow[v].n;
            const int nl = has ? vrow[v].n : 1;
            for (int l = 0; l < nl; ++l) {
                const int u = has ? vrow[v].idx[l] : v;
                const double w = wq * (has ? vrow[v].w[l] : 1.0);
                int r = 0;
                while (r < rows[i].n && rows[i].idx[r] != u) ++r;
                if (r == rows[i].n) {
                    rows[i].idx[r] = u;
                    rows[i].w[r] = 0;
                    ++rows[i].n;
                }
                rows[i].w[r] += w;
            }
        }
    }
    for (int v = 0; v < m->nv; ++v) {
        free(vrow[v].idx);
        free(vrow[v].w);
    }
    free(vrow);
    free(vbest);
    free(fstamp);
    free(vstamp);
    free(angle);
    /* the new CSR */
    size_t len = 0;
    for (int i = 0; i < cn->ncp; ++i)
        len += rows[i].n ? (size_t)rows[i].n : (size_t)(cn->stencil_offset[i + 1] - cn->stencil_offset[i]);
    int *off = malloc(sizeof(int) * (size_t)(cn->ncp + 1)), *idx = malloc(sizeof(int) * (len + 1));
    double *w = malloc(sizeof(double) * (len + 1));
    if (!st && (!off || !idx || !w)) st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    if (!st) {
        size_t at = 0;
        off[0] = 0;
        for (int i = 0; i < cn->ncp; ++i) {
            if (rows[i].n) {
                memcpy(idx + at, rows[i].idx, sizeof(int) * (size_t)rows[i].n);
                memcpy(w + at, rows[i].w, sizeof(double) * (size_t)rows[i].n);
                at += (size_t)rows[i].n;
            } else {
                for (int q = cn->stencil_offset[i]; q < cn->stencil_offset[i + 1]; ++q, ++at) {
                    idx[at] = cn->stencil_index[q];
                    w[at] = cn->stencil_weight[q];
                }
            }
            off[i + 1] = (int)at;
        }
        osdm_controlnet_set_stencils(cn, off, idx, w);
    } else {
        free(off);
        free(idx);
        free(w);
    }
    for (int i = 0; i < cn->ncp; ++i) {
        free(rows[i].idx);
        free(rows[i].w);
    }
    free(rows);
    free(first);
    free(order);
    return st;
}

/* ------------------------------------------- fits in the tangent plane (no development) */

#define TAN_MAX_RINGS 8   /* rings of vertices around the home face searched for samples */
#define TAN_MIN_COS 0.5   /* a sample's vertex normal within 60 degrees of the plane's normal */

/* Appends to nb the vertices around nb[lo .. n) not yet marked (stamp[v] == cur marks the
 * vertices taken): one more ring. The new count, -1 past cap. */
static int tangent_ring(const osdm_mesh *m, int lo, int n, int *stamp, int cur, int *nb, int cap)
{
    const int hi = n;
    for (int i = lo; i < hi; ++i) {
        const int h0 = m->vert_he[nb[i]];
        for (int h = h0; h >= 0;) {
            for (int c = 0; c < 3; ++c) {
                const int v = m->tri[3 * osdm_he_face(h) + c];
                if (stamp[v] == cur) continue;
                if (n == cap) return -1;
                stamp[v] = cur;
                nb[n++] = v;
            }
            h = osdm_he_rotate_ccw(m, h);
            if (h == h0) break;
        }
    }
    return n;
}

/* Per vertex: the sum of the area-weighted normals of the faces around it, into vn[4 v .. 4 v + 2],
 * and its length at vn[4 v + 3] (0 where degenerate or unused). */
static void vertex_normals(const osdm_mesh *m, double *vn)
{
    for (int v = 0; v < m->nv; ++v) {
        double *nrm = vn + 4 * (size_t)v;
        nrm[0] = nrm[1] = nrm[2] = 0;
        const int h0 = m->vert_he[v];
        for (int h = h0; h >= 0;) {
            const int f = osdm_he_face(h);
            double x[3];
            osdm_mesh_tri_cross(m->pos, m->tri[3 * f], m->tri[3 * f + 1], m->tri[3 * f + 2], x);
            for (int c = 0; c < 3; ++c) nrm[c] += x[c];
            h = osdm_he_rotate_ccw(m, h);
            if (h == h0) break;
        }
        nrm[3] = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    }
}

/* Two unit vectors completing the unit normal n to an orthonormal frame. */
static void tangent_frame(const double n[3], double t1[3], double t2[3])
{
    const int ax = fabs(n[0]) <= fabs(n[1]) && fabs(n[0]) <= fabs(n[2]) ? 0 : (fabs(n[1]) <= fabs(n[2]) ? 1 : 2);
    const double e[3] = {ax == 0, ax == 1, ax == 2};
    t1[0] = n[1] * e[2] - n[2] * e[1];
    t1[1] = n[2] * e[0] - n[0] * e[2];
    t1[2] = n[0] * e[1] - n[1] * e[0];
    const double l = sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
    for (int c = 0; c < 3; ++c) t1[c] /= l;
    t2[0] = n[1] * t1[2] - n[2] * t1[1];
    t2[1] = n[2] * t1[0] - n[0] * t1[2];
    t2[2] = n[0] * t1[1] - n[1] * t1[0];
}

/* Control point i's stencil by the tangent-plane fit (controlnet.h), into sv / sw; its
 * length, 0 where there is no fit (then the row stays). vn: vertex_normals. stamp: one
 * int per vertex, *cur a value no vertex has yet. */
static int tangent_row(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k, const unsigned char *is_data,
                       const double *vn, const osdm_controlnet *cn, int i, int K, int *stamp, int *cur, int *sv,
                       double *sw)
{
    const int n = cn->degree, r0 = cn->stencil_offset[i], r1 = cn->stencil_offset[i + 1];
    int beta[3], nb[FIT_MAX_PTS], ns = 0, nv = 0;
    const int t = home_of(m, n, &cn->key[i], beta);
    const int *tv = m->tri + 3 * t;
    /* the samples: data vertices of the rings around the home face, grown until there are 3 K */
    const int mark = (*cur)++;
    for (int c = 0; c < 3; ++c)
        if (stamp[tv[c]] != mark) {
            stamp[tv[c]] = mark;
            ns += is_data[tv[c]];
            nb[nv++] = tv[c];
        }
    for (int rings = 1, lo = 0; rings <= TAN_MAX_RINGS; ++rings) {
        const int hi = nv;
        nv = tangent_ring(m, lo, hi, stamp, mark, nb, FIT_MAX_PTS);
        if (nv < 0) break;
        for (int q = hi; q < nv; ++q) ns += is_data[nb[q]];
        if (ns >= 3 * K) break;
        lo = hi;
    }
    if (nv <= 0 || ns < 2 * K) return 0;
    double s[3] = {0, 0, 0}, nrm[3] = {0, 0, 0}, t1[3], t2[3], h = 0;
    for (int q = r0; q < r1; ++q)
        for (int c = 0; c < 3; ++c) s[c] += cn->stencil_weight[q] * m->pos[3 * (size_t)cn->stencil_index[q] + c];
    for (int c = 0; c < 3; ++c) {
        for (int e = 0; e < 3; ++e) nrm[e] += vn[4 * (size_t)tv[c] + e];
        const double *p = m->pos + 3 * (size_t)tv[c], *q = m->pos + 3 * (size_t)tv[(c + 1) % 3];
        const double d[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
        h = fmax(h, sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    }
    const double ln = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    if (!(ln > 0) || !(h > 0)) return 0;
    for (int c = 0; c < 3; ++c) nrm[c] /= ln;
    tangent_frame(nrm, t1, t2);
    /* one sheet over the plane: a vertex whose surface turns away (normal more than 60 degrees
     * from the plane's) or that lies more steeply off the plane than 45 degrees from the site
     * belongs to a fold that no height function carries */
    double sxy[2 * FIT_MAX_PTS];
    ns = 0;
    for (int q = 0; q < nv; ++q) {
        if (!is_data[nb[q]]) continue;
        const double *p = m->pos + 3 * (size_t)nb[q], *nq = vn + 4 * (size_t)nb[q];
        const double d[3] = {p[0] - s[0], p[1] - s[1], p[2] - s[2]};
        const double x = d[0] * t1[0] + d[1] * t1[1] + d[2] * t1[2], y = d[0] * t2[0] + d[1] * t2[1] + d[2] * t2[2];
        const double z = d[0] * nrm[0] + d[1] * nrm[1] + d[2] * nrm[2];
        if (!(nq[3] > 0) || nq[0] * nrm[0] + nq[1] * nrm[1] + nq[2] * nrm[2] < TAN_MIN_COS * nq[3] ||
            fabs(z) > hypot(x, y))
            continue;
        sv[ns] = nb[q];
        sxy[2 * ns] = x / h;
        sxy[2 * ns + 1] = y / h;
        ++ns;
    }
    /* the key's knots, carried from the home face's chart into 3-D by its affine map and
     * projected onto the plane */
    const osdm_rigid2 id = osdm_rigid2_identity();
    const double *c0 = a->corner + 6 * t;
    const double D = (c0[2] - c0[0]) * (c0[5] - c0[1]) - (c0[3] - c0[1]) * (c0[4] - c0[0]);
    if (D == 0) return 0;
    double X[2 * (OSDM_DMS_MAX_DEGREE + 1)], x0[2] = {0, 0};
    int nx = 0;
    for (int c = 0; c < 3; ++c) {
        double cloud[2 * (OSDM_DMS_MAX_DEGREE + 1)];
        osdm_knots_of_vertex(m, a, k, 3 * t + c, &id, cloud);
        for (int j = 0; j < beta[c]; ++j, ++nx) {
            const double *x = cloud + 2 * j;
            const double l1 = ((x[0] - c0[0]) * (c0[5] - c0[1]) - (x[1] - c0[1]) * (c0[4] - c0[0])) / D;
            const double l2 = ((c0[2] - c0[0]) * (x[1] - c0[1]) - (c0[3] - c0[1]) * (x[0] - c0[0])) / D;
            const double lam[3] = {1 - l1 - l2, l1, l2};
            double P[3] = {0, 0, 0};
            for (int r = 0; r < 3; ++r)
                for (int e = 0; e < 3; ++e) P[e] += lam[r] * (m->pos[3 * (size_t)tv[r] + e] - s[e]);
            X[2 * nx] = (P[0] * t1[0] + P[1] * t1[1] + P[2] * t1[2]) / h;
            X[2 * nx + 1] = (P[0] * t2[0] + P[1] * t2[1] + P[2] * t2[2]) / h;
            x0[0] += X[2 * nx] / n;
            x0[1] += X[2 * nx + 1] / n;
        }
    }
    if (!mls_weights(sxy, ns, NULL, x0, FIT_RADIUS, n, K, X, nx, sw)) return 0;
    int cnt = 0;
    for (int q = 0; q < ns; ++q)
        if (sw[q] != 0) {
            sv[cnt] = sv[q];
            sw[cnt++] = sw[q];
        }
    return cnt;
}

osdm_status osdm_controlnet_fit_tangent(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                                        const unsigned char *is_data, const unsigned char *fit_face,
                                        const double *blend, osdm_controlnet *cn, int *nfitted, osdm_error *err)
{
    const int n = cn->degree, ncp = cn->ncp, K = n >= 2 ? 6 : 3;
    *nfitted = 0;
    if (!m->pos || ncp == 0 || n < 1) return OSDM_OK;
    int *stamp = malloc(sizeof(int) * (size_t)(m->nv + 1));
    double *vn = malloc(sizeof(double) * 4 * (size_t)(m->nv + 1));
    int *off = malloc(sizeof(int) * (size_t)(ncp + 1));
    int cap = cn->stencil_offset[ncp] * 8 + 64, len = 0, cur = 0;
    int *idx = malloc(sizeof(int) * (size_t)cap);
    double *w = malloc(sizeof(double) * (size_t)cap);
    osdm_status st = OSDM_OK;
    if (!stamp || !vn || !off || !idx || !w) st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    if (!st) {
        for (int v = 0; v < m->nv; ++v) stamp[v] = -1;
        vertex_normals(m, vn);
        off[0] = 0;
    }
    for (int i = 0; i < ncp && !st; ++i) {
        int sv[FIT_MAX_PTS], beta[3];
        double sw[FIT_MAX_PTS];
        const int t = home_of(m, n, &cn->key[i], beta), r0 = cn->stencil_offset[i], nr = cn->stencil_offset[i + 1] - r0;
        const double b = blend ? blend[i] : 1.0;
        const int cnt = fit_face[t] && b > 0 ? tangent_row(m, a, k, is_data, vn, cn, i, K, stamp, &cur, sv, sw) : 0;
        if (len + cnt + nr > cap) {
            cap = 2 * (len + cnt + nr);
            int *i2 = realloc(idx, sizeof(int) * (size_t)cap);
            if (i2) idx = i2;
            double *w2 = realloc(w, sizeof(double) * (size_t)cap);
            if (w2) w = w2;
            if (!i2 || !w2) {
                st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                break;
            }
        }
        if (cnt == 0) { /* the row stays */
            memcpy(idx + len, cn->stencil_index + r0, sizeof(int) * (size_t)nr);
            memcpy(w + len, cn->stencil_weight + r0, sizeof(double) * (size_t)nr);
            len += nr;
        } else {
            ++*nfitted;
            const int start = len;
            for (int q = 0; q < cnt; ++q) {
                idx[len] = sv[q];
                w[len++] = b < 1 ? b * sw[q] : sw[q];
            }
            for (int q = r0; q < r0 + nr && b < 1; ++q) { /* the row as it was, weighted 1 - b */
                int r = start;
                while (r < len && idx[r] != cn->stencil_index[q]) ++r;
                if (r == len) {
                    idx[len] = cn->stencil_index[q];
                    w[len++] = 0;
                }
                w[r] += (1 - b) * cn->stencil_weight[q];
            }
        }
        off[i + 1] = len;
    }
    free(stamp);
    free(vn);
    if (st) {
        free(off);
        free(idx);
        free(w);
        return st;
    }
    osdm_controlnet_set_stencils(cn, off, idx, w);
    return OSDM_OK;
}
