/* topology.c: homology generators and their dual cycles by tree-cotree, per
 * component (shortest-path primal tree, maximum-weight dual tree). */
#include "topology.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

/* ---- binary min-heap of (key, vertex) with lazy deletion ---- */
typedef struct heap_item {
    double key;
    int v;
} heap_item;

typedef struct heap {
    heap_item *a;
    int n, cap;
} heap;

static int heap_push(heap *hp, double key, int v)
{
    if (hp->n == hp->cap) {
        int cap = hp->cap ? 2 * hp->cap : 256;
        heap_item *a = realloc(hp->a, sizeof *a * (size_t)cap);
        if (!a) return 0;
        hp->a = a;
        hp->cap = cap;
    }
    int i = hp->n++;
    while (i > 0) {
        int p = (i - 1) / 2;
        if (hp->a[p].key <= key) break;
        hp->a[i] = hp->a[p];
        i = p;
    }
    hp->a[i].key = key;
    hp->a[i].v = v;
    return 1;
}

static heap_item heap_pop(heap *hp)
{
    heap_item top = hp->a[0], last = hp->a[--hp->n];
    int i = 0;
    for (;;) {
        int c = 2 * i + 1;
        if (c >= hp->n) break;
        if (c + 1 < hp->n && hp->a[c + 1].key < hp->a[c].key) ++c;
        if (last.key <= hp->a[c].key) break;
        hp->a[i] = hp->a[c];
        i = c;
    }
    if (hp->n > 0) hp->a[i] = last;
    return top;
}

static double edge_length(const osdm_mesh *m, int e) { return osdm_mesh_he_length(m, m->edge_he[e]); }

static int uf_find(int *p, int x)
{
    while (p[x] != x) {
        p[x] = p[p[x]];
        x = p[x];
    }
    return x;
}

typedef struct cand {
    double w;
    int e;
} cand;

static int cmp_cand_desc(const void *pa, const void *pb)
{
    const cand *x = pa, *y = pb;
    if (x->w != y->w) return x->w > y->w ? -1 : 1;
    return (x->e > y->e) - (x->e < y->e);
}

void osdm_homology_free(osdm_homology *h)
{
    if (!h) return;
    free(h->loop_comp);
    free(h->loop_offset);
    free(h->loop_vert);
    free(h->loop_edge);
    free(h->loop_sign);
    free(h->dual_offset);
    free(h->dual_edge);
    free(h->dual_sign);
    memset(h, 0, sizeof *h);
}

typedef struct work {
    double *dist;   /* nv */
    int *vpar;      /* nv: parent edge in the primal tree, -1 at roots */
    int *vdepth;    /* nv */
    unsigned char *in_tree; /* ne: 1 primal tree, 2 dual tree, 3 generator */
    int *npar;      /* dual nodes (nf + ncomp): parent edge in the dual tree */
    int *nparnode;  /* dual nodes: parent node */
    int *ndepth;
    int *uf;
    cand *cands;
    int *gens;      /* generator edges */
    int ngens;
} work;

/* Other vertex of edge e. */
static int edge_other(const osdm_mesh *m, int e, int v)
{
    int h = m->edge_he[e];
    int a = osdm_he_origin(m, h);
    return a == v ? osdm_he_dest(m, h) : a;
}

static signed char edge_dir(const osdm_mesh *m, int e, int from)
{
    return osdm_he_origin(m, m->edge_he[e]) == from ? 1 : -1;
}

/* Dual node on the other side of edge e from node x (faces are nodes 0..nf-1,
 * the outside of component c is node nf + c). */
static int dual_other(const osdm_mesh *m, int e, int x)
{
    int h = m->edge_he[e], f = osdm_he_face(h);
    int g = m->twin[h] >= 0 ? osdm_he_face(m->twin[h]) : m->nf + m->tri_comp[f];
    return x == f ? g : f;
}

static signed char dual_dir(const osdm_mesh *m, int e, int from)
{
    return osdm_he_face(m->edge_he[e]) == from ? 1 : -1;
}

static osdm_status build_trees(const osdm_mesh *m, work *w, osdm_error *err)
{
    heap hp = {NULL, 0, 0};
    for (int v = 0; v < m->nv; ++v) {
        w->dist[v] = INFINITY;
        w->vpar[v] = -1;
        w->vdepth[v] = 0;
    }
    memset(w->in_tree, 0, (size_t)m->ne);
    /* Primal shortest-path forest, one root per component. */
    for (int r = 0; r < m->nv; ++r) {
        if (m->vert_he[r] < 0 || w->dist[r] < INFINITY) continue;
        w->dist[r] = 0;
        if (!heap_push(&hp, 0, r)) goto oom;
        while (hp.n) {
            heap_item it = heap_pop(&hp);
            int v = it.v;
            if (it.key > w->dist[v]) continue;
            /* Final: the parent was final before (edge lengths are positive). */
            w->vdepth[v] = w->vpar[v] < 0 ? 0 : w->vdepth[edge_other(m, w->vpar[v], v)] + 1;
            int h0 = m->vert_he[v], h = h0;
            /* All edges at v: outgoing half-edges by rotation, plus the incoming boundary edge. */
            do {
                int e = m->he_edge[h], u = osdm_he_dest(m, h);
                double d = w->dist[v] + edge_length(m, e);
                if (d < w->dist[u]) {
                    w->dist[u] = d;
                    w->vpar[u] = e;
                    if (!heap_push(&hp, d, u)) goto oom;
                }
                int g = osdm_he_rotate_ccw(m, h);
                if (g < 0) {
                    int hin = osdm_he_prev(h); /* the last face's incoming edge, on the boundary */
                    int ein = m->he_edge[hin], uin = osdm_he_origin(m, hin);
                    double din = w->dist[v] + edge_length(m, ein);
                    if (din < w->dist[uin]) {
                        w->dist[uin] = din;
                        w->vpar[uin] = ein;
                        if (!heap_push(&hp, din, uin)) goto oom;
                    }
                }
                h = g;
            } while (h >= 0 && h != h0);
        }
    }
    free(hp.a);
    for (int v = 0; v < m->nv; ++v)
        if (w->vpar[v] >= 0) w->in_tree[w->vpar[v]] = 1;

    /* Dual maximum spanning forest over the non-tree edges, weighted by loop length. */
    const int nn = m->nf + m->ncomp;
    for (int x = 0; x < nn; ++x) w->uf[x] = x;
    int nc = 0;
    for (int e = 0; e < m->ne; ++e) {
        if (w->in_tree[e]) continue;
        int h = m->edge_he[e];
        w->cands[nc].w = w->dist[osdm_he_origin(m, h)] + w->dist[osdm_he_dest(m, h)] + edge_length(m, e);
        w->cands[nc].e = e;
        ++nc;
    }
    qsort(w->cands, (size_t)nc, sizeof *w->cands, cmp_cand_desc);
    w->ngens = 0;
    for (int i = 0; i < nc; ++i) {
        int e = w->cands[i].e, h = m->edge_he[e];
        int a = osdm_he_face(h), b = dual_other(m, e, a);
        int ra = uf_find(w->uf, a), rb = uf_find(w->uf, b);
        if (ra != rb) {
            w->uf[ra] = rb;
            w->in_tree[e] = 2;
        } else {
            w->in_tree[e] = 3;
            w->gens[w->ngens++] = e;
        }
    }
    /* Root the dual forest: BFS from one node per component (its outside if it has a boundary). */
    for (int x = 0; x < nn; ++x) {
        w->npar[x] = -2; /* unvisited */
        w->ndepth[x] = 0;
    }
    int *queue = w->uf; /* reuse */
    for (int c = 0; c < m->ncomp; ++c) {
        int root = -1;
        if (m->comp[c].boundary_loops > 0) {
            root = m->nf + c;
        } else {
            for (int t = 0; t < m->nf; ++t)
                if (m->tri_comp[t] == c) {
                    root = t;
                    break;
                }
        }
        int head = 0, tail = 0;
        queue[tail++] = root;
        w->npar[root] = -1;
        w->nparnode[root] = -1;
        while (head < tail) {
            int x = queue[head++];
            if (x < m->nf) {
                for (int k = 0; k < 3; ++k) {
                    int e = m->he_edge[3 * x + k];
                    if (w->in_tree[e] != 2) continue;
                    int y = dual_other(m, e, x);
                    if (w->npar[y] != -2) continue;
                    w->npar[y] = e;
                    w->nparnode[y] = x;
                    w->ndepth[y] = w->ndepth[x] + 1;
                    queue[tail++] = y;
                }
            } else {
                for (int l = 0; l < m->nloops; ++l) {
                    if (m->loop_comp[l] != c) continue;
                    for (int k = m->loop_offset[l]; k < m->loop_offset[l + 1]; ++k) {
                        int e = m->he_edge[m->loop_he[k]];
                        if (w->in_tree[e] != 2) continue;
                        int y = osdm_he_face(m->loop_he[k]);
                        if (w->npar[y] != -2) continue;
                        w->npar[y] = e;
                        w->nparnode[y] = x;
                        w->ndepth[y] = 1;
                        queue[tail++] = y;
                    }
                }
            }
        }
    }
    return OSDM_OK;
oom:
    free(hp.a);
    return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory in tree-cotree");
}

osdm_status osdm_homology_compute(const osdm_mesh *m, osdm_homology *out, osdm_error *err)
{
    if (!m || !out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "NULL argument");
    memset(out, 0, sizeof *out);
    work w;
    memset(&w, 0, sizeof w);
    const int nn = m->nf + m->ncomp;
    w.dist = malloc(sizeof *w.dist * (size_t)m->nv);
    w.vpar = malloc(sizeof *w.vpar * (size_t)m->nv);
    w.vdepth = malloc(sizeof *w.vdepth * (size_t)m->nv);
    w.in_tree = malloc((size_t)m->ne + 1);
    w.npar = malloc(sizeof *w.npar * (size_t)nn);
    w.nparnode = malloc(sizeof *w.nparnode * (size_t)nn);
    w.ndepth = malloc(sizeof *w.ndepth * (size_t)nn);
    w.uf = malloc(sizeof *w.uf * (size_t)nn);
    w.cands = malloc(sizeof *w.cands * (size_t)(m->ne + 1));
    w.gens = malloc(sizeof *w.gens * (size_t)(m->ne + 1));
    osdm_status st = OSDM_OK;
    if (!w.dist || !w.vpar || !w.vdepth || !w.in_tree || !w.npar || !w.nparnode || !w.ndepth || !w.uf ||
        !w.cands || !w.gens) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory in tree-cotree");
        goto done;
    }
    if ((st = build_trees(m, &w, err))) goto done;

    int expected = 0;
    for (int c = 0; c < m->ncomp; ++c) {
        const osdm_component_info *ci = &m->comp[c];
        expected += 2 * ci->genus + (ci->boundary_loops > 0 ? ci->boundary_loops - 1 : 0);
    }
    if (w.ngens != expected) {
        st = osdm_fail(err, OSDM_ERR_NUMERICAL, "tree-cotree found %d generators, expected %d", w.ngens,
                       expected);
        goto done;
    }
    /* Generators in component order, then edge order, for reproducibility. */
    const int ng = w.ngens;
    out->nloops = ng;
    out->loop_comp = malloc(sizeof *out->loop_comp * (size_t)(ng + 1));
    out->loop_offset = malloc(sizeof *out->loop_offset * (size_t)(ng + 1));
    out->dual_offset = malloc(sizeof *out->dual_offset * (size_t)(ng + 1));
    if (!out->loop_comp || !out->loop_offset || !out->dual_offset) goto oom;
    /* Sort generator edges by (component, edge id). */
    for (int i = 1; i < ng; ++i) {
        int e = w.gens[i], j = i;
        int ce = m->tri_comp[osdm_he_face(m->edge_he[e])];
        while (j > 0) {
            int p = w.gens[j - 1], cp = m->tri_comp[osdm_he_face(m->edge_he[p])];
            if (cp < ce || (cp == ce && p < e)) break;
            w.gens[j] = p;
            --j;
        }
        w.gens[j] = e;
    }
    /* Lengths first, then fill. */
    size_t lcap = 0, dcap = 0;
    for (int pass = 0; pass < 2; ++pass) {
        size_t lat = 0, dat = 0;
        for (int i = 0; i < ng; ++i) {
            int e = w.gens[i], h = m->edge_he[e];
            int a = osdm_he_origin(m, h), b = osdm_he_dest(m, h);
            if (pass) {
                out->loop_comp[i] = m->tri_comp[osdm_he_face(h)];
                out->loop_offset[i] = (int)lat;
                out->dual_offset[i] = (int)dat;
            }
            /* Primal: a -> b across e, then b up to the LCA, then the LCA down to a. */
            int pu = b, pv = a;
            int nup = 0, ndown = 0;
            {
                int x = pu, y = pv;
                while (w.vdepth[x] > w.vdepth[y]) { x = edge_other(m, w.vpar[x], x); ++nup; }
                while (w.vdepth[y] > w.vdepth[x]) { y = edge_other(m, w.vpar[y], y); ++ndown; }
                while (x != y) {
                    x = edge_other(m, w.vpar[x], x); ++nup;
                    y = edge_other(m, w.vpar[y], y); ++ndown;
                }
            }
            if (pass) {
                size_t k = lat;
                out->loop_vert[k] = a;
                out->loop_edge[k] = e;
                out->loop_sign[k] = 1;
                ++k;
                int x = b;
                for (int s = 0; s < nup; ++s, ++k) {
                    int pe = w.vpar[x];
                    out->loop_vert[k] = x;
                    out->loop_edge[k] = pe;
                    out->loop_sign[k] = edge_dir(m, pe, x);
                    x = edge_other(m, pe, x);
                }
                /* Down part: walk from a up, then write reversed. */
                int y = a;
                for (int s = 0; s < ndown; ++s) {
                    int pe = w.vpar[y];
                    int py = edge_other(m, pe, y);
                    size_t slot = k + (size_t)(ndown - 1 - s);
                    out->loop_vert[slot] = py;
                    out->loop_edge[slot] = pe;
                    out->loop_sign[slot] = edge_dir(m, pe, py);
                    y = py;
                }
            }
            lat += 1 + (size_t)nup + (size_t)ndown;

            /* Dual: L -> R across e, then R up to the LCA, then down to L. */
            int L = osdm_he_face(h), R = dual_other(m, e, L);
            int dup = 0, ddown = 0;
            {
                int x = R, y = L;
                while (w.ndepth[x] > w.ndepth[y]) { x = w.nparnode[x]; ++dup; }
                while (w.ndepth[y] > w.ndepth[x]) { y = w.nparnode[y]; ++ddown; }
                while (x != y) { x = w.nparnode[x]; ++dup; y = w.nparnode[y]; ++ddown; }
            }
            if (pass) {
                size_t k = dat;
                out->dual_edge[k] = e;
                out->dual_sign[k] = dual_dir(m, e, L);
                ++k;
                int x = R;
                for (int s = 0; s < dup; ++s, ++k) {
                    out->dual_edge[k] = w.npar[x];
                    out->dual_sign[k] = dual_dir(m, w.npar[x], x);
                    x = w.nparnode[x];
                }
                int y = L;
                for (int s = 0; s < ddown; ++s) {
                    int py = w.nparnode[y];
                    size_t slot = k + (size_t)(ddown - 1 - s);
                    out->dual_edge[slot] = w.npar[y];
                    out->dual_sign[slot] = dual_dir(m, w.npar[y], py);
                    y = py;
                }
            }
            dat += 1 + (size_t)dup + (size_t)ddown;
        }
        if (!pass) {
            lcap = lat;
            dcap = dat;
            out->loop_vert = malloc(sizeof *out->loop_vert * (lcap + 1));
            out->loop_edge = malloc(sizeof *out->loop_edge * (lcap + 1));
            out->loop_sign = malloc(lcap + 1);
            out->dual_edge = malloc(sizeof *out->dual_edge * (dcap + 1));
            out->dual_sign = malloc(dcap + 1);
            if (!out->loop_vert || !out->loop_edge || !out->loop_sign || !out->dual_edge || !out->dual_sign)
                goto oom;
        }
    }
    out->loop_offset[ng] = (int)lcap;
    out->dual_offset[ng] = (int)dcap;
    goto done;
oom:
    st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory in tree-cotree");
done:
    free(w.dist);
    free(w.vpar);
    free(w.vdepth);
    free(w.in_tree);
    free(w.npar);
    free(w.nparnode);
    free(w.ndepth);
    free(w.uf);
    free(w.cands);
    free(w.gens);
    if (st) osdm_homology_free(out);
    return st;
}
