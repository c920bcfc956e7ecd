/* dms_cells.c: the per-cell compiled evaluation of a patch's DMS basis (see
 * dms_cells.h): the quadtree build (classification of the graph nodes against
 * each cell, cost/memory trade-off) and the evaluation of one leaf. */
#include "dms_cells.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dms_internal.h"
#include "error.h"
#include "simplex.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#ifndef CELLS_MAX_DEPTH
#define CELLS_MAX_DEPTH 7
#endif
#define CELLS_ID_BITS 28
#define CELLS_ID_MASK ((1u << CELLS_ID_BITS) - 1u)
#define CELLS_UV_TOL 1e-12

/* Cost model, in units of one recurrence step (about 3 ns): what one point of
 * a leaf costs, and what a byte of compiled data is worth. */
#define COST_STEP 1.0      /* a node of degree > 0 */
#define COST_CONST 0.15    /* a degree-0 node constant on the leaf */
#define COST_EDGE 0.6      /* one half-open edge test */
#define COST_TOP 0.6       /* one basis function handed to the gather */
#define COST_LEAF 6.0      /* locating the leaf, setting up */
#define COST_CORE 8.0      /* a core leaf: the Bezier form */
#ifndef SPLIT_GAIN
#define SPLIT_GAIN 0.5
#endif
#ifndef SPLIT_BYTES
#define SPLIT_BYTES 1.8
#endif
#ifndef COST_PER_BYTE
#define COST_PER_BYTE 0.004
#endif

typedef struct cells_leaf {
    uint32_t off;     /* ent[off ..]: k0 constant, k0 tested, then degree 1 .. n */
    uint32_t top_off; /* top[top_off ..] */
    uint16_t cnt[OSDM_DMS_MAX_DEGREE + 2]; /* [0] k0 constant, [1] k0 tested, [1 + k] degree k */
    uint16_t ntop;
    uint16_t kind;
} cells_leaf;

struct osdm_dms_cells {
    int32_t root;
    int ntree, nleaves, nent, ntop;
    int32_t *tree;
    cells_leaf *leaf;
    uint32_t *ent;
    uint16_t *top;
    int nbasis;         /* nfaces * ncoef */
    int32_t *bnode;     /* nbasis: graph node of basis (i, beta) */
    double *barea;      /* nbasis: its factor area(Delta) */
    int32_t *bcp;       /* nbasis: its control point (osdm_dms_cells_create's basis_cp) */
};

/* The nodes live on one cell: degree-0 nodes with the edges still to test in
 * bits 28..30, then nodes of degree 1..n in increasing degree; live basis functions. */
typedef struct cell_list {
    uint32_t *k0, *kk;
    uint16_t *top;
    int n0, nk, ntop, ntest, nedges;
    int nkl[OSDM_DMS_MAX_DEGREE + 1];
} cell_list;

struct osdm_dms_cells_scratch {
    int cap;
    uint32_t *stamp;
    uint32_t cur;
    int lcap, tcap;
    cell_list lv[CELLS_MAX_DEPTH + 2]; /* lv[0]: the reachable set; lv[1 + d]: the cell at depth d */
    uint32_t *core0;
    int ncore0, has_core;
    /* output */
    int32_t *tree;
    int ntree, tree_cap;
    cells_leaf *leaf;
    int nleaves, leaf_cap;
    uint32_t *ent;
    int nent, ent_cap;
    uint16_t *top;
    int ntopout, top_cap;
    int oom;
    /* current build */
    const osdm_dms_domain *d;
    const int *faces;
    const double *q;
    double margin;
};

/* ------------------------------------------------------------------ scratch */

static void list_free(cell_list *l)
{
    free(l->k0);
    free(l->kk);
    free(l->top);
    memset(l, 0, sizeof *l);
}

osdm_status osdm_dms_cells_scratch_create(int max_nodes, osdm_dms_cells_scratch **out, osdm_error *err)
{
    osdm_dms_cells_scratch *s = calloc(1, sizeof *s);
    if (!s) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "cells: out of memory");
    s->cap = max_nodes > 0 ? max_nodes : 1;
    s->stamp = calloc((size_t)s->cap, sizeof *s->stamp);
    if (!s->stamp) {
        osdm_dms_cells_scratch_destroy(s);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "cells: out of memory");
    }
    *out = s;
    return OSDM_OK;
}

void osdm_dms_cells_scratch_destroy(osdm_dms_cells_scratch *s)
{
    if (!s) return;
    free(s->stamp);
    for (int i = 0; i < CELLS_MAX_DEPTH + 2; ++i) list_free(&s->lv[i]);
    free(s->core0);
    free(s->tree);
    free(s->leaf);
    free(s->ent);
    free(s->top);
    free(s);
}

static uint32_t next_stamp(osdm_dms_cells_scratch *s)
{
    if (++s->cur == 0) {
        memset(s->stamp, 0, (size_t)s->cap * sizeof *s->stamp);
        s->cur = 1;
    }
    return s->cur;
}

static int ensure_lists(osdm_dms_cells_scratch *s, int nodes, int tops)
{
    if (nodes > s->lcap) {
        for (int i = 0; i < CELLS_MAX_DEPTH + 2; ++i) {
            uint32_t *a = realloc(s->lv[i].k0, sizeof(uint32_t) * (size_t)nodes);
            if (!a) return -1;
            s->lv[i].k0 = a;
            a = realloc(s->lv[i].kk, sizeof(uint32_t) * (size_t)nodes);
            if (!a) return -1;
            s->lv[i].kk = a;
        }
        uint32_t *c = realloc(s->core0, sizeof(uint32_t) * (size_t)nodes);
        if (!c) return -1;
        s->core0 = c;
        s->lcap = nodes;
    }
    if (tops > s->tcap) {
        for (int i = 0; i < CELLS_MAX_DEPTH + 2; ++i) {
            uint16_t *a = realloc(s->lv[i].top, sizeof(uint16_t) * (size_t)tops);
            if (!a) return -1;
            s->lv[i].top = a;
        }
        s->tcap = tops;
    }
    return 0;
}

#define GROW(ptr, n, cap, need)                                                   \
    do {                                                                          \
        if ((n) + (need) > (cap)) {                                               \
            int nc_ = (cap) ? 2 * (cap) : 256;                                    \
            while (nc_ < (n) + (need)) nc_ *= 2;                                  \
            void *np_ = realloc((ptr), sizeof *(ptr) * (size_t)nc_);              \
            if (!np_) {                                                           \
                s->oom = 1;                                                       \
                return INT32_MIN;                                                 \
            }                                                                     \
            (ptr) = np_;                                                          \
            (cap) = nc_;                                                          \
        }                                                                         \
    } while (0)

/* ------------------------------------------------------------------ classification */

/* Degree-0 node (corners p, counter-clockwise) against the convex polygon X
 * (nX points, counter-clockwise; nX = 1: a point) whose edge k runs from X[k] in
 * the direction D[k] (any length; D may be NULL for nX < 3). Returns 0 when the
 * closed triangle misses the polygon by more than the margin, else 1 with *nm the
 * edges of `mask` that do not keep the whole polygon strictly inside.
 * The directions come from the cell's (u, v) edges through the face's Jacobian,
 * not from differences of X: the clipped square has sliver edges (~1e-12 of the
 * face, where a corner lies within CELLS_UV_TOL of u + v = 1) whose X difference
 * is mostly rounding when the face is small against its chart coordinates
 * (fertility's faces next to its 14 pi cone: 500 times), and such an axis
 * dropped live nodes. */
static int k0_classify(const double *p, unsigned mask, const double *X, const double *D, int nX, double margin,
                       unsigned *nm)
{
    unsigned m = 0;
    for (int e = 0; e < 3; ++e) {
        if (!((mask >> e) & 1u)) continue;
        const double *a = p + 2 * e, *b = p + 2 * ((e + 1) % 3);
        double ex = b[0] - a[0], ey = b[1] - a[1];
        double tol = margin * (fabs(ex) + fabs(ey)); /* >= margin * length */
        double smin = INFINITY, smax = -INFINITY;
        for (int k = 0; k < nX; ++k) {
            double sv = ex * (X[2 * k + 1] - a[1]) - ey * (X[2 * k] - a[0]);
            if (sv < smin) smin = sv;
            if (sv > smax) smax = sv;
        }
        if (smax < -tol) return 0;
        if (!(smin > tol)) m |= 1u << e;
    }
    if (m && nX >= 3)
        for (int k = 0; k < nX; ++k) { /* the polygon's edges as separating axes */
            const double *a = X + 2 * k;
            double ex = D[2 * k], ey = D[2 * k + 1];
            double tol = margin * (fabs(ex) + fabs(ey));
            int out = 1;
            for (int c = 0; c < 3 && out; ++c)
                if (!(ex * (p[2 * c + 1] - a[1]) - ey * (p[2 * c] - a[0]) < -tol)) out = 0;
            if (out) return 0;
        }
    *nm = m;
    return 1;
}

static int popcount3(unsigned m) { return (int)(m & 1u) + (int)((m >> 1) & 1u) + (int)((m >> 2) & 1u); }

/* C = the nodes of P live on the polygon X (edge directions D, as k0_classify). */
static void classify(osdm_dms_cells_scratch *s, const cell_list *P, const double *X, const double *D, int nX,
                     cell_list *C)
{
    const osdm_dms_domain *d = s->d;
    const uint32_t cur = next_stamp(s);
    C->n0 = C->nk = C->ntop = C->ntest = C->nedges = 0;
    double pb[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY}; /* the polygon's box, with the margin */
    for (int k = 0; k < nX; ++k) {
        pb[0] = fmin(pb[0], X[2 * k]);
        pb[1] = fmax(pb[1], X[2 * k]);
        pb[2] = fmin(pb[2], X[2 * k + 1]);
        pb[3] = fmax(pb[3], X[2 * k + 1]);
    }
    pb[0] -= s->margin;
    pb[1] += s->margin;
    pb[2] -= s->margin;
    pb[3] += s->margin;
    for (int i = 0; i < P->n0; ++i) {
        uint32_t id = P->k0[i] & CELLS_ID_MASK;
        unsigned mask = P->k0[i] >> CELLS_ID_BITS, nm;
        const float *bb = d->nodes[id].bb; /* rounded outwards */
        if (mask && ((double)bb[0] > pb[1] || (double)bb[1] < pb[0] || (double)bb[2] > pb[3] || (double)bb[3] < pb[2]))
            continue;
        double p[7];
        dms_node_coefs(d->knots, d->nodes + id, p);
        if (!k0_classify(p, mask, X, D, nX, s->margin, &nm)) continue;
        C->k0[C->n0++] = id | (uint32_t)nm << CELLS_ID_BITS;
        s->stamp[id] = cur;
        if (nm) {
            C->ntest++;
            C->nedges += popcount3(nm);
        }
    }
    const int n = d->n;
    int i = 0;
    for (int k = 1; k <= n; ++k) {
        int cnt = 0;
        for (int e = 0; e < P->nkl[k]; ++e, ++i) {
            uint32_t id = P->kk[i] & CELLS_ID_MASK;
            const dms_node *nd = d->nodes + id;
            if (s->stamp[nd->child[0]] == cur || s->stamp[nd->child[1]] == cur || s->stamp[nd->child[2]] == cur) {
                C->kk[C->nk++] = id;
                s->stamp[id] = cur;
                ++cnt;
            }
        }
        C->nkl[k] = cnt;
    }
    const int nc = d->ncoef;
    for (int t = 0; t < P->ntop; ++t) {
        int f = s->faces[P->top[t] >> 6], b = P->top[t] & 63;
        int id = d->top[f * nc + b];
        if (id >= 0 && s->stamp[id] == cur) C->top[C->ntop++] = P->top[t];
    }
}

/* ------------------------------------------------------------------ build */

static void collect(osdm_dms_cells_scratch *s, int id, cell_list *R, int *byk, int *nbyk, uint32_t cur)
{
    if (id < 0 || s->stamp[id] == cur) return;
    s->stamp[id] = cur;
    const dms_node *nd = s->d->nodes + id;
    if (nd->k < 0) return;
    if (nd->k == 0) {
        R->k0[R->n0++] = (uint32_t)id | 7u << CELLS_ID_BITS;
        return;
    }
    for (int j = 0; j < 3; ++j) collect(s, nd->child[j], R, byk, nbyk, cur);
    byk[(*nbyk)++] = id;
}

static int is_core(const osdm_dms_cells_scratch *s, const cell_list *C)
{
    if (!s->has_core || C->ntest || C->n0 != s->ncore0) return 0;
    for (int i = 0; i < C->n0; ++i)
        if (C->k0[i] != s->core0[i]) return 0;
    return 1;
}

static double leaf_time(const cell_list *C, int core)
{
    if (core) return COST_CORE;
    return COST_LEAF + COST_STEP * C->nk + COST_CONST * (C->n0 - C->ntest) + COST_EDGE * C->nedges +
           0.3 * C->ntest + COST_TOP * C->ntop;
}

static double leaf_bytes(const cell_list *C, int core)
{
    return (double)sizeof(cells_leaf) + (core ? 0.0 : 4.0 * (C->n0 + C->nk) + 2.0 * C->ntop);
}

static int32_t emit_leaf(osdm_dms_cells_scratch *s, const cell_list *C, int core)
{
    GROW(s->leaf, s->nleaves, s->leaf_cap, 1);
    cells_leaf *L = &s->leaf[s->nleaves];
    memset(L, 0, sizeof *L);
    L->kind = (uint16_t)(core ? OSDM_DMS_CELL_CORE : OSDM_DMS_CELL_PROGRAM);
    L->off = (uint32_t)s->nent;
    L->top_off = (uint32_t)s->ntopout;
    if (!core) {
        GROW(s->ent, s->nent, s->ent_cap, C->n0 + C->nk);
        GROW(s->top, s->ntopout, s->top_cap, C->ntop);
        uint32_t *e = s->ent + s->nent;
        int w = 0;
        for (int i = 0; i < C->n0; ++i)
            if (!(C->k0[i] >> CELLS_ID_BITS)) e[w++] = C->k0[i];
        L->cnt[0] = (uint16_t)w;
        for (int i = 0; i < C->n0; ++i)
            if (C->k0[i] >> CELLS_ID_BITS) e[w++] = C->k0[i];
        L->cnt[1] = (uint16_t)(w - L->cnt[0]);
        memcpy(e + w, C->kk, sizeof(uint32_t) * (size_t)C->nk);
        for (int k = 1; k <= s->d->n; ++k) L->cnt[1 + k] = (uint16_t)C->nkl[k];
        s->nent += C->n0 + C->nk;
        memcpy(s->top + s->ntopout, C->top, sizeof(uint16_t) * (size_t)C->ntop);
        L->ntop = (uint16_t)C->ntop;
        s->ntopout += C->ntop;
    }
    return -(s->nleaves++ + 1);
}

static void uv_to_x(const double *q, double u, double v, double x[2])
{
    const double l0 = 1.0 - u - v;
    x[0] = l0 * q[0] + u * q[2] + v * q[4];
    x[1] = l0 * q[1] + u * q[3] + v * q[5];
}

/* Builds the cell [u0, u0 + h] x [v0, v0 + h] at depth `depth` from the parent's list P;
 * returns its tree slot and its objective (expected time weighted by area, plus bytes). */
static int32_t build_cell(osdm_dms_cells_scratch *s, double u0, double v0, double h, int depth, const cell_list *P,
                          double *J)
{
    *J = 0.0;
    if (u0 + v0 > 1.0 + CELLS_UV_TOL) return INT32_MIN; /* misses the triangle */
    /* the square clipped to u + v <= 1 + tol, counter-clockwise */
    double sq[8] = {u0, v0, u0 + h, v0, u0 + h, v0 + h, u0, v0 + h}, uvp[10];
    int np = 0;
    const double lim = 1.0 + CELLS_UV_TOL;
    for (int k = 0; k < 4; ++k) {
        const double *a = sq + 2 * k, *b = sq + 2 * ((k + 1) % 4);
        double fa = a[0] + a[1] - lim, fb = b[0] + b[1] - lim;
        if (fa <= 0) {
            uvp[2 * np] = a[0];
            uvp[2 * np + 1] = a[1];
            ++np;
        }
        if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) {
            double t = fa / (fa - fb);
            uvp[2 * np] = a[0] + t * (b[0] - a[0]);
            uvp[2 * np + 1] = a[1] + t * (b[1] - a[1]);
            ++np;
        }
    }
    double X[10], D[10], area = 0.0;
    const double *q = s->q;
    for (int k = 0; k < np; ++k) {
        uv_to_x(q, uvp[2 * k], uvp[2 * k + 1], X + 2 * k);
        const double *a = uvp + 2 * k, *b = uvp + 2 * ((k + 1) % np);
        area += a[0] * b[1] - a[1] * b[0];
        /* the edge's direction: its (u, v) difference (exact for the square's and nearly so
         * for the clip's edges) through the Jacobian */
        const double du = b[0] - a[0], dv = b[1] - a[1];
        D[2 * k] = du * (q[2] - q[0]) + dv * (q[4] - q[0]);
        D[2 * k + 1] = du * (q[3] - q[1]) + dv * (q[5] - q[1]);
    }
    const double w = area; /* (2 * area) / (2 * area of the uv triangle = 1) */
    if (np < 3) return INT32_MIN;
    cell_list *C = &s->lv[1 + depth];
    classify(s, P, X, D, np, C);
    const int core = is_core(s, C);
    const double jleaf = w * leaf_time(C, core) + COST_PER_BYTE * leaf_bytes(C, core);
    /* split when the children could plausibly pay: at most half the time saved, children
     * each about 0.6 of this leaf's size (an estimate that bounds the search) */
    if (depth < CELLS_MAX_DEPTH && C->ntest > 0 &&
        SPLIT_GAIN * w * (leaf_time(C, core) - COST_CORE) > COST_PER_BYTE * (SPLIT_BYTES * leaf_bytes(C, core) + 16.0)) {
        const int sv_tree = s->ntree, sv_leaf = s->nleaves, sv_ent = s->nent, sv_top = s->ntopout;
        GROW(s->tree, s->ntree, s->tree_cap, 4);
        const int r = s->ntree / 4;
        s->ntree += 4;
        double jsplit = COST_PER_BYTE * 16.0;
        const double hh = 0.5 * h;
        for (int qi = 0; qi < 4 && !s->oom; ++qi) {
            double jc;
            int32_t slot = build_cell(s, u0 + ((qi & 1) ? hh : 0.0), v0 + ((qi & 2) ? hh : 0.0), hh, depth + 1, C,
                                      &jc);
            s->tree[4 * r + qi] = slot;
            jsplit += jc;
        }
        if (s->oom) return INT32_MIN;
        if (jsplit < jleaf) {
            *J = jsplit;
            return r;
        }
        s->ntree = sv_tree;
        s->nleaves = sv_leaf;
        s->nent = sv_ent;
        s->ntopout = sv_top;
        /* the children overwrote the deeper lists only: C is intact */
    }
    *J = jleaf;
    return emit_leaf(s, C, core);
}

osdm_status osdm_dms_cells_create(const osdm_dms_domain *d, int nfaces, const int *faces, const double q[6],
                                  const double *core_uv, const int *basis_cp, osdm_dms_cells_scratch *s,
                                  osdm_dms_cells **out, osdm_error *err)
{
    *out = NULL;
    if (!d || !faces || nfaces < 1 || !s) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "cells: bad arguments");
    if ((uint32_t)d->nnodes > CELLS_ID_MASK || nfaces > 1024 || d->ncoef > 64 || d->nnodes > s->cap) return OSDM_OK;
    const int nc = d->ncoef;
    s->d = d;
    s->faces = faces;
    s->q = q;
    double scale = 0.0;
    for (int i = 0; i < 6; ++i) scale = fmax(scale, fabs(q[i]));
    scale += fabs(q[2] - q[0]) + fabs(q[3] - q[1]) + fabs(q[4] - q[0]) + fabs(q[5] - q[1]);
    s->margin = 1e-10 * scale;
    if (ensure_lists(s, d->nnodes, nfaces * nc)) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "cells: out of memory");
    s->ntree = s->nleaves = s->nent = s->ntopout = 0;
    s->oom = 0;
    /* the reachable set, degree-0 nodes in first-reached order, others by degree */
    cell_list *R = &s->lv[0];
    R->n0 = R->nk = R->ntop = R->ntest = R->nedges = 0;
    int *byk = malloc(sizeof(int) * (size_t)d->nnodes);
    if (!byk) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "cells: out of memory");
    int nbyk = 0;
    uint32_t cur = next_stamp(s);
    for (int i = 0; i < nfaces; ++i)
        for (int b = 0; b < nc; ++b) {
            int id = d->top[faces[i] * nc + b];
            collect(s, id, R, byk, &nbyk, cur);
            if (id >= 0 && d->nodes[id].k >= 0) R->top[R->ntop++] = (uint16_t)(i << 6 | b);
        }
    for (int k = 1; k <= d->n; ++k) {
        int cnt = 0;
        for (int i = 0; i < nbyk; ++i)
            if (d->nodes[byk[i]].k == k) R->kk[R->nk++] = (uint32_t)byk[i], ++cnt;
        R->nkl[k] = cnt;
    }
    free(byk);
    /* the core's pattern */
    s->has_core = 0;
    if (core_uv) {
        double x[2];
        uv_to_x(q, core_uv[0], core_uv[1], x);
        cell_list *C = &s->lv[1];
        classify(s, R, x, NULL, 1, C);
        if (C->ntest == 0) {
            s->has_core = 1;
            s->ncore0 = C->n0;
            memcpy(s->core0, C->k0, sizeof(uint32_t) * (size_t)C->n0);
        }
    }
    double J;
    int32_t root = build_cell(s, 0.0, 0.0, 1.0, 0, R, &J);
    if (s->oom) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "cells: out of memory");
    osdm_dms_cells *c = calloc(1, sizeof *c);
    if (!c) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "cells: out of memory");
    c->root = root;
    c->ntree = s->ntree / 4;
    c->nleaves = s->nleaves;
    c->nent = s->nent;
    c->ntop = s->ntopout;
    c->tree = malloc(sizeof(int32_t) * (size_t)(s->ntree + 1));
    c->leaf = malloc(sizeof(cells_leaf) * (size_t)(s->nleaves + 1));
    c->ent = malloc(sizeof(uint32_t) * (size_t)(s->nent + 1));
    c->top = malloc(sizeof(uint16_t) * (size_t)(s->ntopout + 1));
    c->nbasis = nfaces * nc;
    c->bnode = malloc(sizeof(int32_t) * (size_t)c->nbasis);
    c->barea = malloc(sizeof(double) * (size_t)c->nbasis);
    c->bcp = malloc(sizeof(int32_t) * (size_t)c->nbasis);
    if (!c->tree || !c->leaf || !c->ent || !c->top || !c->bnode || !c->barea || !c->bcp) {
        osdm_dms_cells_destroy(c);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "cells: out of memory");
    }
    if (s->ntree) memcpy(c->tree, s->tree, sizeof(int32_t) * (size_t)s->ntree);
    if (s->nleaves) memcpy(c->leaf, s->leaf, sizeof(cells_leaf) * (size_t)s->nleaves);
    if (s->nent) memcpy(c->ent, s->ent, sizeof(uint32_t) * (size_t)s->nent);
    if (s->ntopout) memcpy(c->top, s->top, sizeof(uint16_t) * (size_t)s->ntopout);
    for (int i = 0; i < nfaces; ++i)
        for (int b = 0; b < nc; ++b) {
            const int id = d->top[faces[i] * nc + b];
            c->bnode[i * nc + b] = id >= 0 ? id : 0; /* a dead basis is never listed */
            c->barea[i * nc + b] = d->top_area[faces[i] * nc + b];
            c->bcp[i * nc + b] = basis_cp ? basis_cp[i * nc + b] : -1;
        }
    *out = c;
    return OSDM_OK;
}

void osdm_dms_cells_destroy(osdm_dms_cells *c)
{
    if (!c) return;
    free(c->tree);
    free(c->leaf);
    free(c->ent);
    free(c->top);
    free(c->bnode);
    free(c->barea);
    free(c->bcp);
    free(c);
}

size_t osdm_dms_cells_bytes(const osdm_dms_cells *c)
{
    if (!c) return 0;
    return sizeof *c + sizeof(int32_t) * 4 * (size_t)c->ntree + sizeof(cells_leaf) * (size_t)c->nleaves +
           sizeof(uint32_t) * (size_t)c->nent + sizeof(uint16_t) * (size_t)c->ntop +
           (2 * sizeof(int32_t) + sizeof(double)) * (size_t)c->nbasis;
}

int osdm_dms_cells_num_leaves(const osdm_dms_cells *c) { return c ? c->nleaves : 0; }

int osdm_dms_cells_locate(const osdm_dms_cells *c, double u, double v, int *kind)
{
    int l = osdm_dms_cells_locate_tree(c->tree, c->root, u, v);
    *kind = l >= 0 ? c->leaf[l].kind : -1;
    return l;
}

/* ------------------------------------------------------------------ evaluation */

/* side(a, b, x) > 0 by the floating-point filter of osdm_orient2d_sign_fast
 * alone: *sure is 0 where the filter cannot decide (then ask osdm_simplex_side). */
static inline int side_pos_filtered(const double *a, const double *b, const double *c, int *sure)
{
    double detleft = (a[0] - c[0]) * (b[1] - c[1]);
    double detright = (a[1] - c[1]) * (b[0] - c[0]);
    double det = detleft - detright;
    double bound = 3.3306690738754716e-16 * (fabs(detleft) + fabs(detright));
    *sure = (det > bound) | (-det > bound);
    return det > bound;
}

/* The value of one degree-0 node with the edges of mask m to test, where the
 * filter could not decide edge e (bit e of `unsure`): that edge by the exact
 * half-open rule (osdm_simplex_side), the others by the filter's answer
 * (bit e of `pos`), which is the rule's answer where the filter decides. */
static double __attribute__((noinline)) k0_value_exact(const dms_node *nd, const double *kn, unsigned m,
                                                        unsigned unsure, unsigned pos, const double x[2])
{
    const double *p[3] = {kn + 2 * (size_t)nd->w[0], kn + 2 * (size_t)nd->w[1], kn + 2 * (size_t)nd->w[2]};
    for (int e = 0; e < 3; ++e) {
        if (!((m >> e) & 1u)) continue;
        const int in = ((unsure >> e) & 1u) ? osdm_simplex_side(p[e], p[(e + 1) % 3], x) > 0 : (int)((pos >> e) & 1u);
        if (!in) return 0.0;
    }
    return nd->inv;
}

/* The value of one degree-0 node with the edges of mask m to test. */
static inline double k0_value(const dms_node *nd, const double *kn, uint32_t m, const double x[2])
{
    const double *a = kn + 2 * (size_t)nd->w[0], *b = kn + 2 * (size_t)nd->w[1], *c = kn + 2 * (size_t)nd->w[2];
    int s0, s1, s2;
    const int i0 = side_pos_filtered(a, b, x, &s0);
    const int i1 = side_pos_filtered(b, c, x, &s1);
    const int i2 = side_pos_filtered(c, a, x, &s2);
    const int n0 = !(m & 1u), n1 = !((m >> 1) & 1u), n2 = !((m >> 2) & 1u);
    if (!((s0 | n0) & (s1 | n1) & (s2 | n2)))
        return k0_value_exact(nd, kn, m, (unsigned)(!s0) | (unsigned)(!s1) << 1 | (unsigned)(!s2) << 2,
                              (unsigned)i0 | (unsigned)i1 << 1 | (unsigned)i2 << 2, x);
    return nd->inv * (double)((i0 | n0) & (i1 | n1) & (i2 | n2));
}

/* The zero invariant: ws->zval holds 0 wherever no evaluation is running, so
 * that a node dropped from a leaf reads as 0 when a live parent asks for it.
 * Layout: values z0[id], first derivatives z1[2 id + 0..1], second z2[3 id + 0..2]
 * (dense where most nodes need their value only). A node of degree k gets
 * the derivatives of order <= nderiv - (n - k) only: a derivative of M(u|V)
 * needs only the values of its children (simplex.h), so lower derivatives of
 * lower nodes are never read; what is computed is computed with the
 * arithmetic of osdm_simplex_combine (the graph walk's). */
static inline void run_program(const osdm_dms_domain *d, const osdm_dms_cells *c, const cells_leaf *L,
                               const double x[2], int nderiv, double *z0, double *z1, double *z2)
{
    const uint32_t *e = c->ent + L->off;
    const dms_node *nodes = d->nodes;
    const double *kn = d->knots;
    const int n = d->n;
    const double x0 = x[0], x1 = x[1];
    /* degree 0: constant on the leaf */
    for (int i = 0; i < L->cnt[0]; ++i) z0[e[i]] = nodes[e[i]].inv;
    e += L->cnt[0];
    /* degree 0: the edge tests the leaf leaves open */
    for (int i = 0; i < L->cnt[1]; ++i) {
        const uint32_t id = e[i] & CELLS_ID_MASK, m = e[i] >> CELLS_ID_BITS;
        z0[id] = k0_value(nodes + id, kn, m, x);
    }
    e += L->cnt[1];
    for (int k = 1; k <= n; ++k) {
        const int cnt = L->cnt[1 + k];
        const int r = nderiv - (n - k);
        const double kd = (double)k;
        int i = 0;
#ifdef __SSE2__
        if (r <= 1) { /* two nodes at a time, the same arithmetic lane by lane */
            const __m128d X0 = _mm_set1_pd(x0), X1 = _mm_set1_pd(x1);
            for (; i + 1 < cnt; i += 2) {
                const dms_node *na = nodes + e[i], *nb = nodes + e[i + 1];
                const __m128d a0 = _mm_loadu_pd(kn + 2 * (size_t)na->w[0]), b0 = _mm_loadu_pd(kn + 2 * (size_t)nb->w[0]);
                const __m128d a1 = _mm_loadu_pd(kn + 2 * (size_t)na->w[1]), b1 = _mm_loadu_pd(kn + 2 * (size_t)nb->w[1]);
                const __m128d a2 = _mm_loadu_pd(kn + 2 * (size_t)na->w[2]), b2 = _mm_loadu_pd(kn + 2 * (size_t)nb->w[2]);
                const __m128d ax = _mm_sub_pd(_mm_unpacklo_pd(a0, b0), X0), ay = _mm_sub_pd(_mm_unpackhi_pd(a0, b0), X1);
                const __m128d bx = _mm_sub_pd(_mm_unpacklo_pd(a1, b1), X0), by = _mm_sub_pd(_mm_unpackhi_pd(a1, b1), X1);
                const __m128d cx = _mm_sub_pd(_mm_unpacklo_pd(a2, b2), X0), cy = _mm_sub_pd(_mm_unpackhi_pd(a2, b2), X1);
                const __m128d inv = _mm_set_pd(nb->inv, na->inv);
                const __m128d l0 = _mm_mul_pd(_mm_sub_pd(_mm_mul_pd(bx, cy), _mm_mul_pd(by, cx)), inv);
                const __m128d l1 = _mm_mul_pd(_mm_sub_pd(_mm_mul_pd(cx, ay), _mm_mul_pd(cy, ax)), inv);
                const __m128d l2 = _mm_mul_pd(_mm_sub_pd(_mm_mul_pd(ax, by), _mm_mul_pd(ay, bx)), inv);
                const __m128d v0 = _mm_set_pd(z0[nb->child[0]], z0[na->child[0]]);
                const __m128d v1 = _mm_set_pd(z0[nb->child[1]], z0[na->child[1]]);
                const __m128d v2 = _mm_set_pd(z0[nb->child[2]], z0[na->child[2]]);
                const __m128d o = _mm_add_pd(_mm_add_pd(_mm_mul_pd(l0, v0), _mm_mul_pd(l1, v1)), _mm_mul_pd(l2, v2));
                _mm_storel_pd(z0 + e[i], o);
                _mm_storeh_pd(z0 + e[i + 1], o);
                if (r == 1) {
                    const __m128d kk = _mm_mul_pd(_mm_set1_pd(kd), inv);
                    const __m128d pax = _mm_unpacklo_pd(a0, b0), pay = _mm_unpackhi_pd(a0, b0);
                    const __m128d pbx = _mm_unpacklo_pd(a1, b1), pby = _mm_unpackhi_pd(a1, b1);
                    const __m128d pcx = _mm_unpacklo_pd(a2, b2), pcy = _mm_unpackhi_pd(a2, b2);
                    const __m128d g0x = _mm_sub_pd(pby, pcy), g0y = _mm_sub_pd(pcx, pbx);
                    const __m128d g1x = _mm_sub_pd(pcy, pay), g1y = _mm_sub_pd(pax, pcx);
                    const __m128d g2x = _mm_sub_pd(pay, pby), g2y = _mm_sub_pd(pbx, pax);
                    const __m128d dx = _mm_mul_pd(
                        kk, _mm_add_pd(_mm_add_pd(_mm_mul_pd(g0x, v0), _mm_mul_pd(g1x, v1)), _mm_mul_pd(g2x, v2)));
                    const __m128d dy = _mm_mul_pd(
                        kk, _mm_add_pd(_mm_add_pd(_mm_mul_pd(g0y, v0), _mm_mul_pd(g1y, v1)), _mm_mul_pd(g2y, v2)));
                    _mm_storeu_pd(z1 + 2 * (size_t)e[i], _mm_unpacklo_pd(dx, dy));
                    _mm_storeu_pd(z1 + 2 * (size_t)e[i + 1], _mm_unpackhi_pd(dx, dy));
                }
            }
        }
#endif
        for (; i < cnt; ++i) {
            const uint32_t id = e[i];
            const dms_node *nd = nodes + id;
            const int *ch = nd->child;
            const double *pa = kn + 2 * (size_t)nd->w[0], *pb = kn + 2 * (size_t)nd->w[1], *pc = kn + 2 * (size_t)nd->w[2];
            const double cp[6] = {pa[0], pa[1], pb[0], pb[1], pc[0], pc[1]};
            const double inv = nd->inv;
            double ax = cp[0] - x0, ay = cp[1] - x1;
            double bx = cp[2] - x0, by = cp[3] - x1;
            double cx = cp[4] - x0, cy = cp[5] - x1;
            double l0 = (bx * cy - by * cx) * inv;
            double l1 = (cx * ay - cy * ax) * inv;
            double l2 = (ax * by - ay * bx) * inv;
            const double v0 = z0[ch[0]], v1 = z0[ch[1]], v2 = z0[ch[2]];
            z0[id] = l0 * v0 + l1 * v1 + l2 * v2;
            if (r >= 1) {
                double kk = kd * inv;
                double g0x = cp[3] - cp[5], g0y = cp[4] - cp[2];
                double g1x = cp[5] - cp[1], g1y = cp[0] - cp[4];
                double g2x = cp[1] - cp[3], g2y = cp[2] - cp[0];
                z1[2 * (size_t)id] = kk * (g0x * v0 + g1x * v1 + g2x * v2);
                z1[2 * (size_t)id + 1] = kk * (g0y * v0 + g1y * v1 + g2y * v2);
                if (r >= 2) {
                    const double *d0 = z1 + 2 * (size_t)ch[0], *d1 = z1 + 2 * (size_t)ch[1], *d2 = z1 + 2 * (size_t)ch[2];
                    double *o = z2 + 3 * (size_t)id;
                    o[0] = kk * (g0x * d0[0] + g1x * d1[0] + g2x * d2[0]);
                    o[1] = kk * (g0x * d0[1] + g1x * d1[1] + g2x * d2[1]);
                    o[2] = kk * (g0y * d0[1] + g1y * d1[1] + g2y * d2[1]);
                }
            }
        }
        e += cnt;
    }
}

static inline void restore_zero(const osdm_dms_domain *d, const osdm_dms_cells *c, const cells_leaf *L, int nderiv,
                                double *z0, double *z1, double *z2)
{
    const int n = d->n;
    const uint32_t *e = c->ent + L->off;
    const int n0 = L->cnt[0] + L->cnt[1];
    for (int i = 0; i < n0; ++i) z0[e[i] & CELLS_ID_MASK] = 0.0;
    e += n0;
    for (int k = 1; k <= n; ++k) {
        const int cnt = L->cnt[1 + k];
        const int r = nderiv - (n - k);
        for (int i = 0; i < cnt; ++i) z0[e[i]] = 0.0;
        if (r >= 1)
            for (int i = 0; i < cnt; ++i) z1[2 * (size_t)e[i]] = z1[2 * (size_t)e[i] + 1] = 0.0;
        if (r >= 2)
            for (int i = 0; i < cnt; ++i) z2[3 * (size_t)e[i]] = z2[3 * (size_t)e[i] + 1] = z2[3 * (size_t)e[i] + 2] = 0.0;
        e += cnt;
    }
}

void osdm_dms_cells_eval(const osdm_dms_domain *d, const osdm_dms_cells *c, int leaf, const double x[2], int nderiv,
                         double *vals, const uint16_t **top, int *ntop, osdm_dms_workspace *ws)
{
    const cells_leaf *L = &c->leaf[leaf];
    const size_t N1 = (size_t)d->nnodes + 1;
    double *z0 = ws->zval, *z1 = z0 + N1, *z2 = z0 + 3 * N1;
    run_program(d, c, L, x, nderiv, z0, z1, z2);
    const uint16_t *tp = c->top + L->top_off;
    const int nc = d->ncoef;
    for (int t = 0; t < L->ntop; ++t) {
        const int ib = (tp[t] >> 6) * nc + (tp[t] & 63);
        const size_t id = (size_t)c->bnode[ib];
        const double a = c->barea[ib];
        double *o = vals + 6 * (size_t)t;
        o[0] = a * z0[id];
        o[1] = a * z1[2 * id];
        o[2] = a * z1[2 * id + 1];
        if (nderiv >= 2) {
            o[3] = a * z2[3 * id];
            o[4] = a * z2[3 * id + 1];
            o[5] = a * z2[3 * id + 2];
        } else {
            o[3] = o[4] = o[5] = 0.0;
        }
    }
    *top = tp;
    *ntop = L->ntop;
    restore_zero(d, c, L, nderiv, z0, z1, z2);
}

void osdm_dms_cells_eval_data(const osdm_dms_domain *d, const osdm_dms_cells *c, int leaf, const double x[2],
                              int nderiv, const double *control, int ncomp, const double *ref, double *out,
                              osdm_dms_workspace *ws)
{
    const cells_leaf *L = &c->leaf[leaf];
    const size_t N1 = (size_t)d->nnodes + 1;
    double *z0 = ws->zval, *z1 = z0 + N1, *z2 = z0 + 3 * N1;
    run_program(d, c, L, x, nderiv, z0, z1, z2);
    const uint16_t *tp = c->top + L->top_off;
    const int nc = d->ncoef;
    const int rows = nderiv == 0 ? 1 : (nderiv == 1 ? 3 : 6);
    if (ncomp == 3 && nderiv == 1) { /* the common case, unrolled */
        const double r0 = ref[0], r1 = ref[1], r2 = ref[2];
        double o[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
        for (int t = 0; t < L->ntop; ++t) {
            const int ib = (tp[t] >> 6) * nc + (tp[t] & 63);
            const size_t id = (size_t)c->bnode[ib];
            const double a = c->barea[ib];
            const double v0 = a * z0[id], v1 = a * z1[2 * id], v2 = a * z1[2 * id + 1];
            if (v0 == 0 && v1 == 0 && v2 == 0) continue;
            const double *cb = control + (size_t)c->bcp[ib] * 3;
            const double e0 = cb[0] - r0, e1 = cb[1] - r1, e2 = cb[2] - r2;
            o[0] += v0 * e0;
            o[1] += v0 * e1;
            o[2] += v0 * e2;
            o[3] += v1 * e0;
            o[4] += v1 * e1;
            o[5] += v1 * e2;
            o[6] += v2 * e0;
            o[7] += v2 * e1;
            o[8] += v2 * e2;
        }
        for (int i = 0; i < 9; ++i) out[i] = o[i];
    } else {
        for (int i = 0; i < rows * ncomp; ++i) out[i] = 0.0;
        for (int t = 0; t < L->ntop; ++t) {
            const int ib = (tp[t] >> 6) * nc + (tp[t] & 63);
            const size_t id = (size_t)c->bnode[ib];
            const double a = c->barea[ib];
            double v[6] = {a * z0[id], a * z1[2 * id], a * z1[2 * id + 1], 0, 0, 0};
            if (nderiv >= 2) {
                v[3] = a * z2[3 * id];
                v[4] = a * z2[3 * id + 1];
                v[5] = a * z2[3 * id + 2];
            }
            if (v[0] == 0 && v[1] == 0 && v[2] == 0 && v[3] == 0 && v[4] == 0 && v[5] == 0) continue;
            const double *cb = control + (size_t)c->bcp[ib] * ncomp;
            for (int r = 0; r < rows; ++r)
                for (int k = 0; k < ncomp; ++k) out[r * ncomp + k] += v[r] * (cb[k] - ref[k]);
        }
    }
    restore_zero(d, c, L, nderiv, z0, z1, z2);
}
