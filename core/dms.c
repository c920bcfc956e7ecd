/* dms.c: the DMS basis over a planar triangulation with per-vertex knot
 * clouds: domain creation (the compiled, deduplicated graph of simplex
 * splines), evaluation per face or per point, knot validity and knot
 * generation. See dms.h; the simplex-spline primitives live in simplex.c. */
#include "dms.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dms_internal.h"
#include "error.h"
#include "simplex.h"

/* Node under construction (doubles, before rounding the box). */
typedef struct build_rec {
    dms_node nd;
    double bb[4];
    double hull[3 * DMS_MAX_LOCAL]; /* (nx, ny, c): outward unit normal, n . u <= c inside */
    int nhull;
} build_rec;

/* ------------------------------------------------------------------ beta */

void osdm_dms_beta_from_index(int n, int idx, int beta[3])
{
    int i = 0;
    for (int b0 = n; b0 >= 0; --b0)
        for (int b1 = n - b0; b1 >= 0; --b1, ++i)
            if (i == idx) {
                beta[0] = b0;
                beta[1] = b1;
                beta[2] = n - b0 - b1;
                return;
            }
    beta[0] = beta[1] = beta[2] = -1;
}

int osdm_dms_beta_index(int n, const int beta[3])
{
    int b0 = beta[0], b1 = beta[1], b2 = beta[2];
    if (b0 < 0 || b1 < 0 || b2 < 0 || b0 + b1 + b2 != n) return -1;
    /* rows b0' = n .. b0+1 hold (n - b0' + 1) entries each */
    int before = 0;
    for (int r = n; r > b0; --r) before += n - r + 1;
    return before + (n - b0 - b1);
}

/* ------------------------------------------------------------------ build */

typedef struct node_key {
    int v[3];        /* cloud vertices, increasing, -1 unused (at the end) */
    uint32_t m[3];   /* bit j: knot t_{v,j} */
} node_key;

typedef struct builder {
    osdm_dms_domain *d;
    int cap;         /* nodes capacity */
    node_key *keys;  /* per node */
    int hcap;        /* hash slots, power of two */
    int *hash;       /* node index or -1 */
    osdm_status status;
} builder;

static uint64_t key_hash(const node_key *k)
{
    uint64_t h = 1469598103934665603ull;
    for (int i = 0; i < 3; ++i) {
        h ^= (uint64_t)(uint32_t)k->v[i] * 0x9E3779B97F4A7C15ull;
        h = (h << 27 | h >> 37) * 0x100000001B3ull;
        h ^= (uint64_t)k->m[i] * 0xC2B2AE3D27D4EB4Full;
        h = (h << 31 | h >> 33) * 0x100000001B3ull;
    }
    return h ^ (h >> 29);
}

static int key_eq(const node_key *a, const node_key *b)
{
    return a->v[0] == b->v[0] && a->v[1] == b->v[1] && a->v[2] == b->v[2] &&
           a->m[0] == b->m[0] && a->m[1] == b->m[1] && a->m[2] == b->m[2];
}

static int hash_find(const builder *b, const node_key *k, int *slot)
{
    uint32_t h = (uint32_t)key_hash(k) & (uint32_t)(b->hcap - 1);
    for (;;) {
        int idx = b->hash[h];
        if (idx < 0) {
            *slot = (int)h;
            return -1;
        }
        if (key_eq(&b->keys[idx], k)) return idx;
        h = (h + 1) & (uint32_t)(b->hcap - 1);
    }
}

static int hash_grow(builder *b)
{
    int ncap = b->hcap * 2;
    int *nh = malloc((size_t)ncap * sizeof *nh);
    if (!nh) return -1;
    for (int i = 0; i < ncap; ++i) nh[i] = -1;
    for (int i = 0; i < b->d->nnodes; ++i) {
        uint32_t h = (uint32_t)key_hash(&b->keys[i]) & (uint32_t)(ncap - 1);
        while (nh[h] >= 0) h = (h + 1) & (uint32_t)(ncap - 1);
        nh[h] = i;
    }
    free(b->hash);
    b->hash = nh;
    b->hcap = ncap;
    return 0;
}

static float round_down(double x)
{
    float f = (float)x;
    if ((double)f > x) f = nextafterf(f, -INFINITY);
    return f;
}

static float round_up(double x)
{
    float f = (float)x;
    if ((double)f < x) f = nextafterf(f, INFINITY);
    return f;
}

static int append_node(builder *b, const build_rec *rec, const node_key *k)
{
    osdm_dms_domain *d = b->d;
    if (d->nnodes == b->cap) {
        int ncap = b->cap ? 2 * b->cap : 256;
        dms_node *nn = realloc(d->nodes, (size_t)ncap * sizeof *nn);
        if (!nn) return -1;
        d->nodes = nn;
        node_key *nk = realloc(b->keys, (size_t)ncap * sizeof *nk);
        if (!nk) return -1;
        b->keys = nk;
        b->cap = ncap;
    }
    if (2 * (d->nnodes + 1) > b->hcap && hash_grow(b) != 0) return -1;
    int slot;
    if (hash_find(b, k, &slot) >= 0) return -1; /* cannot happen */
    int idx = d->nnodes++;
    d->nodes[idx] = rec->nd;
    d->nodes[idx].bb[0] = round_down(rec->bb[0]);
    d->nodes[idx].bb[1] = round_up(rec->bb[1]);
    d->nodes[idx].bb[2] = round_down(rec->bb[2]);
    d->nodes[idx].bb[3] = round_up(rec->bb[3]);
    if (rec->nhull > 0) {
        if (d->nhull + rec->nhull > d->hull_cap) {
            int ncap = d->hull_cap ? 2 * d->hull_cap : 1024;
            while (ncap < d->nhull + rec->nhull) ncap *= 2;
            double *nh = realloc(d->hull, (size_t)ncap * 3 * sizeof *nh);
            if (!nh) return -1;
            d->hull = nh;
            d->hull_cap = ncap;
        }
        memcpy(d->hull + 3 * (size_t)d->nhull, rec->hull, (size_t)rec->nhull * 3 * sizeof(double));
        d->nodes[idx].hull_off = d->nhull;
        d->nodes[idx].hull_n = rec->nhull;
        d->nhull += rec->nhull;
    }
    b->keys[idx] = *k;
    b->hash[slot] = idx;
    return idx;
}

static const double *knot_pos(const osdm_dms_domain *d, int g) { return d->knots + 2 * (size_t)g; }

/* The key without global knot g. */
static node_key key_remove(const node_key *k, int n, int g)
{
    node_key r = *k;
    int v = g / (n + 1), j = g % (n + 1);
    for (int c = 0; c < 3; ++c)
        if (r.v[c] == v) {
            r.m[c] &= ~(1u << j);
            if (r.m[c] == 0) {
                for (int e = c; e < 2; ++e) {
                    r.v[e] = r.v[e + 1];
                    r.m[e] = r.m[e + 1];
                }
                r.v[2] = -1;
                r.m[2] = 0;
            }
            break;
        }
    return r;
}

/* Convex hull of m points (counter-clockwise, collinear points dropped) as
 * outward edge lines (nx, ny, c), unit normal, n . u <= c inside. */
static int hull_lines(const double *pts, int m, double *lines)
{
    int order[DMS_MAX_LOCAL], h[2 * DMS_MAX_LOCAL + 1];
    for (int i = 0; i < m; ++i) order[i] = i;
    for (int i = 1; i < m; ++i) { /* insertion sort by (x, y) */
        int x = order[i], j = i - 1;
        while (j >= 0 && (pts[2 * order[j]] > pts[2 * x] ||
                          (pts[2 * order[j]] == pts[2 * x] && pts[2 * order[j] + 1] > pts[2 * x + 1]))) {
            order[j + 1] = order[j];
            --j;
        }
        order[j + 1] = x;
    }
    int nh = 0;
    for (int pass = 0; pass < 2; ++pass) { /* lower chain, then upper chain */
        int start = nh;
        for (int t = 0; t < m; ++t) {
            int i = pass == 0 ? order[t] : order[m - 1 - t];
            while (nh >= start + 2 &&
                   osdm_orient2d_sign(pts + 2 * h[nh - 2], pts + 2 * h[nh - 1], pts + 2 * i) <= 0)
                --nh;
            h[nh++] = i;
        }
        --nh; /* the last point starts the other chain */
    }
    int ne = 0;
    for (int e = 0; e < nh; ++e) {
        const double *p = pts + 2 * h[e], *q = pts + 2 * h[(e + 1) % nh];
        double dx = q[0] - p[0], dy = q[1] - p[1], len = sqrt(dx * dx + dy * dy);
        if (!(len > 0.0)) continue;
        double nx = dy / len, ny = -dx / len;
        lines[3 * ne] = nx;
        lines[3 * ne + 1] = ny;
        lines[3 * ne + 2] = nx * p[0] + ny * p[1];
        ++ne;
    }
    return nh >= 3 ? ne : 0;
}

static int build_node(builder *b, const node_key *k)
{
    if (b->status != OSDM_OK) return -1;
    int slot;
    int found = hash_find(b, k, &slot);
    if (found >= 0) return found;
    osdm_dms_domain *d = b->d;
    const int n = d->n;
    int ids[DMS_MAX_LOCAL], cl[DMS_MAX_LOCAL];
    double pts[2 * DMS_MAX_LOCAL];
    int m = 0;
    build_rec rec;
    memset(&rec, 0, sizeof rec);
    double *bb = rec.bb;
    bb[0] = bb[2] = INFINITY;
    bb[1] = bb[3] = -INFINITY;
    for (int c = 0; c < 3 && k->v[c] >= 0; ++c)
        for (int j = 0; j <= n; ++j)
            if ((k->m[c] >> j) & 1u) {
                int g = k->v[c] * (n + 1) + j;
                const double *p = knot_pos(d, g);
                ids[m] = g;
                cl[m] = k->v[c];
                pts[2 * m] = p[0];
                pts[2 * m + 1] = p[1];
                if (p[0] < bb[0]) bb[0] = p[0];
                if (p[0] > bb[1]) bb[1] = p[0];
                if (p[1] < bb[2]) bb[2] = p[1];
                if (p[1] > bb[3]) bb[3] = p[1];
                ++m;
            }
    dms_node *nd = &rec.nd;
    nd->k = m - 3;
    nd->child[0] = nd->child[1] = nd->child[2] = -1;
    if (m == 3) {
        double a2 = fabs((pts[2] - pts[0]) * (pts[5] - pts[1]) - (pts[3] - pts[1]) * (pts[4] - pts[0]));
        int o = osdm_orient2d_sign(pts, pts + 2, pts + 4);
        if (a2 > 0.0 && o != 0) {
            /* store counter-clockwise: the half-open test is the same (side() is antisymmetric) */
            nd->w[0] = ids[0];
            nd->w[1] = ids[o > 0 ? 1 : 2];
            nd->w[2] = ids[o > 0 ? 2 : 1];
            nd->inv = 2.0 / a2;
        } else {
            nd->k = -1;
        }
    } else {
        int w[3];
        double lc[OSDM_SIMPLEX_NCOEF];
        if (osdm_simplex_choose_w(pts, cl, m, OSDM_SIMPLEX_W_CLOUDS, w) != 0 ||
            osdm_simplex_lambda_coefs(pts + 2 * w[0], pts + 2 * w[1], pts + 2 * w[2], lc) != 0) {
            nd->k = -1;
        } else {
            for (int j = 0; j < 3; ++j) nd->w[j] = ids[w[j]];
            nd->inv = lc[6];
            rec.nhull = hull_lines(pts, m, rec.hull);
            for (int j = 0; j < 3; ++j) {
                node_key ck = key_remove(k, n, ids[w[j]]);
                int ch = build_node(b, &ck);
                if (ch < 0) return -1;
                nd->child[j] = ch;
            }
        }
    }
    int idx = append_node(b, &rec, k);
    if (idx < 0) b->status = OSDM_ERR_OUT_OF_MEMORY;
    return idx;
}

/* ------------------------------------------------------------------ domain */

void osdm_dms_domain_destroy(osdm_dms_domain *d)
{
    if (!d) return;
    free(d->verts);
    free(d->faces);
    free(d->knots);
    free(d->nodes);
    free(d->hull);
    free(d->top);
    free(d->top_area);
    free(d->face_bb);
    free(d);
}

static osdm_status validate_desc(const osdm_dms_desc *desc, osdm_error *err)
{
    if (!desc) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms: no description");
    const int n = desc->degree;
    if (n < 0 || n > OSDM_DMS_MAX_DEGREE)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms: degree %d outside 0..%d", n,
                         OSDM_DMS_MAX_DEGREE);
    if (desc->nverts < 3 || desc->nfaces < 1 || !desc->verts || !desc->faces ||
        (n > 0 && !desc->knots))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT,
                         "dms: need >= 3 vertices, >= 1 face and their arrays (nverts %d, nfaces %d)",
                         desc->nverts, desc->nfaces);
    if ((long long)desc->nverts * (n + 1) > (1ll << 28) || desc->nfaces > (1 << 26))
        return osdm_fail(err, OSDM_ERR_LIMIT, "dms: domain too large");
    for (int i = 0; i < 2 * desc->nverts; ++i)
        if (!isfinite(desc->verts[i]))
            return osdm_fail(err, OSDM_ERR_NONFINITE, "dms: vertex %d is not finite", i / 2);
    for (long long i = 0; i < 2ll * desc->nverts * n; ++i)
        if (!isfinite(desc->knots[i]))
            return osdm_fail(err, OSDM_ERR_NONFINITE, "dms: knot %lld of vertex %lld is not finite",
                             (i / 2) % n + 1, i / 2 / n);
    for (int f = 0; f < desc->nfaces; ++f) {
        const int *t = desc->faces + 3 * f;
        for (int c = 0; c < 3; ++c)
            if (t[c] < 0 || t[c] >= desc->nverts)
                return osdm_fail(err, OSDM_ERR_INDEX_RANGE, "dms: face %d corner %d = %d outside [0,%d)",
                                 f, c, t[c], desc->nverts);
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
            return osdm_fail(err, OSDM_ERR_DEGENERATE_FACE, "dms: face %d repeats a corner", f);
        if (osdm_orient2d_sign(desc->verts + 2 * t[0], desc->verts + 2 * t[1],
                               desc->verts + 2 * t[2]) == 0)
            return osdm_fail(err, OSDM_ERR_DEGENERATE_FACE, "dms: face %d has zero area", f);
    }
    return OSDM_OK;
}

osdm_status osdm_dms_domain_create(const osdm_dms_desc *desc, osdm_dms_domain **out,
                                   osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms: no output pointer");
    *out = NULL;
    osdm_status s = validate_desc(desc, err);
    if (s != OSDM_OK) return s;
    const int n = desc->degree, nv = desc->nverts, nf = desc->nfaces;
    osdm_dms_domain *d = calloc(1, sizeof *d);
    if (!d) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "dms: out of memory");
    d->n = n;
    d->nv = nv;
    d->nf = nf;
    d->ncoef = osdm_dms_num_coefs(n);
    d->verts = malloc((size_t)nv * 2 * sizeof *d->verts);
    d->faces = malloc((size_t)nf * 3 * sizeof *d->faces);
    d->knots = malloc((size_t)nv * (n + 1) * 2 * sizeof *d->knots);
    d->top = malloc((size_t)nf * d->ncoef * sizeof *d->top);
    d->top_area = malloc((size_t)nf * d->ncoef * sizeof *d->top_area);
    d->face_bb = malloc((size_t)nf * 4 * sizeof *d->face_bb);
    builder b = {d, 0, NULL, 1024, NULL, OSDM_OK};
    b.hash = malloc((size_t)b.hcap * sizeof *b.hash);
    if (!d->verts || !d->faces || !d->knots || !d->top || !d->top_area || !d->face_bb || !b.hash) {
        free(b.hash);
        osdm_dms_domain_destroy(d);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "dms: out of memory");
    }
    for (int i = 0; i < b.hcap; ++i) b.hash[i] = -1;
    memcpy(d->verts, desc->verts, (size_t)nv * 2 * sizeof *d->verts);
    memcpy(d->faces, desc->faces, (size_t)nf * 3 * sizeof *d->faces);
    for (int v = 0; v < nv; ++v) {
        double *k = d->knots + 2 * (size_t)v * (n + 1);
        k[0] = desc->verts[2 * v];
        k[1] = desc->verts[2 * v + 1];
        for (int j = 1; j <= n; ++j) {
            k[2 * j] = desc->knots[2 * ((size_t)v * n + j - 1)];
            k[2 * j + 1] = desc->knots[2 * ((size_t)v * n + j - 1) + 1];
        }
    }
    for (int f = 0; f < nf && b.status == OSDM_OK; ++f) {
        const int *t = d->faces + 3 * f;
        double *bb = d->face_bb + 4 * f;
        bb[0] = bb[2] = INFINITY;
        bb[1] = bb[3] = -INFINITY;
        for (int c = 0; c < 3; ++c)
            for (int j = 0; j <= n; ++j) {
                const double *p = knot_pos(d, t[c] * (n + 1) + j);
                bb[0] = fmin(bb[0], p[0]);
                bb[1] = fmax(bb[1], p[0]);
                bb[2] = fmin(bb[2], p[1]);
                bb[3] = fmax(bb[3], p[1]);
            }
        for (int i = 0; i < d->ncoef; ++i) {
            int beta[3];
            osdm_dms_beta_from_index(n, i, beta);
            /* key: corners sorted by vertex id, prefix masks 0..b_c */
            int order[3] = {0, 1, 2};
            for (int a = 0; a < 2; ++a)
                for (int c = 0; c < 2 - a; ++c)
                    if (t[order[c]] > t[order[c + 1]]) {
                        int x = order[c];
                        order[c] = order[c + 1];
                        order[c + 1] = x;
                    }
            node_key k;
            for (int c = 0; c < 3; ++c) {
                k.v[c] = t[order[c]];
                k.m[c] = (2u << beta[order[c]]) - 1u;
            }
            d->top[f * d->ncoef + i] = build_node(&b, &k);
            const double *a = knot_pos(d, t[0] * (n + 1) + beta[0]);
            const double *bp = knot_pos(d, t[1] * (n + 1) + beta[1]);
            const double *c = knot_pos(d, t[2] * (n + 1) + beta[2]);
            d->top_area[f * d->ncoef + i] =
                0.5 * fabs((bp[0] - a[0]) * (c[1] - a[1]) - (bp[1] - a[1]) * (c[0] - a[0]));
        }
    }
    free(b.hash);
    free(b.keys);
    if (b.status != OSDM_OK) {
        osdm_dms_domain_destroy(d);
        return osdm_fail(err, b.status, "dms: out of memory while compiling the basis");
    }
    /* one node per cache line */
    dms_node *al = aligned_alloc(64, ((size_t)d->nnodes + 1) * sizeof *al);
    if (!al) {
        osdm_dms_domain_destroy(d);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "dms: out of memory");
    }
    if (d->nnodes) memcpy(al, d->nodes, (size_t)d->nnodes * sizeof *al);
    free(d->nodes);
    d->nodes = al;
    *out = d;
    return OSDM_OK;
}

int osdm_dms_degree(const osdm_dms_domain *d) { return d->n; }
int osdm_dms_num_faces(const osdm_dms_domain *d) { return d->nf; }
int osdm_dms_num_verts(const osdm_dms_domain *d) { return d->nv; }
int osdm_dms_num_nodes(const osdm_dms_domain *d) { return d->nnodes; }
size_t osdm_dms_graph_bytes(const osdm_dms_domain *d)
{
    return (size_t)d->nnodes * sizeof(dms_node) +
           (size_t)d->nhull * 3 * sizeof(double) +
           (size_t)d->nf * d->ncoef * (sizeof(int) + sizeof(double));
}

void osdm_dms_face_verts(const osdm_dms_domain *d, int face, int v[3])
{
    for (int c = 0; c < 3; ++c) v[c] = d->faces[3 * face + c];
}

void osdm_dms_knot(const osdm_dms_domain *d, int v, int j, double p[2])
{
    const double *k = knot_pos(d, v * (d->n + 1) + j);
    p[0] = k[0];
    p[1] = k[1];
}

void osdm_dms_control_knots(const osdm_dms_domain *d, int face, int idx, int *knot_ids,
                            double *pos, double *delta_area)
{
    int beta[3];
    osdm_dms_beta_from_index(d->n, idx, beta);
    int m = 0;
    for (int c = 0; c < 3; ++c)
        for (int j = 0; j < beta[c]; ++j, ++m) {
            int g = d->faces[3 * face + c] * (d->n + 1) + j;
            if (knot_ids) knot_ids[m] = g;
            if (pos) {
                pos[2 * m] = knot_pos(d, g)[0];
                pos[2 * m + 1] = knot_pos(d, g)[1];
            }
        }
    if (delta_area) *delta_area = d->top_area[face * d->ncoef + idx];
}

void osdm_dms_face_bbox(const osdm_dms_domain *d, int face, double bb[4])
{
    memcpy(bb, d->face_bb + 4 * face, 4 * sizeof *bb);
}

int osdm_dms_face_may_touch(const osdm_dms_domain *d, int face, const double u[2])
{
    const double *bb = d->face_bb + 4 * face;
    return u[0] >= bb[0] && u[0] <= bb[1] && u[1] >= bb[2] && u[1] <= bb[3];
}

/* ------------------------------------------------------------------ evaluation */

osdm_status osdm_dms_workspace_create(const osdm_dms_domain *d, osdm_dms_workspace **out,
                                      osdm_error *err)
{
    if (!d || !out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms workspace: NULL argument");
    osdm_dms_workspace *ws = calloc(1, sizeof *ws);
    if (!ws) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "dms workspace: out of memory");
    ws->d = d;
    ws->stamp = calloc((size_t)d->nnodes + 1, sizeof *ws->stamp);
    ws->val = malloc(((size_t)d->nnodes + 1) * 6 * sizeof *ws->val);
    ws->zval = calloc(((size_t)d->nnodes + 1) * 6, sizeof *ws->zval);
    if (!ws->stamp || !ws->val || !ws->zval) {
        osdm_dms_workspace_destroy(ws);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "dms workspace: out of memory");
    }
    *out = ws;
    return OSDM_OK;
}

void osdm_dms_workspace_destroy(osdm_dms_workspace *ws)
{
    if (!ws) return;
    free(ws->stamp);
    free(ws->val);
    free(ws->zval);
    free(ws);
}

typedef struct eval_ctx {
    const dms_node *nodes;
    const double *knots;
    const double *hull;
    uint32_t *stamp;
    double *val;
    uint32_t cur;
    double u[2];
    int nderiv;
} eval_ctx;

static const double k_zero[6] = {0, 0, 0, 0, 0, 0};

static inline void zero6(double *o)
{
    o[0] = o[1] = o[2] = o[3] = o[4] = o[5] = 0.0;
}

static const double *eval_node(const eval_ctx *e, int id)
{
    double *out = e->val + 6 * (size_t)id;
    if (e->stamp[id] == e->cur) return out;
    e->stamp[id] = e->cur;
    const dms_node *nd = e->nodes + id;
    const double x = e->u[0], y = e->u[1];
    if (nd->k < 0 || x < (double)nd->bb[0] || x > (double)nd->bb[1] || y < (double)nd->bb[2] ||
        y > (double)nd->bb[3]) {
        zero6(out);
        return out;
    }
    if (nd->k == 0) {
        zero6(out);
        if (osdm_simplex_halfopen_inside_ccw(e->knots + 2 * (size_t)nd->w[0], e->knots + 2 * (size_t)nd->w[1],
                                             e->knots + 2 * (size_t)nd->w[2], e->u))
            out[0] = nd->inv;
        return out;
    }
    /* outside the convex hull of S (by more than rounding): identically 0 */
    const double *hl = e->hull + 3 * (size_t)nd->hull_off;
    const double slack = 1e-12 * (fabs(x) + fabs(y));
    for (int i = 0; i < nd->hull_n; ++i, hl += 3)
        if (hl[0] * x + hl[1] * y - hl[2] > slack + 1e-12 * fabs(hl[2])) {
            zero6(out);
            return out;
        }
    const double *c0 = eval_node(e, nd->child[0]);
    const double *c1 = eval_node(e, nd->child[1]);
    const double *c2 = eval_node(e, nd->child[2]);
    double cf[OSDM_SIMPLEX_NCOEF];
    dms_node_coefs(e->knots, nd, cf);
    osdm_simplex_combine(cf, nd->k, e->u, e->nderiv, c0, c1, c2, out);
    return out;
}

static void begin_eval(osdm_dms_workspace *ws, eval_ctx *e, const double u[2], int nderiv)
{
    if (++ws->cur == 0) {
        memset(ws->stamp, 0, ((size_t)ws->d->nnodes + 1) * sizeof *ws->stamp);
        ws->cur = 1;
    }
    e->nodes = ws->d->nodes;
    e->knots = ws->d->knots;
    e->hull = ws->d->hull;
    e->stamp = ws->stamp;
    e->val = ws->val;
    e->cur = ws->cur;
    e->u[0] = u[0];
    e->u[1] = u[1];
    e->nderiv = nderiv;
}

static void eval_face_into(const osdm_dms_domain *d, const eval_ctx *e, int face, double *values)
{
    const int nc = d->ncoef;
    if (!osdm_dms_face_may_touch(d, face, e->u)) {
        memset(values, 0, (size_t)nc * 6 * sizeof *values);
        return;
    }
    for (int i = 0; i < nc; ++i) {
        int id = d->top[face * nc + i];
        const double *v = id >= 0 ? eval_node(e, id) : k_zero;
        double a = d->top_area[face * nc + i];
        for (int c = 0; c < 6; ++c) values[6 * i + c] = a * v[c];
    }
}

static osdm_status check_eval_args(const osdm_dms_domain *d, const double u[2], int nderiv,
                                   const void *values, const osdm_dms_workspace *ws,
                                   osdm_error *err)
{
    if (!d || !u || !values || !ws)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms eval: NULL argument");
    if (ws->d != d)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms eval: workspace made for another domain");
    if (nderiv < 0 || nderiv > 2)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms eval: nderiv %d outside 0..2", nderiv);
    if (!isfinite(u[0]) || !isfinite(u[1]))
        return osdm_fail(err, OSDM_ERR_NONFINITE, "dms eval: point is not finite");
    return OSDM_OK;
}

osdm_status osdm_dms_eval_face(const osdm_dms_domain *d, int face, const double u[2], int nderiv,
                               double *values, osdm_dms_workspace *ws, osdm_error *err)
{
    osdm_status s = check_eval_args(d, u, nderiv, values, ws, err);
    if (s != OSDM_OK) return s;
    if (face < 0 || face >= d->nf)
        return osdm_fail(err, OSDM_ERR_INDEX_RANGE, "dms eval: face %d outside [0,%d)", face, d->nf);
    eval_ctx e;
    begin_eval(ws, &e, u, nderiv);
    eval_face_into(d, &e, face, values);
    return OSDM_OK;
}

osdm_status osdm_dms_eval_faces(const osdm_dms_domain *d, int nfaces, const int *faces,
                                const double u[2], int nderiv, double *values,
                                osdm_dms_workspace *ws, osdm_error *err)
{
    osdm_status s = check_eval_args(d, u, nderiv, values, ws, err);
    if (s != OSDM_OK) return s;
    if (nfaces < 0 || (nfaces > 0 && !faces))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms eval: bad face list");
    for (int i = 0; i < nfaces; ++i)
        if (faces[i] < 0 || faces[i] >= d->nf)
            return osdm_fail(err, OSDM_ERR_INDEX_RANGE, "dms eval: face %d outside [0,%d)", faces[i],
                             d->nf);
    eval_ctx e;
    begin_eval(ws, &e, u, nderiv);
    for (int i = 0; i < nfaces; ++i)
        eval_face_into(d, &e, faces[i], values + (size_t)i * d->ncoef * 6);
    return OSDM_OK;
}

int osdm_dms_workspace_visited(const osdm_dms_workspace *ws)
{
    int c = 0;
    for (int i = 0; i < ws->d->nnodes; ++i) c += ws->stamp[i] == ws->cur;
    return c;
}

osdm_status osdm_dms_eval_point(const osdm_dms_domain *d, const double u[2], int nderiv,
                                int max_faces, int *faces, double *values, int *nfaces,
                                osdm_dms_workspace *ws, osdm_error *err)
{
    osdm_status s = check_eval_args(d, u, nderiv, values, ws, err);
    if (s != OSDM_OK) return s;
    if (!faces || !nfaces || max_faces < 0)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms eval: NULL face list");
    eval_ctx e;
    begin_eval(ws, &e, u, nderiv);
    int cnt = 0;
    for (int f = 0; f < d->nf; ++f) {
        if (!osdm_dms_face_may_touch(d, f, u)) continue;
        if (cnt < max_faces) {
            faces[cnt] = f;
            eval_face_into(d, &e, f, values + (size_t)cnt * d->ncoef * 6);
        }
        ++cnt;
    }
    *nfaces = cnt;
    if (cnt > max_faces)
        return osdm_fail(err, OSDM_ERR_LIMIT, "dms eval: %d faces touch the point, room for %d", cnt,
                         max_faces);
    return OSDM_OK;
}

/* ------------------------------------------------------------------ knots */

static const double *desc_knot(const osdm_dms_desc *desc, int v, int j)
{
    return j == 0 ? desc->verts + 2 * v : desc->knots + 2 * ((size_t)v * desc->degree + j - 1);
}

static double signed_area(const double *a, const double *b, const double *c)
{
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

osdm_status osdm_dms_check_knots_desc(const osdm_dms_desc *desc, double tol,
                                      osdm_dms_knot_report *rep, osdm_error *err)
{
    if (!rep) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms knots: no report");
    osdm_status s = validate_desc(desc, err);
    if (s != OSDM_OK) return s;
    const int n = desc->degree;
    rep->min_margin = INFINITY;
    rep->min_face = -1;
    rep->min_beta[0] = rep->min_beta[1] = rep->min_beta[2] = -1;
    rep->nviolations = 0;
    rep->nchecked = 0;
    for (int f = 0; f < desc->nfaces; ++f) {
        const int *t = desc->faces + 3 * f;
        double aI = signed_area(desc->verts + 2 * t[0], desc->verts + 2 * t[1], desc->verts + 2 * t[2]);
        for (int b0 = 0; b0 <= n; ++b0)
            for (int b1 = 0; b0 + b1 <= n; ++b1)
                for (int b2 = 0; b0 + b1 + b2 <= n; ++b2) {
                    double a = signed_area(desc_knot(desc, t[0], b0), desc_knot(desc, t[1], b1),
                                           desc_knot(desc, t[2], b2));
                    double margin = a / aI;
                    rep->nchecked++;
                    if (!(margin > tol)) rep->nviolations++;
                    if (margin < rep->min_margin || rep->min_face < 0) {
                        rep->min_margin = margin;
                        rep->min_face = f;
                        rep->min_beta[0] = b0;
                        rep->min_beta[1] = b1;
                        rep->min_beta[2] = b2;
                    }
                }
    }
    return OSDM_OK;
}

osdm_status osdm_dms_check_knots(const osdm_dms_domain *d, double tol, osdm_dms_knot_report *rep,
                                 osdm_error *err)
{
    if (!d) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms knots: no domain");
    const int n = d->n;
    double *kn = malloc((size_t)d->nv * (n > 0 ? n : 1) * 2 * sizeof *kn);
    if (!kn) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "dms knots: out of memory");
    for (int v = 0; v < d->nv; ++v)
        for (int j = 1; j <= n; ++j) {
            const double *p = knot_pos(d, v * (n + 1) + j);
            kn[2 * ((size_t)v * n + j - 1)] = p[0];
            kn[2 * ((size_t)v * n + j - 1) + 1] = p[1];
        }
    osdm_dms_desc desc = {n, d->nv, d->verts, d->nf, d->faces, kn};
    osdm_status s = osdm_dms_check_knots_desc(&desc, tol, rep, err);
    free(kn);
    return s;
}

static double point_segment_distance(const double *p, const double *a, const double *b)
{
    double ex = b[0] - a[0], ey = b[1] - a[1];
    double px = p[0] - a[0], py = p[1] - a[1];
    double ee = ex * ex + ey * ey;
    double t = ee > 0.0 ? (px * ex + py * ey) / ee : 0.0;
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
    double dx = px - t * ex, dy = py - t * ey;
    return sqrt(dx * dx + dy * dy);
}

osdm_status osdm_dms_generate_knots(int degree, int nverts, const double *verts, int nfaces,
                                    const int *faces, double fraction,
                                    const double *vertex_fraction, double *knots_out,
                                    double *rho_out, osdm_error *err)
{
    if (degree < 0 || degree > OSDM_DMS_MAX_DEGREE || nverts < 0 || nfaces < 0 ||
        (nverts > 0 && !verts) || (nfaces > 0 && !faces) || (degree > 0 && nverts > 0 && !knots_out))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "dms knots: bad arguments");
    if (fraction <= 0.0) fraction = 0.2;
    double *dmin = malloc(((size_t)nverts + 1) * sizeof *dmin);
    if (!dmin) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "dms knots: out of memory");
    for (int v = 0; v < nverts; ++v) dmin[v] = INFINITY;
    for (int f = 0; f < nfaces; ++f) {
        const int *t = faces + 3 * f;
        for (int c = 0; c < 3; ++c) {
            int v = t[c], a = t[(c + 1) % 3], b = t[(c + 2) % 3];
            if (v < 0 || v >= nverts || a < 0 || a >= nverts || b < 0 || b >= nverts) {
                free(dmin);
                return osdm_fail(err, OSDM_ERR_INDEX_RANGE, "dms knots: face %d has a corner outside [0,%d)",
                                 f, nverts);
            }
            double dist = point_segment_distance(verts + 2 * v, verts + 2 * a, verts + 2 * b);
            if (dist < dmin[v]) dmin[v] = dist;
        }
    }
    const double two_pi = 6.283185307179586;
    const double golden = 2.399963229728653; /* pi (3 - sqrt 5) */
    for (int v = 0; v < nverts; ++v) {
        double fv = vertex_fraction ? vertex_fraction[v] : fraction;
        double rho = isfinite(dmin[v]) ? fv * dmin[v] : 0.0;
        if (rho_out) rho_out[v] = rho;
        double ph = 0.7548776662466927 * (double)(v + 1);
        ph = two_pi * (ph - floor(ph));
        for (int j = 1; j <= degree; ++j) {
            double th = ph + golden * j;
            knots_out[2 * ((size_t)v * degree + j - 1)] = verts[2 * v] + rho * cos(th);
            knots_out[2 * ((size_t)v * degree + j - 1) + 1] = verts[2 * v + 1] + rho * sin(th);
        }
    }
    free(dmin);
    return OSDM_OK;
}
