/* pole.c: the removed vertex star of a closed genus-0 component and its fill
 * (see pole.h): the choice of the vertex, the development of the rim's band,
 * the fit, and the evaluation of star and band faces. */
#include "pole.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

#define POLE_PI 3.14159265358979323846
#define POLE_LIN_LO 0.2 /* star faces: the linear map for 1 - l_p <= LO, the inversion for >= HI */
#define POLE_LIN_HI 0.5
#define POLE_GRID 40    /* samples per band face edge in the fit */

/* ------------------------------------------------------------------ choice */

/* The largest angle between a face normal and the faces' mean normal over the faces that
 * share a vertex with v's star (two rings around v): 0 on a plane. */
static double roughness(const osdm_mesh *m, int v)
{
    int ring[64], nr = 0, faces[512], nf = 0;
    const int h0 = m->vert_he[v];
    for (int h = h0; nr < 64;) {
        ring[nr++] = osdm_he_dest(m, h);
        h = osdm_he_rotate_ccw(m, h);
        if (h < 0 || h == h0) break;
    }
    ring[nr++] = v;
    for (int i = 0; i < nr; ++i) {
        const int w = ring[i], g0 = m->vert_he[w];
        for (int h = g0; h >= 0 && nf < 512;) {
            const int f = h / 3;
            int seen = 0;
            for (int j = 0; j < nf && !seen; ++j) seen = faces[j] == f;
            if (!seen) faces[nf++] = f;
            h = osdm_he_rotate_ccw(m, h);
            if (h == g0) break;
        }
    }
    double nrm[512][3], mean[3] = {0, 0, 0};
    for (int j = 0; j < nf; ++j) {
        const int *c = m->tri + 3 * faces[j];
        osdm_mesh_tri_cross(m->pos, c[0], c[1], c[2], nrm[j]);
        for (int k = 0; k < 3; ++k) mean[k] += nrm[j][k];
    }
    const double ml = sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
    double worst = 0;
    for (int j = 0; j < nf; ++j) {
        const double l = sqrt(nrm[j][0] * nrm[j][0] + nrm[j][1] * nrm[j][1] + nrm[j][2] * nrm[j][2]);
        const double c = (nrm[j][0] * mean[0] + nrm[j][1] * mean[1] + nrm[j][2] * mean[2]) / (l * ml);
        worst = fmax(worst, acos(fmax(-1.0, fmin(1.0, c))));
    }
    return worst;
}

int osdm_pole_choose(const osdm_mesh *m, int component, const unsigned char *skip)
{
    int best = -1, best_any = -1;
    double best_d = INFINITY, best_any_d = INFINITY;
    for (int v = 0; v < m->nv; ++v) {
        if (m->vert_comp[v] != component || m->vert_he[v] < 0 || (skip && skip[v])) continue;
        const int h0 = m->vert_he[v];
        if (m->twin[h0] < 0) continue;
        int val = 0;
        double ang = 0, lmin = INFINITY, lmax = 0;
        for (int h = h0;;) {
            ++val;
            if (m->pos) {
                const double *p = m->pos + 3 * v, *a = m->pos + 3 * osdm_he_dest(m, h),
                             *b = m->pos + 3 * m->tri[osdm_he_prev(h)];
                double x[3], y[3], c[3];
                for (int k = 0; k < 3; ++k) {
                    x[k] = a[k] - p[k];
                    y[k] = b[k] - p[k];
                }
                c[0] = x[1] * y[2] - x[2] * y[1];
                c[1] = x[2] * y[0] - x[0] * y[2];
                c[2] = x[0] * y[1] - x[1] * y[0];
                ang += atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), x[0] * y[0] + x[1] * y[1] + x[2] * y[2]);
                const double l = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
                lmin = fmin(lmin, l);
                lmax = fmax(lmax, l);
            }
            h = osdm_he_rotate_ccw(m, h);
            if (h < 0 || h == h0) break;
        }
        const double defect = m->pos ? fabs(2 * POLE_PI - ang) : 0;
        if (defect < best_any_d) {
            best_any_d = defect;
            best_any = v;
        }
        if (val < 5 || val > 8 || (m->pos && lmax > 2 * lmin)) continue;
        const double rough = m->pos ? roughness(m, v) : defect;
        if (rough < best_d) {
            best_d = rough;
            best = v;
        }
    }
    return best >= 0 ? best : best_any;
}

/* ------------------------------------------------------------------ construction */

void osdm_poles_free(osdm_poles *p)
{
    if (!p) return;
    for (int i = 0; i < p->npoles; ++i) {
        osdm_pole *q = &p->pole[i];
        free(q->star);
        free(q->star_ac);
        free(q->star_corner);
        free(q->band);
        free(q->band_q);
        free(q->cp);
        free(q->coef);
    }
    free(p->pole);
    free(p->face_pole);
    free(p->face_slot);
    free(p->cv_off);
    free(p->ncv);
    free(p->cv);
    free(p->fill_pos);
    memset(p, 0, sizeof *p);
}

static int index_of(const int *list, int n, int x)
{
    for (int i = 0; i < n; ++i)
        if (list[i] == x) return i;
    return -1;
}

static double seg_dist(const double p[2], const double a[2], const double b[2])
{
    double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
}

/* xi = s / (x - c) at a chart point and its jets for x(u, v) = x + u e1 + v e2. */
static void inversion_jet(const osdm_pole *P, const double x[2], const double e[4], int nderiv, double px[6],
                          double py[6])
{
    const double complex d = (x[0] - P->c[0]) + I * (x[1] - P->c[1]), q = 1 / d;
    const double complex du = e[0] + I * e[1], dv = e[2] + I * e[3];
    double complex j[6] = {P->s * q, 0, 0, 0, 0, 0};
    if (nderiv >= 1) {
        j[1] = -P->s * du * q * q;
        j[2] = -P->s * dv * q * q;
    }
    if (nderiv >= 2) {
        j[3] = 2 * P->s * du * du * q * q * q;
        j[4] = 2 * P->s * du * dv * q * q * q;
        j[5] = 2 * P->s * dv * dv * q * q * q;
    }
    for (int i = 0; i < 6; ++i) {
        px[i] = creal(j[i]);
        py[i] = cimag(j[i]);
    }
}

/* Grows the pole's band from its rim faces: every domain face reachable from them
 * across edges whose corners are not all within r_in, developed into the pole frame. */
static osdm_status grow_band(osdm_pole *P, const osdm_mesh *m, const osdm_mesh *dm, const osdm_atlas *a,
                             const int *seed, const osdm_rigid2 *seed_map, int nseed, osdm_error *err)
{
    int cap = 4 * nseed + 64, n = 0;
    int *list = malloc(sizeof(int) * (size_t)cap);
    osdm_rigid2 *map = malloc(sizeof *map * (size_t)cap);
    unsigned char *seen = calloc((size_t)m->nf + 1, 1);
    if (!list || !map || !seen) goto oom;
    for (int i = 0; i < nseed; ++i) {
        if (seen[seed[i]]) continue;
        list[n] = seed[i];
        map[n++] = seed_map[i];
        seen[seed[i]] = 1;
    }
    for (int head = 0; head < n; ++head) {
        const int f = list[head];
        for (int k = 0; k < 3; ++k) {
            const int h = 3 * f + k, g = dm->twin[h];
            if (g < 0 || g / 3 >= m->nf || seen[g / 3] || !a->in_domain[g / 3]) continue;
            const int G = g / 3;
            osdm_rigid2 mg = osdm_rigid2_compose(&map[head], &a->to_face[h]);
            double rmax = 0;
            for (int c = 0; c < 3; ++c) {
                double y[2];
                osdm_rigid2_apply(&mg, a->corner + 6 * G + 2 * c, y);
                rmax = fmax(rmax, hypot(y[0] - P->c[0], y[1] - P->c[1]));
            }
            if (rmax <= P->r_in) continue;
            seen[G] = 1;
            if (n == cap) {
                cap *= 2;
                int *l2 = realloc(list, sizeof(int) * (size_t)cap);
                if (l2) list = l2;
                osdm_rigid2 *m2 = realloc(map, sizeof *map * (size_t)cap);
                if (m2) map = m2;
                if (!l2 || !m2) goto oom;
            }
            list[n] = G;
            map[n++] = mg;
        }
    }
    P->nband = n;
    P->band = list;
    P->band_q = malloc(sizeof(double) * 6 * (size_t)n + 1);
    if (!P->band_q) {
        list = NULL;
        goto oom;
    }
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) osdm_rigid2_apply(&map[i], a->corner + 6 * list[i] + 2 * c, P->band_q + 6 * i + 2 * c);
    free(map);
    free(seen);
    return OSDM_OK;
oom:
    free(list);
    free(map);
    free(seen);
    P->band = NULL;
    P->nband = 0;
    return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
}

/* The centre of the inversion: the developed position of the vertex farthest from the pole
 * (hops), the image of the far side, where the flat map concentrates the rest of the surface
 * (a Moebius freedom of the flattening: the rim's centroid need not be near it). Develops the
 * domain faces from rim face f0 (frame map m0) until a face holding that vertex. 1 on failure. */
static int antipode_position(const osdm_mesh *m, const osdm_mesh *dm, const osdm_atlas *a, int p, int f0,
                             const osdm_rigid2 *m0, double c[2])
{
    int *dist = malloc(sizeof(int) * (size_t)m->nv), *queue = malloc(sizeof(int) * (size_t)m->nv);
    int *flist = malloc(sizeof(int) * (size_t)m->nf);
    osdm_rigid2 *fmap = malloc(sizeof *fmap * (size_t)m->nf);
    unsigned char *seen = calloc((size_t)m->nf + 1, 1);
    int bad = 1;
    if (!dist || !queue || !flist || !fmap || !seen) goto done;
    for (int v = 0; v < m->nv; ++v) dist[v] = -1;
    int n = 0, far = p;
    dist[p] = 0;
    queue[n++] = p;
    for (int head = 0; head < n; ++head) {
        const int x = queue[head], h0 = m->vert_he[x];
        if (dist[x] > dist[far] || (dist[x] == dist[far] && x < far)) far = x;
        for (int h = h0; h >= 0;) {
            const int y = osdm_he_dest(m, h);
            if (dist[y] < 0) {
                dist[y] = dist[x] + 1;
                queue[n++] = y;
            }
            h = osdm_he_rotate_ccw(m, h);
            if (h == h0) break;
        }
    }
    int nfl = 0;
    flist[nfl] = f0;
    fmap[nfl++] = *m0;
    seen[f0] = 1;
    for (int head = 0; head < nfl && bad; ++head) {
        const int f = flist[head];
        for (int k = 0; k < 3; ++k)
            if (m->tri[3 * f + k] == far) {
                osdm_rigid2_apply(&fmap[head], a->corner + 6 * f + 2 * k, c);
                bad = 0;
            }
        for (int k = 0; k < 3 && bad; ++k) {
            const int h = 3 * f + k, g = dm->twin[h];
            if (g < 0 || g / 3 >= m->nf || seen[g / 3] || !a->in_domain[g / 3]) continue;
            seen[g / 3] = 1;
            flist[nfl] = g / 3;
            fmap[nfl++] = osdm_rigid2_compose(&fmap[head], &a->to_face[h]);
        }
    }
done:
    free(dist);
    free(queue);
    free(flist);
    free(fmap);
    free(seen);
    return bad;
}

/* One pole: star, rim, frame, band. Returns 1 when the geometry does not allow a fill. */
static int pole_geometry(osdm_pole *P, const osdm_mesh *m, const osdm_mesh *dm, const osdm_atlas *a,
                         const osdm_patch_table *pt, int vertex, osdm_status *st, osdm_error *err)
{
    P->vertex = vertex;
    P->component = m->vert_comp[vertex];
    int val = 0;
    const int h0 = m->vert_he[vertex];
    for (int h = h0;;) {
        ++val;
        h = osdm_he_rotate_ccw(m, h);
        if (h < 0) return 1;
        if (h == h0) break;
    }
    P->nstar = val;
    P->star = malloc(sizeof(int) * (size_t)val);
    P->star_corner = malloc(sizeof(int) * (size_t)val);
    P->star_ac = malloc(sizeof(double) * 4 * (size_t)val);
    int *rimf = malloc(sizeof(int) * (size_t)val);
    osdm_rigid2 *rmap = malloc(sizeof *rmap * (size_t)val);
    double *rim = malloc(sizeof(double) * 2 * (size_t)val);
    int bad = 0;
    if (!P->star || !P->star_corner || !P->star_ac || !rimf || !rmap || !rim) {
        *st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        bad = 1;
        goto done;
    }
    /* star faces CCW; rim faces across their outer edges, developed into the first one's frame
     * along the rim (each shares the rim vertex b_i = a_(i+1) with the next) */
    for (int i = 0, h = h0; i < val; ++i, h = osdm_he_rotate_ccw(m, h)) {
        const int f = h / 3, cp = h % 3, hab = 3 * f + (cp + 1) % 3, g = m->twin[hab];
        P->star[i] = f;
        P->star_corner[i] = cp;
        if (g < 0 || !a->in_domain[g / 3] || a->in_domain[f] || pt->patch_of_face[g / 3] < 0) {
            bad = 1;
            goto done;
        }
        rimf[i] = g / 3;
    }
    {
        int nring = 0, cap = 16 * val;
        int *ring = malloc(sizeof(int) * (size_t)cap);
        if (!ring) {
            *st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            bad = 1;
            goto done;
        }
        /* the faces around the rim vertices outside the star, connected through edges */
        for (int i = 0; i < val; ++i) {
            const int f = P->star[i], va = m->tri[3 * f + (P->star_corner[i] + 1) % 3];
            const int hv0 = m->vert_he[va];
            for (int hv = hv0;;) {
                const int F = hv / 3;
                if (F != P->star[0] && index_of(P->star, val, F) < 0 && index_of(ring, nring, F) < 0 && nring < cap)
                    ring[nring++] = F;
                hv = osdm_he_rotate_ccw(m, hv);
                if (hv < 0 || hv == hv0) break;
            }
        }
        osdm_rigid2 *maps = malloc(sizeof *maps * (size_t)(nring + 1));
        int j0 = index_of(ring, nring, rimf[0]);
        if (!maps || j0 < 0) {
            free(ring);
            free(maps);
            if (!maps) *st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            bad = 1;
            goto done;
        }
        ring[j0] = ring[0];
        ring[0] = rimf[0];
        osdm_status ds = osdm_atlas_develop(dm, a, rimf[0], ring, nring, maps, NULL);
        for (int i = 0; !ds && i < val; ++i) rmap[i] = maps[index_of(ring, nring, rimf[i])];
        free(ring);
        free(maps);
        if (ds) {
            bad = 1;
            goto done;
        }
    }
    /* rim polygon a_0, a_1, ... (clockwise seen from the domain inside it) */
    for (int i = 0; i < val; ++i) {
        const int f = P->star[i], g = m->twin[3 * f + (P->star_corner[i] + 1) % 3], G = g / 3;
        osdm_rigid2_apply(&rmap[i], a->corner + 6 * G + 2 * ((g % 3 + 1) % 3), rim + 2 * i); /* dest(g) = a_i */
    }
    {
        double A = 0; /* signed area: negative when the domain lies inside the rim */
        for (int i = 0; i < val; ++i) {
            const double *p = rim + 2 * i, *q = rim + 2 * ((i + 1) % val);
            A += p[0] * q[1] - q[0] * p[1];
        }
        if (!(A < 0) || antipode_position(m, dm, a, vertex, rimf[0], &rmap[0], P->c)) {
            bad = 1;
            goto done;
        }
        double wind = 0, dmin = INFINITY;
        for (int i = 0; i < val; ++i) {
            const double *p = rim + 2 * i, *q = rim + 2 * ((i + 1) % val);
            wind += atan2((p[0] - P->c[0]) * (q[1] - P->c[1]) - (p[1] - P->c[1]) * (q[0] - P->c[0]),
                          (p[0] - P->c[0]) * (q[0] - P->c[0]) + (p[1] - P->c[1]) * (q[1] - P->c[1]));
            dmin = fmin(dmin, seg_dist(P->c, p, q));
        }
        if (!(fabs(wind + 2 * POLE_PI) < 1e-6) || !(dmin > 0)) { /* c not inside the rim */
            bad = 1;
            goto done;
        }
        P->r_out = OSDM_POLE_RIM_MARGIN * dmin;
        P->r_in = P->r_out / OSDM_POLE_RATIO;
        P->s = P->r_in;
    }
    for (int i = 0; i < val; ++i) {
        const double *p = rim + 2 * i, *q = rim + 2 * ((i + 1) % val);
        P->star_ac[4 * i] = p[0] - P->c[0];
        P->star_ac[4 * i + 1] = p[1] - P->c[1];
        P->star_ac[4 * i + 2] = q[0] - P->c[0];
        P->star_ac[4 * i + 3] = q[1] - P->c[1];
    }
    if ((*st = grow_band(P, m, dm, a, rimf, rmap, val, err))) {
        bad = 1;
        goto done;
    }
    for (int i = 0; i < P->nband; ++i)
        if (pt->patch_of_face[P->band[i]] < 0 || pt->patch[pt->patch_of_face[P->band[i]]].fillp >= 0) bad = 1;
done:
    free(rimf);
    free(rmap);
    free(rim);
    return bad;
}

/* The fit of P(xi) to the spline on the band r_in <= r <= r_out (fill.h's conventions). */
static osdm_status pole_fit(osdm_pole *P, const osdm_patch_table *pt, osdm_error *err)
{
    const int nm = OSDM_FILL_NMONO;
    int cap = 256, ncl = 0;
    P->cp = malloc(sizeof(int) * (size_t)cap);
    if (!P->cp) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int i = 0; i < P->nband; ++i) {
        const osdm_patch *Q = &pt->patch[pt->patch_of_face[P->band[i]]];
        for (int j = 0; j < Q->ncv; ++j) {
            const int c = pt->cv[Q->cv_off + j];
            if (index_of(P->cp, ncl, c) >= 0) continue;
            if (ncl == cap) {
                int *q = realloc(P->cp, sizeof(int) * (size_t)(cap *= 2));
                if (!q) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                P->cp = q;
            }
            P->cp[ncl++] = c;
        }
    }
    P->ncp = ncl;
    P->coef = calloc((size_t)nm * ncl, sizeof(double));
    double *N = calloc((size_t)nm * nm, sizeof(double)), *w = malloc(sizeof(double) * 6 * (size_t)(pt->max_cv + 1));
    int *lmap = malloc(sizeof(int) * (size_t)(pt->max_cv + 1));
    osdm_patch_ws *ws = NULL;
    osdm_status st = (!P->coef || !N || !w || !lmap) ? osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory")
                                                     : osdm_patch_ws_create(pt, &ws, err);
    double *R = P->coef;
    const int G = POLE_GRID;
    int samples = 0;
    for (int i = 0; i < P->nband && !st; ++i) {
        const int p = pt->patch_of_face[P->band[i]];
        const osdm_patch *Q = &pt->patch[p];
        const double *q = P->band_q + 6 * i;
        const double area = 0.5 * fabs((q[2] - q[0]) * (q[5] - q[1]) - (q[3] - q[1]) * (q[4] - q[0]));
        const double wa = area / ((G + 1) * (G + 2) / 2);
        for (int j = 0; j < Q->ncv; ++j) lmap[j] = index_of(P->cp, ncl, pt->cv[Q->cv_off + j]);
        for (int iu = 0; iu <= G && !st; ++iu)
            for (int iv = 0; iv + iu <= G; ++iv) {
                const double u = (iu + 1.0 / 3) / (G + 1), v = (iv + 1.0 / 3) / (G + 1), l0 = 1 - u - v;
                const double x[2] = {l0 * q[0] + u * q[2] + v * q[4], l0 * q[1] + u * q[3] + v * q[5]};
                const double r = hypot(x[0] - P->c[0], x[1] - P->c[1]);
                if (r < P->r_in || r > P->r_out) continue;
                if ((st = osdm_patch_eval_basis(pt, p, u, v, 0, 0, w, NULL, ws, err))) break;
                double px[6], py[6], mono[6 * OSDM_FILL_NMONO], mv[OSDM_FILL_NMONO];
                inversion_jet(P, x, (const double[4]){1, 0, 0, 1}, 0, px, py);
                osdm_fill_monomial_jets(px, py, 0, mono);
                for (int a2 = 0; a2 < nm; ++a2) mv[a2] = mono[6 * a2];
                for (int a2 = 0; a2 < nm; ++a2)
                    for (int b = 0; b < nm; ++b) N[a2 * nm + b] += wa * mv[a2] * mv[b];
                for (int j = 0; j < Q->ncv; ++j)
                    if (w[j] != 0)
                        for (int a2 = 0; a2 < nm; ++a2) R[a2 * ncl + lmap[j]] += wa * mv[a2] * w[j];
                ++samples;
            }
    }
    if (!st && samples < nm) st = osdm_fail(err, OSDM_ERR_NUMERICAL, "pole fill: too few samples on its band");
    if (!st) {
        osdm_fill_regularize(N, nm);
        if (osdm_fill_spd_solve(N, nm, R, ncl))
            st = osdm_fail(err, OSDM_ERR_NUMERICAL, "fill of the pole at vertex %d: singular fitting system", P->vertex);
        else
            osdm_fill_fix_constants(R, nm, ncl);
    }
    osdm_patch_ws_destroy(ws);
    free(N);
    free(w);
    free(lmap);
    return st;
}

osdm_status osdm_poles_create(const osdm_mesh *m, const osdm_mesh *dm, const osdm_atlas *a,
                              const osdm_patch_table *pt, const int *vertex, int n, osdm_poles *out, int *failed,
                              osdm_error *err)
{
    memset(out, 0, sizeof *out);
    if (failed) *failed = 0;
    if (n <= 0) return OSDM_OK;
    out->nf = m->nf;
    out->pole = calloc((size_t)n, sizeof *out->pole);
    out->face_pole = malloc(sizeof(int) * (size_t)m->nf);
    out->face_slot = malloc(sizeof(int) * (size_t)m->nf);
    out->cv_off = malloc(sizeof(int) * (size_t)m->nf);
    out->ncv = calloc((size_t)m->nf, sizeof(int));
    if (!out->pole || !out->face_pole || !out->face_slot || !out->cv_off || !out->ncv) {
        osdm_poles_free(out);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    for (int f = 0; f < m->nf; ++f) out->face_pole[f] = out->face_slot[f] = out->cv_off[f] = -1;
    osdm_status st = OSDM_OK;
    for (int i = 0; i < n && !st; ++i) {
        osdm_pole *P = &out->pole[out->npoles];
        if (pole_geometry(P, m, dm, a, pt, vertex[i], &st, err) || st || (st = pole_fit(P, pt, err))) {
            if (st == OSDM_ERR_NUMERICAL) st = OSDM_OK; /* this pole stays unfilled */
            free(P->star);
            free(P->star_ac);
            free(P->star_corner);
            free(P->band);
            free(P->band_q);
            free(P->cp);
            free(P->coef);
            memset(P, 0, sizeof *P);
            if (failed) ++*failed;
            continue;
        }
        ++out->npoles;
    }
    /* per face: its control points (a band face's patch ones first, then the fill's others) */
    size_t total = 0;
    for (int i = 0; i < out->npoles && !st; ++i) {
        const osdm_pole *P = &out->pole[i];
        total += (size_t)P->nstar * P->ncp;
        for (int j = 0; j < P->nband; ++j) total += (size_t)P->ncp + pt->patch[pt->patch_of_face[P->band[j]]].ncv;
    }
    out->cv = malloc(sizeof(int) * (total + 1));
    out->fill_pos = malloc(sizeof(int) * (total + 1));
    if (!st && (!out->cv || !out->fill_pos)) st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    int off = 0;
    for (int i = 0; i < out->npoles && !st; ++i) {
        const osdm_pole *P = &out->pole[i];
        for (int j = 0; j < P->nstar; ++j) {
            const int f = P->star[j];
            out->face_pole[f] = i;
            out->face_slot[f] = j;
            out->cv_off[f] = off;
            out->ncv[f] = P->ncp;
            for (int l = 0; l < P->ncp; ++l) {
                out->cv[off + l] = P->cp[l];
                out->fill_pos[off + l] = l;
            }
            off += P->ncp;
        }
        for (int j = 0; j < P->nband; ++j) {
            const int f = P->band[j];
            const osdm_patch *Q = &pt->patch[pt->patch_of_face[f]];
            out->face_pole[f] = i;
            out->face_slot[f] = -1 - j;
            out->cv_off[f] = off;
            memcpy(out->cv + off, pt->cv + Q->cv_off, sizeof(int) * (size_t)Q->ncv);
            int k = Q->ncv;
            for (int l = 0; l < P->ncp; ++l) {
                int at = index_of(pt->cv + Q->cv_off, Q->ncv, P->cp[l]);
                if (at < 0) {
                    at = k++;
                    out->cv[off + at] = P->cp[l];
                }
                out->fill_pos[off + l] = at;
            }
            out->ncv[f] = k;
            off += k;
        }
    }
    for (int f = 0; f < m->nf; ++f)
        if (out->ncv[f] > out->max_cv) out->max_cv = out->ncv[f];
    out->bytes = sizeof(int) * (4 * (size_t)m->nf + 2 * (size_t)off);
    for (int i = 0; i < out->npoles; ++i)
        out->bytes += sizeof(double) * ((size_t)OSDM_FILL_NMONO * out->pole[i].ncp + 6 * (size_t)out->pole[i].nband) +
                      sizeof(int) * (size_t)out->pole[i].ncp;
    if (st) osdm_poles_free(out);
    return st;
}

/* ------------------------------------------------------------------ evaluation */

/* xi's jets on star face j at (u, v): the inversion's map, turning into the linear map near p. */
static void star_jet(const osdm_pole *P, int j, double u, double v, int nderiv, double px[6], double py[6])
{
    static const double G[3][2] = {{-1, -1}, {1, 0}, {0, 1}};
    const int cp = P->star_corner[j], ka = (cp + 1) % 3, kb = (cp + 2) % 3;
    const double lam[3] = {1 - u - v, u, v};
    const double complex A = P->star_ac[4 * j] + I * P->star_ac[4 * j + 1];
    const double complex B = P->star_ac[4 * j + 2] + I * P->star_ac[4 * j + 3];
    const double L = 1 - lam[cp], Lu = -G[cp][0], Lv = -G[cp][1];
    /* linear map: xi_lin = s (l_a / A + l_b / B) */
    double complex lin[6] = {P->s * (lam[ka] / A + lam[kb] / B), P->s * (G[ka][0] / A + G[kb][0] / B),
                             P->s * (G[ka][1] / A + G[kb][1] / B), 0, 0, 0};
    double complex out[6];
    memcpy(out, lin, sizeof lin);
    if (L > POLE_LIN_LO) {
        const double complex D = lam[ka] * A + lam[kb] * B, Du = G[ka][0] * A + G[kb][0] * B,
                             Dv = G[ka][1] * A + G[kb][1] * B, q = 1 / D;
        const double N[6] = {L * L, 2 * L * Lu, 2 * L * Lv, 2 * Lu * Lu, 2 * Lu * Lv, 2 * Lv * Lv};
        const double complex Q[6] = {q, -Du * q * q, -Dv * q * q, 2 * Du * Du * q * q * q, 2 * Du * Dv * q * q * q,
                                     2 * Dv * Dv * q * q * q};
        double complex rat[6] = {P->s * N[0] * Q[0], P->s * (N[1] * Q[0] + N[0] * Q[1]),
                                 P->s * (N[2] * Q[0] + N[0] * Q[2]),
                                 P->s * (N[3] * Q[0] + 2 * N[1] * Q[1] + N[0] * Q[3]),
                                 P->s * (N[4] * Q[0] + N[1] * Q[2] + N[2] * Q[1] + N[0] * Q[4]),
                                 P->s * (N[5] * Q[0] + 2 * N[2] * Q[2] + N[0] * Q[5])};
        if (L >= POLE_LIN_HI) {
            memcpy(out, rat, sizeof rat);
        } else {
            double sm[3], w = POLE_LIN_HI - POLE_LIN_LO;
            osdm_fill_smoothstep((L - POLE_LIN_LO) / w, sm);
            const double b[6] = {sm[0], sm[1] / w * Lu, sm[1] / w * Lv, sm[2] / (w * w) * Lu * Lu,
                                 sm[2] / (w * w) * Lu * Lv, sm[2] / (w * w) * Lv * Lv};
            double dr[6], di[6], jr[6], ji[6];
            for (int i = 0; i < 6; ++i) {
                dr[i] = creal(rat[i] - lin[i]);
                di[i] = cimag(rat[i] - lin[i]);
            }
            osdm_jet_mul(b, dr, 2, jr);
            osdm_jet_mul(b, di, 2, ji);
            for (int i = 0; i < 6; ++i) out[i] = lin[i] + jr[i] + I * ji[i];
        }
    }
    for (int i = 0; i < 6; ++i) {
        const int keep = i == 0 || (i < 3 && nderiv >= 1) || nderiv >= 2;
        px[i] = keep ? creal(out[i]) : 0;
        py[i] = keep ? cimag(out[i]) : 0;
    }
}

osdm_status osdm_poles_eval_basis(const osdm_poles *p, const osdm_patch_table *pt, int f, double u, double v,
                                  int nderiv, double *w, osdm_patch_ws *ws, osdm_error *err)
{
    const osdm_pole *P = &p->pole[p->face_pole[f]];
    const int slot = p->face_slot[f], ncv = p->ncv[f], *pos = p->fill_pos + p->cv_off[f];
    const int nm = OSDM_FILL_NMONO, rows = nderiv >= 2 ? 6 : (nderiv >= 1 ? 3 : 1);
    memset(w, 0, sizeof(double) * 6 * (size_t)ncv);
    double px[6], py[6], b[6] = {1, 0, 0, 0, 0, 0}, mono[6 * OSDM_FILL_NMONO];
    int blend = 0;
    if (slot < 0) { /* band face: the spline, blended */
        const int j = -1 - slot, pp = pt->patch_of_face[f], nq = pt->patch[pp].ncv;
        const double *q = P->band_q + 6 * j;
        const double e[4] = {q[2] - q[0], q[3] - q[1], q[4] - q[0], q[5] - q[1]};
        const double x[2] = {q[0] + u * e[0] + v * e[2], q[1] + u * e[1] + v * e[3]};
        const double d[2] = {x[0] - P->c[0], x[1] - P->c[1]};
        double *wf = malloc(sizeof(double) * 6 * (size_t)nq);
        if (!wf) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        osdm_status st = osdm_patch_eval_basis(pt, pp, u, v, nderiv, 0, wf, NULL, ws, err);
        if (!st)
            for (int r = 0; r < 6; ++r)
                for (int i = 0; i < nq; ++i) w[r * ncv + i] = wf[r * nq + i];
        free(wf);
        if (st) return st;
        if (hypot(d[0], d[1]) <= P->r_in) return OSDM_OK;
        osdm_fill_radial_step(d, P->r_in, P->r_out, e, nderiv, b);
        inversion_jet(P, x, e, nderiv, px, py);
        blend = 1;
    } else {
        star_jet(P, slot, u, v, nderiv, px, py);
    }
    osdm_fill_monomial_jets(px, py, nderiv, mono);
    double pj[6], fj[6], dj[6], bj[6];
    for (int l = 0; l < P->ncp; ++l) {
        const int i = pos[l];
        for (int r = 0; r < 6; ++r) {
            double s = 0;
            if (r < rows)
                for (int mm = 0; mm < nm; ++mm) s += P->coef[mm * P->ncp + l] * mono[6 * mm + r];
            pj[r] = s;
        }
        if (!blend) {
            for (int r = 0; r < 6; ++r) w[r * ncv + i] = pj[r];
            continue;
        }
        for (int r = 0; r < 6; ++r) {
            fj[r] = w[r * ncv + i];
            dj[r] = pj[r] - fj[r];
        }
        osdm_jet_mul(b, dj, nderiv, bj);
        for (int r = 0; r < 6; ++r) w[r * ncv + i] = fj[r] + (r < rows ? bj[r] : 0);
    }
    /* (every control point of a band face's patch is one of the fill's: the fill's are their union) */
    return OSDM_OK;
}

int osdm_poles_in_disk(const osdm_poles *p, int f, double u, double v)
{
    if (!osdm_poles_has(p, f)) return 0;
    const osdm_pole *P = &p->pole[p->face_pole[f]];
    const int slot = p->face_slot[f];
    if (slot >= 0) return 1;
    const double *q = P->band_q + 6 * (-1 - slot);
    const double l0 = 1 - u - v;
    const double x[2] = {l0 * q[0] + u * q[2] + v * q[4], l0 * q[1] + u * q[3] + v * q[5]};
    return hypot(x[0] - P->c[0], x[1] - P->c[1]) > P->r_in;
}
