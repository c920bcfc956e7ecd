/* refine.c: edge-midpoint refinement of the domain, the refined vertices'
 * stencils, and the input-face -> child map with point location (refine.h). */
#include "refine.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

void osdm_refinement_free(osdm_refinement *r)
{
    if (!r) return;
    free(r->tri);
    free(r->pos);
    free(r->parent);
    free(r->bary);
    free(r->vedge);
    memset(r, 0, sizeof *r);
}

osdm_status osdm_refinement_init(const osdm_mesh *m, osdm_refinement *r, osdm_error *err)
{
    memset(r, 0, sizeof *r);
    r->nv_in = r->nv = m->nv;
    r->nf_in = r->nf = m->nf;
    r->cap_v = m->nv + 16;
    r->cap_f = m->nf + 32;
    r->tri = malloc(sizeof(int) * 3 * (size_t)r->cap_f);
    r->pos = m->pos ? malloc(sizeof(double) * 3 * (size_t)r->cap_v) : NULL;
    r->parent = malloc(sizeof(int) * (size_t)r->cap_f);
    r->bary = malloc(sizeof(double) * 9 * (size_t)r->cap_f);
    r->vedge = malloc(sizeof(int) * 2 * (size_t)(r->cap_v - r->nv_in));
    if (!r->tri || (m->pos && !r->pos) || !r->parent || !r->bary || !r->vedge) {
        osdm_refinement_free(r);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    memcpy(r->tri, m->tri, sizeof(int) * 3 * (size_t)m->nf);
    if (m->pos) memcpy(r->pos, m->pos, sizeof(double) * 3 * (size_t)m->nv);
    for (int t = 0; t < m->nf; ++t) {
        r->parent[t] = t;
        for (int k = 0; k < 9; ++k) r->bary[9 * t + k] = (k % 4 == 0); /* identity rows */
    }
    return OSDM_OK;
}

static int grow(osdm_refinement *r)
{
    if (r->nv == r->cap_v) {
        int cv = 2 * r->cap_v;
        if (r->pos) {
            double *p = realloc(r->pos, sizeof(double) * 3 * (size_t)cv);
            if (!p) return -1;
            r->pos = p;
        }
        int *e = realloc(r->vedge, sizeof(int) * 2 * (size_t)(cv - r->nv_in));
        if (!e) return -1;
        r->vedge = e;
        r->cap_v = cv;
    }
    if (r->nf + 2 > r->cap_f) {
        int cf = 2 * r->cap_f + 2;
        int *t = realloc(r->tri, sizeof(int) * 3 * (size_t)cf);
        if (t) r->tri = t;
        int *p = realloc(r->parent, sizeof(int) * (size_t)cf);
        if (p) r->parent = p;
        double *b = realloc(r->bary, sizeof(double) * 9 * (size_t)cf);
        if (b) r->bary = b;
        if (!t || !p || !b) return -1;
        r->cap_f = cf;
    }
    return 0;
}

int osdm_refinement_split(osdm_refinement *r, int a, int b, osdm_error *err)
{
    int fa = -1, ka = -1, fb = -1, kb = -1; /* faces with a -> b and b -> a, corner of the edge's origin */
    for (int t = 0; t < r->nf; ++t)
        for (int k = 0; k < 3; ++k) {
            const int x = r->tri[3 * t + k], y = r->tri[3 * t + (k + 1) % 3];
            if (x == a && y == b) fa = t, ka = k;
            if (x == b && y == a) fb = t, kb = k;
        }
    if (fa < 0 && fb < 0) return -1;
    if (grow(r)) {
        osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        return -2;
    }
    const int mv = r->nv++;
    r->vedge[2 * (mv - r->nv_in)] = a;
    r->vedge[2 * (mv - r->nv_in) + 1] = b;
    if (r->pos)
        for (int c = 0; c < 3; ++c) r->pos[3 * mv + c] = 0.5 * (r->pos[3 * a + c] + r->pos[3 * b + c]);
    const int fs[2] = {fa, fb}, ks[2] = {ka, kb};
    for (int i = 0; i < 2; ++i) {
        const int t = fs[i], k = ks[i];
        if (t < 0) continue;
        /* face (x, y, z) with x -> y the split edge: (x, m, z) keeps t, (m, y, z) is new */
        const int kx = k, ky = (k + 1) % 3, kz = (k + 2) % 3, n = r->nf++;
        const int x = r->tri[3 * t + kx], y = r->tri[3 * t + ky], z = r->tri[3 * t + kz];
        double bx[3], by[3], bz[3], bm[3];
        memcpy(bx, r->bary + 9 * t + 3 * kx, sizeof bx);
        memcpy(by, r->bary + 9 * t + 3 * ky, sizeof by);
        memcpy(bz, r->bary + 9 * t + 3 * kz, sizeof bz);
        for (int c = 0; c < 3; ++c) bm[c] = 0.5 * (bx[c] + by[c]);
        r->tri[3 * t] = x;
        r->tri[3 * t + 1] = mv;
        r->tri[3 * t + 2] = z;
        memcpy(r->bary + 9 * t, bx, sizeof bx);
        memcpy(r->bary + 9 * t + 3, bm, sizeof bm);
        memcpy(r->bary + 9 * t + 6, bz, sizeof bz);
        r->tri[3 * n] = mv;
        r->tri[3 * n + 1] = y;
        r->tri[3 * n + 2] = z;
        r->parent[n] = r->parent[t];
        memcpy(r->bary + 9 * n, bm, sizeof bm);
        memcpy(r->bary + 9 * n + 3, by, sizeof by);
        memcpy(r->bary + 9 * n + 6, bz, sizeof bz);
    }
    return mv;
}

int osdm_refinement_flip(osdm_refinement *r, int a, int b)
{
    int fa = -1, ka = -1, fb = -1, kb = -1;
    for (int t = 0; t < r->nf; ++t)
        for (int k = 0; k < 3; ++k) {
            const int x = r->tri[3 * t + k], y = r->tri[3 * t + (k + 1) % 3];
            if (x == a && y == b) fa = t, ka = k;
            if (x == b && y == a) fb = t, kb = k;
        }
    if (fa < 0 || fb < 0 || r->parent[fa] != r->parent[fb]) return -1;
    /* (a, b, c) and (b, a, d) become (a, d, c) and (d, b, c) */
    double ba[3], bb[3], bc[3], bd[3];
    memcpy(ba, r->bary + 9 * fa + 3 * ka, sizeof ba);
    memcpy(bb, r->bary + 9 * fa + 3 * ((ka + 1) % 3), sizeof bb);
    memcpy(bc, r->bary + 9 * fa + 3 * ((ka + 2) % 3), sizeof bc);
    memcpy(bd, r->bary + 9 * fb + 3 * ((kb + 2) % 3), sizeof bd);
    const int c = r->tri[3 * fa + (ka + 2) % 3], d = r->tri[3 * fb + (kb + 2) % 3];
    const int t1[3] = {a, d, c}, t2[3] = {d, b, c};
    const double *b1[3] = {ba, bd, bc}, *b2[3] = {bd, bb, bc};
    for (int k = 0; k < 3; ++k) {
        r->tri[3 * fa + k] = t1[k];
        memcpy(r->bary + 9 * fa + 3 * k, b1[k], sizeof ba);
        r->tri[3 * fb + k] = t2[k];
        memcpy(r->bary + 9 * fb + 3 * k, b2[k], sizeof ba);
    }
    return 0;
}

int osdm_refinement_star(const osdm_refinement *r, int v, int *nb, int *ln, int cap, int *nl)
{
    int n = 0;
    *nl = 0;
    for (int t = 0; t < r->nf; ++t)
        for (int k = 0; k < 3; ++k)
            if (r->tri[3 * t + k] == v) {
                if (n < cap) {
                    nb[n] = r->tri[3 * t + (k + 1) % 3];
                    ln[(*nl)++] = r->tri[3 * t + (k + 1) % 3];
                    ln[(*nl)++] = r->tri[3 * t + (k + 2) % 3];
                }
                ++n;
            }
    return n;
}

int osdm_refinement_split_star(osdm_refinement *r, int v, int red, osdm_error *err)
{
    int cap = 0, n, nl;
    for (int t = 0; t < r->nf; ++t)
        for (int k = 0; k < 3; ++k) cap += r->tri[3 * t + k] == v;
    int *nb = malloc(sizeof(int) * (size_t)(4 * cap + 1)), *ln = nb + cap, *mid = nb + 3 * cap;
    if (!nb) {
        osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        return -1;
    }
    n = osdm_refinement_star(r, v, nb, ln, cap, &nl);
    int rc = 0;
    for (int i = 0; i < n && !rc; ++i)
        if ((mid[i] = osdm_refinement_split(r, v, nb[i], err)) == -2) rc = -1;
    for (int i = 0; i < n && !rc; ++i)
        if (osdm_refinement_split(r, ln[2 * i], ln[2 * i + 1], err) == -2) rc = -1;
    for (int i = 0; i < n && !rc && red; ++i) { /* star face i = (v, a, b): the diagonal m_a - b or m_b - a */
        int j = 0;
        while (j < n && nb[j] != ln[2 * i + 1]) ++j;
        if (j == n || mid[i] < 0 || mid[j] < 0) continue;
        if (osdm_refinement_flip(r, mid[i], ln[2 * i + 1])) osdm_refinement_flip(r, mid[j], ln[2 * i]);
    }
    free(nb);
    return rc;
}

osdm_status osdm_refinement_mesh(const osdm_refinement *r, osdm_mesh **out, osdm_error *err)
{
    osdm_mesh_desc d = {r->nv, r->pos, r->nf, NULL, r->tri};
    osdm_status st = osdm_mesh_create(&d, out, err);
    if (st) return st;
    if ((*out)->nreoriented || memcmp((*out)->tri, r->tri, sizeof(int) * 3 * (size_t)r->nf)) {
        osdm_mesh_destroy(*out);
        *out = NULL;
        return osdm_fail(err, OSDM_ERR_NUMERICAL, "refinement: the refined mesh does not keep its triangles");
    }
    return OSDM_OK;
}

int osdm_refinement_vertex_stencil(const osdm_refinement *r, int v, int *idx, double *w, int cap)
{
    enum { DEPTH = 64 };
    int sv[DEPTH], top = 0, n = 0;
    double sw[DEPTH];
    sv[top] = v;
    sw[top++] = 1;
    while (top > 0) { /* refined vertices expand into the two ends of their edge */
        const int x = sv[--top];
        const double wx = sw[top];
        if (x >= r->nv_in) {
            if (top + 2 > DEPTH) return -1;
            for (int e = 0; e < 2; ++e) {
                sv[top] = r->vedge[2 * (x - r->nv_in) + e];
                sw[top++] = 0.5 * wx;
            }
            continue;
        }
        int j = 0;
        while (j < n && idx[j] != x) ++j;
        if (j == n) {
            if (n == cap) return -1;
            idx[n] = x;
            w[n++] = 0;
        }
        w[j] += wx;
    }
    return n;
}

/* The transition across refined half-edge h of atlas a (its corners laid out): the identity
 * between children of one parent (they share its frame) and off the domain, else a
 * translation matching the shared vertex (translation atlases: it stays one) or the rigid map
 * matching the shared edge. */
static osdm_rigid2 refined_transition(const osdm_refinement *r, const osdm_mesh *rm, const osdm_atlas *a, int h)
{
    const int g = rm->twin[h], t = h / 3;
    if (g < 0 || r->parent[g / 3] == r->parent[t] || !a->in_domain[t] || !a->in_domain[g / 3])
        return osdm_rigid2_identity();
    if (!a->translation_only) return osdm_atlas_rigid_across(a, h, g);
    /* origin(h) is corner h % 3 of t and corner (g % 3 + 1) % 3 of g's face */
    const double *p = a->corner + 6 * t + 2 * (h % 3), *q = a->corner + 6 * (g / 3) + 2 * ((g % 3 + 1) % 3);
    const osdm_rigid2 m = {1, 0, p[0] - q[0], p[1] - q[1]};
    return m;
}

osdm_status osdm_atlas_refine(const osdm_refinement *r, const osdm_mesh *rm, const osdm_atlas *a, osdm_atlas *out,
                              osdm_error *err)
{
    memset(out, 0, sizeof *out);
    const int nf = rm->nf, nv = rm->nv;
    out->nf = nf;
    out->nv = nv;
    out->translation_only = a->translation_only;
    out->corner = malloc(sizeof(double) * 6 * (size_t)nf);
    out->to_face = malloc(sizeof(osdm_rigid2) * 3 * (size_t)nf);
    out->in_domain = malloc((size_t)nf);
    out->flipped = calloc((size_t)nf + 1, 1);
    out->vertex_order = calloc((size_t)nv, sizeof(int));
    out->angle_sum = calloc((size_t)nv, sizeof(double));
    if (!out->corner || !out->to_face || !out->in_domain || !out->flipped || !out->vertex_order || !out->angle_sum) {
        osdm_atlas_free(out);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    for (int t = 0; t < nf; ++t) {
        const int P = r->parent[t];
        const double *q = a->corner + 6 * P;
        for (int k = 0; k < 3; ++k) {
            const double *l = r->bary + 9 * t + 3 * k;
            out->corner[6 * t + 2 * k] = l[0] * q[0] + l[1] * q[2] + l[2] * q[4];
            out->corner[6 * t + 2 * k + 1] = l[0] * q[1] + l[1] * q[3] + l[2] * q[5];
        }
        out->in_domain[t] = a->in_domain[P];
        out->flipped[t] = a->flipped[P];
    }
    for (int h = 0; h < 3 * nf; ++h) out->to_face[h] = refined_transition(r, rm, out, h);
    for (int v = 0; v < nv && v < a->nv; ++v) out->vertex_order[v] = a->vertex_order[v];
    osdm_atlas_angle_sums(rm, out);
    return OSDM_OK;
}

#define REFINE_TWO_PI 6.28318530717958647692

/* zeta = (x, y)^e on the principal branch, or (when near is given) the root of (x, y) nearest it. */
static void zeta_root(double x, double y, double e, int k, const double *near, double z[2])
{
    const double r = hypot(x, y), th = atan2(y, x);
    z[0] = z[1] = 0;
    if (!(r > 0)) return;
    double best = INFINITY;
    for (int j = 0; j <= (near ? k : 0); ++j) {
        const double an = e * (th + REFINE_TWO_PI * j), cx = pow(r, e) * cos(an), cy = pow(r, e) * sin(an);
        const double d = near ? hypot(cx - near[0], cy - near[1]) : 0;
        if (d < best) {
            best = d;
            z[0] = cx;
            z[1] = cy;
        }
    }
}

osdm_status osdm_atlas_zeta_midpoints(const osdm_refinement *r, const osdm_mesh *rm, osdm_atlas *a, const int *zero,
                                      int nzero, int *placed, osdm_error *err)
{
    const int nf = rm->nf, nv = rm->nv;
    if (placed) *placed = 0;
    if (!a->translation_only) return OSDM_OK;
    double *wv = malloc(sizeof(double) * 2 * (size_t)(nv + 1)), *T = malloc(sizeof(double) * 2 * (size_t)(nf + 1));
    double *save = malloc(sizeof(double) * 6 * (size_t)(nf + 1));
    int *queue = malloc(sizeof(int) * (size_t)(nf + 1));
    /* seen: 1 in the region, 2 reached; has: a vertex laid out in wv */
    unsigned char *seen = calloc((size_t)nf + 1, 1), *has = calloc((size_t)nv + 1, 1);
    unsigned char *pmark = calloc((size_t)r->nf_in + 1, 1), *nbm = calloc((size_t)nv + 1, 1);
    osdm_status st = OSDM_OK;
    if (!wv || !T || !save || !queue || !seen || !has || !pmark || !nbm) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int i = 0; i < nzero; ++i) {
        const int z = zero[i], k = z >= 0 && z < nv ? a->vertex_order[z] : 0;
        if (k < 1 || z >= r->nv_in) continue;
        /* z's input star: an input face holds z iff one of its children has it as a corner
         * (f0: the first such child); z's neighbours are the other input vertices of those children */
        int f0 = -1;
        memset(pmark, 0, (size_t)r->nf_in);
        memset(nbm, 0, (size_t)nv);
        for (int t = 0; t < nf; ++t)
            for (int c = 0; c < 3; ++c)
                if (rm->tri[3 * t + c] == z) {
                    pmark[r->parent[t]] = 1;
                    if (f0 < 0) f0 = t;
                }
        if (f0 < 0) continue;
        for (int t = 0; t < nf; ++t)
            for (int c = 0; c < 3 && pmark[r->parent[t]]; ++c)
                if (rm->tri[3 * t + c] < r->nv_in && rm->tri[3 * t + c] != z) nbm[rm->tri[3 * t + c]] = 1;
        int ok = 0;
        /* first with the midpoints of the star's rim moved too (into the faces across it), then
         * without them */
        for (int rim = 1; rim >= 0 && !ok; --rim) {
            /* the region, laid out in one frame (translations only: w is single-valued round a
             * zero) from a child at z: the star's children, with `rim` also the faces holding a
             * rim midpoint */
            for (int t = 0; t < nf; ++t) {
                seen[t] = pmark[r->parent[t]];
                for (int c = 0; c < 3 && rim && !seen[t]; ++c) {
                    const int v = rm->tri[3 * t + c];
                    seen[t] = v >= r->nv_in && nbm[r->vedge[2 * (v - r->nv_in)]] && nbm[r->vedge[2 * (v - r->nv_in) + 1]];
                }
            }
            memset(has, 0, (size_t)nv);
            int head = 0, tail = 0;
            queue[tail++] = f0;
            T[2 * f0] = T[2 * f0 + 1] = 0;
            seen[f0] = 2;
            while (head < tail) {
                const int t = queue[head++];
                for (int c = 0; c < 3; ++c) {
                    const int v = rm->tri[3 * t + c];
                    if (!has[v]) {
                        has[v] = 1;
                        wv[2 * v] = a->corner[6 * t + 2 * c] + T[2 * t];
                        wv[2 * v + 1] = a->corner[6 * t + 2 * c + 1] + T[2 * t + 1];
                    }
                    const int g = rm->twin[3 * t + c];
                    if (g < 0 || seen[g / 3] != 1) continue;
                    seen[g / 3] = 2; /* to_face[3t + c] takes g's face's frame into t's */
                    T[2 * (g / 3)] = T[2 * t] + a->to_face[3 * t + c].tx;
                    T[2 * (g / 3) + 1] = T[2 * t + 1] + a->to_face[3 * t + c].ty;
                    queue[tail++] = g / 3;
                }
            }
            const double e = 1.0 / (k + 1), wz[2] = {wv[2 * z], wv[2 * z + 1]};
            for (int m = r->nv_in; m < nv; ++m) {
                const int ea = r->vedge[2 * (m - r->nv_in)], eb = r->vedge[2 * (m - r->nv_in) + 1];
                if (!has[m] || !has[ea] || !has[eb] || (!rim && ea < r->nv_in && eb < r->nv_in && ea != z && eb != z))
                    continue;
                double za[2], zb[2];
                zeta_root(wv[2 * ea] - wz[0], wv[2 * ea + 1] - wz[1], e, k, NULL, za);
                zeta_root(wv[2 * eb] - wz[0], wv[2 * eb + 1] - wz[1], e, k, za, zb);
                const double mx = 0.5 * (za[0] + zb[0]), my = 0.5 * (za[1] + zb[1]), rr = pow(hypot(mx, my), k + 1);
                const double th = (k + 1) * atan2(my, mx);
                wv[2 * m] = wz[0] + rr * cos(th);
                wv[2 * m + 1] = wz[1] + rr * sin(th);
            }
            ok = 1;
            int written = 0; /* the region's faces written, their old corners in save */
            for (int h = 0; h < tail && ok; ++h, ++written) {
                const int t = queue[h];
                double *q = a->corner + 6 * t;
                memcpy(save + 6 * h, q, sizeof(double) * 6);
                for (int c = 0; c < 3; ++c) {
                    q[2 * c] = wv[2 * rm->tri[3 * t + c]] - T[2 * t];
                    q[2 * c + 1] = wv[2 * rm->tri[3 * t + c] + 1] - T[2 * t + 1];
                }
                ok = (q[2] - q[0]) * (q[5] - q[1]) - (q[3] - q[1]) * (q[4] - q[0]) > 0;
            }
            for (int h = 0; h < written && !ok; ++h) memcpy(a->corner + 6 * queue[h], save + 6 * h, sizeof(double) * 6);
        }
        if (ok && placed) ++*placed;
    }
    for (int h = 0; h < 3 * nf; ++h) a->to_face[h] = refined_transition(r, rm, a, h);
    osdm_atlas_angle_sums(rm, a);
done:
    free(wv);
    free(T);
    free(save);
    free(queue);
    free(seen);
    free(has);
    free(pmark);
    free(nbm);
    return st;
}

/* Inverse of the 3 x 3 matrix B (rows: the child's corners over the parent's barycentrics). */
static int invert3(const double *B, double *inv)
{
    const double a = B[0], b = B[1], c = B[2], d = B[3], e = B[4], f = B[5], g = B[6], h = B[7], i = B[8];
    const double A = e * i - f * h, Bc = -(d * i - f * g), C = d * h - e * g;
    const double det = a * A + b * Bc + c * C;
    if (!(fabs(det) > 1e-300)) return -1;
    inv[0] = A / det;
    inv[1] = -(b * i - c * h) / det;
    inv[2] = (b * f - c * e) / det;
    inv[3] = Bc / det;
    inv[4] = (a * i - c * g) / det;
    inv[5] = -(a * f - c * d) / det;
    inv[6] = C / det;
    inv[7] = -(a * h - b * g) / det;
    inv[8] = (a * e - b * d) / det;
    return 0;
}

void osdm_facemap_free(osdm_facemap *fm)
{
    if (!fm) return;
    free(fm->off);
    free(fm->child);
    free(fm->inv);
    memset(fm, 0, sizeof *fm);
}

osdm_status osdm_facemap_create(const osdm_refinement *r, osdm_facemap *out, osdm_error *err)
{
    memset(out, 0, sizeof *out);
    out->nf_in = r->nf_in;
    out->off = calloc((size_t)r->nf_in + 1, sizeof(int));
    out->child = malloc(sizeof(int) * (size_t)r->nf);
    out->inv = malloc(sizeof(double) * 9 * (size_t)r->nf);
    if (!out->off || !out->child || !out->inv) {
        osdm_facemap_free(out);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    for (int t = 0; t < r->nf; ++t) out->off[r->parent[t] + 1]++;
    for (int f = 0; f < r->nf_in; ++f) out->off[f + 1] += out->off[f];
    int *fill = malloc(sizeof(int) * (size_t)r->nf_in + 1);
    if (!fill) {
        osdm_facemap_free(out);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    memcpy(fill, out->off, sizeof(int) * (size_t)r->nf_in);
    for (int t = 0; t < r->nf; ++t) { /* children in id order: the input face's own id first */
        const int k = fill[r->parent[t]]++;
        out->child[k] = t;
        if (invert3(r->bary + 9 * t, out->inv + 9 * k)) {
            free(fill);
            osdm_facemap_free(out);
            return osdm_fail(err, OSDM_ERR_NUMERICAL, "refinement: degenerate child face %d", t);
        }
    }
    free(fill);
    return OSDM_OK;
}

int osdm_facemap_locate(const osdm_facemap *fm, int f, double u, double v, double *u2, double *v2, double J[4])
{
    const double lam[3] = {1 - u - v, u, v};
    int best = fm->off[f];
    double best_min = -INFINITY, mu_best[3] = {lam[0], lam[1], lam[2]};
    for (int k = fm->off[f]; k < fm->off[f + 1]; ++k) {
        const double *M = fm->inv + 9 * k;
        double mu[3];
        for (int c = 0; c < 3; ++c) mu[c] = lam[0] * M[c] + lam[1] * M[3 + c] + lam[2] * M[6 + c];
        const double mn = fmin(mu[0], fmin(mu[1], mu[2]));
        if (mn > best_min) {
            best_min = mn;
            best = k;
            memcpy(mu_best, mu, sizeof mu);
        }
    }
    const double *M = fm->inv + 9 * best;
    *u2 = mu_best[1];
    *v2 = mu_best[2];
    /* d mu / du = (-1, 1, 0) M, d mu / dv = (-1, 0, 1) M */
    J[0] = M[4] - M[1];
    J[1] = M[7] - M[1];
    J[2] = M[5] - M[2];
    J[3] = M[8] - M[2];
    return best;
}

void osdm_facemap_apply_jacobian(const double J[4], int nderiv, double *rows, size_t stride, int count)
{
    const double a = J[0], b = J[1], c = J[2], d = J[3];
    for (int i = 0; i < count; ++i) {
        double *p = rows + i;
        if (nderiv >= 1) {
            const double pu = p[stride], pv = p[2 * stride];
            p[stride] = a * pu + c * pv;
            p[2 * stride] = b * pu + d * pv;
        }
        if (nderiv >= 2) {
            const double uu = p[3 * stride], uv = p[4 * stride], vv = p[5 * stride];
            p[3 * stride] = a * a * uu + 2 * a * c * uv + c * c * vv;
            p[4 * stride] = a * b * uu + (a * d + b * c) * uv + c * d * vv;
            p[5 * stride] = b * b * uu + 2 * b * d * uv + d * d * vv;
        }
    }
}
