/* controlnet.c: reduced control-point keys and Greville stencils from base
 * vertices (see controlnet.h). */
#include "controlnet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dms.h"
#include "error.h"

#define CN_MAX_RING 256

void osdm_controlnet_free(osdm_controlnet *cn)
{
    if (!cn) return;
    free(cn->vert_cp);
    free(cn->edge_cp);
    free(cn->face_cp);
    free(cn->key);
    free(cn->stencil_offset);
    free(cn->stencil_index);
    free(cn->stencil_weight);
    free(cn->greville_face);
    memset(cn, 0, sizeof *cn);
}

void osdm_controlnet_set_stencils(osdm_controlnet *cn, int *off, int *idx, double *w)
{
    free(cn->stencil_offset);
    free(cn->stencil_index);
    free(cn->stencil_weight);
    cn->stencil_offset = off;
    cn->stencil_index = idx;
    cn->stencil_weight = w;
}

/* Position of beta among the betas of degree n with all entries >= 1, in the DMS order; -1 otherwise. */
static int interior_slot(int n, const int beta[3])
{
    if (beta[0] < 1 || beta[1] < 1 || beta[2] < 1) return -1;
    int slot = 0, nc = osdm_dms_num_coefs(n);
    for (int i = 0; i < nc; ++i) {
        int b[3];
        osdm_dms_beta_from_index(n, i, b);
        if (b[0] < 1 || b[1] < 1 || b[2] < 1) continue;
        if (b[0] == beta[0] && b[1] == beta[1] && b[2] == beta[2]) return slot;
        ++slot;
    }
    return -1;
}

/* The edge of face t between corners a and b, and the multiplicity of the edge key. */
static void edge_of(const osdm_mesh *m, int t, int a, int b, const int beta[3], int *edge, int *mult)
{
    int h = (b == (a + 1) % 3) ? 3 * t + a : 3 * t + b;
    int e = m->he_edge[h];
    int origin_corner = h % 3; /* corner of t at origin(h) */
    if (m->edge_he[e] != h) origin_corner = (h % 3 + 1) % 3;
    *edge = e;
    *mult = beta[origin_corner];
}

int osdm_controlnet_index(const osdm_controlnet *cn, const osdm_mesh *m, int t, const int beta[3])
{
    const int n = cn->degree;
    int nz = 0, c0 = -1, c1 = -1;
    for (int c = 0; c < 3; ++c)
        if (beta[c] > 0) {
            if (nz == 0) c0 = c;
            else c1 = c;
            ++nz;
        }
    if (nz == 1) return cn->vert_cp[m->tri[3 * t + c0]];
    if (nz == 2) {
        int e, mult;
        edge_of(m, t, c0, c1, beta, &e, &mult);
        return cn->edge_cp[e] < 0 ? -1 : cn->edge_cp[e] + mult - 1;
    }
    return cn->face_cp[t] < 0 ? -1 : cn->face_cp[t] + interior_slot(n, beta);
}

size_t osdm_controlnet_bytes(const osdm_controlnet *cn, const osdm_mesh *m)
{
    size_t nnz = cn->ncp ? (size_t)cn->stencil_offset[cn->ncp] : 0;
    return (size_t)m->nv * sizeof(int) + (size_t)m->ne * sizeof(int) + (size_t)m->nf * sizeof(int) +
           (size_t)cn->ncp * (sizeof(osdm_cp_key) + 2 * sizeof(int)) + nnz * (sizeof(int) + sizeof(double));
}

static double cross2(const double a[2], const double b[2], const double c[2])
{
    /* (a - c) x (b - c) */
    return (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
}

/* Barycentric coordinates of x in triangle p0 p1 p2 from cross products of differences to x. */
static void barycentric(const double *p0, const double *p1, const double *p2, const double x[2], double l[3])
{
    double a0 = cross2(p1, p2, x), a1 = cross2(p2, p0, x), a2 = cross2(p0, p1, x);
    double s = a0 + a1 + a2;
    l[0] = a0 / s;
    l[1] = a1 / s;
    l[2] = a2 / s;
}

osdm_status osdm_controlnet_create(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                                   osdm_controlnet *out, osdm_error *err)
{
    memset(out, 0, sizeof *out);
    const int n = k->degree, nc = osdm_dms_num_coefs(n);
    const int per_face = (n - 1) * (n - 2) / 2;
    out->degree = n;
    out->vert_cp = malloc(sizeof(int) * (size_t)(m->nv > 0 ? m->nv : 1));
    out->edge_cp = malloc(sizeof(int) * (size_t)(m->ne > 0 ? m->ne : 1));
    out->face_cp = malloc(sizeof(int) * (size_t)(m->nf > 0 ? m->nf : 1));
    if (!out->vert_cp || !out->edge_cp || !out->face_cp) goto oom;
    int ncp = 0;
    for (int v = 0; v < m->nv; ++v) {
        int h = m->vert_he[v];
        out->vert_cp[v] = h >= 0 && a->in_domain[h / 3] ? ncp++ : -1;
    }
    out->nvert = ncp;
    for (int e = 0; e < m->ne; ++e) {
        out->edge_cp[e] = a->in_domain[m->edge_he[e] / 3] && n >= 2 ? ncp : -1;
        if (out->edge_cp[e] >= 0) ncp += n - 1;
    }
    out->nedge = ncp - out->nvert;
    for (int t = 0; t < m->nf; ++t) {
        out->face_cp[t] = a->in_domain[t] && per_face > 0 ? ncp : -1;
        if (out->face_cp[t] >= 0) ncp += per_face;
    }
    out->nface = ncp - out->nvert - out->nedge;
    out->ncp = ncp;
    out->key = malloc(sizeof *out->key * (size_t)(ncp > 0 ? ncp : 1));
    out->stencil_offset = malloc(sizeof(int) * (size_t)(ncp + 1));
    out->stencil_index = malloc(sizeof(int) * 3 * (size_t)(ncp > 0 ? ncp : 1));
    out->stencil_weight = malloc(sizeof(double) * 3 * (size_t)(ncp > 0 ? ncp : 1));
    out->greville_face = malloc(sizeof(int) * (size_t)(ncp > 0 ? ncp : 1));
    if (!out->key || !out->stencil_offset || !out->stencil_index || !out->stencil_weight || !out->greville_face)
        goto oom;
    for (int i = 0; i <= ncp; ++i) out->stencil_offset[i] = 3 * i;
    for (int i = 0; i < ncp; ++i) out->greville_face[i] = -1;

    /* Keys and Greville sites, grouped by home face so that each home face's ring is developed once. */
    int ring[CN_MAX_RING];
    osdm_rigid2 maps[CN_MAX_RING];
    const osdm_rigid2 id = osdm_rigid2_identity();
    for (int t = 0; t < m->nf; ++t) {
        if (!a->in_domain[t]) continue;
        /* keys homed at t */
        int homed[64 * 3], nh = 0; /* (cp, beta index) pairs, at most nc of them */
        int bidx[64 * 3];
        for (int i = 0; i < nc; ++i) {
            int beta[3];
            osdm_dms_beta_from_index(n, i, beta);
            int nz = (beta[0] > 0) + (beta[1] > 0) + (beta[2] > 0);
            int home = 0, cp = osdm_controlnet_index(out, m, t, beta);
            osdm_cp_key key = {nz - 1, -1, {0, 0, 0}};
            if (nz == 1) {
                int c = beta[0] ? 0 : (beta[1] ? 1 : 2), v = m->tri[3 * t + c];
                home = m->vert_he[v] == 3 * t + c;
                key.id = v;
            } else if (nz == 2) {
                int c0 = beta[0] ? 0 : 1, c1 = beta[2] ? 2 : 1, e, mult;
                edge_of(m, t, c0, c1, beta, &e, &mult);
                home = m->edge_he[e] / 3 == t;
                key.id = e;
                key.beta[0] = mult;
            } else {
                home = 1;
                key.id = t;
                memcpy(key.beta, beta, sizeof beta);
            }
            if (!home) continue;
            out->key[cp] = key;
            homed[nh] = cp;
            bidx[nh] = i;
            ++nh;
        }
        if (nh == 0) continue;
        int nr = osdm_atlas_face_ring(m, t, ring, CN_MAX_RING);
        if (nr > CN_MAX_RING) {
            osdm_controlnet_free(out);
            return osdm_fail(err, OSDM_ERR_LIMIT, "control net: face %d has %d faces around it (more than %d)", t, nr,
                             CN_MAX_RING);
        }
        osdm_status st = osdm_atlas_develop(m, a, t, ring, nr, maps, err);
        if (st) {
            osdm_controlnet_free(out);
            return st;
        }
        double cloud[3][2 * (OSDM_DMS_MAX_DEGREE + 1)];
        for (int c = 0; c < 3; ++c) osdm_knots_of_vertex(m, a, k, 3 * t + c, &id, cloud[c]);
        for (int s = 0; s < nh; ++s) {
            int beta[3];
            osdm_dms_beta_from_index(n, bidx[s], beta);
            double x[2] = {0, 0};
            for (int c = 0; c < 3; ++c)
                for (int j = 0; j < beta[c]; ++j) {
                    x[0] += cloud[c][2 * j];
                    x[1] += cloud[c][2 * j + 1];
                }
            x[0] /= n;
            x[1] /= n;
            int best = -1;
            double best_min = -INFINITY, best_l[3] = {0, 0, 0};
            for (int r = 0; r < nr; ++r) {
                int f = ring[r];
                double p[3][2];
                for (int c = 0; c < 3; ++c) osdm_rigid2_apply(&maps[r], a->corner + 6 * f + 2 * c, p[c]);
                double l[3];
                barycentric(p[0], p[1], p[2], x, l);
                double mn = fmin(l[0], fmin(l[1], l[2]));
                if (mn > best_min) {
                    best_min = mn;
                    best = f;
                    memcpy(best_l, l, sizeof l);
                }
            }
            int cp = homed[s];
            out->greville_face[cp] = best;
            for (int c = 0; c < 3; ++c) {
                out->stencil_index[3 * cp + c] = m->tri[3 * best + c];
                out->stencil_weight[3 * cp + c] = best_l[c];
            }
        }
    }
    for (int i = 0; i < ncp; ++i)
        if (out->greville_face[i] < 0) {
            osdm_controlnet_free(out);
            return osdm_fail(err, OSDM_ERR_NUMERICAL, "control net: control point %d has no Greville site", i);
        }
    return OSDM_OK;
oom:
    osdm_controlnet_free(out);
    return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
}
