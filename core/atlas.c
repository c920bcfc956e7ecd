/* atlas.c: face frames, edge transitions and local development (see atlas.h). */
#include "atlas.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

#define ATLAS_PI 3.14159265358979323846

osdm_rigid2 osdm_rigid2_identity(void)
{
    osdm_rigid2 r = {1, 0, 0, 0};
    return r;
}

osdm_rigid2 osdm_rigid2_compose(const osdm_rigid2 *a, const osdm_rigid2 *b)
{
    osdm_rigid2 r;
    r.c = a->c * b->c - a->s * b->s;
    r.s = a->s * b->c + a->c * b->s;
    double t[2] = {b->tx, b->ty}, u[2];
    osdm_rigid2_apply(a, t, u);
    r.tx = u[0];
    r.ty = u[1];
    return r;
}

void osdm_atlas_free(osdm_atlas *a)
{
    if (!a) return;
    free(a->corner);
    free(a->to_face);
    free(a->in_domain);
    free(a->flipped);
    free(a->vertex_order);
    free(a->angle_sum);
    memset(a, 0, sizeof *a);
}

/* The translation between two frames that share the edge of half-edge h. */
static osdm_rigid2 translation_across(const osdm_atlas *a, int h, int g)
{
    /* In face(h), corner h%3 is origin(h); in face(g), corner (g%3 + 1) % 3 is the same vertex. */
    int t = h / 3, u = g / 3;
    const double *p = a->corner + 6 * t + 2 * (h % 3);
    const double *q = a->corner + 6 * u + 2 * ((g % 3 + 1) % 3);
    osdm_rigid2 r = {1, 0, p[0] - q[0], p[1] - q[1]};
    return r;
}

osdm_status osdm_atlas_from_holomorphic(const osdm_mesh *m, const osdm_holomorphic *h, osdm_atlas *out,
                                        osdm_error *err)
{
    memset(out, 0, sizeof *out);
    out->nf = m->nf;
    out->nv = m->nv;
    out->translation_only = 1;
    out->corner = calloc((size_t)6 * m->nf, sizeof *out->corner);
    out->to_face = calloc((size_t)3 * m->nf, sizeof *out->to_face);
    out->in_domain = calloc((size_t)m->nf, 1);
    out->flipped = malloc((size_t)m->nf + 1);
    out->vertex_order = calloc((size_t)m->nv, sizeof *out->vertex_order);
    out->angle_sum = calloc((size_t)m->nv, sizeof *out->angle_sum);
    if (!out->corner || !out->to_face || !out->in_domain || !out->flipped || !out->vertex_order || !out->angle_sum) {
        osdm_atlas_free(out);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    memcpy(out->flipped, h->face_flipped, (size_t)m->nf);
    for (int t = 0; t < m->nf; ++t) {
        if (!osdm_holomorphic_eligible(m, m->tri_comp[t])) continue;
        out->in_domain[t] = 1;
        double *c = out->corner + 6 * t;
        c[0] = c[1] = 0;
        for (int k = 0; k < 2; ++k) {
            int hh = 3 * t + k, e = m->he_edge[hh];
            double s = m->edge_he[e] == hh ? 1 : -1;
            c[2 * (k + 1)] = c[2 * k] + s * h->omega[2 * e];
            c[2 * (k + 1) + 1] = c[2 * k + 1] + s * h->omega[2 * e + 1];
        }
    }
    for (int hh = 0; hh < 3 * m->nf; ++hh) {
        int g = m->twin[hh];
        out->to_face[hh] = osdm_rigid2_identity();
        if (g >= 0 && out->in_domain[hh / 3]) out->to_face[hh] = translation_across(out, hh, g);
    }
    /* Angle sums of the frames: 2 pi (k + 1) at a zero of order k. */
    osdm_atlas_angle_sums(m, out);
    for (int v = 0; v < m->nv; ++v)
        out->vertex_order[v] = m->vert_he[v] >= 0 && out->in_domain[m->vert_he[v] / 3]
                                   ? (int)lround(out->angle_sum[v] / (2 * ATLAS_PI)) - 1
                                   : 0;
    return OSDM_OK;
}

/* Corner 2 of a triangle with corner 0 at the origin and corner 1 at (c, 0), from
 * b = |corner 2 - corner 0| and a = |corner 2 - corner 1|; returns 0 when the
 * strict triangle inequality fails (corner 2 then on the axis). */
static int lay_out_corner(double a, double b, double c, double *x, double *y)
{
    /* Kahan's Heron: p >= q >= r. */
    double p = a, q = b, r = c, t;
    if (p < q) { t = p; p = q; q = t; }
    if (q < r) { t = q; q = r; r = t; }
    if (p < q) { t = p; p = q; q = t; }
    double f = (p + (q + r)) * (r - (p - q)) * (r + (p - q)) * (p + (q - r));
    *x = (b * b + c * c - a * a) / (2 * c);
    if (!(r - (p - q) > 0) || !(f > 0)) {
        *y = 0;
        return 0;
    }
    *y = 0.5 * sqrt(f) / c; /* 2 area / c, area = sqrt(f) / 4 */
    return 1;
}

double osdm_atlas_corner_angle(const double *c, int k)
{
    const double *p = c + 2 * k, *q = c + 2 * ((k + 1) % 3), *r = c + 2 * ((k + 2) % 3);
    double ax = q[0] - p[0], ay = q[1] - p[1], bx = r[0] - p[0], by = r[1] - p[1];
    return atan2(ax * by - ay * bx, ax * bx + ay * by);
}

void osdm_atlas_angle_sums(const osdm_mesh *m, osdm_atlas *a)
{
    for (int v = 0; v < a->nv; ++v) a->angle_sum[v] = 0;
    for (int t = 0; t < m->nf; ++t) {
        if (!a->in_domain[t]) continue;
        for (int k = 0; k < 3; ++k) a->angle_sum[m->tri[3 * t + k]] += osdm_atlas_corner_angle(a->corner + 6 * t, k);
    }
}

osdm_rigid2 osdm_atlas_rigid_across(const osdm_atlas *a, int h, int g)
{
    int t = h / 3, u = g / 3;
    const double *p0 = a->corner + 6 * t + 2 * (h % 3), *p1 = a->corner + 6 * t + 2 * ((h % 3 + 1) % 3);
    const double *q0 = a->corner + 6 * u + 2 * ((g % 3 + 1) % 3), *q1 = a->corner + 6 * u + 2 * (g % 3);
    double px = p1[0] - p0[0], py = p1[1] - p0[1], qx = q1[0] - q0[0], qy = q1[1] - q0[1];
    /* (c + i s) = (p1 - p0) / (q1 - q0), normalised. */
    double c = px * qx + py * qy, s = py * qx - px * qy, n = hypot(c, s);
    osdm_rigid2 r = {1, 0, 0, 0};
    if (n > 0) {
        r.c = c / n;
        r.s = s / n;
    }
    double qm[2] = {0.5 * (q0[0] + q1[0]), 0.5 * (q0[1] + q1[1])}, rq[2];
    osdm_rigid2_rotate(&r, qm, rq);
    r.tx = 0.5 * (p0[0] + p1[0]) - rq[0];
    r.ty = 0.5 * (p0[1] + p1[1]) - rq[1];
    return r;
}

osdm_status osdm_atlas_from_metric(const osdm_mesh *m, const double *edge_length, const unsigned char *in_domain,
                                   const int *vertex_order, osdm_atlas *out, osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "atlas: no output");
    memset(out, 0, sizeof *out);
    if (!m || !edge_length) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "atlas: no mesh or no edge lengths");
    for (int t = 0; t < m->nf; ++t) {
        if (in_domain && !in_domain[t]) continue;
        for (int k = 0; k < 3; ++k) {
            double l = edge_length[m->he_edge[3 * t + k]];
            if (!(l > 0) || !isfinite(l))
                return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "atlas: edge %d of face %d has length %g",
                                 m->he_edge[3 * t + k], t, l);
        }
    }
    out->nf = m->nf;
    out->nv = m->nv;
    out->translation_only = 0;
    out->corner = calloc((size_t)6 * m->nf, sizeof *out->corner);
    out->to_face = calloc((size_t)3 * m->nf, sizeof *out->to_face);
    out->in_domain = calloc((size_t)m->nf, 1);
    out->flipped = calloc((size_t)m->nf + 1, 1);
    out->vertex_order = calloc((size_t)m->nv, sizeof *out->vertex_order);
    out->angle_sum = calloc((size_t)m->nv, sizeof *out->angle_sum);
    unsigned char *boundary = calloc((size_t)m->nv + 1, 1);
    if (!out->corner || !out->to_face || !out->in_domain || !out->flipped || !out->vertex_order || !out->angle_sum ||
        !boundary) {
        free(boundary);
        osdm_atlas_free(out);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    for (int t = 0; t < m->nf; ++t) {
        if (in_domain && !in_domain[t]) continue;
        out->in_domain[t] = 1;
        double c = edge_length[m->he_edge[3 * t]], a = edge_length[m->he_edge[3 * t + 1]],
               b = edge_length[m->he_edge[3 * t + 2]];
        double *q = out->corner + 6 * t;
        q[0] = q[1] = 0;
        q[2] = c;
        q[3] = 0;
        if (!lay_out_corner(a, b, c, &q[4], &q[5])) out->flipped[t] = 1;
    }
    for (int hh = 0; hh < 3 * m->nf; ++hh) {
        int g = m->twin[hh];
        out->to_face[hh] = osdm_rigid2_identity();
        if (!out->in_domain[hh / 3]) continue;
        if (g >= 0 && out->in_domain[g / 3]) {
            out->to_face[hh] = osdm_atlas_rigid_across(out, hh, g);
        } else {
            boundary[m->tri[hh]] = 1;
            boundary[m->tri[osdm_he_next(hh)]] = 1;
        }
    }
    osdm_atlas_angle_sums(m, out);
    for (int v = 0; v < m->nv; ++v) {
        if (vertex_order)
            out->vertex_order[v] = vertex_order[v];
        else if (m->vert_he[v] >= 0 && !boundary[v] && out->angle_sum[v] > 0)
            out->vertex_order[v] = (int)lround(out->angle_sum[v] / (2 * ATLAS_PI)) - 1;
    }
    free(boundary);
    return OSDM_OK;
}

int osdm_atlas_face_ring(const osdm_mesh *m, int face, int *faces, int cap)
{
    int n = 0;
    if (cap > 0) faces[0] = face;
    n = 1;
    for (int k = 0; k < 3; ++k) {
        int v = m->tri[3 * face + k], h0 = m->vert_he[v], h = h0;
        do {
            int t = h / 3, dup = 0;
            for (int i = 0; i < n && i < cap; ++i)
                if (faces[i] == t) { dup = 1; break; }
            if (!dup) {
                if (n < cap) faces[n] = t;
                ++n;
            }
            h = osdm_he_rotate_ccw(m, h);
        } while (h >= 0 && h != h0);
    }
    return n;
}

osdm_status osdm_atlas_develop(const osdm_mesh *m, const osdm_atlas *a, int face, const int *faces, int nfaces,
                               osdm_rigid2 *maps, osdm_error *err)
{
    enum { MAXQ = 256 };
    if (nfaces > MAXQ) return osdm_fail(err, OSDM_ERR_LIMIT, "development of %d faces (more than %d)", nfaces, MAXQ);
    unsigned char done[MAXQ] = {0};
    int queue[MAXQ], head = 0, tail = 0, start = -1;
    for (int i = 0; i < nfaces; ++i)
        if (faces[i] == face) start = i;
    if (start < 0) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "face %d is not in its own development", face);
    maps[start] = osdm_rigid2_identity();
    done[start] = 1;
    queue[tail++] = start;
    while (head < tail) {
        int i = queue[head++], t = faces[i];
        for (int k = 0; k < 3; ++k) {
            int hh = 3 * t + k, g = m->twin[hh];
            if (g < 0) continue;
            int u = g / 3;
            for (int j = 0; j < nfaces; ++j) {
                if (faces[j] != u || done[j]) continue;
                /* frame(u) -> frame(t) -> frame(face) */
                maps[j] = osdm_rigid2_compose(&maps[i], &a->to_face[hh]);
                done[j] = 1;
                queue[tail++] = j;
            }
        }
    }
    if (tail != nfaces)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "faces around face %d are not connected through edges", face);
    return OSDM_OK;
}
