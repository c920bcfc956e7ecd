/* singular_layout.c: re-embedding of the neighbourhood of each singular point of
 * a translation atlas so that it becomes one clean cone (atlas.h,
 * osdm_atlas_regularize_singular).
 *
 * The discrete holomorphic form leaves its zeros in poor shape: faces of the
 * zero's star with angles near pi (the angles at a zero of order k are about
 * k + 1 times the mesh's), zeros spread over adjacent vertices of indices +2
 * and -1, and flipped faces (a zero inside a face). Around each singular point
 * the disk D of faces within one ring of its vertices is laid out again: D's
 * boundary keeps its positions w_b (so every transition to the outside is
 * unchanged), the cone vertex z goes to a point c around which the boundary
 * winds k + 1 times (w_z itself, or for a zero inside a flipped face that
 * face's centroid), and in the uniformising coordinate
 * zeta = (w - c)^(1/(k+1)), in which D is an ordinary planar disk, the interior
 * vertices are placed by a mean-value (Floater) embedding with z pinned at 0,
 * then z's neighbours are spread evenly around it (their mean radius and mean
 * rotation kept) and the rest embedded again; then w = c + zeta^(k+1). (The
 * holomorphic atlas multiplies the angles at a zero by k + 1: uneven mesh
 * angles there become slivers, a 87-degree face turning into 174 degrees, which
 * made z's knot cloud tiny and its star's spline folded.) The cone goes to the
 * singular point's vertex or a neighbour, the first whose valence keeps every
 * angle at the cone below pi and whose layout succeeds. The result is a flat
 * metric on D with one cone of angle 2 pi (k + 1) at z and every face
 * positively oriented. Checked and skipped (left as it was) when D is not a
 * disk, the boundary does not wind k + 1 times around c, D holds another
 * singular point's vertex, or a face would flip. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "atlas.h"
#include "error.h"

#define SL_PI 3.14159265358979323846

/* tan(half the angle at vertex `a` of triangle a, b, c) in 3-D (or 1/sqrt(3) without positions). */
static double half_tan(const osdm_mesh *m, int a, int b, int c)
{
    if (!m->pos) return tan(SL_PI / 6);
    const double *p = m->pos + 3 * a, *q = m->pos + 3 * b, *r = m->pos + 3 * c;
    double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    double cx = u[1] * v[2] - u[2] * v[1], cy = u[2] * v[0] - u[0] * v[2], cz = u[0] * v[1] - u[1] * v[0];
    double ang = atan2(sqrt(cx * cx + cy * cy + cz * cz), u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
    return tan(ang / 2);
}

typedef struct sl_work {
    int *flocal;   /* nf: index in D or -1 */
    int *vlocal;   /* nv: local vertex or -1 */
    int *faces, *verts;
    osdm_rigid2 *map; /* per D face: frame -> common */
    double complex *w, *zeta;
    unsigned char *bnd;
    unsigned char *cone; /* nv: a singular point's vertex (another point's disk must not take it) */
} sl_work;

/* Largest angle a cone of order k at v gets (its neighbours go evenly around it): 2 pi (k + 1) / valence. */
static double predicted_max_angle(const osdm_mesh *m, int v, int k)
{
    int h0 = m->vert_he[v], h = h0, d = 0;
    do {
        ++d;
        h = osdm_he_rotate_ccw(m, h);
    } while (h >= 0 && h != h0);
    return h < 0 ? INFINITY : 2 * SL_PI * (k + 1) / d;
}

/* Gauss-Seidel on the mean-value (Floater) weights of the 3-D mesh for the vertices of D that are
 * neither fixed (W->bnd) nor the cone (lz). */
static void mean_value_solve(const osdm_mesh *m, sl_work *W, int nvl, int lz, double scale)
{
    for (int it = 0; it < 20000; ++it) {
        double change = 0;
        for (int i = 0; i < nvl; ++i) {
            if (W->bnd[i] || i == lz) continue;
            int v = W->verts[i], g0 = m->vert_he[v], g = g0;
            double complex acc = 0;
            double ws = 0;
            do {
                int b = osdm_he_dest(m, g);
                int hp = osdm_he_prev(g);              /* b's previous: the face of g is (v, b, c) */
                int cc = m->tri[hp];
                int gt = m->twin[g];                    /* the other face (b, v, d) */
                int dd = m->tri[osdm_he_prev(gt)];
                double len = 1;
                if (m->pos) {
                    const double *x = m->pos + 3 * v, *y = m->pos + 3 * b;
                    len = sqrt((x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) +
                               (x[2] - y[2]) * (x[2] - y[2]));
                }
                double wgt = (half_tan(m, v, b, cc) + half_tan(m, v, dd, b)) / len;
                acc += wgt * W->zeta[W->vlocal[b]];
                ws += wgt;
                g = osdm_he_rotate_ccw(m, g);
            } while (g != g0);
            double complex nz = acc / ws;
            change = fmax(change, cabs(nz - W->zeta[i]));
            W->zeta[i] = nz;
        }
        if (change <= 1e-15 * scale) break;
    }
}

/* One singular point: the disk around `center`, the cone at z (center or a neighbour);
 * returns 1 if re-laid out, 0 if skipped. */
static int relayout(const osdm_mesh *m, osdm_atlas *a, int center, int z, int k, int uniform, int grow, sl_work *W)
{
    int nd = 0, nvl = 0, ok = 1;
    /* D: faces incident to z or to a neighbour of z whose index or star is singular, i.e. the
     * faces within one ring of the cluster: here, the faces touching z's star's vertices that
     * are singular or touch a flipped face, plus z's star itself, grown to a disk below. */
    int h0 = m->vert_he[center], h = h0;
    if (h0 < 0) return 0;
    /* seed vertices: the centre, the cone and the centre's neighbours that are singular or on a flipped face */
    int seeds[512], ns = 0;
    seeds[ns++] = center;
    if (z != center) seeds[ns++] = z;
    do {
        int v = osdm_he_dest(m, h), t = h / 3;
        int bad = a->vertex_order[v] != 0 || a->flipped[t];
        if (bad && ns < 512) seeds[ns++] = v;
        h = osdm_he_rotate_ccw(m, h);
    } while (h >= 0 && h != h0);
    if (h < 0) return 0;
    /* grow > 1: the seeds' neighbours are seeds too (a larger disk) */
    for (int gr = 1, n0 = ns; gr < grow; ++gr) {
        const int n1 = ns;
        for (int i = gr == 1 ? 0 : n0; i < n1; ++i) {
            int g0 = m->vert_he[seeds[i]], g = g0;
            do {
                int v = osdm_he_dest(m, g), seen = 0;
                for (int j = 0; j < ns; ++j) seen |= seeds[j] == v;
                if (!seen && ns < 512) seeds[ns++] = v;
                g = osdm_he_rotate_ccw(m, g);
            } while (g >= 0 && g != g0);
        }
        n0 = n1;
    }
    /* faces around every vertex within one edge of a seed */
    for (int i = 0; i < ns && ok; ++i) {
        int g0 = m->vert_he[seeds[i]], g = g0;
        do {
            int v = osdm_he_dest(m, g);
            int e0 = m->vert_he[v], e = e0;
            do {
                int t = e / 3;
                if (W->flocal[t] < 0) {
                    if (nd >= 4096) ok = 0;
                    else {
                        W->flocal[t] = nd;
                        W->faces[nd++] = t;
                    }
                }
                e = osdm_he_rotate_ccw(m, e);
            } while (e >= 0 && e != e0 && ok);
            if (e < 0) ok = 0;
            g = osdm_he_rotate_ccw(m, g);
        } while (g >= 0 && g != g0 && ok);
    }
    /* vertices, development (BFS through shared edges) */
    int head = 0;
    int *queue = W->verts + 8192; /* scratch after the vertex list */
    int qt = 0;
    if (ok && nd > 0) {
        W->map[0] = osdm_rigid2_identity();
        queue[qt++] = W->faces[0];
        for (int i = 1; i < nd; ++i) W->map[i].c = 2; /* unset */
        while (head < qt) {
            int f = queue[head++], lf = W->flocal[f];
            for (int c = 0; c < 3; ++c) {
                int g = m->twin[3 * f + c];
                if (g < 0) continue;
                int lg = W->flocal[g / 3];
                if (lg < 0 || W->map[lg].c != 2) continue;
                W->map[lg] = osdm_rigid2_compose(&W->map[lf], &a->to_face[3 * f + c]);
                queue[qt++] = g / 3;
            }
        }
        if (qt != nd) ok = 0;
    }
    if (ok)
        for (int i = 0; i < nd && ok; ++i) {
            int f = W->faces[i];
            for (int c = 0; c < 3; ++c) {
                int v = m->tri[3 * f + c];
                double p[2];
                osdm_rigid2_apply(&W->map[i], a->corner + 6 * f + 2 * c, p);
                if (W->vlocal[v] < 0) {
                    if (nvl >= 8192) {
                        ok = 0;
                        break;
                    }
                    W->vlocal[v] = nvl;
                    W->verts[nvl] = v;
                    W->w[nvl] = p[0] + I * p[1];
                    W->bnd[nvl] = 0;
                    ++nvl;
                } else if (cabs(W->w[W->vlocal[v]] - (p[0] + I * p[1])) > 1e-9 * (1 + cabs(W->w[W->vlocal[v]]))) {
                    ok = 0; /* D wraps around a handle */
                }
            }
        }
    /* boundary loop of D: half-edges of D faces whose twin is outside D */
    int nb = 0, hstart = -1;
    double complex wz = 0;
    if (ok) {
        for (int i = 0; i < nd; ++i)
            for (int c = 0; c < 3; ++c) {
                int hh = 3 * W->faces[i] + c, g = m->twin[hh];
                if (g >= 0 && W->flocal[g / 3] < 0) {
                    ++nb;
                    hstart = hh;
                    W->bnd[W->vlocal[m->tri[hh]]] = 1;
                }
            }
        if (nb < 3 || W->bnd[W->vlocal[z]]) ok = 0;
    }
    int *loop = queue; /* reuse */
    if (ok) {
        int len = 0, hh = hstart;
        do {
            loop[len++] = m->tri[hh];
            /* next boundary half-edge: from dest(hh), rotate around it inside D */
            int g = osdm_he_next(hh);
            while (m->twin[g] >= 0 && W->flocal[m->twin[g] / 3] >= 0) g = osdm_he_next(m->twin[g]);
            hh = g;
        } while (hh != hstart && len <= nb);
        if (len != nb) ok = 0; /* more than one boundary loop: not a disk */
        /* Euler characteristic of D must be 1 */
        int ne2 = 0;
        for (int i = 0; i < nd; ++i)
            for (int c = 0; c < 3; ++c) {
                int hh2 = 3 * W->faces[i] + c, g = m->twin[hh2];
                ne2 += (g >= 0 && W->flocal[g / 3] >= 0) ? 1 : 2;
            }
        if (ok && nvl - ne2 / 2 + nd != 1) ok = 0;
        if (ok) {
            /* The cone's position: a point around which the boundary winds k + 1 times: w_z,
             * else (a zero inside a flipped face) the centroid of a flipped face, else of any face. */
            int found = 0;
            for (int cand = -1; cand < 2 * nd && !found; ++cand) {
                if (cand < 0) {
                    wz = W->w[W->vlocal[z]];
                } else {
                    int f = W->faces[cand % nd];
                    if ((cand < nd) != (a->flipped[f] != 0)) continue;
                    wz = (W->w[W->vlocal[m->tri[3 * f]]] + W->w[W->vlocal[m->tri[3 * f + 1]]] +
                          W->w[W->vlocal[m->tri[3 * f + 2]]]) / 3;
                }
                double tot = 0;
                for (int i = 0; i < len; ++i)
                    tot += carg((W->w[W->vlocal[loop[(i + 1) % len]]] - wz) / (W->w[W->vlocal[loop[i]]] - wz));
                found = fabs(tot - 2 * SL_PI * (k + 1)) < 1e-6;
            }
            if (!found) ok = 0;
        }
        if (ok) {
            /* zeta on the boundary along a continuous branch */
            double ang = carg(W->w[W->vlocal[loop[0]]] - wz), tot = 0;
            const double p = 1.0 / (k + 1);
            for (int i = 0; i < len; ++i) {
                int lv = W->vlocal[loop[i]];
                double complex d = W->w[lv] - wz;
                if (i > 0) tot += carg(d / (W->w[W->vlocal[loop[i - 1]]] - wz));
                W->zeta[lv] = pow(cabs(d), p) * cexp(I * (ang + tot) * p);
            }
        }
    }
    if (ok) {
        /* interior vertices: mean-value embedding in zeta with z pinned at 0 (Gauss-Seidel) */
        const int lz = W->vlocal[z];
        double scale = 0;
        for (int i = 0; i < nvl; ++i) {
            if (!W->bnd[i]) W->zeta[i] = 0;
            else scale = fmax(scale, cabs(W->zeta[i]));
        }
        mean_value_solve(m, W, nvl, lz, scale);
        if (uniform) {
        /* the cone's neighbours evenly around it (same mean radius and mean rotation): the
         * holomorphic atlas multiplies the angles at the cone by k + 1, so uneven mesh angles
         * there turn into slivers (a 87-degree face becomes 174 degrees for k = 1) */
        {
            int g0 = m->vert_he[z], g = g0, d = 0;
            double R = 0, sc = 0, ss = 0;
            do {
                ++d;
                g = osdm_he_rotate_ccw(m, g);
            } while (g != g0);
            int j = 0;
            do {
                double complex q = W->zeta[W->vlocal[osdm_he_dest(m, g)]];
                R += cabs(q) / d;
                double ph = carg(q * cexp(-I * 2 * SL_PI * j / d));
                sc += cos(ph);
                ss += sin(ph);
                ++j;
                g = osdm_he_rotate_ccw(m, g);
            } while (g != g0);
            const double ph0 = atan2(ss, sc);
            j = 0;
            do {
                int lv = W->vlocal[osdm_he_dest(m, g)];
                if (W->bnd[lv]) ok = 0;
                W->zeta[lv] = R * cexp(I * (ph0 + 2 * SL_PI * j / d));
                W->bnd[lv] = 2;
                ++j;
                g = osdm_he_rotate_ccw(m, g);
            } while (g != g0);
            mean_value_solve(m, W, nvl, lz, scale);
            for (int i = 0; i < nvl; ++i)
                if (W->bnd[i] == 2) W->bnd[i] = 0;
        }
        }
        /* back to w, with the faces' orientation checked */
        for (int i = 0; i < nvl; ++i)
            if (!W->bnd[i]) W->w[i] = i == lz ? wz : wz + cpow(W->zeta[i], k + 1);
        for (int i = 0; i < nd && ok; ++i) {
            int f = W->faces[i];
            int c0 = W->vlocal[m->tri[3 * f]], c1 = W->vlocal[m->tri[3 * f + 1]], c2 = W->vlocal[m->tri[3 * f + 2]];
            /* faces at z: the angle there, in zeta, must stay below pi / (k + 1) */
            for (int c = 0; c < 3; ++c) {
                if (m->tri[3 * f + c] != z) continue;
                double complex za = W->zeta[W->vlocal[m->tri[3 * f + (c + 1) % 3]]];
                double complex zb = W->zeta[W->vlocal[m->tri[3 * f + (c + 2) % 3]]];
                double an = carg(zb / za);
                if (!(an > 0 && an * (k + 1) < SL_PI * 0.98)) ok = 0;
            }
            double complex e1 = W->w[c1] - W->w[c0], e2 = W->w[c2] - W->w[c0];
            double ar = cimag(conj(e1) * e2), l2 = fmax(cabs(e1), cabs(e2));
            if (!(ar > 1e-6 * l2 * l2)) ok = 0;
        }
    }
    for (int i = 0; i < nvl && ok; ++i)
        if (W->cone[W->verts[i]] && W->verts[i] != z && W->verts[i] != center) ok = 0;
    if (ok) {
        W->cone[center] = 0;
        W->cone[z] = 1;
        /* write the frames: corner 0 at the origin; transitions are translations */
        for (int i = 0; i < nd; ++i) {
            int f = W->faces[i];
            double complex o = W->w[W->vlocal[m->tri[3 * f]]];
            for (int c = 0; c < 3; ++c) {
                double complex d = W->w[W->vlocal[m->tri[3 * f + c]]] - o;
                a->corner[6 * f + 2 * c] = creal(d);
                a->corner[6 * f + 2 * c + 1] = cimag(d);
            }
            a->flipped[f] = 0;
        }
        for (int i = 0; i < nd; ++i) {
            int f = W->faces[i];
            double complex of = W->w[W->vlocal[m->tri[3 * f]]];
            for (int c = 0; c < 3; ++c) {
                int hh = 3 * f + c, g = m->twin[hh];
                if (g < 0) continue;
                int lg = W->flocal[g / 3];
                double complex og; /* common position of g's frame origin */
                if (lg >= 0) {
                    og = W->w[W->vlocal[m->tri[3 * (g / 3)]]];
                } else {
                    /* g's frame maps into the common frame by W->map[i] o to_face[hh] (unchanged outside) */
                    osdm_rigid2 mg = osdm_rigid2_compose(&W->map[i], &a->to_face[hh]);
                    og = mg.tx + I * mg.ty;
                    osdm_rigid2 back = {1, 0, creal(of - og), cimag(of - og)};
                    a->to_face[g] = back;
                }
                osdm_rigid2 t = {1, 0, creal(og - of), cimag(og - of)};
                a->to_face[hh] = t;
            }
        }
        for (int i = 0; i < nvl; ++i) a->vertex_order[W->verts[i]] = W->verts[i] == z ? k : 0;
        for (int i = 0; i < nvl; ++i) a->angle_sum[W->verts[i]] = W->verts[i] == z ? 2 * SL_PI * (k + 1) : 2 * SL_PI;
    }
    for (int i = 0; i < nd; ++i) W->flocal[W->faces[i]] = -1;
    for (int i = 0; i < nvl; ++i) W->vlocal[W->verts[i]] = -1;
    return ok;
}

osdm_status osdm_atlas_regularize_singular(const osdm_mesh *m, osdm_atlas *a, int *vertex, const int *order,
                                           int n, int *regularized, osdm_error *err)
{
    if (regularized) *regularized = 0;
    if (!a->translation_only || n == 0) return OSDM_OK;
    sl_work W;
    memset(&W, 0, sizeof W);
    W.flocal = malloc(sizeof(int) * (size_t)m->nf);
    W.vlocal = malloc(sizeof(int) * (size_t)m->nv);
    W.faces = malloc(sizeof(int) * 4096);
    W.verts = malloc(sizeof(int) * (8192 + 3 * 4096 + 16));
    W.map = malloc(sizeof(osdm_rigid2) * 4096);
    W.w = malloc(sizeof(double complex) * 8192);
    W.zeta = malloc(sizeof(double complex) * 8192);
    W.bnd = malloc(8192);
    W.cone = calloc((size_t)m->nv + 1, 1);
    osdm_status st = OSDM_OK;
    if (!W.flocal || !W.vlocal || !W.faces || !W.verts || !W.map || !W.w || !W.zeta || !W.bnd || !W.cone) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int t = 0; t < m->nf; ++t) W.flocal[t] = -1;
    for (int v = 0; v < m->nv; ++v) W.vlocal[v] = -1;
    /* every singular point's vertex is taken: another point's disk must not swallow it */
    for (int i = 0; i < n; ++i) W.cone[vertex[i]] = 1;
    for (int i = 0; i < n; ++i) {
        const int c = vertex[i], k = order[i];
        if (k < 1 || m->vert_he[c] < 0 || !a->in_domain[m->vert_he[c] / 3]) continue;
        /* the cone goes to the centre or a neighbour, the one whose star would get the smallest
         * largest angle (an angle at the cone must stay below pi) */
        int cand[256], nc = 0, h0 = m->vert_he[c], h = h0;
        double pred[256];
        cand[nc] = c;
        pred[nc++] = predicted_max_angle(m, c, k);
        do {
            if (nc < 256) {
                cand[nc] = osdm_he_dest(m, h);
                pred[nc] = predicted_max_angle(m, cand[nc], k);
                ++nc;
            }
            h = osdm_he_rotate_ccw(m, h);
        } while (h >= 0 && h != h0);
        for (int x = 1; x < nc; ++x) /* insertion sort, stable: ties keep the centre first */
            for (int y = x; y > 0 && pred[y] < pred[y - 1]; --y) {
                double tp = pred[y];
                pred[y] = pred[y - 1];
                pred[y - 1] = tp;
                int tc = cand[y];
                cand[y] = cand[y - 1];
                cand[y - 1] = tc;
            }
        /* first the cone's neighbours evenly spread, then as the mean-value embedding puts
         * them, then both on a disk one ring larger */
        int done = 0;
        for (int attempt = 0; attempt < 4 && !done; ++attempt)
            for (int x = 0; x < nc && !done; ++x) {
                if (!(pred[x] < SL_PI)) break;
                if (relayout(m, a, c, cand[x], k, !(attempt & 1), 1 + attempt / 2, &W)) {
                    vertex[i] = cand[x];
                    if (regularized) ++*regularized;
                    done = 1;
                }
            }
    }
done:
    free(W.flocal);
    free(W.vlocal);
    free(W.faces);
    free(W.verts);
    free(W.map);
    free(W.w);
    free(W.zeta);
    free(W.bnd);
    free(W.cone);
    return st;
}
