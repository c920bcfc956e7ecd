/* laplacian.c: cotangent weights from positions or lengths, the cotangent
 * Laplacian as triplets, its pinned SPD version, and the intrinsic Delaunay
 * triangulation by edge flips. See laplacian.h for the conventions. */
#include "laplacian.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

static inline int he_next(int h) { return h - h % 3 + (h % 3 + 1) % 3; }
static inline int he_prev(int h) { return h - h % 3 + (h % 3 + 2) % 3; }

/* ---- triangle geometry ---------------------------------------------------- */

/* Area by Kahan's stable Heron formula; 0 when degenerate (see laplacian.h),
 * -1 when the triangle inequality fails or a length is not positive/finite. */
static double kahan_area(double l0, double l1, double l2)
{
    if (!(l0 > 0.0) || !(l1 > 0.0) || !(l2 > 0.0) || !isfinite(l0) || !isfinite(l1) || !isfinite(l2)) return -1.0;
    double a = l0, b = l1, c = l2, t;
    if (a < b) { t = a; a = b; b = t; }
    if (b < c) { t = b; b = c; c = t; }
    if (a < b) { t = a; a = b; b = t; }
    /* a >= b >= c */
    double q = c - (a - b);
    if (!(q > 0.0)) return -1.0;
    double area = 0.25 * sqrt((a + (b + c)) * q * (c + (a - b)) * (a + (b - c)));
    if (!(area > DBL_EPSILON * (l0 * l0 + l1 * l1 + l2 * l2))) return 0.0;
    return area;
}

/* Cotangents opposite the three sides (side k = half-edge k), from lengths. */
static int tri_cot(const double *l, double *cot, double *area_out)
{
    double area = kahan_area(l[0], l[1], l[2]);
    if (area_out) *area_out = area;
    if (!(area > 0.0)) return 0;
    double s0 = l[0] * l[0], s1 = l[1] * l[1], s2 = l[2] * l[2];
    double inv = 1.0 / (4.0 * area);
    cot[0] = (s1 + s2 - s0) * inv;
    cot[1] = (s2 + s0 - s1) * inv;
    cot[2] = (s0 + s1 - s2) * inv;
    return 1;
}

static osdm_status degenerate_lengths(osdm_error *err, int t, const double *l, double area)
{
    if (area < 0.0)
        return osdm_fail(err, OSDM_ERR_NUMERICAL,
                         "triangle %d is degenerate: lengths %.17g, %.17g, %.17g violate the triangle inequality",
                         t, l[0], l[1], l[2]);
    return osdm_fail(err, OSDM_ERR_NUMERICAL, "triangle %d is degenerate: zero area (lengths %.17g, %.17g, %.17g)",
                     t, l[0], l[1], l[2]);
}

static osdm_status check_tri(int nv, int nf, const int *tri, osdm_error *err)
{
    if (nv < 0 || nf < 0) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "negative size (nv %d, nf %d)", nv, nf);
    if (nf > 0 && !tri) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "triangles are NULL");
    if (nf > 0x2aaaaaaa) return osdm_fail(err, OSDM_ERR_LIMIT, "too many triangles (%d)", nf);
    for (int h = 0; h < 3 * nf; h++)
        if (tri[h] < 0 || tri[h] >= nv)
            return osdm_fail(err, OSDM_ERR_INDEX_RANGE, "triangle %d: corner %d is vertex %d, outside [0, %d)", h / 3,
                             h % 3, tri[h], nv);
    return OSDM_OK;
}

osdm_status osdm_edge_lengths_from_positions(int nv, const double *pos, int nf, const int *tri, double *len,
                                             osdm_error *err)
{
    osdm_status st = check_tri(nv, nf, tri, err);
    if (st != OSDM_OK) return st;
    if (nf > 0 && (!pos || !len)) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "positions or lengths are NULL");
    for (int h = 0; h < 3 * nf; h++) {
        const double *p = pos + 3 * (size_t)tri[h], *q = pos + 3 * (size_t)tri[he_next(h)];
        double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
        double l = sqrt(dx * dx + dy * dy + dz * dz);
        if (!isfinite(l))
            return osdm_fail(err, OSDM_ERR_NONFINITE, "triangle %d: non-finite vertex position", h / 3);
        len[h] = l;
    }
    return OSDM_OK;
}

osdm_status osdm_cotangents_from_lengths(int nf, const double *len, double *cot, double *area, osdm_error *err)
{
    if (nf < 0 || (nf > 0 && (!len || !cot)))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_cotangents_from_lengths: invalid argument");
    for (int t = 0; t < nf; t++) {
        const double *l = len + 3 * (size_t)t;
        double a;
        if (!isfinite(l[0]) || !isfinite(l[1]) || !isfinite(l[2]))
            return osdm_fail(err, OSDM_ERR_NONFINITE, "triangle %d: non-finite edge length", t);
        if (!tri_cot(l, cot + 3 * (size_t)t, &a)) return degenerate_lengths(err, t, l, a);
        if (area) area[t] = a;
    }
    return OSDM_OK;
}

osdm_status osdm_cotangents_from_positions(int nv, const double *pos, int nf, const int *tri, double *cot,
                                           double *area, osdm_error *err)
{
    osdm_status st = check_tri(nv, nf, tri, err);
    if (st != OSDM_OK) return st;
    if (nf > 0 && (!pos || !cot)) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "positions or cotangents are NULL");
    for (int t = 0; t < nf; t++) {
        const double *p[3];
        for (int k = 0; k < 3; k++) p[k] = pos + 3 * (size_t)tri[3 * t + k];
        double e[3][3]; /* e[k] = p[k+1] - p[k] */
        double sq = 0.0;
        for (int k = 0; k < 3; k++) {
            for (int d = 0; d < 3; d++) e[k][d] = p[(k + 1) % 3][d] - p[k][d];
            sq += e[k][0] * e[k][0] + e[k][1] * e[k][1] + e[k][2] * e[k][2];
        }
        if (!isfinite(sq)) return osdm_fail(err, OSDM_ERR_NONFINITE, "triangle %d: non-finite vertex position", t);
        /* 2A = |e0 x (-e2)| = |(p1 - p0) x (p2 - p0)| */
        double cx = e[0][1] * (-e[2][2]) - e[0][2] * (-e[2][1]);
        double cy = e[0][2] * (-e[2][0]) - e[0][0] * (-e[2][2]);
        double cz = e[0][0] * (-e[2][1]) - e[0][1] * (-e[2][0]);
        double twice = sqrt(cx * cx + cy * cy + cz * cz);
        double a = 0.5 * twice;
        if (!(a > DBL_EPSILON * sq)) {
            double l[3];
            for (int k = 0; k < 3; k++) l[k] = sqrt(e[k][0] * e[k][0] + e[k][1] * e[k][1] + e[k][2] * e[k][2]);
            return osdm_fail(err, OSDM_ERR_NUMERICAL, "triangle %d is degenerate: zero area (lengths %.17g, %.17g, %.17g)",
                             t, l[0], l[1], l[2]);
        }
        for (int k = 0; k < 3; k++) {
            /* opposite corner m = k+2: u = p_k - p_m = e[m], v = p_{k+1} - p_m = -e[k+1] */
            const double *u = e[(k + 2) % 3], *v = e[(k + 1) % 3];
            double dot = -(u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
            cot[3 * t + k] = dot / twice;
        }
        if (area) area[t] = a;
    }
    return OSDM_OK;
}

osdm_status osdm_twins_from_triangles(int nv, int nf, const int *tri, int *twin, osdm_error *err)
{
    osdm_status st = check_tri(nv, nf, tri, err);
    if (st != OSDM_OK) return st;
    if (nf > 0 && !twin) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "twin is NULL");
    int nh = 3 * nf;
    for (int t = 0; t < nf; t++) {
        int a = tri[3 * t], b = tri[3 * t + 1], c = tri[3 * t + 2];
        if (a == b || b == c || c == a)
            return osdm_fail(err, OSDM_ERR_DEGENERATE_FACE, "triangle %d has a repeated corner (%d, %d, %d)", t, a, b, c);
    }
    /* bucket half-edges by origin (CSR) */
    int *off = calloc((size_t)nv + 1, sizeof *off);
    int *list = malloc((size_t)(nh > 0 ? nh : 1) * sizeof *list);
    if (!off || !list) {
        free(off);
        free(list);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "osdm_twins_from_triangles: out of memory");
    }
    for (int h = 0; h < nh; h++) off[tri[h] + 1]++;
    for (int v = 0; v < nv; v++) off[v + 1] += off[v];
    int *fill = malloc((size_t)(nv > 0 ? nv : 1) * sizeof *fill);
    if (!fill) {
        free(off);
        free(list);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "osdm_twins_from_triangles: out of memory");
    }
    memcpy(fill, off, (size_t)nv * sizeof *fill);
    for (int h = 0; h < nh; h++) list[fill[tri[h]]++] = h;
    free(fill);
    st = OSDM_OK;
    for (int h = 0; h < nh && st == OSDM_OK; h++) {
        int a = tri[h], b = tri[he_next(h)];
        twin[h] = -1;
        for (int p = off[a]; p < off[a + 1]; p++) {
            int g = list[p];
            if (g != h && tri[he_next(g)] == b) {
                st = osdm_fail(err, OSDM_ERR_NONMANIFOLD_EDGE,
                               "edge %d -> %d is used in the same direction by triangles %d and %d "
                               "(non-manifold or inconsistently oriented)", a, b, h / 3, g / 3);
                break;
            }
        }
        for (int p = off[b]; p < off[b + 1]; p++) {
            int g = list[p];
            if (tri[he_next(g)] == a) {
                twin[h] = g;
                break;
            }
        }
    }
    free(off);
    free(list);
    return st;
}

/* Checks a caller's twin array against tri (and len when given). */
static osdm_status check_twins(int nf, const int *tri, const int *twin, const double *len, osdm_error *err)
{
    int nh = 3 * nf;
    for (int h = 0; h < nh; h++) {
        int g = twin[h];
        if (g == -1) continue;
        if (g < 0 || g >= nh || g == h)
            return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "twin[%d] = %d is not a valid half-edge", h, g);
        if (twin[g] != h)
            return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "twin[twin[%d]] = %d, not %d", h, twin[g], h);
        if (tri[g] != tri[he_next(h)] || tri[he_next(g)] != tri[h])
            return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT,
                             "half-edges %d (%d -> %d) and %d (%d -> %d) are twins but not reversed", h, tri[h],
                             tri[he_next(h)], g, tri[g], tri[he_next(g)]);
        if (len) {
            double a = len[h], b = len[g];
            if (fabs(a - b) > 1e-12 * fmax(fabs(a), fabs(b)))
                return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT,
                                 "half-edges %d and %d are twins with different lengths %.17g and %.17g", h, g, a, b);
        }
    }
    return OSDM_OK;
}

void osdm_cotan_weights(int nf, const int *tri, const double *cot, const int *twin, double *weight,
                        osdm_cotan_stats *stats)
{
    osdm_cotan_stats s;
    memset(&s, 0, sizeof s);
    s.min_weight_he = -1;
    s.min_weight = INFINITY;
    s.min_interior_weight = INFINITY;
    s.max_weight = -INFINITY;
    for (int h = 0; h < 3 * nf; h++) {
        int g = twin ? twin[h] : -1;
        double w = g >= 0 ? 0.5 * (cot[h] + cot[g]) : 0.5 * cot[h];
        weight[h] = w;
        if (g >= 0 && g < h) continue; /* count each edge once */
        s.nedges++;
        if (g < 0) s.nboundary++;
        if (tri && tri[h] == tri[he_next(h)]) s.nloops++;
        if (w < 0.0) {
            s.nnegative++;
            if (g >= 0) s.nnegative_interior++;
        }
        if (w < s.min_weight) {
            s.min_weight = w;
            s.min_weight_he = h;
        }
        if (g >= 0 && w < s.min_interior_weight) s.min_interior_weight = w;
        if (w > s.max_weight) s.max_weight = w;
    }
    if (s.nedges == 0) {
        s.min_weight = 0.0;
        s.max_weight = 0.0;
    }
    if (stats) *stats = s;
}

/* ---- the Laplacian -------------------------------------------------------- */

void osdm_laplacian_free(osdm_laplacian *L)
{
    if (!L) return;
    free(L->cot);
    free(L->weight);
    free(L->area);
    free(L->comp);
    free(L->row);
    free(L->col);
    free(L->val);
    memset(L, 0, sizeof *L);
}

static int uf_find(int *parent, int x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

/* Components, triplets and stats from L->cot (already filled). */
static osdm_status assemble(osdm_laplacian *L, const int *tri, const int *twin, osdm_error *err)
{
    int nv = L->nv, nf = L->nf, nh = 3 * nf;
    osdm_cotan_weights(nf, tri, L->cot, twin, L->weight, &L->stats);

    /* components through shared corners */
    L->comp = malloc((size_t)(nv > 0 ? nv : 1) * sizeof *L->comp);
    int *parent = malloc((size_t)(nv > 0 ? nv : 1) * sizeof *parent);
    if (!L->comp || !parent) {
        free(parent);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "Laplacian: out of memory");
    }
    for (int v = 0; v < nv; v++) {
        parent[v] = v;
        L->comp[v] = -1;
    }
    for (int h = 0; h < nh; h++) {
        int a = uf_find(parent, tri[h]), b = uf_find(parent, tri[he_next(h)]);
        if (a != b) parent[a < b ? b : a] = a < b ? a : b;
    }
    int ncomp = 0;
    for (int h = 0; h < nh; h++) L->comp[tri[h]] = -2; /* used */
    for (int v = 0; v < nv; v++) {
        if (L->comp[v] == -1) continue;
        int r = uf_find(parent, v);
        if (r == v) L->comp[v] = ncomp++;
    }
    for (int v = 0; v < nv; v++)
        if (L->comp[v] == -2) L->comp[v] = L->comp[uf_find(parent, v)];
    L->ncomp = ncomp;
    free(parent);

    size_t nnz = (size_t)nv + (size_t)(L->stats.nedges - L->stats.nloops);
    L->nnz = nnz;
    L->row = malloc((nnz > 0 ? nnz : 1) * sizeof *L->row);
    L->col = malloc((nnz > 0 ? nnz : 1) * sizeof *L->col);
    L->val = calloc(nnz > 0 ? nnz : 1, sizeof *L->val);
    if (!L->row || !L->col || !L->val) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "Laplacian: out of memory");
    for (int v = 0; v < nv; v++) {
        L->row[v] = v;
        L->col[v] = v;
    }
    size_t k = (size_t)nv;
    for (int h = 0; h < nh; h++) {
        int g = twin ? twin[h] : -1;
        if (g >= 0 && g < h) continue;
        int i = tri[h], j = tri[he_next(h)];
        if (i == j) continue;
        double w = L->weight[h];
        L->val[i] += w;
        L->val[j] += w;
        L->row[k] = i > j ? i : j;
        L->col[k] = i > j ? j : i;
        L->val[k] = -w;
        k++;
    }
    return OSDM_OK;
}

static osdm_status laplacian_alloc(osdm_laplacian *L, int nv, int nf, osdm_error *err)
{
    memset(L, 0, sizeof *L);
    L->nv = nv;
    L->nf = nf;
    size_t nh = 3 * (size_t)nf;
    L->cot = malloc((nh > 0 ? nh : 1) * sizeof *L->cot);
    L->weight = malloc((nh > 0 ? nh : 1) * sizeof *L->weight);
    L->area = malloc((nf > 0 ? (size_t)nf : 1) * sizeof *L->area);
    if (!L->cot || !L->weight || !L->area) {
        osdm_laplacian_free(L);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "Laplacian: out of memory");
    }
    return OSDM_OK;
}

osdm_status osdm_laplacian_from_positions(int nv, const double *pos, int nf, const int *tri, osdm_laplacian *L,
                                          osdm_error *err)
{
    if (!L) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_laplacian_from_positions: L is NULL");
    memset(L, 0, sizeof *L);
    osdm_status st = check_tri(nv, nf, tri, err);
    if (st != OSDM_OK) return st;
    if (nv > 0 && !pos) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "positions are NULL");
    for (size_t i = 0; i < 3 * (size_t)nv; i++)
        if (!isfinite(pos[i]))
            return osdm_fail(err, OSDM_ERR_NONFINITE, "vertex %zu has a non-finite coordinate", i / 3);
    if ((st = laplacian_alloc(L, nv, nf, err)) != OSDM_OK) return st;
    int *twin = malloc((size_t)(nf > 0 ? 3 * (size_t)nf : 1) * sizeof *twin);
    if (!twin) {
        osdm_laplacian_free(L);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "Laplacian: out of memory");
    }
    st = osdm_cotangents_from_positions(nv, pos, nf, tri, L->cot, L->area, err);
    if (st == OSDM_OK) st = osdm_twins_from_triangles(nv, nf, tri, twin, err);
    if (st == OSDM_OK) st = assemble(L, tri, twin, err);
    free(twin);
    if (st != OSDM_OK) osdm_laplacian_free(L);
    return st;
}

osdm_status osdm_laplacian_from_lengths(int nv, int nf, const int *tri, const int *twin, const double *len,
                                        osdm_laplacian *L, osdm_error *err)
{
    if (!L) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_laplacian_from_lengths: L is NULL");
    memset(L, 0, sizeof *L);
    osdm_status st = check_tri(nv, nf, tri, err);
    if (st != OSDM_OK) return st;
    if (nf > 0 && !len) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "lengths are NULL");
    int *own = NULL;
    if (twin) {
        if ((st = check_twins(nf, tri, twin, len, err)) != OSDM_OK) return st;
    } else {
        own = malloc((size_t)(nf > 0 ? 3 * (size_t)nf : 1) * sizeof *own);
        if (!own) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "Laplacian: out of memory");
        if ((st = osdm_twins_from_triangles(nv, nf, tri, own, err)) != OSDM_OK ||
            (st = check_twins(nf, tri, own, len, err)) != OSDM_OK) {
            free(own);
            return st;
        }
        twin = own;
    }
    if ((st = laplacian_alloc(L, nv, nf, err)) == OSDM_OK) {
        st = osdm_cotangents_from_lengths(nf, len, L->cot, L->area, err);
        if (st == OSDM_OK) st = assemble(L, tri, twin, err);
        if (st != OSDM_OK) osdm_laplacian_free(L);
    }
    free(own);
    return st;
}

static void symv_triplets(int n, size_t nnz, const int *row, const int *col, const double *val, const double *x,
                          double *y)
{
    memset(y, 0, (size_t)n * sizeof *y);
    for (size_t k = 0; k < nnz; k++) {
        int i = row[k], j = col[k];
        y[i] += val[k] * x[j];
        if (i != j) y[j] += val[k] * x[i];
    }
}

void osdm_laplacian_apply(const osdm_laplacian *L, const double *x, double *y)
{
    symv_triplets(L->nv, L->nnz, L->row, L->col, L->val, x, y);
}

void osdm_laplacian_component_pins(const osdm_laplacian *L, int *pins)
{
    for (int c = 0; c < L->ncomp; c++) pins[c] = -1;
    for (int v = 0; v < L->nv; v++) {
        int c = L->comp[v];
        if (c >= 0 && pins[c] < 0) pins[c] = v;
    }
}

/* ---- pinned system -------------------------------------------------------- */

void osdm_pinned_laplacian_free(osdm_pinned_laplacian *P)
{
    if (!P) return;
    free(P->reduced);
    free(P->vertex);
    free(P->row);
    free(P->col);
    free(P->val);
    free(P->couple_row);
    free(P->couple_vertex);
    free(P->couple_val);
    memset(P, 0, sizeof *P);
}

osdm_status osdm_laplacian_pin(const osdm_laplacian *L, int npin, const int *pins, osdm_pinned_laplacian *P,
                               osdm_error *err)
{
    if (!P) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_laplacian_pin: P is NULL");
    memset(P, 0, sizeof *P);
    if (!L || npin < 0 || (npin > 0 && !pins))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_laplacian_pin: invalid argument");
    int nv = L->nv;
    P->nv = nv;
    P->reduced = malloc((size_t)(nv > 0 ? nv : 1) * sizeof *P->reduced);
    int *haspin = calloc((size_t)(L->ncomp > 0 ? L->ncomp : 1), sizeof *haspin);
    if (!P->reduced || !haspin) {
        free(haspin);
        osdm_pinned_laplacian_free(P);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "osdm_laplacian_pin: out of memory");
    }
    osdm_status st = OSDM_OK;
    for (int v = 0; v < nv; v++) P->reduced[v] = 0; /* 0 free, -1 pinned/unused (marks for now) */
    for (int k = 0; k < npin && st == OSDM_OK; k++) {
        int v = pins[k];
        if (v < 0 || v >= nv)
            st = osdm_fail(err, OSDM_ERR_INDEX_RANGE, "pinned vertex %d outside [0, %d)", v, nv);
        else if (L->comp[v] < 0)
            st = osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "pinned vertex %d is in no triangle", v);
        else if (P->reduced[v] == -1)
            st = osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "vertex %d is pinned twice", v);
        else {
            P->reduced[v] = -1;
            haspin[L->comp[v]] = 1;
        }
    }
    if (st == OSDM_OK) {
        for (int v = 0; v < nv; v++)
            if (L->comp[v] >= 0 && !haspin[L->comp[v]]) {
                st = osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT,
                               "component %d (vertex %d) has no pinned vertex: its Laplacian block is singular",
                               L->comp[v], v);
                break;
            }
    }
    free(haspin);
    if (st != OSDM_OK) {
        osdm_pinned_laplacian_free(P);
        return st;
    }
    int n = 0;
    for (int v = 0; v < nv; v++) P->reduced[v] = (L->comp[v] >= 0 && P->reduced[v] == 0) ? n++ : -1;
    P->n = n;
    P->vertex = malloc((size_t)(n > 0 ? n : 1) * sizeof *P->vertex);
    if (!P->vertex) {
        osdm_pinned_laplacian_free(P);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "osdm_laplacian_pin: out of memory");
    }
    for (int v = 0; v < nv; v++)
        if (P->reduced[v] >= 0) P->vertex[P->reduced[v]] = v;

    size_t nnz = 0, ncouple = 0;
    for (size_t k = 0; k < L->nnz; k++) {
        int ri = P->reduced[L->row[k]], rj = P->reduced[L->col[k]];
        if (ri >= 0 && rj >= 0) nnz++;
        else if (L->row[k] != L->col[k] && (ri >= 0 || rj >= 0)) ncouple++;
    }
    P->row = malloc((nnz > 0 ? nnz : 1) * sizeof *P->row);
    P->col = malloc((nnz > 0 ? nnz : 1) * sizeof *P->col);
    P->val = malloc((nnz > 0 ? nnz : 1) * sizeof *P->val);
    P->couple_row = malloc((ncouple > 0 ? ncouple : 1) * sizeof *P->couple_row);
    P->couple_vertex = malloc((ncouple > 0 ? ncouple : 1) * sizeof *P->couple_vertex);
    P->couple_val = malloc((ncouple > 0 ? ncouple : 1) * sizeof *P->couple_val);
    if (!P->row || !P->col || !P->val || !P->couple_row || !P->couple_vertex || !P->couple_val) {
        osdm_pinned_laplacian_free(P);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "osdm_laplacian_pin: out of memory");
    }
    size_t a = 0, c = 0;
    for (size_t k = 0; k < L->nnz; k++) {
        int i = L->row[k], j = L->col[k];
        int ri = P->reduced[i], rj = P->reduced[j];
        if (ri >= 0 && rj >= 0) {
            P->row[a] = ri > rj ? ri : rj;
            P->col[a] = ri > rj ? rj : ri;
            P->val[a] = L->val[k];
            a++;
        } else if (i != j && (ri >= 0 || rj >= 0)) {
            P->couple_row[c] = ri >= 0 ? ri : rj;
            P->couple_vertex[c] = ri >= 0 ? j : i;
            P->couple_val[c] = L->val[k];
            c++;
        }
    }
    P->nnz = nnz;
    P->ncouple = ncouple;
    return OSDM_OK;
}

void osdm_pinned_rhs(const osdm_pinned_laplacian *P, int nrhs, const double *b, const double *u, double *b_red)
{
    size_t nv = (size_t)P->nv, n = (size_t)P->n;
    for (int c = 0; c < nrhs; c++) {
        const double *bc = b + (size_t)c * nv;
        double *rc = b_red + (size_t)c * n;
        for (size_t r = 0; r < n; r++) rc[r] = bc[P->vertex[r]];
        if (u) {
            const double *uc = u + (size_t)c * nv;
            for (size_t k = 0; k < P->ncouple; k++) rc[P->couple_row[k]] -= P->couple_val[k] * uc[P->couple_vertex[k]];
        }
    }
}

void osdm_pinned_expand(const osdm_pinned_laplacian *P, int nrhs, const double *x_red, const double *u, double *x)
{
    size_t nv = (size_t)P->nv, n = (size_t)P->n;
    for (int c = 0; c < nrhs; c++) {
        double *xc = x + (size_t)c * nv;
        const double *rc = x_red + (size_t)c * n;
        for (size_t v = 0; v < nv; v++) {
            int r = P->reduced[v];
            xc[v] = r >= 0 ? rc[r] : (u ? u[(size_t)c * nv + v] : 0.0);
        }
    }
}

/* ---- intrinsic Delaunay --------------------------------------------------- */

void osdm_delaunay_options_default(osdm_delaunay_options *opt)
{
    if (!opt) return;
    opt->tol = 1e-13;
    opt->max_flips = 0;
    opt->nforms = 0;
    opt->forms = NULL;
}

void osdm_intrinsic_delaunay_free(osdm_intrinsic_delaunay *D)
{
    if (!D) return;
    free(D->tri);
    free(D->twin);
    free(D->len);
    free(D->cot);
    free(D->weight);
    memset(D, 0, sizeof *D);
}

/* Cotangent opposite slot k of triangle t and the triangle's cot sum K. */
static int opposite_cot(const double *len, int t, int k, double *cot_k, double *K)
{
    double c[3];
    if (!tri_cot(len + 3 * (size_t)t, c, NULL)) return 0;
    *cot_k = c[k];
    *K = c[0] + c[1] + c[2];
    return 1;
}

/* Flips the edge of half-edge h (twin g, different triangles, convex quad).
 * The nforms closed 1-forms in forms (per half-edge, stride 3nf) are carried:
 * the new edge c -> d gets c -> a -> d, the other four half-edges keep theirs. */
static osdm_status flip_edge(int *tri, int *twin, double *len, int h, double *forms, int nforms, size_t stride,
                             osdm_error *err)
{
    int g = twin[h];
    int t = h / 3, s = g / 3;
    int h1 = he_next(h), h2 = he_prev(h), g1 = he_next(g), g2 = he_prev(g);
    int a = tri[h], b = tri[h1], c = tri[h2], d = tri[g2];
    double lab = len[h], lbc = len[h1], lca = len[h2], lad = len[g1], ldb = len[g2];
    double At = kahan_area(lab, lbc, lca), As = kahan_area(lab, lad, ldb);
    /* layout: a = (0,0), b = (lab, 0), c above, d below */
    double cx = (lab * lab + lca * lca - lbc * lbc) / (2.0 * lab), cy = 2.0 * At / lab;
    double dx = (lab * lab + lad * lad - ldb * ldb) / (2.0 * lab), dy = -2.0 * As / lab;
    double lcd = hypot(cx - dx, cy - dy);

    for (int q = 0; q < nforms; ++q) {
        double *F = forms + (size_t)q * stride;
        double fh1 = F[h1], fh2 = F[h2], fg1 = F[g1], fg2 = F[g2];
        F[3 * t + 0] = fh2 + fg1;
        F[3 * t + 1] = fg2;
        F[3 * t + 2] = fh1;
        F[3 * s + 0] = -(fh2 + fg1);
        F[3 * s + 1] = fh2;
        F[3 * s + 2] = fg1;
    }

    int old[4] = {h1, h2, g1, g2};
    int nw[4] = {3 * t + 2, 3 * s + 1, 3 * s + 2, 3 * t + 1};
    int ot[4] = {twin[h1], twin[h2], twin[g1], twin[g2]};

    tri[3 * t + 0] = c; tri[3 * t + 1] = d; tri[3 * t + 2] = b;
    len[3 * t + 0] = lcd; len[3 * t + 1] = ldb; len[3 * t + 2] = lbc;
    tri[3 * s + 0] = d; tri[3 * s + 1] = c; tri[3 * s + 2] = a;
    len[3 * s + 0] = lcd; len[3 * s + 1] = lca; len[3 * s + 2] = lad;
    twin[3 * t] = 3 * s;
    twin[3 * s] = 3 * t;
    for (int k = 0; k < 4; k++) {
        int o = ot[k];
        if (o < 0) {
            twin[nw[k]] = -1;
            continue;
        }
        int m = o;
        for (int j = 0; j < 4; j++)
            if (o == old[j]) m = nw[j];
        twin[nw[k]] = m;
        twin[m] = nw[k];
    }
    if (!(kahan_area(len[3 * t], len[3 * t + 1], len[3 * t + 2]) > 0.0) ||
        !(kahan_area(len[3 * s], len[3 * s + 1], len[3 * s + 2]) > 0.0))
        return osdm_fail(err, OSDM_ERR_NUMERICAL, "intrinsic flip of the edge between triangles %d and %d "
                         "produced a degenerate triangle", t, s);
    return OSDM_OK;
}

osdm_status osdm_intrinsic_delaunay_build(int nv, int nf, const int *tri, const int *twin, const double *len,
                                          const osdm_delaunay_options *opt, osdm_intrinsic_delaunay *D,
                                          osdm_error *err)
{
    if (!D) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_intrinsic_delaunay_build: D is NULL");
    memset(D, 0, sizeof *D);
    osdm_status st = check_tri(nv, nf, tri, err);
    if (st != OSDM_OK) return st;
    if (nf > 0 && (!twin || !len))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_intrinsic_delaunay_build: twin and len are required");
    if ((st = check_twins(nf, tri, twin, len, err)) != OSDM_OK) return st;
    osdm_delaunay_options o;
    osdm_delaunay_options_default(&o);
    if (opt) o = *opt;
    if (!(o.tol >= 0.0) || !isfinite(o.tol))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_intrinsic_delaunay_build: tol must be finite and >= 0");
    size_t nh = 3 * (size_t)nf;
    long long max_flips = o.max_flips > 0 ? o.max_flips : 1000LL * (long long)nh + 1000000LL;

    D->nv = nv;
    D->nf = nf;
    size_t cap = nh > 0 ? nh : 1;
    D->tri = malloc(cap * sizeof *D->tri);
    D->twin = malloc(cap * sizeof *D->twin);
    D->len = malloc(cap * sizeof *D->len);
    D->cot = malloc(cap * sizeof *D->cot);
    D->weight = malloc(cap * sizeof *D->weight);
    int *stack = malloc(cap * sizeof *stack);
    unsigned char *queued = calloc(cap, 1);
    if (!D->tri || !D->twin || !D->len || !D->cot || !D->weight || !stack || !queued) {
        free(stack);
        free(queued);
        osdm_intrinsic_delaunay_free(D);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "intrinsic Delaunay: out of memory");
    }
    if (nh > 0) {
        memcpy(D->tri, tri, nh * sizeof *tri);
        memcpy(D->twin, twin, nh * sizeof *twin);
        memcpy(D->len, len, nh * sizeof *len);
        /* make twin lengths bit-identical */
        for (size_t h = 0; h < nh; h++)
            if (twin[h] >= 0 && (size_t)twin[h] < h) D->len[h] = D->len[twin[h]];
    }
    st = osdm_cotangents_from_lengths(nf, D->len, D->cot, NULL, err);

    size_t top = 0;
    for (size_t h = 0; h < nh && st == OSDM_OK; h++)
        if (D->twin[h] > (int)h) {
            stack[top++] = (int)h;
            queued[h] = 1;
        }
    while (top > 0 && st == OSDM_OK) {
        int h = stack[--top];
        queued[h] = 0;
        int g = D->twin[h];
        if (g < 0) continue;
        int t = h / 3, s = g / 3;
        if (t == s) continue; /* both halves in one triangle: two angles of one triangle, always Delaunay */
        double ca, cb, Kt, Ks;
        if (!opposite_cot(D->len, t, h % 3, &ca, &Kt) || !opposite_cot(D->len, s, g % 3, &cb, &Ks)) {
            st = osdm_fail(err, OSDM_ERR_NUMERICAL, "intrinsic Delaunay: degenerate triangle %d or %d", t, s);
            break;
        }
        if (!(ca + cb < -o.tol * (Kt + Ks))) continue;
        if (D->nflips >= max_flips) {
            st = osdm_fail(err, OSDM_ERR_NUMERICAL, "intrinsic Delaunay did not terminate within %lld flips", max_flips);
            break;
        }
        if ((st = flip_edge(D->tri, D->twin, D->len, h, o.forms, o.forms ? o.nforms : 0, nh, err)) != OSDM_OK) break;
        D->nflips++;
        int around[4] = {3 * t + 1, 3 * t + 2, 3 * s + 1, 3 * s + 2};
        for (int k = 0; k < 4; k++) {
            int e = around[k];
            if (D->twin[e] >= 0 && !queued[e] && !queued[D->twin[e]]) {
                stack[top++] = e;
                queued[e] = 1;
            }
        }
    }
    free(stack);
    free(queued);
    if (st == OSDM_OK) st = osdm_cotangents_from_lengths(nf, D->len, D->cot, NULL, err);
    if (st != OSDM_OK) {
        osdm_intrinsic_delaunay_free(D);
        return st;
    }
    osdm_cotan_weights(nf, D->tri, D->cot, D->twin, D->weight, &D->stats);
    return OSDM_OK;
}
