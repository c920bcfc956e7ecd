/* phantom.c: the phantom strip beyond a mesh boundary: domain mesh, extended
 * atlas and the phantom vertices' stencils (see phantom.h). */
#include "phantom.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

#define PH_PI 3.14159265358979323846
#define PH_MIN_QUALITY 0.02 /* 4 sqrt(3) area / sum of squared edges of a phantom triangle */

void osdm_phantom_free(osdm_phantom *p)
{
    if (!p) return;
    osdm_mesh_destroy(p->dm);
    osdm_atlas_free(&p->at);
    free(p->st_off);
    free(p->st_idx);
    free(p->st_w);
    memset(p, 0, sizeof *p);
}

static double tri_quality(const double *a, const double *b, const double *c)
{
    double ar = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    double s = 0;
    const double *p[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
        double dx = p[(k + 1) % 3][0] - p[k][0], dy = p[(k + 1) % 3][1] - p[k][1];
        s += dx * dx + dy * dy;
    }
    return s > 0 ? 4 * sqrt(3.0) * ar / s : 0;
}

/* Barycentric coordinates of x in the triangle (p0, p1, p2) (any point of the plane). */
static void barycentric(const double *p0, const double *p1, const double *p2, const double *x, double l[3])
{
    double d = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
    l[1] = ((x[0] - p0[0]) * (p2[1] - p0[1]) - (x[1] - p0[1]) * (p2[0] - p0[0])) / d;
    l[2] = ((p1[0] - p0[0]) * (x[1] - p0[1]) - (p1[1] - p0[1]) * (x[0] - p0[0])) / d;
    l[0] = 1 - l[1] - l[2];
}

/* Boundary half-edge h (a -> b, face on its left): the phantom point of a (at_origin)
 * or of b in face(h)'s frame, at distance len along the bisector of the exterior angle phi. */
static void phantom_point(const osdm_atlas *a, int h, int at_origin, double len, double phi, double out[2])
{
    const double *c = a->corner + 6 * (h / 3);
    const double *A = c + 2 * (h % 3), *B = c + 2 * ((h % 3 + 1) % 3);
    double ex = B[0] - A[0], ey = B[1] - A[1], L = hypot(ex, ey);
    ex /= L;
    ey /= L;
    double nx = ey, ny = -ex; /* outward: right of a -> b */
    double cs = cos(0.5 * phi), sn = sin(0.5 * phi);
    const double *P = at_origin ? A : B;
    double sx = at_origin ? ex : -ex, sy = at_origin ? ey : -ey;
    out[0] = P[0] + len * (cs * sx + sn * nx);
    out[1] = P[1] + len * (cs * sy + sn * ny);
}

static double he_len(const osdm_atlas *a, int h)
{
    const double *c = a->corner + 6 * (h / 3);
    const double *A = c + 2 * (h % 3), *B = c + 2 * ((h % 3 + 1) % 3);
    return hypot(B[0] - A[0], B[1] - A[1]);
}

osdm_status osdm_phantom_extend(const osdm_mesh *m, const osdm_atlas *a, osdm_phantom *out, osdm_error *err)
{
    memset(out, 0, sizeof *out);
    out->nv_in = m->nv;
    out->nf_in = m->nf;
    int nb = 0; /* boundary half-edges of loops in the domain */
    for (int l = 0; l < m->nloops; ++l)
        if (a->in_domain[m->loop_he[m->loop_offset[l]] / 3]) nb += m->loop_offset[l + 1] - m->loop_offset[l];
    if (nb == 0) return OSDM_OK;

    const int nv_max = m->nv + nb, nf_max = m->nf + 2 * nb;
    int *pv = malloc(sizeof(int) * (size_t)m->nv);          /* phantom of boundary vertex, -1 none */
    int *in_he = malloc(sizeof(int) * (size_t)m->nv);       /* boundary half-edge ending at v */
    double *phi = malloc(sizeof(double) * (size_t)m->nv), *hlen = malloc(sizeof(double) * (size_t)m->nv);
    int *tri = malloc(sizeof(int) * 3 * (size_t)nf_max);
    double *corner = malloc(sizeof(double) * 6 * (size_t)nf_max);
    double *pos = m->pos ? malloc(sizeof(double) * 3 * (size_t)nv_max) : NULL;
    out->st_off = malloc(sizeof(int) * (size_t)(nb + 1));
    out->st_idx = malloc(sizeof(int) * 6 * (size_t)nb);
    out->st_w = malloc(sizeof(double) * 6 * (size_t)nb);
    osdm_status st = OSDM_OK;
    if (!pv || !in_he || !phi || !hlen || !tri || !corner || (m->pos && !pos) || !out->st_off || !out->st_idx || !out->st_w) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int v = 0; v < m->nv; ++v) pv[v] = in_he[v] = -1;
    memcpy(tri, m->tri, sizeof(int) * 3 * (size_t)m->nf);
    memcpy(corner, a->corner, sizeof(double) * 6 * (size_t)m->nf);
    if (pos) memcpy(pos, m->pos, sizeof(double) * 3 * (size_t)m->nv);

    /* exterior angles, and phantom distances: the mean of the two boundary edges' lengths, at most
     * half the distance to where the bisectors of the edge's two ends cross (convex quads) */
    for (int l = 0; l < m->nloops; ++l) {
        const int b0 = m->loop_offset[l], b1 = m->loop_offset[l + 1];
        if (!a->in_domain[m->loop_he[b0] / 3]) continue;
        for (int i = b0; i < b1; ++i) {
            const int h = m->loop_he[i], g = m->loop_he[i > b0 ? i - 1 : b1 - 1], v = osdm_he_origin(m, h);
            phi[v] = 2 * PH_PI - a->angle_sum[v];
            hlen[v] = 0.5 * (he_len(a, g) + he_len(a, h));
        }
        for (int i = b0; i < b1; ++i) {
            const int h = m->loop_he[i], va = osdm_he_origin(m, h), vb = osdm_he_dest(m, h);
            const double al = 0.5 * phi[va], be = 0.5 * phi[vb], L = he_len(a, h);
            if (al > 0 && be > 0 && al + be < PH_PI) {
                hlen[va] = fmin(hlen[va], 0.5 * L * sin(be) / sin(al + be));
                hlen[vb] = fmin(hlen[vb], 0.5 * L * sin(al) / sin(al + be));
            }
        }
    }
    /* phantom vertices: one per boundary vertex with a wide enough exterior angle */
    int nv = m->nv, nf = m->nf, ns = 0;
    out->st_off[0] = 0;
    for (int l = 0; l < m->nloops; ++l) {
        const int b0 = m->loop_offset[l], b1 = m->loop_offset[l + 1];
        if (!a->in_domain[m->loop_he[b0] / 3]) continue;
        for (int i = b0; i < b1; ++i) in_he[osdm_he_dest(m, m->loop_he[i])] = m->loop_he[i];
        for (int i = b0; i < b1; ++i) {
            const int h = m->loop_he[i], v = osdm_he_origin(m, h), g = in_he[v]; /* g ends at v, h leaves it */
            if (!(phi[v] >= OSDM_PHANTOM_MIN_ANGLE) || g < 0) {
                ++out->weak_vertices;
                continue;
            }
            const double len = hlen[v];
            /* p_v in the frames of both boundary faces at v; its stencil averages their barycentrics */
            double x2[2], x1[2], l2[3], l1[3];
            const double *c2 = a->corner + 6 * (h / 3), *c1 = a->corner + 6 * (g / 3);
            phantom_point(a, h, 1, len, phi[v], x2);
            phantom_point(a, g, 0, len, phi[v], x1);
            barycentric(c2, c2 + 2, c2 + 4, x2, l2);
            barycentric(c1, c1 + 2, c1 + 4, x1, l1);
            const int k0 = out->st_off[ns];
            for (int k = 0; k < 3; ++k) {
                out->st_idx[k0 + k] = m->tri[3 * (h / 3) + k];
                out->st_w[k0 + k] = 0.5 * l2[k];
                out->st_idx[k0 + 3 + k] = m->tri[3 * (g / 3) + k];
                out->st_w[k0 + 3 + k] = 0.5 * l1[k];
            }
            out->st_off[ns + 1] = k0 + 6;
            if (pos)
                for (int c = 0; c < 3; ++c) {
                    double s = 0;
                    for (int k = k0; k < k0 + 6; ++k) s += out->st_w[k] * m->pos[3 * out->st_idx[k] + c];
                    pos[3 * nv + c] = s;
                }
            pv[v] = nv++;
            ++ns;
        }
        /* quads: boundary edge a -> b as (b, a, p_a) + (b, p_a, p_b) or (b, a, p_b) + (a, p_a, p_b) */
        for (int i = b0; i < b1; ++i) {
            const int h = m->loop_he[i], va = osdm_he_origin(m, h), vb = osdm_he_dest(m, h);
            if (pv[va] < 0 || pv[vb] < 0) continue;
            const double la = hlen[va], lb = hlen[vb];
            const double *c = a->corner + 6 * (h / 3);
            const double *A = c + 2 * (h % 3), *B = c + 2 * ((h % 3 + 1) % 3);
            double PA[2], PB[2];
            phantom_point(a, h, 1, la, phi[va], PA);
            phantom_point(a, h, 0, lb, phi[vb], PB);
            double q1 = fmin(tri_quality(B, A, PA), tri_quality(B, PA, PB));
            double q2 = fmin(tri_quality(B, A, PB), tri_quality(A, PA, PB));
            if (!(fmax(q1, q2) >= PH_MIN_QUALITY)) continue;
            const int first = q1 >= q2;
            const int t0[3] = {vb, va, first ? pv[va] : pv[vb]};
            const int t1[3] = {first ? vb : va, pv[va], pv[vb]};
            const double *p0[3] = {B, A, first ? PA : PB};
            const double *p1[3] = {first ? B : A, PA, PB};
            for (int k = 0; k < 3; ++k) {
                tri[3 * nf + k] = t0[k];
                tri[3 * (nf + 1) + k] = t1[k];
                corner[6 * nf + 2 * k] = p0[k][0];
                corner[6 * nf + 2 * k + 1] = p0[k][1];
                corner[6 * (nf + 1) + 2 * k] = p1[k][0];
                corner[6 * (nf + 1) + 2 * k + 1] = p1[k][1];
            }
            nf += 2;
        }
    }
    out->nphantom_vertices = nv - m->nv;
    out->nphantom_faces = nf - m->nf;
    if (nf == m->nf) goto done; /* nothing to extend */

    osdm_mesh_desc d = {nv, pos, nf, NULL, tri};
    if ((st = osdm_mesh_create(&d, &out->dm, err))) goto done;
    if (out->dm->nf != nf || out->dm->nreoriented != 0 || memcmp(out->dm->tri, tri, sizeof(int) * 3 * (size_t)nf)) {
        st = osdm_fail(err, OSDM_ERR_NUMERICAL, "phantom strip: the domain mesh does not keep the input's triangles");
        goto done;
    }
    /* the extended atlas */
    osdm_atlas *x = &out->at;
    const osdm_mesh *dm = out->dm;
    x->nf = nf;
    x->nv = nv;
    x->translation_only = 0;
    x->corner = corner;
    corner = NULL;
    x->to_face = malloc(sizeof *x->to_face * 3 * (size_t)nf);
    x->in_domain = malloc((size_t)nf);
    x->flipped = calloc((size_t)nf + 1, 1);
    x->vertex_order = calloc((size_t)nv, sizeof *x->vertex_order);
    x->angle_sum = calloc((size_t)nv, sizeof *x->angle_sum);
    if (!x->to_face || !x->in_domain || !x->flipped || !x->vertex_order || !x->angle_sum) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    memcpy(x->in_domain, a->in_domain, (size_t)m->nf);
    memset(x->in_domain + m->nf, 1, (size_t)(nf - m->nf));
    memcpy(x->flipped, a->flipped, (size_t)m->nf);
    memcpy(x->vertex_order, a->vertex_order, sizeof(int) * (size_t)m->nv);
    for (int h = 0; h < 3 * nf; ++h) {
        const int g = dm->twin[h];
        if (h < 3 * m->nf && m->twin[h] >= 0) x->to_face[h] = a->to_face[h];
        else if (g >= 0 && x->in_domain[h / 3] && x->in_domain[g / 3]) x->to_face[h] = osdm_atlas_rigid_across(x, h, g);
        else x->to_face[h] = osdm_rigid2_identity();
    }
    osdm_atlas_angle_sums(dm, x);
done:
    free(pv);
    free(in_he);
    free(phi);
    free(hlen);
    free(tri);
    free(corner);
    free(pos);
    if (st || !out->dm) {
        int keep_weak = out->weak_vertices;
        osdm_phantom_free(out);
        out->nv_in = m->nv;
        out->nf_in = m->nf;
        out->weak_vertices = keep_weak;
    }
    return st;
}
