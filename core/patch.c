/* patch.c: the patch table: evaluability, charts (shared developments compiled
 * into DMS domains, at once or, for a saved spline, on first use), per-face patches
 * with their control points, the exact core Bezier stencils, the singular-region
 * fills, and the evaluation of one point (see patch.h). */
#include "patch.h"

#include <math.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#ifndef __STDC_NO_THREADS__
#include <threads.h>
#endif

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dms_cells.h"
#include "error.h"
#include "simplex.h"

#define PT_MAXC OSDM_PATCH_MAX_COEF
#define PT_MAXK (OSDM_DMS_MAX_DEGREE + 1)

struct osdm_patch_ws {
    const osdm_patch_table *t;
    osdm_dms_workspace **dws; /* ncharts, made on first use */
    double *vals;             /* max_ring * ncoef * 6 */
    uint16_t *all;            /* max_ring * ncoef: (j << 6) | beta in order (the graph walk's list) */
};

const char *osdm_patch_reason_text(int reason)
{
    switch (reason) {
    case OSDM_PATCH_OK: return "evaluable";
    case OSDM_PATCH_NOT_COVERED: return "its component has no atlas";
    case OSDM_PATCH_SINGULAR_CORNER: return "a corner is a singular point of the atlas";
    case OSDM_PATCH_FLIPPED_RING: return "a neighbouring face has a flipped chart (a zero of the form inside it)";
    case OSDM_PATCH_INVALID_KNOTS: return "a neighbouring face has degenerate knot triangles";
    case OSDM_PATCH_RING_LIMIT: return "too many faces around it";
    case OSDM_PATCH_DEVELOPMENT: return "its neighbourhood does not develop into the plane";
    case OSDM_PATCH_NO_FILL: return "it touches a cone whose singular disk could not be filled";
    case OSDM_PATCH_BOUNDARY: return "a corner is on the boundary of the spline's domain (no phantom strip there)";
    }
    return "unknown reason";
}

/* ------------------------------------------------------------------ small helpers */

static double cross_at(const double a[2], const double b[2], const double c[2])
{
    /* (a - c) x (b - c) */
    return (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
}

/* Barycentric coordinates of x in (p0, p1, p2), from cross products of differences to x. */
static void bary(const double *p0, const double *p1, const double *p2, const double x[2], double l[3])
{
    double a0 = cross_at(p1, p2, x), a1 = cross_at(p2, p0, x), a2 = cross_at(p0, p1, x);
    double s = a0 + a1 + a2;
    l[0] = a0 / s;
    l[1] = a1 / s;
    l[2] = a2 / s;
}

static double frame_area2(const double *c)
{
    return (c[2] - c[0]) * (c[5] - c[1]) - (c[3] - c[1]) * (c[4] - c[0]);
}

static int num_threads(int requested)
{
#ifdef _OPENMP
    return requested > 0 ? requested : omp_get_max_threads();
#else
    (void)requested;
    return 1;
#endif
}

static double factorial(int k)
{
    double f = 1;
    for (int i = 2; i <= k; ++i) f *= i;
    return f;
}

/* ------------------------------------------------------------------ Bernstein tables */

static void init_bernstein_tables(osdm_patch_table *t)
{
    const int n = t->degree;
    for (int li = 0; li < 3; ++li) {
        int L = n - li;
        if (L < 0) continue;
        int nc = osdm_dms_num_coefs(L);
        for (int i = 0; i < nc; ++i) {
            int b[3];
            osdm_dms_beta_from_index(L, i, b);
            memcpy(t->lvl_exp[li][i], b, sizeof b);
            t->multi[li][i] = factorial(L) / (factorial(b[0]) * factorial(b[1]) * factorial(b[2]));
        }
    }
    static const int pair[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
    for (int g = 0; g < t->ncoef; ++g) {
        int b[3];
        osdm_dms_beta_from_index(n, g, b);
        for (int i = 0; i < 3; ++i) {
            int d[3] = {b[0], b[1], b[2]};
            d[i]--;
            t->dn1[g][i] = (short)(n >= 1 && d[i] >= 0 ? osdm_dms_beta_index(n - 1, d) : -1);
        }
        for (int pr = 0; pr < 6; ++pr) {
            int d[3] = {b[0], b[1], b[2]};
            d[pair[pr][0]]--;
            d[pair[pr][1]]--;
            t->dn2[g][pr] = (short)(n >= 2 && d[0] >= 0 && d[1] >= 0 && d[2] >= 0 ? osdm_dms_beta_index(n - 2, d) : -1);
        }
    }
}

/* Bernstein weights of degree n at (u, v): B[d * ncoef + gamma], d = 0..5 (P, Du, Dv, Duu, Duv, Dvv). */
static void bernstein_eval(const osdm_patch_table *t, double u, double v, int nderiv, double *B)
{
    const int n = t->degree, nc = t->ncoef;
    const double l[3] = {1.0 - u - v, u, v};
    double pw[3][PT_MAXK];
    for (int i = 0; i < 3; ++i) {
        pw[i][0] = 1.0;
        for (int e = 1; e <= n; ++e) pw[i][e] = pw[i][e - 1] * l[i];
    }
    double lv[3][PT_MAXC];
    int levels = nderiv + 1 < 3 ? nderiv + 1 : 3;
    for (int li = 0; li < levels; ++li) {
        int L = n - li;
        if (L < 0) break;
        int ncl = osdm_dms_num_coefs(L);
        for (int i = 0; i < ncl; ++i) {
            const int *e = t->lvl_exp[li][i];
            lv[li][i] = t->multi[li][i] * pw[0][e[0]] * pw[1][e[1]] * pw[2][e[2]];
        }
    }
    for (int g = 0; g < nc; ++g) B[g] = lv[0][g];
    if (nderiv >= 1) {
        for (int g = 0; g < nc; ++g) {
            const short *d = t->dn1[g];
            double b0 = d[0] >= 0 ? lv[1][d[0]] : 0, b1 = d[1] >= 0 ? lv[1][d[1]] : 0, b2 = d[2] >= 0 ? lv[1][d[2]] : 0;
            B[nc + g] = n * (b1 - b0);
            B[2 * nc + g] = n * (b2 - b0);
        }
    } else {
        memset(B + nc, 0, sizeof(double) * 2 * (size_t)nc);
    }
    if (nderiv >= 2 && n >= 2) {
        const double f = (double)n * (n - 1);
        for (int g = 0; g < nc; ++g) {
            const short *d = t->dn2[g];
            double c[6];
            for (int k = 0; k < 6; ++k) c[k] = d[k] >= 0 ? lv[2][d[k]] : 0;
            /* pairs: 00 01 02 11 12 22 */
            B[3 * nc + g] = f * (c[3] - 2 * c[1] + c[0]);
            B[4 * nc + g] = f * (c[4] - c[1] - c[2] + c[0]);
            B[5 * nc + g] = f * (c[5] - 2 * c[2] + c[0]);
        }
    } else {
        memset(B + 3 * nc, 0, sizeof(double) * 3 * (size_t)nc);
    }
}

/* ------------------------------------------------------------------ knots of faces */

/* 1 if every Delta^J_beta, |beta| <= n, of face t has positive area (I's orientation). */
static int face_knots_valid(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k, int t)
{
    const int n = k->degree;
    const osdm_rigid2 id = osdm_rigid2_identity();
    double cl[3][2 * PT_MAXK];
    for (int c = 0; c < 3; ++c) osdm_knots_of_vertex(m, a, k, 3 * t + c, &id, cl[c]);
    for (int b0 = 0; b0 <= n; ++b0)
        for (int b1 = 0; b0 + b1 <= n; ++b1)
            for (int b2 = 0; b0 + b1 + b2 <= n; ++b2) {
                const double *p = cl[0] + 2 * b0, *q = cl[1] + 2 * b1, *r = cl[2] + 2 * b2;
                double ar = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
                if (!(ar > 0)) return 0;
            }
    return 1;
}

/* ------------------------------------------------------------------ evaluability */

static unsigned char face_reason(const osdm_mesh *m, const osdm_atlas *a, const osdm_cones *cones,
                                 const unsigned char *knots_ok, int t, int *nring_out)
{
    *nring_out = 0;
    if (!a->in_domain[t]) return OSDM_PATCH_NOT_COVERED;
    const int cone = osdm_cones_of_face(m, cones, t, NULL, NULL);
    for (int c = 0; c < 3; ++c) {
        int v = m->tri[3 * t + c];
        if (m->twin[m->vert_he[v]] < 0) return OSDM_PATCH_BOUNDARY; /* its star is not whole */
        if (a->vertex_order[v] != 0 && (cone < 0 || cones->cone[cone].vertex != v)) return OSDM_PATCH_SINGULAR_CORNER;
    }
    int ring[OSDM_PATCH_MAX_RING];
    int nr = osdm_cones_face_ring(m, cones, t, ring, OSDM_PATCH_MAX_RING);
    if (nr > OSDM_PATCH_MAX_RING) return OSDM_PATCH_RING_LIMIT;
    for (int i = 0; i < nr; ++i) {
        int f = ring[i];
        if (!a->in_domain[f]) return OSDM_PATCH_NOT_COVERED;
        if (a->flipped[f] || !(frame_area2(a->corner + 6 * f) > 0)) return OSDM_PATCH_FLIPPED_RING;
        if (!knots_ok[f]) return OSDM_PATCH_INVALID_KNOTS;
    }
    osdm_rigid2 maps[OSDM_PATCH_MAX_RING];
    if (osdm_atlas_develop(m, a, t, ring, nr, maps, NULL) != OSDM_OK) return OSDM_PATCH_DEVELOPMENT;
    /* every vertex at one place */
    int vid[3 * OSDM_PATCH_MAX_RING], nvid = 0;
    double vpos[6 * OSDM_PATCH_MAX_RING];
    for (int i = 0; i < nr; ++i) {
        const double *c = a->corner + 6 * ring[i];
        double emin = INFINITY;
        for (int k = 0; k < 3; ++k) emin = fmin(emin, hypot(c[2 * ((k + 1) % 3)] - c[2 * k], c[2 * ((k + 1) % 3) + 1] - c[2 * k + 1]));
        for (int k = 0; k < 3; ++k) {
            int v = m->tri[3 * ring[i] + k], j;
            double p[2];
            osdm_rigid2_apply(&maps[i], c + 2 * k, p);
            for (j = 0; j < nvid; ++j)
                if (vid[j] == v) break;
            if (j == nvid) {
                vid[nvid] = v;
                vpos[2 * nvid] = p[0];
                vpos[2 * nvid + 1] = p[1];
                ++nvid;
            } else if (hypot(p[0] - vpos[2 * j], p[1] - vpos[2 * j + 1]) > 1e-6 * emin) {
                return OSDM_PATCH_DEVELOPMENT;
            }
        }
    }
    *nring_out = nr;
    return OSDM_PATCH_OK;
}

/* ------------------------------------------------------------------ charts */

typedef struct chart_layout {
    int nfaces, nverts;
    int *faces;    /* mesh faces, BFS order */
    int *tri;      /* 3 nfaces local vertex ids */
    double *verts; /* 2 nverts */
    double *knots; /* 2 n nverts */
    double *vrho;  /* nverts: cloud radius of each vertex (made for the patches) */
} chart_layout;

static void layout_free(chart_layout *L)
{
    free(L->faces);
    free(L->tri);
    free(L->verts);
    free(L->knots);
    free(L->vrho);
    memset(L, 0, sizeof *L);
}

typedef struct layout_scratch {
    int *local;      /* nf, -1 */
    int *vloc;       /* nv, -1 */
    int *dfaces;     /* growing list of domain faces */
    int dcap;
    int *order;      /* BFS order */
    osdm_rigid2 *map;/* per domain face (indexed by local id) */
    int *vlist;      /* vertices touched */
    int vcap;
    double *vpos;
    int *vface;      /* per local vertex: half-edge for its knots */
    int *vmapi;      /* per local vertex: local face whose map carries its knots */
} layout_scratch;

static int grow_int(int **p, int *cap, int need)
{
    if (need <= *cap) return 0;
    int nc = *cap ? *cap : 256;
    while (nc < need) nc *= 2;
    int *q = realloc(*p, sizeof(int) * (size_t)nc);
    if (!q) return -1;
    *p = q;
    *cap = nc;
    return 0;
}

/* Develops the faces of `list` and their rings into the frame of list[0].
 * With expand = 0 the domain is `list` itself.
 * Returns 1 on success (layout filled), 0 when the development is not
 * consistent or not connected, -1 when out of memory. */
static int try_layout(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k, const int *list, int len,
                      int expand, layout_scratch *S, chart_layout *out)
{
    const int n = k->degree;
    int nd = 0, ok = 1, oom = 0;
    int ring[OSDM_PATCH_MAX_RING];
    for (int i = 0; i < len && !oom; ++i) {
        int nr = 1;
        if (expand) {
            nr = osdm_atlas_face_ring(m, list[i], ring, OSDM_PATCH_MAX_RING);
            if (nr > OSDM_PATCH_MAX_RING) nr = OSDM_PATCH_MAX_RING; /* cannot happen for evaluable faces */
        } else {
            ring[0] = list[i];
        }
        for (int j = 0; j < nr; ++j) {
            int f = ring[j];
            if (S->local[f] >= 0) continue;
            if (grow_int(&S->dfaces, &S->dcap, nd + 1)) {
                oom = 1;
                break;
            }
            S->local[f] = nd;
            S->dfaces[nd++] = f;
        }
    }
    osdm_rigid2 *map = NULL;
    int *order = NULL, *seen = NULL, nvt = 0;
    if (!oom) {
        map = malloc(sizeof *map * (size_t)nd);
        order = malloc(sizeof *order * (size_t)nd);
        seen = calloc((size_t)nd, sizeof *seen);
        if (!map || !order || !seen) oom = 1;
    }
    int head = 0, tail = 0;
    if (!oom) {
        int r = S->local[list[0]];
        /* The chart frame is the seed's frame moved so that the seed's centroid is the origin:
         * coordinates stay small, and no vertex (knot) sits exactly at the origin (where the DMS
         * hull test's relative slack vanishes). */
        const double *c0 = a->corner + 6 * list[0];
        osdm_rigid2 centre = {1, 0, -(c0[0] + c0[2] + c0[4]) / 3, -(c0[1] + c0[3] + c0[5]) / 3};
        map[r] = centre;
        seen[r] = 1;
        order[tail++] = r;
        while (head < tail) {
            int li = order[head++], f = S->dfaces[li];
            for (int c = 0; c < 3; ++c) {
                int h = 3 * f + c, g = m->twin[h];
                if (g < 0) continue;
                int lj = S->local[g / 3];
                if (lj < 0 || seen[lj]) continue;
                map[lj] = osdm_rigid2_compose(&map[li], &a->to_face[h]);
                seen[lj] = 1;
                order[tail++] = lj;
            }
        }
        if (tail != nd) ok = 0;
    }
    /* vertex positions */
    int *vh = NULL, *vmi = NULL;
    double *vp = NULL;
    int *vl = NULL;
    if (!oom && ok) {
        vh = malloc(sizeof *vh * 3 * (size_t)nd);
        vmi = malloc(sizeof *vmi * 3 * (size_t)nd);
        vp = malloc(sizeof *vp * 6 * (size_t)nd);
        vl = malloc(sizeof *vl * 3 * (size_t)nd);
        if (!vh || !vmi || !vp || !vl) oom = 1;
    }
    if (!oom && ok) {
        for (int oi = 0; oi < nd && ok; ++oi) {
            int li = order[oi], f = S->dfaces[li];
            const double *c = a->corner + 6 * f;
            double emin = INFINITY;
            for (int q = 0; q < 3; ++q)
                emin = fmin(emin, hypot(c[2 * ((q + 1) % 3)] - c[2 * q], c[2 * ((q + 1) % 3) + 1] - c[2 * q + 1]));
            for (int q = 0; q < 3; ++q) {
                int v = m->tri[3 * f + q];
                double p[2];
                osdm_rigid2_apply(&map[li], c + 2 * q, p);
                int lv = S->vloc[v];
                if (lv < 0) {
                    lv = nvt++;
                    S->vloc[v] = lv;
                    vl[lv] = v;
                    vp[2 * lv] = p[0];
                    vp[2 * lv + 1] = p[1];
                    vh[lv] = 3 * f + q;
                    vmi[lv] = li;
                } else if (hypot(p[0] - vp[2 * lv], p[1] - vp[2 * lv + 1]) > 1e-6 * emin) {
                    ok = 0;
                    break;
                }
            }
        }
    }
    if (!oom && ok) {
        memset(out, 0, sizeof *out);
        out->nfaces = nd;
        out->nverts = nvt;
        out->faces = malloc(sizeof(int) * (size_t)nd);
        out->tri = malloc(sizeof(int) * 3 * (size_t)nd);
        out->verts = malloc(sizeof(double) * 2 * (size_t)nvt);
        out->knots = malloc(sizeof(double) * 2 * (size_t)n * (size_t)nvt + 1);
        if (!out->faces || !out->tri || !out->verts || !out->knots) {
            layout_free(out);
            oom = 1;
        } else {
            for (int oi = 0; oi < nd; ++oi) {
                int f = S->dfaces[order[oi]];
                out->faces[oi] = f;
                for (int q = 0; q < 3; ++q) out->tri[3 * oi + q] = S->vloc[m->tri[3 * f + q]];
            }
            double cl[2 * PT_MAXK];
            for (int lv = 0; lv < nvt; ++lv) {
                osdm_knots_of_vertex(m, a, k, vh[lv], &map[vmi[lv]], cl);
                out->verts[2 * lv] = cl[0];
                out->verts[2 * lv + 1] = cl[1];
                memcpy(out->knots + 2 * (size_t)n * lv, cl + 2, sizeof(double) * 2 * (size_t)n);
            }
        }
    }
    /* reset the marks */
    for (int i = 0; i < nd; ++i) S->local[S->dfaces[i]] = -1;
    if (vl)
        for (int i = 0; i < nvt; ++i) S->vloc[vl[i]] = -1;
    free(map);
    free(order);
    free(seen);
    free(vh);
    free(vmi);
    free(vp);
    free(vl);
    if (oom) return -1;
    return ok;
}

/* Appends L (taking its arrays); frees L and returns -1 when out of memory. */
static int push_layout(chart_layout **layouts, int *n, int *cap, chart_layout *L)
{
    if (*n == *cap) {
        int ncap = *cap ? 2 * *cap : 64;
        chart_layout *nl = realloc(*layouts, sizeof *nl * (size_t)ncap);
        if (!nl) {
            layout_free(L);
            return -1;
        }
        *layouts = nl;
        *cap = ncap;
    }
    (*layouts)[(*n)++] = *L;
    return 0;
}

/* ------------------------------------------------------------------ lazy charts */

/* A saved spline's chart until an evaluation needs its domain: the development it is
 * compiled from (freed once compiled) and a lock so that one thread compiles it. */
struct osdm_chart_lazy {
    atomic_int ready;       /* 1 once dom is set (store release, load acquire) */
#ifndef __STDC_NO_THREADS__
    mtx_t lock;
#else
    atomic_flag lock;       /* a spin lock where C11 threads are missing */
#endif
    osdm_dms_domain *dom;   /* written under the lock */
    int degree, nverts, nfaces;
    int *tri;
    double *verts, *knots;
};

static int lazy_lock_init(osdm_chart_lazy *z)
{
#ifndef __STDC_NO_THREADS__
    return mtx_init(&z->lock, mtx_plain) == thrd_success ? 0 : -1;
#else
    atomic_flag_clear(&z->lock);
    return 0;
#endif
}

static void lazy_lock(osdm_chart_lazy *z)
{
#ifndef __STDC_NO_THREADS__
    mtx_lock(&z->lock);
#else
    while (atomic_flag_test_and_set_explicit(&z->lock, memory_order_acquire)) {
    }
#endif
}

static void lazy_unlock(osdm_chart_lazy *z)
{
#ifndef __STDC_NO_THREADS__
    mtx_unlock(&z->lock);
#else
    atomic_flag_clear_explicit(&z->lock, memory_order_release);
#endif
}

static void lazy_free(osdm_chart_lazy *z)
{
    if (!z) return;
#ifndef __STDC_NO_THREADS__
    mtx_destroy(&z->lock);
#endif
    osdm_dms_domain_destroy(z->dom);
    free(z->tri);
    free(z->verts);
    free(z->knots);
    free(z);
}

/* A lazy chart over layout L, taking its arrays (L->faces stays). NULL when out of memory. */
static osdm_chart_lazy *lazy_create(chart_layout *L, int degree)
{
    osdm_chart_lazy *z = calloc(1, sizeof *z);
    if (!z) return NULL;
    if (lazy_lock_init(z)) {
        free(z);
        return NULL;
    }
    atomic_init(&z->ready, 0);
    z->degree = degree;
    z->nverts = L->nverts;
    z->nfaces = L->nfaces;
    z->tri = L->tri;
    z->verts = L->verts;
    z->knots = L->knots;
    L->tri = NULL;
    L->verts = L->knots = NULL;
    return z;
}

/* What osdm_dms_domain_create would refuse in a development (dms.c's own checks: finite
 * coordinates, faces of nonzero area), checked when a chart's compilation is put off so
 * that the refusal comes at construction as for a compiled chart. */
static osdm_status check_layout(const chart_layout *L, int n, int c, osdm_error *err)
{
    if (L->nverts < 3 || L->nfaces < 1)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "patch table: chart %d has %d vertices and %d faces", c,
                         L->nverts, L->nfaces);
    for (int i = 0; i < 2 * L->nverts; ++i)
        if (!isfinite(L->verts[i]))
            return osdm_fail(err, OSDM_ERR_NONFINITE, "patch table: chart %d: vertex %d is not finite", c, i / 2);
    for (size_t i = 0; i < 2 * (size_t)n * (size_t)L->nverts; ++i)
        if (!isfinite(L->knots[i]))
            return osdm_fail(err, OSDM_ERR_NONFINITE, "patch table: chart %d: a knot of vertex %zu is not finite", c,
                             i / 2 / (size_t)n);
    for (int f = 0; f < L->nfaces; ++f) {
        const int *q = L->tri + 3 * f;
        if (q[0] == q[1] || q[1] == q[2] || q[0] == q[2] ||
            osdm_orient2d_sign(L->verts + 2 * q[0], L->verts + 2 * q[1], L->verts + 2 * q[2]) == 0)
            return osdm_fail(err, OSDM_ERR_DEGENERATE_FACE, "patch table: chart %d: face %d has zero area", c, f);
    }
    return OSDM_OK;
}

osdm_status osdm_patch_chart_domain(const osdm_patch_table *t, int c, const osdm_dms_domain **dom, osdm_error *err)
{
    const osdm_chart *ch = &t->chart[c];
    osdm_chart_lazy *z = ch->lazy;
    if (!z) {
        *dom = ch->dom;
        return OSDM_OK;
    }
    if (atomic_load_explicit(&z->ready, memory_order_acquire)) {
        *dom = z->dom;
        return OSDM_OK;
    }
    osdm_status st = OSDM_OK;
    lazy_lock(z);
    if (!z->dom) {
        osdm_dms_desc d = {z->degree, z->nverts, z->verts, z->nfaces, z->tri, z->knots};
        osdm_dms_domain *nd = NULL;
        st = osdm_dms_domain_create(&d, &nd, err);
        if (!st && (osdm_dms_num_nodes(nd) != ch->nodes || osdm_dms_graph_bytes(nd) != ch->graph_bytes)) {
            st = osdm_fail(err, OSDM_ERR_PARSE,
                           "saved spline corrupted or of a build with other DMS graphs: chart %d compiles to %d nodes "
                           "(%zu bytes), the file says %d (%zu)",
                           c, osdm_dms_num_nodes(nd), osdm_dms_graph_bytes(nd), ch->nodes, ch->graph_bytes);
            osdm_dms_domain_destroy(nd);
        }
        if (!st && (st = osdm_patch_cells_build_chart(t, c, nd, err))) osdm_dms_domain_destroy(nd);
        if (!st) {
            z->dom = nd;
            free(z->tri);
            free(z->verts);
            free(z->knots);
            z->tri = NULL;
            z->verts = z->knots = NULL;
            atomic_store_explicit(&z->ready, 1, memory_order_release);
        }
    }
    *dom = st ? NULL : z->dom;
    lazy_unlock(z);
    return st;
}

int osdm_patch_num_compiled_charts(const osdm_patch_table *t)
{
    int n = 0;
    for (int c = 0; c < t->ncharts; ++c)
        n += !t->chart[c].lazy || atomic_load_explicit(&t->chart[c].lazy->ready, memory_order_acquire);
    return n;
}

/* ------------------------------------------------------------------ table */

void osdm_patch_table_free(osdm_patch_table *t)
{
    if (!t) return;
    osdm_patch_cells_free(t);
    if (t->chart)
        for (int c = 0; c < t->ncharts; ++c) {
            free(t->chart[c].faces);
            free(t->chart[c].cp);
            osdm_dms_domain_destroy(t->chart[c].dom);
            lazy_free(t->chart[c].lazy);
        }
    free(t->chart);
    free(t->patch_of_face);
    free(t->reason);
    free(t->patch);
    free(t->ring);
    free(t->cvmap);
    free(t->cv);
    free(t->bezier);
    osdm_cones_free(&t->cones);
    free(t->fill);
    free(t->fillpatch);
    free(t->fill_cp);
    free(t->fill_map);
    free(t->fill_coef);
    memset(t, 0, sizeof *t);
}

typedef struct face_pair {
    int face, local;
} face_pair;

static int cmp_pair(const void *x, const void *y)
{
    const face_pair *a = x, *b = y;
    return (a->face > b->face) - (a->face < b->face);
}

static int find_local(const face_pair *sorted, int n, int face)
{
    int lo = 0, hi = n - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (sorted[mid].face == face) return sorted[mid].local;
        if (sorted[mid].face < face) lo = mid + 1;
        else hi = mid - 1;
    }
    return -1;
}

/* Inverts the nc x nc matrix a (row-major) into inv by Gauss-Jordan with partial pivoting; -1 if singular. */
static int invert(double *a, double *inv, int nc)
{
    for (int i = 0; i < nc; ++i)
        for (int j = 0; j < nc; ++j) inv[i * nc + j] = i == j;
    for (int c = 0; c < nc; ++c) {
        int p = c;
        for (int r = c + 1; r < nc; ++r)
            if (fabs(a[r * nc + c]) > fabs(a[p * nc + c])) p = r;
        if (!(fabs(a[p * nc + c]) > 1e-300)) return -1;
        if (p != c)
            for (int j = 0; j < nc; ++j) {
                double s = a[c * nc + j];
                a[c * nc + j] = a[p * nc + j];
                a[p * nc + j] = s;
                s = inv[c * nc + j];
                inv[c * nc + j] = inv[p * nc + j];
                inv[p * nc + j] = s;
            }
        double d = 1.0 / a[c * nc + c];
        for (int j = 0; j < nc; ++j) {
            a[c * nc + j] *= d;
            inv[c * nc + j] *= d;
        }
        for (int r = 0; r < nc; ++r) {
            if (r == c) continue;
            double f = a[r * nc + c];
            if (f == 0) continue;
            for (int j = 0; j < nc; ++j) {
                a[r * nc + j] -= f * a[c * nc + j];
                inv[r * nc + j] -= f * inv[c * nc + j];
            }
        }
    }
    return 0;
}

/* Knot t_{v,j} of a development (what its DMS domain's osdm_dms_knot gives: dms.c copies them). */
static void layout_knot(const chart_layout *L, int n, int v, int j, double p[2])
{
    const double *k = j == 0 ? L->verts + 2 * (size_t)v : L->knots + 2 * ((size_t)v * n + j - 1);
    p[0] = k[0];
    p[1] = k[1];
}

/* Index tables of the blossom recurrence: child[k][g][i] is the index at level k - 1 of
 * gamma - e_i for the index g at level k (-1 where gamma_i = 0); beta[b] is beta of index b. */
typedef struct blossom_tab {
    short child[PT_MAXK][PT_MAXC][3];
    int beta[PT_MAXC][3];
} blossom_tab;

static void blossom_tab_init(blossom_tab *bt, int n)
{
    for (int kk = 1; kk <= n; ++kk)
        for (int g = 0; g < osdm_dms_num_coefs(kk); ++g) {
            int e[3];
            osdm_dms_beta_from_index(kk, g, e);
            for (int i = 0; i < 3; ++i) {
                int d[3] = {e[0], e[1], e[2]};
                d[i]--;
                bt->child[kk][g][i] = (short)(e[i] == 0 ? -1 : osdm_dms_beta_index(kk - 1, d));
            }
        }
    for (int b = 0; b < osdm_dms_num_coefs(n); ++b) osdm_dms_beta_from_index(n, b, bt->beta[b]);
}

/* The core stencil S = M^-1 of a patch, M[beta][gamma] = blossom of B_gamma at X^I_beta
 * (barycentric coordinates in I's triangle q; X^I_beta of face lface of development L, as
 * osdm_dms_control_knots orders it). Returns -1 when M is singular. */
static int core_stencil(const osdm_patch_table *t, const blossom_tab *bt, const chart_layout *L, int lface,
                        const double q[6], double *S)
{
    const int n = t->degree, nc = t->ncoef;
    double M[PT_MAXC * PT_MAXC];
    for (int b = 0; b < nc; ++b) {
        double pos[2 * OSDM_DMS_MAX_DEGREE];
        const int *beta = bt->beta[b];
        int nk = 0;
        for (int c = 0; c < 3; ++c)
            for (int j = 0; j < beta[c]; ++j, ++nk) layout_knot(L, n, L->tri[3 * lface + c], j, pos + 2 * nk);
        double cur[PT_MAXC], nxt[PT_MAXC];
        cur[0] = 1.0;
        for (int kk = 1; kk <= n; ++kk) {
            double l[3];
            bary(q, q + 2, q + 4, pos + 2 * (kk - 1), l);
            int ncl = osdm_dms_num_coefs(kk);
            for (int g = 0; g < ncl; ++g) {
                const short *ch = bt->child[kk][g];
                double s = 0;
                for (int i = 0; i < 3; ++i) {
                    if (ch[i] < 0) continue;
                    s += l[i] * cur[ch[i]];
                }
                nxt[g] = s;
            }
            memcpy(cur, nxt, sizeof(double) * (size_t)ncl);
        }
        for (int g = 0; g < nc; ++g) M[b * nc + g] = cur[g];
    }
    /* S = M^-1: Bezier point gamma = sum_beta S[gamma][beta] c_beta */
    return invert(M, S, nc);
}

/* ------------------------------------------------------------------ fills */

static int index_of(const int *list, int n, int x)
{
    for (int i = 0; i < n; ++i)
        if (list[i] == x) return i;
    return -1;
}

/* The cone's position and the cumulative angle of face g = hg / 3's reference corner
 * (corner hg % 3), carried from listed face li across the edge of half-edge hg (its twin
 * in faces[li]): cpos, ref, th of the listed faces as in cone_fill_faces. */
static void carry_cone(const osdm_mesh *m, const osdm_atlas *a, const int *faces, const double *cpos, const int *ref,
                       const double *th, int li, int hg, double cg[2], double *thg)
{
    const int fl = faces[li];
    const double *cl = cpos + 2 * li, *ql = a->corner + 6 * fl;
    osdm_rigid2_apply(&a->to_face[hg], cl, cg);
    /* the shared edge's origin in g is the destination in fl */
    const int vs = m->tri[hg];
    int kl = 0;
    while (m->tri[3 * fl + kl] != vs) ++kl;
    const double rx = ql[2 * ref[li]] - cl[0], ry = ql[2 * ref[li] + 1] - cl[1];
    const double vx = ql[2 * kl] - cl[0], vy = ql[2 * kl + 1] - cl[1];
    *thg = th[li] + atan2(rx * vy - ry * vx, rx * vx + ry * vy);
}

/* The faces of cone ci's fill with their geometry (chart frames). The star always; when
 * the ring around it (faces sharing a vertex with the star) is made of ordinary unclaimed
 * patches, the ring too, with the blend band between the star's outer corners and the
 * ring's outer boundary ("wide" fill: the spline inside a cone's star is poorly shaped,
 * so the fill replaces all of it and blends where the spline is good), ring after ring
 * (at most max_rings) until the band is OSDM_FILL_WIDE_RATIO wide; past OSDM_FILL_RINGS
 * rings only while each new face sees the cone at one place and angle from all its listed
 * neighbours, and the band is the outer OSDM_FILL_WIDE_RATIO of the fill (the rings inside
 * are the uneven ones). Otherwise the star alone with the band at [OSDM_FILL_R1, OSDM_FILL_R2]
 * rho_z. Returns the count (at most cap), or -1 when the star is not all evaluable. */
static int cone_fill_faces(const osdm_patch_table *t, const osdm_mesh *m, const osdm_atlas *a, int ci, double rho,
                           int max_rings, const unsigned char *claimed, int *faces, osdm_fill_geom *g, int cap)
{
    if (cap > 1024) cap = 1024;
    const osdm_cones *C = &t->cones;
    const osdm_cone *cz = &C->cone[ci];
    if (cz->nfaces > cap) return -1;
    int n = 0;
    double rmax = 0;
    for (int i = 0; i < cz->nfaces; ++i) {
        const int f = C->face[cz->off + i], p = t->patch_of_face[f], c = C->corner[cz->off + i];
        if (p < 0 || claimed[f]) return -1;
        const osdm_patch *P = &t->patch[p];
        faces[n] = f;
        osdm_fill_geom_init(&g[n], P->q, c, C->theta[cz->off + i], C->alpha[cz->off + i], cz->order, rho);
        const double *qa = P->q + 2 * ((c + 1) % 3);
        rmax = fmax(rmax, hypot(qa[0] - g[n].z[0], qa[1] - g[n].z[1]));
        ++n;
    }
    const int nstar = n;
    /* Rings of faces around the star (faces sharing a vertex with those listed), each face's
     * cone position (its atlas frame) and a reference corner with its cumulative angle carried
     * across an edge shared with a face listed before it. */
    double cpos[2 * 1024], th[1024];
    int ref[1024];
    for (int i = 0; i < nstar; ++i) {
        const int f = faces[i], c = C->corner[cz->off + i];
        cpos[2 * i] = a->corner[6 * f + 2 * c];
        cpos[2 * i + 1] = a->corner[6 * f + 2 * c + 1];
        ref[i] = (c + 1) % 3;
        th[i] = C->theta[cz->off + i];
    }
    int best = nstar, best_ring = 0;
    double best_r2 = 0;
    for (int ring = 1, lo = 0; ring <= max_rings; ++ring) {
        const int hi = n;
        int ok = 1;
        for (int progress = 1; progress && ok;) {
            progress = 0;
            for (int i = lo; i < hi && ok; ++i)
                for (int q = 0; q < 3 && ok; ++q) {
                    const int v = m->tri[3 * faces[i] + q], h0 = m->vert_he[v];
                    int h = h0;
                    do {
                        const int gf = h / 3;
                        if (index_of(faces, n, gf) < 0) {
                            /* an edge of gf shared with a listed face */
                            int hg = -1, li = -1;
                            for (int e = 0; e < 3 && hg < 0; ++e) {
                                int tw = m->twin[3 * gf + e];
                                int j = tw >= 0 ? index_of(faces, n, tw / 3) : -1;
                                if (j >= 0) {
                                    hg = 3 * gf + e;
                                    li = j;
                                }
                            }
                            if (hg >= 0) {
                                const int p = t->patch_of_face[gf];
                                if (p < 0 || claimed[gf] || osdm_cones_of_face(m, C, gf, NULL, NULL) >= 0 || n >= cap) {
                                    ok = 0;
                                    break;
                                }
                                double cg[2], thg;
                                carry_cone(m, a, faces, cpos, ref, th, li, hg, cg, &thg);
                                /* past OSDM_FILL_RINGS rings (a flat-metric cone's) the fill may
                                 * reach round a handle: every listed neighbour must see the cone
                                 * at the same place and angle (mod its total), else stop here */
                                for (int e = 0; e < 3 && ok && ring > OSDM_FILL_RINGS; ++e) {
                                    const int tw = m->twin[3 * gf + e];
                                    const int j = tw >= 0 && 3 * gf + e != hg ? index_of(faces, n, tw / 3) : -1;
                                    if (j < 0) continue;
                                    double c2[2], t2;
                                    carry_cone(m, a, faces, cpos, ref, th, j, 3 * gf + e, c2, &t2);
                                    /* t2 is corner e's angle: turn it to corner hg % 3's */
                                    const double *qg = a->corner + 6 * gf;
                                    const double ex = qg[2 * e] - c2[0], ey = qg[2 * e + 1] - c2[1];
                                    const double fx = qg[2 * (hg % 3)] - c2[0], fy = qg[2 * (hg % 3) + 1] - c2[1];
                                    t2 += atan2(ex * fy - ey * fx, ex * fx + ey * fy);
                                    const double dth = (t2 - thg) / (cz->order + 1);
                                    if (hypot(c2[0] - cg[0], c2[1] - cg[1]) > 1e-6 * rmax ||
                                        hypot(cos(dth) - 1, sin(dth)) > 1e-6)
                                        ok = 0;
                                }
                                if (!ok) break;
                                faces[n] = gf;
                                cpos[2 * n] = cg[0];
                                cpos[2 * n + 1] = cg[1];
                                ref[n] = hg % 3;
                                th[n] = thg;
                                ++n;
                                progress = 1;
                            }
                        }
                        h = osdm_he_rotate_ccw(m, h);
                    } while (h >= 0 && h != h0);
                    if (h < 0) ok = 0;
                }
        }
        if (!ok) break;
        /* the band: from just beyond the star's corners to just inside the outer boundary */
        double rmin = INFINITY;
        for (int i = nstar; i < n; ++i) {
            const int f = faces[i];
            const double *q = a->corner + 6 * f, *zc = cpos + 2 * i;
            for (int c = 0; c < 3; ++c) {
                int tw = m->twin[3 * f + c];
                if (tw >= 0 && index_of(faces, n, tw / 3) >= 0) continue;
                const double *x = q + 2 * c, *y = q + 2 * ((c + 1) % 3);
                double dx = y[0] - x[0], dy = y[1] - x[1];
                double sp = ((zc[0] - x[0]) * dx + (zc[1] - x[1]) * dy) / (dx * dx + dy * dy);
                sp = sp < 0 ? 0 : (sp > 1 ? 1 : sp);
                rmin = fmin(rmin, hypot(x[0] + sp * dx - zc[0], x[1] + sp * dy - zc[1]));
            }
        }
        best = n;
        best_ring = ring;
        best_r2 = 0.98 * rmin;
        if (best_r2 >= OSDM_FILL_WIDE_RATIO * 1.02 * rmax) break;
        lo = hi;
    }
    const double r2 = best_r2;
    double r1 = 1.02 * rmax;
    if (!(r2 > OSDM_FILL_MIN_RATIO * r1)) return nstar;
    if (best_ring > OSDM_FILL_RINGS) r1 = fmax(r1, r2 / OSDM_FILL_WIDE_RATIO);
    n = best;
    for (int i = nstar; i < n; ++i) {
        /* atlas frame -> chart frame (rigid, from the first edge) */
        const int f = faces[i];
        const osdm_patch *P = &t->patch[t->patch_of_face[f]];
        const double *c0 = a->corner + 6 * f;
        double ex = c0[2] - c0[0], ey = c0[3] - c0[1], qx = P->q[2] - P->q[0], qy = P->q[3] - P->q[1];
        double l2 = ex * ex + ey * ey, cr = (ex * qx + ey * qy) / l2, sr = (ex * qy - ey * qx) / l2;
        double dx = cpos[2 * i] - c0[0], dy = cpos[2 * i + 1] - c0[1];
        double zc[2] = {P->q[0] + cr * dx - sr * dy, P->q[1] + sr * dx + cr * dy};
        osdm_fill_geom_init_outer(&g[i], zc, P->q + 2 * ref[i], th[i], cz->order, rho);
    }
    for (int i = 0; i < n; ++i) osdm_fill_geom_set_radii(&g[i], r1, r2);
    return n;
}

/* The least-squares fit of one fill's coefficients R (OSDM_FILL_NMONO x ncl, on the fill's
 * control points cl) to the spline on its patches fillpatch[fp0 ..]; N, w, lmap: scratch. */
static osdm_status fit_fill(const osdm_patch_table *t, int fp0, const int *cl, int ncl, int cone_vertex, double *R,
                            double *N, double *w, int *lmap, osdm_patch_ws *ws, osdm_error *err)
{
    const int nm = OSDM_FILL_NMONO;
    osdm_status st = OSDM_OK;
    memset(R, 0, sizeof(double) * (size_t)nm * ncl);
    memset(N, 0, sizeof(double) * (size_t)nm * nm);
    /* least squares against the spline on the blend band: a barycentric grid on every fill
     * face, the points with r1 <= r <= r2, weighted by their share of the face's area */
    const int G = 40;
    for (int i = fp0; i < t->nfillpatches && !st; ++i) {
        const osdm_fill_patch *FP = &t->fillpatch[i];
        const osdm_patch *P = &t->patch[FP->patch];
        const double wa = 0.5 * fabs(frame_area2(P->q)) / ((G + 1) * (G + 2) / 2);
        for (int j = 0; j < P->ncv; ++j) lmap[j] = index_of(cl, ncl, t->cv[P->cv_off + j]);
        for (int iu = 0; iu <= G && !st; ++iu)
            for (int iv = 0; iv + iu <= G; ++iv) {
                double u = (iu + 1.0 / 3) / (G + 1), v = (iv + 1.0 / 3) / (G + 1), l0 = 1 - u - v;
                double x[2] = {l0 * P->q[0] + u * P->q[2] + v * P->q[4], l0 * P->q[1] + u * P->q[3] + v * P->q[5]};
                double r = hypot(x[0] - FP->g.z[0], x[1] - FP->g.z[1]);
                if (r < FP->g.r1 || r > FP->g.r2) continue;
                if ((st = osdm_patch_eval_basis(t, FP->patch, u, v, 0, 0, w, NULL, ws, err))) break;
                double mono[OSDM_FILL_NMONO];
                osdm_fill_monomials_at(&FP->g, x, mono);
                for (int a2 = 0; a2 < nm; ++a2)
                    for (int b = 0; b < nm; ++b) N[a2 * nm + b] += wa * mono[a2] * mono[b];
                for (int j = 0; j < P->ncv; ++j) {
                    if (w[j] == 0) continue;
                    const int li = lmap[j];
                    for (int a2 = 0; a2 < nm; ++a2) R[a2 * ncl + li] += wa * mono[a2] * w[j];
                }
            }
    }
    if (st) return st;
    osdm_fill_regularize(N, nm);
    if (osdm_fill_spd_solve(N, nm, R, ncl)) {
        return osdm_fail(err, OSDM_ERR_NUMERICAL, "fill of the cone at vertex %d: singular fitting system",
                         cone_vertex);
    }
    /* The spline has partition of unity on the ring, so the exact fit reproduces constants:
     * sum_l C[m][l] = (m == 0). Remove the rounding of the normal equations from those sums. */
    osdm_fill_fix_constants(R, nm, ncl);
    return OSDM_OK;
}

/* Drops the patches of faces that lost theirs (OSDM_PATCH_NO_FILL), renumbering the others in
 * order (patch_of_face, fill patches), with the figures over the patches left. Their ring, cv
 * and Bezier blocks stay where they are (counted in bytes: still allocated). */
static void drop_lost_patches(osdm_patch_table *t)
{
    for (int i = 0; i < t->nfillpatches; ++i) t->fillpatch[i].patch = t->patch[t->fillpatch[i].patch].face;
    int np = 0;
    for (int p = 0; p < t->npatches; ++p) {
        const int f = t->patch[p].face;
        if (t->patch_of_face[f] != p) continue;
        t->patch[np] = t->patch[p];
        t->patch_of_face[f] = np++;
    }
    for (int i = 0; i < t->nfillpatches; ++i) t->fillpatch[i].patch = t->patch_of_face[t->fillpatch[i].patch];
    if (np == t->npatches) return;
    t->npatches = np;
    t->max_ring = t->max_cv = 0;
    t->area = t->core_area = 0;
    for (int p = 0; p < np; ++p) {
        const osdm_patch *P = &t->patch[p];
        if (P->nring > t->max_ring) t->max_ring = P->nring;
        if (P->ncv > t->max_cv) t->max_cv = P->ncv;
        double A = 0.5 * frame_area2(P->q);
        t->area += A;
        t->core_area += A * P->core_ratio * P->core_ratio;
    }
}

/* Fits the fill of every cone whose star is evaluable (fill.h, cone_fill_faces) and turns
 * its faces' patches into fill patches; the star faces of other cones become not
 * evaluable (without a fill the spline is wrong near the cone). With saved fills, their
 * coefficients instead of the fit (after checking that they are for the same cones and
 * control points). */
static osdm_status build_fills(osdm_patch_table *t, const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                               const osdm_patch_options *opt, const osdm_patch_saved *saved, osdm_error *err)
{
    const osdm_cones *C = &t->cones;
    const int nm = OSDM_FILL_NMONO;
    enum { FCAP = 1024 };
    if (!C->ncones) {
        if (saved && saved->nfills)
            return osdm_fail(err, OSDM_ERR_PARSE, "saved spline corrupted: %d fills saved, the spline has no cone",
                             saved->nfills);
        return OSDM_OK;
    }
    unsigned char *claimed = calloc((size_t)t->nf + 1, 1);
    int *ffaces = malloc(sizeof(int) * FCAP);
    osdm_fill_geom *fgeom = malloc(sizeof(osdm_fill_geom) * FCAP);
    t->fill = calloc((size_t)C->ncones, sizeof *t->fill);
    int fpcap = 64;
    t->fillpatch = calloc((size_t)fpcap, sizeof *t->fillpatch);
    osdm_patch_ws *ws = NULL;
    osdm_status st = saved ? OSDM_OK : osdm_patch_ws_create(t, &ws, err);
    if (st) {
        free(claimed);
        free(ffaces);
        free(fgeom);
        return st;
    }
    int cpcap = 1024, ncpall = 0, coefcap = 1024, ncoefall = 0, mapcap = 1024, nmap = 0;
    t->fill_cp = malloc(sizeof(int) * (size_t)cpcap);
    t->fill_coef = malloc(sizeof(double) * (size_t)coefcap);
    t->fill_map = malloc(sizeof(int) * (size_t)mapcap);
    double *w = malloc(sizeof(double) * 6 * (size_t)(t->max_cv + 1));
    int *lmap = malloc(sizeof(int) * (size_t)(t->max_cv + 1));
    double *N = malloc(sizeof(double) * (size_t)nm * nm);
    if (!claimed || !ffaces || !fgeom || !t->fill || !t->fillpatch || !t->fill_cp || !t->fill_coef ||
        !t->fill_map || !w || !lmap || !N) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int ci = 0; ci < C->ncones && !st; ++ci) {
        const osdm_cone *cz = &C->cone[ci];
        const double rho = k->rho[cz->vertex];
        int max_rings = OSDM_FILL_RINGS;
        for (int i = 0; opt && opt->wide_cones && i < opt->nwide_cones; ++i)
            if (opt->wide_cones[i] == cz->vertex) max_rings = OSDM_FILL_MAX_RINGS;
        const int nff = cone_fill_faces(t, m, a, ci, rho, max_rings, claimed, ffaces, fgeom, FCAP);
        if (nff < 0) {
            for (int i = 0; i < cz->nfaces; ++i) {
                int f = C->face[cz->off + i];
                if (t->patch_of_face[f] >= 0) {
                    t->patch_of_face[f] = -1;
                    t->reason[f] = OSDM_PATCH_NO_FILL;
                }
            }
            continue;
        }
        osdm_fill *F = &t->fill[t->nfills];
        F->cone = ci;
        F->cp_off = ncpall;
        /* fill patches and the union of their control points */
        int fp0 = t->nfillpatches;
        if (t->nfillpatches + nff > fpcap) {
            while (t->nfillpatches + nff > fpcap) fpcap *= 2;
            osdm_fill_patch *q = realloc(t->fillpatch, sizeof *q * (size_t)fpcap);
            if (!q) {
                st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                goto done;
            }
            t->fillpatch = q;
        }
        for (int i = 0; i < nff; ++i) {
            claimed[ffaces[i]] = 1;
            int p = t->patch_of_face[ffaces[i]];
            osdm_patch *P = &t->patch[p];
            osdm_fill_patch *FP = &t->fillpatch[t->nfillpatches++];
            FP->patch = p;
            FP->fill = t->nfills;
            FP->g = fgeom[i];
            for (int j = 0; j < P->ncv; ++j) {
                int cp = t->cv[P->cv_off + j];
                if (index_of(t->fill_cp + F->cp_off, F->ncp, cp) >= 0) continue;
                if (ncpall == cpcap) {
                    int *q = realloc(t->fill_cp, sizeof(int) * (size_t)(cpcap *= 2));
                    if (!q) {
                        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                        goto done;
                    }
                    t->fill_cp = q;
                }
                t->fill_cp[ncpall++] = cp;
                ++F->ncp;
            }
        }
        const int ncl = F->ncp;
        const int *cl = t->fill_cp + F->cp_off;
        if (ncoefall + nm * ncl > coefcap) {
            while (ncoefall + nm * ncl > coefcap) coefcap *= 2;
            double *q = realloc(t->fill_coef, sizeof(double) * (size_t)coefcap);
            if (!q) {
                st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                goto done;
            }
            t->fill_coef = q;
        }
        F->coef_off = ncoefall;
        double *R = t->fill_coef + ncoefall;
        ncoefall += nm * ncl;
        if (saved) {
            const osdm_patch_saved_fill *sf = t->nfills < saved->nfills ? &saved->fill[t->nfills] : NULL;
            if (!sf || sf->cone != ci || sf->ncp != ncl) {
                st = osdm_fail(err, OSDM_ERR_PARSE,
                               "saved spline corrupted: fill %d is of cone %d with %d control points, the file "
                               "says cone %d with %d",
                               t->nfills, ci, ncl, sf ? sf->cone : -1, sf ? sf->ncp : 0);
                break;
            }
            memcpy(R, sf->coef, sizeof(double) * (size_t)nm * ncl);
        } else {
            st = fit_fill(t, fp0, cl, ncl, cz->vertex, R, N, w, lmap, ws, err);
            if (st) break;
        }
        t->nfills++;
        /* each fill patch: its spline control points, then the fill's others */
        for (int i = fp0; i < t->nfillpatches; ++i) {
            osdm_fill_patch *FP = &t->fillpatch[i];
            osdm_patch *P = &t->patch[FP->patch];
            if (nmap + ncl > mapcap) {
                while (nmap + ncl > mapcap) mapcap *= 2;
                int *q = realloc(t->fill_map, sizeof(int) * (size_t)mapcap);
                if (!q) {
                    st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                    goto done;
                }
                t->fill_map = q;
            }
            FP->map_off = nmap;
            int extra = 0;
            for (int l = 0; l < ncl; ++l) {
                int j = index_of(t->cv + P->cv_off, P->ncv, cl[l]);
                t->fill_map[nmap + l] = j >= 0 ? j : P->ncv + extra++;
            }
            nmap += ncl;
            P->fillp = i;
            P->ncv_spline = P->ncv;
            P->ncv += extra;
        }
    }
    if (st) goto done;
    if (saved && saved->nfills != t->nfills) {
        st = osdm_fail(err, OSDM_ERR_PARSE, "saved spline corrupted: %d fills saved, the spline has %d",
                       saved->nfills, t->nfills);
        goto done;
    }
    /* move the fill patches' control point lists to the end of cv, extended */
    {
        int total = 0, add = 0;
        for (int p = 0; p < t->npatches; ++p) total += t->patch[p].ncv_spline;
        for (int i = 0; i < t->nfillpatches; ++i) add += t->patch[t->fillpatch[i].patch].ncv;
        int *q = realloc(t->cv, sizeof(int) * (size_t)(total + add + 1));
        if (!q) {
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            goto done;
        }
        t->cv = q;
        int off = total;
        for (int i = 0; i < t->nfillpatches; ++i) {
            const osdm_fill_patch *FP = &t->fillpatch[i];
            osdm_patch *P = &t->patch[FP->patch];
            const osdm_fill *F = &t->fill[FP->fill];
            memmove(t->cv + off, t->cv + P->cv_off, sizeof(int) * (size_t)P->ncv_spline);
            for (int l = 0; l < F->ncp; ++l) t->cv[off + t->fill_map[FP->map_off + l]] = t->fill_cp[F->cp_off + l];
            P->cv_off = off;
            off += P->ncv;
            if (P->ncv > t->max_cv) t->max_cv = P->ncv;
        }
        t->bytes += sizeof(int) * (size_t)(add + ncpall + nmap) + sizeof(double) * (size_t)ncoefall +
                    sizeof(osdm_fill_patch) * (size_t)t->nfillpatches + sizeof(osdm_fill) * (size_t)t->nfills;
    }
    drop_lost_patches(t);
done:
    free(w);
    free(lmap);
    free(N);
    free(claimed);
    free(ffaces);
    free(fgeom);
    osdm_patch_ws_destroy(ws);
    return st;
}

/* osdm_patch_table_create, or with saved (a saved spline's figures) osdm_patch_table_create_saved. */
static osdm_status table_create(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                                const osdm_controlnet *cn, const osdm_patch_options *opt,
                                const osdm_patch_saved *saved, osdm_patch_table *out, osdm_error *err)
{
    memset(out, 0, sizeof *out);
    const int n = k->degree, nc = osdm_dms_num_coefs(n), nf = m->nf;
    const int K = opt && opt->chart_faces > 0 ? opt->chart_faces : OSDM_PATCH_DEFAULT_CHART_FACES;
    const int nt = num_threads(opt ? opt->threads : 0);
    (void)nt;
    out->degree = n;
    out->ncoef = nc;
    out->nf = nf;
    init_bernstein_tables(out);
    osdm_status st = OSDM_OK;
    unsigned char *knots_ok = malloc((size_t)nf + 1);
    int *nring = malloc(sizeof(int) * (size_t)(nf + 1));
    out->patch_of_face = malloc(sizeof(int) * (size_t)(nf + 1));
    out->reason = malloc((size_t)nf + 1);
    int *assigned = malloc(sizeof(int) * (size_t)(nf + 1));
    int *bfs = malloc(sizeof(int) * (size_t)(K + 1));
    layout_scratch S;
    memset(&S, 0, sizeof S);
    S.local = malloc(sizeof(int) * (size_t)(nf + 1));
    S.vloc = malloc(sizeof(int) * (size_t)(m->nv + 1));
    chart_layout *layouts = NULL;
    int nlayouts = 0, layout_cap = 0;
    if (!knots_ok || !nring || !out->patch_of_face || !out->reason || !assigned || !bfs || !S.local ||
        !S.vloc) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int t = 0; t < nf; ++t) S.local[t] = -1;
    for (int v = 0; v < m->nv; ++v) S.vloc[v] = -1;
    if ((st = osdm_cones_create(m, a, &out->cones, err))) goto done;

    /* 1. knot validity per face, evaluability */
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 64) num_threads(nt)
#endif
    for (int t = 0; t < nf; ++t) knots_ok[t] = a->in_domain[t] ? (unsigned char)face_knots_valid(m, a, k, t) : 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 64) num_threads(nt)
#endif
    for (int t = 0; t < nf; ++t) out->reason[t] = face_reason(m, a, &out->cones, knots_ok, t, &nring[t]);

    /* 2. charts: BFS-grown balls of evaluable faces, halved until their development is consistent */
    /* (faces at a cone get their own development below: -4) */
    for (int t = 0; t < nf; ++t)
        assigned[t] = out->reason[t] != OSDM_PATCH_OK ? -3 : (osdm_cones_of_face(m, &out->cones, t, NULL, NULL) >= 0 ? -4 : -1);
    for (int seed = 0; seed < nf && st == OSDM_OK; ++seed) {
        if (assigned[seed] != -1) continue;
        for (int kk = K;;) {
            int len = 0, head = 0;
            bfs[len++] = seed;
            assigned[seed] = -2;
            while (head < len && len < kk) {
                int f = bfs[head++];
                for (int c = 0; c < 3 && len < kk; ++c) {
                    int g = m->twin[3 * f + c];
                    if (g < 0 || assigned[g / 3] != -1) continue;
                    assigned[g / 3] = -2;
                    bfs[len++] = g / 3;
                }
            }
            chart_layout L;
            int r = try_layout(m, a, k, bfs, len, 1, &S, &L);
            if (r < 0) {
                st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                break;
            }
            if (r == 0) {
                for (int i = 0; i < len; ++i) assigned[bfs[i]] = -1;
                if (len == 1) {
                    out->reason[seed] = OSDM_PATCH_DEVELOPMENT;
                    assigned[seed] = -3;
                    break;
                }
                kk = len / 2;
                continue;
            }
            if (push_layout(&layouts, &nlayouts, &layout_cap, &L)) {
                st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                break;
            }
            for (int i = 0; i < len; ++i) assigned[bfs[i]] = nlayouts - 1;
            break;
        }
    }
    /* faces at a cone: their sector ring, developed as it is */
    for (int t = 0; t < nf && st == OSDM_OK; ++t) {
        if (assigned[t] != -4) continue;
        int ring[OSDM_PATCH_MAX_RING];
        int nr = osdm_cones_face_ring(m, &out->cones, t, ring, OSDM_PATCH_MAX_RING);
        chart_layout L;
        int r = try_layout(m, a, k, ring, nr, 0, &S, &L);
        if (r < 0) {
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            break;
        }
        if (r == 0) {
            out->reason[t] = OSDM_PATCH_DEVELOPMENT;
            assigned[t] = -3;
            continue;
        }
        if (push_layout(&layouts, &nlayouts, &layout_cap, &L)) {
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            break;
        }
        assigned[t] = nlayouts - 1;
    }
    if (st) goto done;

    /* 3. compile one DMS domain per chart (a saved spline's: on first use, osdm_patch_chart_domain) */
    out->ncharts = nlayouts;
    out->chart = calloc((size_t)(nlayouts > 0 ? nlayouts : 1), sizeof *out->chart);
    if (!out->chart) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    if (saved) {
        if (saved->ncharts != nlayouts) {
            st = osdm_fail(err, OSDM_ERR_PARSE, "saved spline corrupted: %d charts saved, the spline has %d",
                           saved->ncharts, nlayouts);
            goto done;
        }
        for (int c = 0; c < nlayouts && !st; ++c) {
            if (saved->chart_faces[c] != layouts[c].nfaces)
                st = osdm_fail(err, OSDM_ERR_PARSE, "saved spline corrupted: chart %d has %d faces, the file says %d",
                               c, layouts[c].nfaces, saved->chart_faces[c]);
            else
                st = check_layout(&layouts[c], n, c, err);
        }
        if (st) goto done;
    }
    {
        osdm_status cst = OSDM_OK;
        osdm_error cerr = {OSDM_OK, ""};
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
#endif
        for (int c = 0; c < nlayouts; ++c) {
            chart_layout *L = &layouts[c];
            osdm_chart *ch = &out->chart[c];
            osdm_error e = {OSDM_OK, ""};
            osdm_status s = OSDM_OK;
            if (saved) {
                ch->nodes = saved->chart_nodes[c];
                ch->graph_bytes = (size_t)saved->chart_graph_bytes[c];
            } else {
                osdm_dms_desc d = {n, L->nverts, L->verts, L->nfaces, L->tri, L->knots};
                s = osdm_dms_domain_create(&d, &ch->dom, &e);
                if (!s) {
                    ch->nodes = osdm_dms_num_nodes(ch->dom);
                    ch->graph_bytes = osdm_dms_graph_bytes(ch->dom);
                }
            }
            ch->nfaces = L->nfaces;
            ch->faces = L->faces;
            L->faces = NULL;
            ch->cp = malloc(sizeof(int) * (size_t)L->nfaces * (size_t)nc);
            if (!s && !ch->cp) s = osdm_fail(&e, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            if (!s)
                for (int i = 0; i < ch->nfaces; ++i)
                    for (int b = 0; b < nc; ++b) {
                        int beta[3];
                        osdm_dms_beta_from_index(n, b, beta);
                        ch->cp[i * nc + b] = osdm_controlnet_index(cn, m, ch->faces[i], beta);
                    }
            if (s) {
#ifdef _OPENMP
#pragma omp critical(osdm_patch_err)
#endif
                if (!cst) {
                    cst = s;
                    cerr = e;
                }
            }
        }
        if (cst) {
            if (err) *err = cerr;
            st = cst;
            goto done;
        }
    }

    /* 4. patches */
    int np = 0, ring_total = 0;
    for (int t = 0; t < nf; ++t) {
        if (out->reason[t] == OSDM_PATCH_OK && assigned[t] >= 0) {
            out->patch_of_face[t] = np++;
            ring_total += nring[t];
        } else {
            out->patch_of_face[t] = -1;
            if (out->reason[t] == OSDM_PATCH_OK) out->reason[t] = OSDM_PATCH_DEVELOPMENT;
        }
    }
    out->npatches = np;
    out->patch = calloc((size_t)(np > 0 ? np : 1), sizeof *out->patch);
    out->ring = malloc(sizeof(int) * (size_t)(ring_total + 1));
    out->cvmap = malloc(sizeof(unsigned short) * (size_t)ring_total * nc + 1);
    out->cv = malloc(sizeof(int) * (size_t)ring_total * nc + 1);
    out->bezier = malloc(sizeof(double) * (size_t)np * nc * nc + 1);
    face_pair **sorted = calloc((size_t)(nlayouts > 0 ? nlayouts : 1), sizeof *sorted);
    if (!out->patch || !out->ring || !out->cvmap || !out->cv || !out->bezier || !sorted) {
        free(sorted);
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int c = 0; c < nlayouts && !st; ++c) {
        osdm_chart *ch = &out->chart[c];
        sorted[c] = malloc(sizeof(face_pair) * (size_t)ch->nfaces);
        if (!sorted[c]) {
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            break;
        }
        for (int i = 0; i < ch->nfaces; ++i) {
            sorted[c][i].face = ch->faces[i];
            sorted[c][i].local = i;
        }
        qsort(sorted[c], (size_t)ch->nfaces, sizeof(face_pair), cmp_pair);
    }
    if (!st) {
        int off = 0;
        for (int t = 0; t < nf; ++t) {
            int p = out->patch_of_face[t];
            if (p < 0) continue;
            osdm_patch *P = &out->patch[p];
            P->face = t;
            P->fillp = -1;
            P->chart = assigned[t];
            P->nring = nring[t];
            P->ring_off = off;
            P->cv_off = off * nc;
            off += nring[t];
        }
        osdm_status pst = OSDM_OK;
        blossom_tab btab;
        blossom_tab_init(&btab, n);
        /* each local vertex's cloud radius, measured on the knots themselves */
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
#endif
        for (int c = 0; c < nlayouts; ++c) {
            chart_layout *L = &layouts[c];
            L->vrho = malloc(sizeof(double) * (size_t)(L->nverts + 1));
            if (!L->vrho) {
#ifdef _OPENMP
#pragma omp critical(osdm_patch_err)
#endif
                pst = OSDM_ERR_OUT_OF_MEMORY;
                continue;
            }
            for (int v = 0; v < L->nverts; ++v) {
                double r = 0, o[2], t0[2];
                layout_knot(L, n, v, 0, t0);
                for (int q = 1; q <= n; ++q) {
                    layout_knot(L, n, v, q, o);
                    r = fmax(r, hypot(o[0] - t0[0], o[1] - t0[1]));
                }
                L->vrho[v] = r;
            }
        }
        if (pst) {
            st = osdm_fail(err, pst, "out of memory");
            goto patches_done;
        }
#ifdef _OPENMP
#pragma omp parallel num_threads(nt)
#endif
        {
        /* slot[cp]: cp's place in the patch's list being made, -1 (reset after each patch) */
        int *slot = malloc(sizeof(int) * (size_t)(cn->ncp + 1));
        if (!slot) {
#ifdef _OPENMP
#pragma omp critical(osdm_patch_err)
#endif
            pst = OSDM_ERR_OUT_OF_MEMORY;
        } else {
            for (int i = 0; i < cn->ncp; ++i) slot[i] = -1;
        }
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 32)
#endif
        for (int p = 0; p < np; ++p) {
            if (!slot) continue;
            osdm_patch *P = &out->patch[p];
            const osdm_chart *ch = &out->chart[P->chart];
            const chart_layout *L = &layouts[P->chart];
            int ring[OSDM_PATCH_MAX_RING];
            osdm_cones_face_ring(m, &out->cones, P->face, ring, OSDM_PATCH_MAX_RING);
            int *rl = out->ring + P->ring_off;
            int bad = 0;
            for (int j = 0; j < P->nring; ++j) {
                rl[j] = find_local(sorted[P->chart], ch->nfaces, ring[j]);
                if (rl[j] < 0) bad = 1;
            }
            for (int j = 0; j < P->nring * nc && !bad; ++j) {
                const int cp = ch->cp[rl[j / nc] * nc + j % nc];
                bad = cp < 0 || cp >= cn->ncp;
            }
            if (bad) {
#ifdef _OPENMP
#pragma omp critical(osdm_patch_err)
#endif
                pst = OSDM_ERR_NUMERICAL;
                continue;
            }
            /* control points: unique cps of (ring face, beta) in ring order */
            int *cv = out->cv + P->cv_off, ncv = 0;
            unsigned short *map = out->cvmap + (size_t)P->ring_off * nc;
            for (int j = 0; j < P->nring; ++j)
                for (int b = 0; b < nc; ++b) {
                    const int cp = ch->cp[rl[j] * nc + b];
                    if (slot[cp] < 0) {
                        slot[cp] = ncv;
                        cv[ncv++] = cp;
                    }
                    map[j * nc + b] = (unsigned short)slot[cp];
                }
            for (int i = 0; i < ncv; ++i) slot[cv[i]] = -1;
            P->ncv = ncv;
            P->ncv_spline = ncv;
            /* geometry (the development's: what the chart's domain holds) */
            const int *lv = L->tri + 3 * rl[0];
            for (int c = 0; c < 3; ++c) layout_knot(L, n, lv[c], 0, P->q + 2 * c);
            P->e[0] = P->q[2] - P->q[0];
            P->e[1] = P->q[3] - P->q[1];
            P->e[2] = P->q[4] - P->q[0];
            P->e[3] = P->q[5] - P->q[1];
            /* the largest cloud radius of the ring's vertices */
            double rho = 0;
            for (int j = 0; j < P->nring; ++j) {
                const int *fv = L->tri + 3 * rl[j];
                for (int c = 0; c < 3; ++c) rho = fmax(rho, L->vrho[fv[c]]);
            }
            P->rho = rho;
            double A2 = frame_area2(P->q), len[3], per = 0, lmax = 0;
            for (int c = 0; c < 3; ++c) {
                const double *x = P->q + 2 * ((c + 1) % 3), *y = P->q + 2 * ((c + 2) % 3);
                len[c] = hypot(y[0] - x[0], y[1] - x[1]); /* edge opposite corner c */
                per += len[c];
                lmax = fmax(lmax, len[c]);
            }
            double thr = rho * (1 + 1e-7) + 1e-12 * lmax, rin = A2 / per;
            P->core_ratio = 1 - thr / rin;
            P->bez_off = -1;
            for (int c = 0; c < 3; ++c) P->core_lo[c] = 2; /* never */
            if (P->core_ratio > 0.02 &&
                core_stencil(out, &btab, L, rl[0], P->q, out->bezier + (size_t)p * nc * nc) == 0) {
                P->bez_off = p * nc * nc;
                for (int c = 0; c < 3; ++c) P->core_lo[c] = thr / (A2 / len[c]); /* height onto edge c = A2 / len */
            } else {
                P->core_ratio = 0;
            }
        }
        free(slot);
        }
        if (pst == OSDM_ERR_OUT_OF_MEMORY) {
            st = osdm_fail(err, pst, "out of memory");
        } else if (pst) {
            st = osdm_fail(err, pst, "patch table: a ring face is missing from its chart or has no control points");
        }
    }
patches_done:
    for (int c = 0; c < nlayouts; ++c) free(sorted[c]);
    free(sorted);
    if (st) goto done;
    /* compact the control point lists */
    {
        int w = 0;
        for (int p = 0; p < np; ++p) {
            osdm_patch *P = &out->patch[p];
            memmove(out->cv + w, out->cv + P->cv_off, sizeof(int) * (size_t)P->ncv);
            P->cv_off = w;
            w += P->ncv;
        }
        int *ncv = realloc(out->cv, sizeof(int) * (size_t)(w + 1));
        if (ncv) out->cv = ncv;
    }
    /* figures */
    out->max_ring = 0;
    out->max_cv = 0;
    for (int p = 0; p < np; ++p) {
        const osdm_patch *P = &out->patch[p];
        if (P->nring > out->max_ring) out->max_ring = P->nring;
        if (P->ncv > out->max_cv) out->max_cv = P->ncv;
        double A = 0.5 * frame_area2(P->q);
        out->area += A;
        out->core_area += A * P->core_ratio * P->core_ratio;
    }
    out->graph_bytes = 0;
    out->max_chart_nodes = 0;
    size_t cbytes = 0;
    for (int c = 0; c < nlayouts; ++c) {
        /* the compiled graphs (a saved spline's as they will be once compiled) */
        out->graph_bytes += out->chart[c].graph_bytes;
        /* osdm_dms_workspace: a stamp and 6 doubles per node */
        out->workspace_bytes += ((size_t)out->chart[c].nodes + 1) * (sizeof(uint32_t) + 6 * sizeof(double));
        cbytes += sizeof(osdm_chart) + sizeof(int) * (size_t)out->chart[c].nfaces * (1 + nc);
        int nn = out->chart[c].nodes;
        if (nn > out->max_chart_nodes) out->max_chart_nodes = nn;
    }
    {
        size_t nb = 0;
        for (int p = 0; p < np; ++p) nb += out->patch[p].bez_off >= 0;
        out->bytes = out->graph_bytes + cbytes + sizeof(osdm_patch) * (size_t)np +
                     (size_t)ring_total * (sizeof(int) + sizeof(unsigned short) * nc) +
                     sizeof(int) * (size_t)(np ? out->patch[np - 1].cv_off + out->patch[np - 1].ncv : 0) +
                     nb * nc * nc * sizeof(double) + (size_t)nf * (sizeof(int) + 1);
    }
    /* a saved spline's charts keep their developments until they are compiled */
    for (int c = 0; saved && c < nlayouts; ++c)
        if (!(out->chart[c].lazy = lazy_create(&layouts[c], n))) {
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            goto done;
        }
    if ((st = build_fills(out, m, a, k, opt, saved, err))) goto done;
    if (!(opt && opt->no_cells) && (st = osdm_patch_cells_build(out, nt, saved ? saved->chart_cells_bytes : NULL, err)))
        goto done;
done:
    if (layouts)
        for (int c = 0; c < nlayouts; ++c) layout_free(&layouts[c]);
    free(layouts);
    free(knots_ok);
    free(nring);
    free(assigned);
    free(bfs);
    free(S.local);
    free(S.vloc);
    free(S.dfaces);
    if (st) osdm_patch_table_free(out);
    return st;
}

osdm_status osdm_patch_table_create(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                                    const osdm_controlnet *cn, const osdm_patch_options *opt,
                                    osdm_patch_table *out, osdm_error *err)
{
    return table_create(m, a, k, cn, opt, NULL, out, err);
}

osdm_status osdm_patch_table_create_saved(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                                          const osdm_controlnet *cn, const osdm_patch_options *opt,
                                          const osdm_patch_saved *saved, osdm_patch_table *out,
                                          osdm_error *err)
{
    if (!saved) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "patch table: no saved figures");
    return table_create(m, a, k, cn, opt, saved, out, err);
}

/* ------------------------------------------------------------------ evaluation */

osdm_status osdm_patch_ws_create(const osdm_patch_table *t, osdm_patch_ws **out, osdm_error *err)
{
    osdm_patch_ws *ws = calloc(1, sizeof *ws);
    if (!ws) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    ws->t = t;
    ws->dws = calloc((size_t)(t->ncharts > 0 ? t->ncharts : 1), sizeof *ws->dws);
    const int mr = t->max_ring > 0 ? t->max_ring : 1;
    ws->vals = malloc(sizeof(double) * 6 * (size_t)mr * t->ncoef);
    ws->all = malloc(sizeof(uint16_t) * (size_t)mr * t->ncoef);
    if (!ws->dws || !ws->vals || !ws->all) {
        osdm_patch_ws_destroy(ws);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    for (int j = 0; j < mr; ++j)
        for (int b = 0; b < t->ncoef; ++b) ws->all[j * t->ncoef + b] = (uint16_t)(j << 6 | b);
    *out = ws;
    return OSDM_OK;
}

void osdm_patch_ws_destroy(osdm_patch_ws *ws)
{
    if (!ws) return;
    if (ws->dws)
        for (int c = 0; c < ws->t->ncharts; ++c) osdm_dms_workspace_destroy(ws->dws[c]);
    free(ws->dws);
    free(ws->vals);
    free(ws->all);
    free(ws);
}

/* The core test of core_lo. */
static int in_core_lo(const osdm_patch *P, double u, double v)
{
    return 1.0 - u - v > P->core_lo[0] && u > P->core_lo[1] && v > P->core_lo[2];
}

/* The compiled leaf of (u, v) (-1: none; *kind its kind) and whether the fast path takes the point. */
static int locate(const osdm_patch_table *t, int p, double u, double v, int force_full, int *leaf, int *kind)
{
    const osdm_patch *P = &t->patch[p];
    const struct osdm_dms_cells *C = NULL;
    if (t->cells && t->chart[P->chart].lazy && !(P->bez_off >= 0 && in_core_lo(P, u, v))) {
        /* a saved spline's chart: its patches' cells come with its compilation (points of the
         * core need neither); a failure shows again, reported, in the evaluation */
        const osdm_dms_domain *dom;
        osdm_error e;
        if (osdm_patch_chart_domain(t, P->chart, &dom, &e) == OSDM_OK) C = t->cells[p];
    } else if (t->cells && !t->chart[P->chart].lazy) {
        C = t->cells[p];
    }
    *leaf = -1;
    *kind = -1;
    if (C && force_full != 2) *leaf = osdm_dms_cells_locate(C, u, v, kind);
    if (P->bez_off < 0) return 0;
    if (in_core_lo(P, u, v)) return 1;
    if (C && force_full == 2) {
        int k;
        osdm_dms_cells_locate(C, u, v, &k);
        return k == OSDM_DMS_CELL_CORE;
    }
    return *kind == OSDM_DMS_CELL_CORE;
}

int osdm_patch_in_core(const osdm_patch_table *t, int p, double u, double v)
{
    int leaf, kind;
    return locate(t, p, u, v, 0, &leaf, &kind);
}

/* Chart-frame basis values of the ring faces at (u, v) into ws->vals: the k-th of *n entries
 * is ring face live[k] >> 6, basis live[k] & 63, values ws->vals[6 k ..]; every other one is 0.
 * From the compiled leaf `leaf` (a program leaf) when >= 0, else from the graph walk. */
static osdm_status eval_ring(const osdm_patch_table *t, const osdm_patch *P, int p, int leaf, int kind, double u,
                             double v, int nderiv, osdm_patch_ws *ws, const uint16_t **live, int *n, osdm_error *err)
{
    const osdm_dms_domain *dom;
    osdm_status s = osdm_patch_chart_domain(t, P->chart, &dom, err);
    if (s) return s;
    if (!ws->dws[P->chart]) {
        s = osdm_dms_workspace_create(dom, &ws->dws[P->chart], err);
        if (s) return s;
    }
    const double l0 = 1.0 - u - v;
    const double x[2] = {l0 * P->q[0] + u * P->q[2] + v * P->q[4], l0 * P->q[1] + u * P->q[3] + v * P->q[5]};
    if (leaf >= 0 && kind == OSDM_DMS_CELL_PROGRAM) {
        osdm_dms_cells_eval(dom, t->cells[p], leaf, x, nderiv, ws->vals, live, n, ws->dws[P->chart]);
        return OSDM_OK;
    }
    *live = ws->all;
    *n = P->nring * t->ncoef;
    return osdm_dms_eval_faces(dom, P->nring, t->ring + P->ring_off, x, nderiv, ws->vals, ws->dws[P->chart], err);
}

/* Chart derivatives (x, y) to (u, v), in place on rows 1..5 of a 6-row block with stride `stride`. */
static void chart_to_uv(const double e[4], int nderiv, double *w, size_t stride, int count)
{
    const double ax = e[0], ay = e[1], bx = e[2], by = e[3];
    for (int i = 0; i < count; ++i) {
        double *r1 = w + stride, *r2 = w + 2 * stride;
        if (nderiv >= 1) {
            double fx = r1[i], fy = r2[i];
            r1[i] = ax * fx + ay * fy;
            r2[i] = bx * fx + by * fy;
        }
        if (nderiv >= 2) {
            double *r3 = w + 3 * stride, *r4 = w + 4 * stride, *r5 = w + 5 * stride;
            double fxx = r3[i], fxy = r4[i], fyy = r5[i];
            r3[i] = ax * ax * fxx + 2 * ax * ay * fxy + ay * ay * fyy;
            r4[i] = ax * bx * fxx + (ax * by + ay * bx) * fxy + ay * by * fyy;
            r5[i] = bx * bx * fxx + 2 * bx * by * fxy + by * by * fyy;
        }
    }
}

/* The spline part of a patch's basis weights (the first ncv_spline entries of rows of stride ncv). */
static osdm_status eval_basis_spline(const osdm_patch_table *t, int p, double u, double v, int nderiv,
                                     int force_full, double *w, int *fast, osdm_patch_ws *ws, osdm_error *err)
{
    const osdm_patch *P = &t->patch[p];
    const int nc = t->ncoef, ncv = P->ncv;
    int leaf, kind;
    if (locate(t, p, u, v, force_full, &leaf, &kind) && !force_full) {
        double B[6 * PT_MAXC];
        bernstein_eval(t, u, v, nderiv, B);
        const double *S = t->bezier + P->bez_off;
        const int rows = nderiv == 0 ? 1 : (nderiv == 1 ? 3 : 6);
        for (int d = 0; d < rows; ++d) {
            const double *Bd = B + d * nc;
            for (int g = 0; g < nc; ++g) {
                double bg = Bd[g];
                if (bg == 0) continue;
                const double *Sg = S + g * nc;
                for (int b = 0; b < nc; ++b) w[d * ncv + b] += bg * Sg[b];
            }
        }
        if (fast) *fast = 1;
        return OSDM_OK;
    }
    const uint16_t *live;
    int nlive;
    osdm_status s = eval_ring(t, P, p, leaf, kind, u, v, nderiv, ws, &live, &nlive, err);
    if (s) return s;
    const unsigned short *map = t->cvmap + (size_t)P->ring_off * nc;
    const int rows = nderiv == 0 ? 1 : (nderiv == 1 ? 3 : 6);
    for (int k = 0; k < nlive; ++k) {
        const double *val = ws->vals + (size_t)k * 6;
        int li = map[(live[k] >> 6) * nc + (live[k] & 63)];
        for (int d = 0; d < rows; ++d) w[d * ncv + li] += val[d];
    }
    chart_to_uv(P->e, nderiv, w, (size_t)ncv, P->ncv_spline);
    if (fast) *fast = 0;
    return OSDM_OK;
}

/* Region of (u, v) for a fill patch (osdm_fill_region), 0 for other patches; x receives the chart point. */
static int fill_region(const osdm_patch_table *t, const osdm_patch *P, double u, double v, double x[2])
{
    const double l0 = 1.0 - u - v;
    x[0] = l0 * P->q[0] + u * P->q[2] + v * P->q[4];
    x[1] = l0 * P->q[1] + u * P->q[3] + v * P->q[5];
    return P->fillp < 0 ? 0 : osdm_fill_region(&t->fillpatch[P->fillp].g, x);
}

osdm_status osdm_patch_eval_basis(const osdm_patch_table *t, int p, double u, double v, int nderiv,
                                  int force_full, double *w, int *fast, osdm_patch_ws *ws, osdm_error *err)
{
    const osdm_patch *P = &t->patch[p];
    const int ncv = P->ncv, rows = nderiv == 0 ? 1 : (nderiv == 1 ? 3 : 6);
    memset(w, 0, sizeof(double) * 6 * (size_t)ncv);
    double x[2];
    const int region = fill_region(t, P, u, v, x);
    if (fast) *fast = 0;
    if (region != 2) {
        osdm_status s = eval_basis_spline(t, p, u, v, nderiv, force_full, w, fast, ws, err);
        if (s || region == 0) return s;
    }
    /* blend with the fill: w = f + b (J - f) per control point */
    const osdm_fill_patch *FP = &t->fillpatch[P->fillp];
    const osdm_fill *F = &t->fill[FP->fill];
    const double *C = t->fill_coef + F->coef_off;
    double b[6], mono[6 * OSDM_FILL_NMONO];
    osdm_fill_jets(&FP->g, x, P->e, nderiv, b, mono);
    for (int l = 0; l < F->ncp; ++l) {
        double J[6] = {0, 0, 0, 0, 0, 0}, f[6] = {0, 0, 0, 0, 0, 0}, o[6];
        for (int q = 0; q < OSDM_FILL_NMONO; ++q) {
            double c = C[q * F->ncp + l];
            for (int d = 0; d < rows; ++d) J[d] += c * mono[6 * q + d];
        }
        const int li = t->fill_map[FP->map_off + l];
        for (int d = 0; d < rows; ++d) {
            f[d] = w[d * ncv + li];
            J[d] -= f[d];
        }
        osdm_jet_mul(b, J, nderiv, o);
        for (int d = 0; d < rows; ++d) w[d * ncv + li] = f[d] + o[d];
    }
    return OSDM_OK;
}

void osdm_patch_bezier_points(const osdm_patch_table *t, int p, const double *control, int ncomp, double *bez)
{
    const osdm_patch *P = &t->patch[p];
    if (P->bez_off < 0) return;
    const int nc = t->ncoef;
    const double *S = t->bezier + P->bez_off;
    const int *cv = t->cv + P->cv_off; /* the face's own control points come first, in beta order */
    const double *ref = control + (size_t)cv[0] * ncomp;
    for (int g = 0; g < nc; ++g)
        for (int c = 0; c < ncomp; ++c) {
            double s = 0;
            for (int b = 0; b < nc; ++b) s += S[g * nc + b] * (control[(size_t)cv[b] * ncomp + c] - ref[c]);
            bez[g * ncomp + c] = s;
        }
}

static osdm_status eval_spline(const osdm_patch_table *t, int p, double u, double v, int nderiv, int force_full,
                               const double *control, int ncomp, const double *bez, double *out, int *fast,
                               osdm_patch_ws *ws, osdm_error *err)
{
    const osdm_patch *P = &t->patch[p];
    const int nc = t->ncoef;
    const int rows = nderiv == 0 ? 1 : (nderiv == 1 ? 3 : 6);
    /* Data relative to the face's first control point: derivative sums cancel over the patch's
     * size instead of the data's magnitude. */
    const double *ref = control + (size_t)t->cv[P->cv_off] * ncomp;
    memset(out, 0, sizeof(double) * 6 * (size_t)ncomp);
    int leaf, kind;
    if (locate(t, p, u, v, force_full, &leaf, &kind) && !force_full) {
        double B[6 * PT_MAXC];
        bernstein_eval(t, u, v, nderiv, B);
        if (bez) {
            for (int d = 0; d < rows; ++d)
                for (int g = 0; g < nc; ++g) {
                    double bg = B[d * nc + g];
                    for (int c = 0; c < ncomp; ++c) out[d * ncomp + c] += bg * bez[g * ncomp + c];
                }
        } else {
            const double *S = t->bezier + P->bez_off;
            const int *cv = t->cv + P->cv_off;
            for (int d = 0; d < rows; ++d)
                for (int b = 0; b < nc; ++b) {
                    double wb = 0;
                    for (int g = 0; g < nc; ++g) wb += B[d * nc + g] * S[g * nc + b];
                    const double *cb = control + (size_t)cv[b] * ncomp;
                    for (int c = 0; c < ncomp; ++c) out[d * ncomp + c] += wb * (cb[c] - ref[c]);
                }
        }
        for (int c = 0; c < ncomp; ++c) out[c] += ref[c];
        if (fast) *fast = 1;
        return OSDM_OK;
    }
    if (leaf >= 0 && kind == OSDM_DMS_CELL_PROGRAM) { /* compiled, summed on the data directly */
        const osdm_dms_domain *dom;
        osdm_status s0 = osdm_patch_chart_domain(t, P->chart, &dom, err); /* compiled: it has cells */
        if (s0) return s0;
        if (!ws->dws[P->chart]) {
            osdm_status s = osdm_dms_workspace_create(dom, &ws->dws[P->chart], err);
            if (s) return s;
        }
        const double l0 = 1.0 - u - v;
        const double x[2] = {l0 * P->q[0] + u * P->q[2] + v * P->q[4], l0 * P->q[1] + u * P->q[3] + v * P->q[5]};
        osdm_dms_cells_eval_data(dom, t->cells[p], leaf, x, nderiv, control, ncomp, ref, out, ws->dws[P->chart]);
        for (int c = 0; c < ncomp; ++c) out[c] += ref[c];
        chart_to_uv(P->e, nderiv, out, (size_t)ncomp, ncomp);
        if (fast) *fast = 0;
        return OSDM_OK;
    }
    const uint16_t *live;
    int nlive;
    osdm_status s = eval_ring(t, P, p, leaf, kind, u, v, nderiv, ws, &live, &nlive, err);
    if (s) return s;
    const osdm_chart *ch = &t->chart[P->chart];
    const int *rl = t->ring + P->ring_off;
    if (ncomp == 3 && rows == 3) { /* the common case, unrolled (the same sums) */
        const double r0 = ref[0], r1 = ref[1], r2 = ref[2];
        double o[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
        for (int k = 0; k < nlive; ++k) {
            const double *val = ws->vals + (size_t)k * 6;
            if (val[0] == 0 && val[1] == 0 && val[2] == 0) continue;
            const double *cb = control + (size_t)ch->cp[(size_t)rl[live[k] >> 6] * nc + (live[k] & 63)] * 3;
            const double d0 = cb[0] - r0, d1 = cb[1] - r1, d2 = cb[2] - r2;
            o[0] += val[0] * d0;
            o[1] += val[0] * d1;
            o[2] += val[0] * d2;
            o[3] += val[1] * d0;
            o[4] += val[1] * d1;
            o[5] += val[1] * d2;
            o[6] += val[2] * d0;
            o[7] += val[2] * d1;
            o[8] += val[2] * d2;
        }
        memcpy(out, o, sizeof o);
    } else {
        for (int k = 0; k < nlive; ++k) {
            const double *val = ws->vals + (size_t)k * 6;
            if (val[0] == 0 && val[1] == 0 && val[2] == 0 && val[3] == 0 && val[4] == 0 && val[5] == 0) continue;
            const double *cb = control + (size_t)ch->cp[(size_t)rl[live[k] >> 6] * nc + (live[k] & 63)] * ncomp;
            for (int d = 0; d < rows; ++d)
                for (int c = 0; c < ncomp; ++c) out[d * ncomp + c] += val[d] * (cb[c] - ref[c]);
        }
    }
    for (int c = 0; c < ncomp; ++c) out[c] += ref[c];
    chart_to_uv(P->e, nderiv, out, (size_t)ncomp, ncomp);
    if (fast) *fast = 0;
    return OSDM_OK;
}

void osdm_patch_fill_points(const osdm_patch_table *t, int p, const double *control, int ncomp, double *fc)
{
    const osdm_patch *P = &t->patch[p];
    if (P->fillp < 0) return;
    const osdm_fill *F = &t->fill[t->fillpatch[P->fillp].fill];
    const double *C = t->fill_coef + F->coef_off;
    const int *cl = t->fill_cp + F->cp_off;
    const double *ref = control + (size_t)t->cv[P->cv_off] * ncomp;
    for (int c = 0; c < ncomp; ++c)
        for (int q = 0; q < OSDM_FILL_NMONO; ++q) {
            double a = 0;
            for (int l = 0; l < F->ncp; ++l) a += C[q * F->ncp + l] * (control[(size_t)cl[l] * ncomp + c] - ref[c]);
            fc[q * ncomp + c] = a;
        }
}

osdm_status osdm_patch_eval(const osdm_patch_table *t, int p, double u, double v, int nderiv, int force_full,
                            const double *control, int ncomp, const double *bez, double *out, int *fast,
                            osdm_patch_ws *ws, osdm_error *err)
{
    return osdm_patch_eval_pre(t, p, u, v, nderiv, force_full, control, ncomp, bez, NULL, out, fast, ws, err);
}

osdm_status osdm_patch_eval_pre(const osdm_patch_table *t, int p, double u, double v, int nderiv, int force_full,
                                const double *control, int ncomp, const double *bez, const double *fc, double *out,
                                int *fast, osdm_patch_ws *ws, osdm_error *err)
{
    const osdm_patch *P = &t->patch[p];
    double x[2];
    const int region = fill_region(t, P, u, v, x);
    if (fast) *fast = 0;
    if (region == 0) return eval_spline(t, p, u, v, nderiv, force_full, control, ncomp, bez, out, fast, ws, err);
    const int rows = nderiv == 0 ? 1 : (nderiv == 1 ? 3 : 6);
    memset(out, 0, sizeof(double) * 6 * (size_t)ncomp);
    if (region == 1) {
        osdm_status s = eval_spline(t, p, u, v, nderiv, force_full, control, ncomp, bez, out, fast, ws, err);
        if (s) return s;
    }
    const osdm_fill_patch *FP = &t->fillpatch[P->fillp];
    const osdm_fill *F = &t->fill[FP->fill];
    const double *C = t->fill_coef + F->coef_off;
    const int *cl = t->fill_cp + F->cp_off;
    const double *ref = control + (size_t)t->cv[P->cv_off] * ncomp;
    double b[6], mono[6 * OSDM_FILL_NMONO];
    osdm_fill_jets(&FP->g, x, P->e, nderiv, b, mono);
    for (int c = 0; c < ncomp; ++c) {
        double J[6] = {ref[c], 0, 0, 0, 0, 0}, f[6] = {0, 0, 0, 0, 0, 0}, o[6];
        for (int q = 0; q < OSDM_FILL_NMONO; ++q) {
            double a;
            if (fc) {
                a = fc[q * ncomp + c];
            } else {
                a = 0;
                for (int l = 0; l < F->ncp; ++l) a += C[q * F->ncp + l] * (control[(size_t)cl[l] * ncomp + c] - ref[c]);
            }
            for (int d = 0; d < rows; ++d) J[d] += a * mono[6 * q + d];
        }
        for (int d = 0; d < rows; ++d) {
            f[d] = out[d * ncomp + c];
            J[d] -= f[d];
        }
        osdm_jet_mul(b, J, nderiv, o);
        for (int d = 0; d < rows; ++d) out[d * ncomp + c] = f[d] + o[d];
    }
    return OSDM_OK;
}
