/* knots.c: knot clouds per vertex and their validity (see knots.h). */
#include "knots.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dms.h"
#include "error.h"

#define KNOTS_PI 3.14159265358979323846

void osdm_knots_free(osdm_knots *k)
{
    if (!k) return;
    free(k->rho);
    free(k->offset);
    free(k->rot);
    memset(k, 0, sizeof *k);
}

/* Height of p over the line through a and b. */
static double point_line_distance(const double p[2], const double a[2], const double b[2])
{
    double dx = b[0] - a[0], dy = b[1] - a[1], px = p[0] - a[0], py = p[1] - a[1];
    double l = sqrt(dx * dx + dy * dy);
    return l > 0 ? fabs(dx * py - dy * px) / l : 0;
}

/* Cloud of v: n knots on the circle of radius rho_v at angle steps 2 pi / n (n odd)
 * or 2 pi / (n + 1) (n even), starting at angle phi. */
static void set_cloud(osdm_knots *k, int v, double phi)
{
    const int n = k->degree, slots = n % 2 ? n : n + 1; /* no two knots opposite: v would lie between them */
    for (int j = 1; j <= n; ++j) {
        double th = phi + 2 * KNOTS_PI * (j - 1) / slots;
        k->offset[2 * (v * n + j - 1)] = k->rho[v] * cos(th);
        k->offset[2 * (v * n + j - 1) + 1] = k->rho[v] * sin(th);
    }
}

/* Smallest height of the triangles formed by three knots of a face's clouds, at
 * least one of them a knot t_{v,j>0} of the cloud in slot `own`, relative to rho
 * of that cloud. Thin knot triangles make thin polynomial pieces and large
 * derivatives, so the clouds' rotations maximise this. */
static double face_thinness(const double *kn, int n, int own, double rho)
{
    const int nk = 3 * (n + 1);
    double best = INFINITY;
    for (int i = 0; i < nk; ++i)
        for (int j = i + 1; j < nk; ++j)
            for (int l = j + 1; l < nk; ++l) {
                int touches = 0;
                const int idx[3] = {i, j, l};
                for (int q = 0; q < 3; ++q)
                    if (idx[q] / (n + 1) == own && idx[q] % (n + 1) != 0) touches = 1;
                if (!touches) continue;
                const double *p = kn + 2 * i, *q = kn + 2 * j, *r = kn + 2 * l;
                double ax = q[0] - p[0], ay = q[1] - p[1], bx = r[0] - p[0], by = r[1] - p[1];
                double cx = r[0] - q[0], cy = r[1] - q[1];
                double a2 = fabs(ax * by - ay * bx);
                double lmax = sqrt(fmax(ax * ax + ay * ay, fmax(bx * bx + by * by, cx * cx + cy * cy)));
                double h = lmax > 0 ? a2 / lmax : 0;
                if (h < best) best = h;
            }
    return best / rho;
}

void osdm_knots_of_vertex(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k, int h,
                          const osdm_rigid2 *to_target, double *out)
{
    const int n = k->degree, v = m->tri[h], t = h / 3;
    const double *p = a->corner + 6 * t + 2 * (h % 3);
    const double c = k->rot[2 * h], s = k->rot[2 * h + 1];
    double q[2];
    osdm_rigid2_apply(to_target, p, q);
    out[0] = q[0];
    out[1] = q[1];
    for (int j = 1; j <= n; ++j) {
        const double *o = k->offset + 2 * (v * n + j - 1);
        double local[2] = {p[0] + c * o[0] - s * o[1], p[1] + s * o[0] + c * o[1]};
        osdm_rigid2_apply(to_target, local, q);
        out[2 * j] = q[0];
        out[2 * j + 1] = q[1];
    }
}

/* Two greedy sweeps over the vertices: each cloud takes the rotation (of 16 in
 * [0, 2 pi / n)) that maximises the thinnest knot triangle over the faces of its star. */
static osdm_status spread_clouds(const osdm_mesh *m, const osdm_atlas *a, osdm_knots *k, osdm_error *err)
{
    (void)err;
    const int n = k->degree, ncand = 16;
    osdm_rigid2 id = osdm_rigid2_identity();
    double kn[6 * (OSDM_DMS_MAX_DEGREE + 1)];
    for (int sweep = 0; sweep < 2; ++sweep)
        for (int v = 0; v < m->nv; ++v) {
            int h0 = m->vert_he[v];
            if (h0 < 0 || !a->in_domain[h0 / 3] || !(k->rho[v] > 0)) continue;
            double best_score = -1, best_phi = 0;
            for (int c = 0; c < ncand; ++c) {
                double phi = 2 * KNOTS_PI * c / (ncand * (n % 2 ? n : n + 1));
                set_cloud(k, v, phi);
                double score = INFINITY;
                int h = h0;
                do {
                    int t = h / 3, own = h % 3;
                    for (int q = 0; q < 3; ++q) osdm_knots_of_vertex(m, a, k, 3 * t + q, &id, kn + 2 * (n + 1) * q);
                    double sc = face_thinness(kn, n, own, k->rho[v]);
                    if (sc < score) score = sc;
                    h = osdm_he_rotate_ccw(m, h);
                } while (h >= 0 && h != h0);
                if (score > best_score) {
                    best_score = score;
                    best_phi = phi;
                }
            }
            set_cloud(k, v, best_phi);
        }
    return OSDM_OK;
}

osdm_status osdm_knots_create(const osdm_mesh *m, const osdm_atlas *a, int degree, double fraction,
                              const double *vertex_fraction, osdm_knots *out, osdm_error *err)
{
    memset(out, 0, sizeof *out);
    if (degree < 1 || degree > OSDM_DMS_MAX_DEGREE)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "degree %d outside [1, %d]", degree, OSDM_DMS_MAX_DEGREE);
    if (!(fraction > 0)) fraction = OSDM_KNOTS_DEFAULT_FRACTION;
    if (!(fraction < 0.5)) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "knot radius fraction %g not below 0.5", fraction);
    const int n = degree;
    out->degree = n;
    out->nv = m->nv;
    out->rho = calloc((size_t)m->nv, sizeof *out->rho);
    out->offset = calloc((size_t)2 * n * m->nv, sizeof *out->offset);
    out->rot = calloc((size_t)6 * m->nf, sizeof *out->rot);
    if (!out->rho || !out->offset || !out->rot) {
        osdm_knots_free(out);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    /* Rotations from each vertex's reference frame (face of vert_he) around its star. */
    for (int v = 0; v < m->nv; ++v) {
        int h0 = m->vert_he[v];
        if (h0 < 0 || !a->in_domain[h0 / 3]) continue;
        double c = 1, s = 0;
        int h = h0;
        do {
            out->rot[2 * h] = c;
            out->rot[2 * h + 1] = s;
            /* next = rotate_ccw(h) = twin(prev(h)): frame(next face) -> frame(this face) is to_face[prev(h)]. */
            int hp = osdm_he_prev(h), g = m->twin[hp];
            if (g < 0) break;
            const osdm_rigid2 *r = &a->to_face[g]; /* frame(face(h)) -> frame(face(g)) */
            double c2 = r->c * c - r->s * s, s2 = r->s * c + r->c * s;
            c = c2;
            s = s2;
            h = g;
        } while (h != h0);
    }
    /* Radii: the smallest height of v over an opposite edge of its star (the line,
     * not the segment: faces next to a zero of the form are slivers in the atlas,
     * and only the height keeps the Delta triangles of such faces valid). */
    for (int t = 0; t < m->nf; ++t) {
        if (!a->in_domain[t]) continue;
        const double *c = a->corner + 6 * t;
        for (int k = 0; k < 3; ++k) {
            int v = m->tri[3 * t + k];
            double d = point_line_distance(c + 2 * k, c + 2 * ((k + 1) % 3), c + 2 * ((k + 2) % 3));
            if (out->rho[v] == 0 || d < out->rho[v]) out->rho[v] = d;
        }
    }
    for (int v = 0; v < m->nv; ++v) {
        double f = vertex_fraction && vertex_fraction[v] > 0 ? vertex_fraction[v] : fraction;
        out->rho[v] *= f;
        set_cloud(out, v, 2 * KNOTS_PI * fmod(0.7548776662466927 * (double)(v + 1), 1.0));
    }
    if (n >= 2) {
        osdm_status st = spread_clouds(m, a, out, err);
        if (st) {
            osdm_knots_free(out);
            return st;
        }
    }
    /* Validity of every face's Delta triangles. */
    out->min_margin = INFINITY;
    out->min_face = -1;
    osdm_rigid2 id = osdm_rigid2_identity();
    for (int t = 0; t < m->nf; ++t) {
        if (!a->in_domain[t]) continue;
        double verts[6], knots[6 * OSDM_DMS_MAX_DEGREE], cloud[2 * (OSDM_DMS_MAX_DEGREE + 1)];
        int faces[3] = {0, 1, 2};
        for (int k = 0; k < 3; ++k) {
            osdm_knots_of_vertex(m, a, out, 3 * t + k, &id, cloud);
            verts[2 * k] = cloud[0];
            verts[2 * k + 1] = cloud[1];
            memcpy(knots + 2 * n * k, cloud + 2, sizeof(double) * 2 * (size_t)n);
        }
        osdm_dms_desc d = {n, 3, verts, 1, faces, knots};
        osdm_dms_knot_report rep;
        osdm_status st = osdm_dms_check_knots_desc(&d, OSDM_KNOTS_MARGIN_TOL, &rep, err);
        if (st) {
            osdm_knots_free(out);
            return st;
        }
        out->violations += rep.nviolations;
        if (rep.min_margin < out->min_margin) {
            out->min_margin = rep.min_margin;
            out->min_face = t;
        }
    }
    return OSDM_OK;
}
