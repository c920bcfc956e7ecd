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

static double point_segment_distance(const double p[2], const double a[2], const double b[2])
{
    double dx = b[0] - a[0], dy = b[1] - a[1], px = p[0] - a[0], py = p[1] - a[1];
    double l2 = dx * dx + dy * dy, t = l2 > 0 ? (px * dx + py * dy) / l2 : 0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    double ex = px - t * dx, ey = py - t * dy;
    return sqrt(ex * ex + ey * ey);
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
    /* Radii: nearest opposite edge of the star, face by face in each face's frame. */
    for (int t = 0; t < m->nf; ++t) {
        if (!a->in_domain[t]) continue;
        const double *c = a->corner + 6 * t;
        for (int k = 0; k < 3; ++k) {
            int v = m->tri[3 * t + k];
            double d = point_segment_distance(c + 2 * k, c + 2 * ((k + 1) % 3), c + 2 * ((k + 2) % 3));
            if (out->rho[v] == 0 || d < out->rho[v]) out->rho[v] = d;
        }
    }
    for (int v = 0; v < m->nv; ++v) {
        double f = vertex_fraction && vertex_fraction[v] > 0 ? vertex_fraction[v] : fraction;
        out->rho[v] *= f;
        double ph = 2 * KNOTS_PI * fmod(0.7548776662466927 * (double)(v + 1), 1.0);
        for (int j = 1; j <= n; ++j) {
            double th = ph + KNOTS_PI * (3 - sqrt(5.0)) * j;
            out->offset[2 * (v * n + j - 1)] = out->rho[v] * cos(th);
            out->offset[2 * (v * n + j - 1) + 1] = out->rho[v] * sin(th);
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
