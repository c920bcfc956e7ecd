/* knots.c: knot clouds per vertex and their validity (see knots.h). */
#include "knots.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dms.h"
#include "error.h"

#ifdef _OPENMP
#include <omp.h>
#endif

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
        k->offset[2 * ((size_t)v * n + j - 1)] = k->rho[v] * cos(th);
        k->offset[2 * ((size_t)v * n + j - 1) + 1] = k->rho[v] * sin(th);
    }
}

/* The triples (i < j < l) of a face's 3 (n + 1) knots (slot q = index / (n + 1), knot
 * j = index % (n + 1)) with at least one knot t_{v,j>0} of the cloud in slot `own`, in
 * increasing lexicographic order: the triangles whose shape the rotation of that cloud
 * changes. Writes 3 indices per triple to out (room for C(3 (n + 1), 3)), returns the count. */
static int touching_triples(int n, int own, unsigned char *out)
{
    const int nk = 3 * (n + 1);
    int cnt = 0;
    for (int i = 0; i < nk; ++i)
        for (int j = i + 1; j < nk; ++j)
            for (int l = j + 1; l < nk; ++l) {
                int touches = 0;
                const int idx[3] = {i, j, l};
                for (int q = 0; q < 3; ++q)
                    if (idx[q] / (n + 1) == own && idx[q] % (n + 1) != 0) touches = 1;
                if (!touches) continue;
                out[3 * cnt] = (unsigned char)i;
                out[3 * cnt + 1] = (unsigned char)j;
                out[3 * cnt + 2] = (unsigned char)l;
                ++cnt;
            }
    return cnt;
}

/* The larger number (maxsd: the second one if either is NaN; the squared lengths it
 * compares are not NaN for finite knots). */
static inline double max_num(double x, double y) { return x > y ? x : y; }

/* Height (twice the area over the longest side) of knot triangle `tri` when it is below
 * *best: updates *best and *best2 and returns 1; else returns 0. The square root is
 * skipped when the height is clearly not below *best (best2 = best^2 (1 + 1e-14), far
 * beyond the rounding of either way of comparing), which gives the same minimum. */
static inline int lower_height(const double *kn, const unsigned char *tri, double *best, double *best2)
{
    const double *p = kn + 2 * tri[0], *q = kn + 2 * tri[1], *r = kn + 2 * tri[2];
    double ax = q[0] - p[0], ay = q[1] - p[1], bx = r[0] - p[0], by = r[1] - p[1];
    double cx = r[0] - q[0], cy = r[1] - q[1];
    double a2 = fabs(ax * by - ay * bx);
    double l2 = max_num(ax * ax + ay * ay, max_num(bx * bx + by * by, cx * cx + cy * cy));
    double a2sq = a2 * a2;
    if (l2 > 0 && a2sq < INFINITY && a2sq > *best2 * l2) return 0;
    double lmax = sqrt(l2);
    double h = lmax > 0 ? a2 / lmax : 0;
    if (!(h < *best)) return 0;
    *best = h;
    *best2 = h * h * (1 + 1e-14);
    return 1;
}

/* set_cloud with the (cos, sin) of its angles given. */
static void set_cloud_cs(osdm_knots *k, int v, const double *cs)
{
    const int n = k->degree;
    for (int j = 1; j <= n; ++j) {
        k->offset[2 * ((size_t)v * n + j - 1)] = k->rho[v] * cs[2 * (j - 1)];
        k->offset[2 * ((size_t)v * n + j - 1) + 1] = k->rho[v] * cs[2 * (j - 1) + 1];
    }
}

/* Smallest height of the triangles formed by three knots of a face's clouds, at
 * least one of them a knot t_{v,j>0} of the cloud in slot `own` (the triples of
 * touching_triples), relative to rho of that cloud. Thin knot triangles make thin
 * polynomial pieces and large derivatives, so the clouds' rotations maximise this.
 * The triples are tried from *hint on (the thinnest one last time: the minimum then
 * comes early and the square roots of the others are skipped); *hint gets the
 * thinnest one. Returns early, with a value below cutoff (or equal to it when
 * `or_equal`), once the answer is known to be so (the rotation then cannot win). */
static double face_thinness(const double *kn, const unsigned char *tri, int ntri, double rho, double cutoff,
                            int or_equal, int *hint)
{
    double best = INFINITY, best2 = INFINITY;
    const int h0 = *hint < ntri ? *hint : 0;
    for (int c = 0, t = h0; c < ntri; ++c, t = t + 1 == ntri ? 0 : t + 1) {
        if (!lower_height(kn, tri + 3 * t, &best, &best2)) continue;
        *hint = t;
        double sc = best / rho;
        if (sc < cutoff || (or_equal && sc == cutoff)) return sc;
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
        const double *o = k->offset + 2 * ((size_t)v * n + j - 1);
        double local[2] = {p[0] + c * o[0] - s * o[1], p[1] + s * o[0] + c * o[1]};
        osdm_rigid2_apply(to_target, local, q);
        out[2 * j] = q[0];
        out[2 * j + 1] = q[1];
    }
}

/* ------------------------------------------------------------------ rotations
 *
 * Two greedy sweeps over the vertices in index order (Gauss-Seidel): each cloud takes
 * the first of 16 rotations in [0, 2 pi / slots) that maximises the thinnest knot
 * triangle over the faces of its star, given the clouds of its neighbours as they
 * are at that moment. Vertex v's choice reads the clouds of the vertices sharing a
 * face with it (symmetric: the mesh is manifold, so the walk below covers every
 * star) and writes only its own. So the sweeps are run as a wavefront: task (s, v)
 * (sweep s of vertex v) comes after (s, u) for the neighbours u < v, after (s - 1, u)
 * for the neighbours u > v and after (s - 1, v); tasks of one level share no
 * neighbour and run in parallel. Each task sees exactly the clouds the sequential
 * sweep would see and makes the same choice from the same floating-point scores (see
 * choose_rotation), so the clouds are bit-identical to the sequential sweeps for any
 * number of threads (test_knots checks both against a plain implementation). */

#define KNOTS_CANDIDATES 16
#define KNOTS_PARALLEL_LEVEL 16 /* levels with fewer tasks run on one thread */

typedef struct cloud_ctx {
    const osdm_mesh *m;
    const osdm_atlas *a;
    osdm_knots *k;
    const unsigned char *tri[3]; /* touching_triples per slot */
    int ntri[3];
    unsigned char *choice;       /* nv: the candidate each vertex took last (first tried next sweep) */
    const double *cs;            /* (cos, sin) of knot j of candidate c at cs[2 (c n + j - 1)], as set_cloud */
} cloud_ctx;

typedef struct cloud_scratch {
    int *star;  /* the star's half-edges, in the order they are scored */
    int *hint;  /* per star face: its thinnest triple last time */
    double *kn; /* 6 (n + 1) per star face: the three clouds in that face's frame */
} cloud_scratch;

static int cloud_active(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k, int v)
{
    int h0 = m->vert_he[v];
    return h0 >= 0 && a->in_domain[h0 / 3] && k->rho[v] > 0;
}

/* Sweep step of one vertex: the first (lowest-index) of the candidate rotations with
 * the largest score, the score being the smallest face_thinness over the star's faces.
 * The result does not depend on the order in which candidates, faces and triples are
 * tried, which is chosen for speed: the other two clouds of each star face do not
 * change while v is chosen, so they are laid out once; the candidate v took in the
 * previous sweep is tried first (usually the best again); a face that rules out a
 * candidate moves to the front; a candidate is dropped as soon as its score cannot
 * beat the best so far. */
static void choose_rotation(const cloud_ctx *c, int v, int sweep, cloud_scratch *w)
{
    const osdm_mesh *m = c->m;
    const osdm_atlas *a = c->a;
    osdm_knots *k = c->k;
    const int n = k->degree, stride = 6 * (n + 1);
    const osdm_rigid2 id = osdm_rigid2_identity();
    int ns = 0, h0 = m->vert_he[v], h = h0;
    do {
        w->star[ns] = h;
        w->hint[ns] = 0;
        for (int q = 0; q < 3; ++q)
            if (q != h % 3)
                osdm_knots_of_vertex(m, a, k, 3 * (h / 3) + q, &id, w->kn + (size_t)stride * ns + 2 * (n + 1) * q);
        ++ns;
        h = osdm_he_rotate_ccw(m, h);
    } while (h >= 0 && h != h0);
    /* first try: v's choice in the previous sweep, else that of a neighbour chosen already */
    int first = 0;
    if (sweep > 0) {
        first = c->choice[v];
    } else {
        for (int f = 0; f < ns && !first; ++f)
            for (int q = 1; q < 3; ++q) {
                int u = m->tri[3 * (w->star[f] / 3) + (w->star[f] % 3 + q) % 3];
                if (u < v && cloud_active(m, a, k, u)) {
                    first = c->choice[u];
                    break;
                }
            }
    }
    double best_score = -1;
    int best_cand = -1;
    for (int i = 0; i < KNOTS_CANDIDATES; ++i) {
        const int cand = (first + i) % KNOTS_CANDIDATES;
        /* wins with a larger score, or an equal one and a lower index */
        const int or_equal = best_cand >= 0 && cand > best_cand;
        set_cloud_cs(k, v, c->cs + 2 * (size_t)cand * n);
        double score = INFINITY;
        int lost = 0;
        for (int f = 0; f < ns; ++f) {
            const int hh = w->star[f], own = hh % 3;
            double *kn = w->kn + (size_t)stride * f;
            osdm_knots_of_vertex(m, a, k, hh, &id, kn + 2 * (n + 1) * own);
            double sc = face_thinness(kn, c->tri[own], c->ntri[own], k->rho[v], best_score, or_equal, &w->hint[f]);
            if (sc < score) score = sc;
            if (score < best_score || (or_equal && score == best_score)) {
                lost = 1;
                if (f > 0) { /* this face first from now on */
                    int hs = w->star[f], ht = w->hint[f];
                    double tmp[6 * (OSDM_DMS_MAX_DEGREE + 1)];
                    memcpy(tmp, kn, sizeof(double) * (size_t)stride);
                    memmove(w->star + 1, w->star, sizeof(int) * (size_t)f);
                    memmove(w->hint + 1, w->hint, sizeof(int) * (size_t)f);
                    memmove(w->kn + stride, w->kn, sizeof(double) * (size_t)stride * (size_t)f);
                    w->star[0] = hs;
                    w->hint[0] = ht;
                    memcpy(w->kn, tmp, sizeof(double) * (size_t)stride);
                }
                break;
            }
        }
        if (!lost && (score > best_score || (score == best_score && cand < best_cand))) {
            best_score = score;
            best_cand = cand;
        }
    }
    if (best_cand < 0) best_cand = 0; /* no score above -1 (NaN knots): the first rotation */
    c->choice[v] = (unsigned char)best_cand;
    set_cloud_cs(k, v, c->cs + 2 * (size_t)best_cand * n);
}

static osdm_status spread_clouds(const osdm_mesh *m, const osdm_atlas *a, osdm_knots *k, int threads,
                                 osdm_error *err)
{
    const int n = k->degree, nv = m->nv, nk = 3 * (n + 1);
    const size_t ntrip = (size_t)nk * (nk - 1) * (nk - 2) / 6;
    cloud_ctx c = {m, a, k, {NULL, NULL, NULL}, {0, 0, 0}, NULL, NULL};
    double cs[2 * KNOTS_CANDIDATES * OSDM_DMS_MAX_DEGREE];
    unsigned char *trip = malloc(3 * 3 * ntrip);
    int *level = malloc(sizeof(int) * 2 * (size_t)(nv > 0 ? nv : 1));
    int *order = malloc(sizeof(int) * 2 * (size_t)(nv > 0 ? nv : 1));
    int *start = NULL;
    cloud_scratch *ws = NULL;
    int nt = 1, maxstar = 1, nlevels = 0;
    osdm_status st = OSDM_OK;
    c.choice = calloc((size_t)(nv > 0 ? nv : 1), 1);
    if (!trip || !level || !order || !c.choice) goto oom;
    {
        const int slots = n % 2 ? n : n + 1;
        for (int cand = 0; cand < KNOTS_CANDIDATES; ++cand) {
            double phi = 2 * KNOTS_PI * cand / (KNOTS_CANDIDATES * slots);
            for (int j = 1; j <= n; ++j) {
                double th = phi + 2 * KNOTS_PI * (j - 1) / slots; /* as set_cloud */
                cs[2 * (cand * n + j - 1)] = cos(th);
                cs[2 * (cand * n + j - 1) + 1] = sin(th);
            }
        }
        c.cs = cs;
    }
    for (int q = 0; q < 3; ++q) {
        c.tri[q] = trip + 3 * ntrip * q;
        c.ntri[q] = touching_triples(n, q, trip + 3 * ntrip * q);
    }
    /* levels of the tasks (s, v) at level[s nv + v]; -1: the vertex keeps its cloud */
    for (int s = 0; s < 2; ++s)
        for (int v = 0; v < nv; ++v) {
            int *lv = level + (size_t)s * nv;
            if (!cloud_active(m, a, k, v)) {
                lv[v] = -1;
                continue;
            }
            int L = s ? level[v] + 1 : 0, h0 = m->vert_he[v], h = h0, ns = 0;
            do {
                for (int q = 1; q < 3; ++q) {
                    int u = m->tri[3 * (h / 3) + (h % 3 + q) % 3];
                    int lu = u < v ? lv[u] : (s ? level[u] : -1);
                    if (lu >= 0 && lu + 1 > L) L = lu + 1;
                }
                ++ns;
                h = osdm_he_rotate_ccw(m, h);
            } while (h >= 0 && h != h0);
            lv[v] = L;
            if (L + 1 > nlevels) nlevels = L + 1;
            if (ns > maxstar) maxstar = ns;
        }
    /* tasks by level (counting sort: within a level in sweep then vertex order) */
    start = calloc((size_t)nlevels + 1, sizeof *start);
    if (!start) goto oom;
    for (int i = 0; i < 2 * nv; ++i)
        if (level[i] >= 0) start[level[i] + 1]++;
    for (int l = 0; l < nlevels; ++l) start[l + 1] += start[l];
    {
        int *fill = malloc(sizeof(int) * (size_t)(nlevels > 0 ? nlevels : 1));
        if (!fill) goto oom;
        memcpy(fill, start, sizeof(int) * (size_t)nlevels);
        for (int i = 0; i < 2 * nv; ++i)
            if (level[i] >= 0) order[fill[level[i]]++] = i;
        free(fill);
    }
#ifdef _OPENMP
    nt = threads > 0 ? threads : omp_get_max_threads();
    if (nt < 1) nt = 1;
#else
    (void)threads;
#endif
    ws = calloc((size_t)nt, sizeof *ws);
    if (!ws) goto oom;
    for (int i = 0; i < nt; ++i) {
        ws[i].star = malloc(sizeof(int) * (size_t)maxstar);
        ws[i].hint = malloc(sizeof(int) * (size_t)maxstar);
        ws[i].kn = malloc(sizeof(double) * 6 * (size_t)(n + 1) * (size_t)maxstar);
        if (!ws[i].star || !ws[i].hint || !ws[i].kn) goto oom;
    }
    if (nt == 1) {
        for (int i = 0; i < start[nlevels]; ++i) choose_rotation(&c, order[i] % nv, order[i] / nv, &ws[0]);
    } else {
#ifdef _OPENMP
#pragma omp parallel num_threads(nt)
#endif
        {
#ifdef _OPENMP
            cloud_scratch *w = &ws[omp_get_thread_num()];
#else
            cloud_scratch *w = &ws[0];
#endif
            /* wide levels shared out; a run of narrow ones (a chain of neighbours in
             * index order) by one thread, without a barrier per level */
            for (int l = 0; l < nlevels;) {
                if (start[l + 1] - start[l] >= KNOTS_PARALLEL_LEVEL) {
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 4)
#endif
                    for (int i = start[l]; i < start[l + 1]; ++i) choose_rotation(&c, order[i] % nv, order[i] / nv, w);
                    ++l;
                } else {
                    int l2 = l;
                    while (l2 < nlevels && start[l2 + 1] - start[l2] < KNOTS_PARALLEL_LEVEL) ++l2;
#ifdef _OPENMP
#pragma omp single
#endif
                    for (int i = start[l]; i < start[l2]; ++i) choose_rotation(&c, order[i] % nv, order[i] / nv, w);
                    l = l2;
                }
            }
        }
    }
    k->sweep_levels = nlevels;
    goto done;
oom:
    st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "knots: out of memory");
done:
    if (ws)
        for (int i = 0; i < nt; ++i) {
            free(ws[i].star);
            free(ws[i].hint);
            free(ws[i].kn);
        }
    free(ws);
    free(start);
    free(order);
    free(level);
    free(trip);
    free(c.choice);
    return st;
}

osdm_status osdm_knots_create(const osdm_mesh *m, const osdm_atlas *a, int degree, double fraction,
                              const double *vertex_fraction, osdm_knots *out, osdm_error *err)
{
    return osdm_knots_create_threads(m, a, degree, fraction, vertex_fraction, 0, out, err);
}

osdm_status osdm_knots_create_threads(const osdm_mesh *m, const osdm_atlas *a, int degree, double fraction,
                                      const double *vertex_fraction, int threads, osdm_knots *out, osdm_error *err)
{
    memset(out, 0, sizeof *out);
    if (degree < 1 || degree > OSDM_DMS_MAX_DEGREE)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "degree %d outside [1, %d]", degree, OSDM_DMS_MAX_DEGREE);
    if (!(fraction > 0)) fraction = OSDM_KNOTS_DEFAULT_FRACTION;
    if (!(fraction < 0.5)) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "knot radius fraction %g not below 0.5", fraction);
    if (vertex_fraction)
        for (int v = 0; v < m->nv; ++v)
            if (!(vertex_fraction[v] < 0.5)) /* NaN too; <= 0 means no override */
                return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "knot radius fraction %g of vertex %d not below 0.5",
                                 vertex_fraction[v], v);
    const int n = degree;
    out->degree = n;
    out->nv = m->nv;
    const size_t nvz = m->nv > 0 ? (size_t)m->nv : 1, nfz = m->nf > 0 ? (size_t)m->nf : 1;
    out->rho = calloc(nvz, sizeof *out->rho);
    out->offset = calloc(2 * (size_t)n * nvz, sizeof *out->offset);
    out->rot = calloc(6 * nfz, sizeof *out->rot);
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
        osdm_status st = spread_clouds(m, a, out, threads, err);
        if (st) {
            osdm_knots_free(out);
            return st;
        }
    }
    osdm_status st = osdm_knots_validate(m, a, out, err);
    if (st) osdm_knots_free(out);
    return st;
}

osdm_status osdm_knots_validate(const osdm_mesh *m, const osdm_atlas *a, osdm_knots *out, osdm_error *err)
{
    const int n = out->degree;
    out->violations = 0;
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
        if (st) return st;
        out->violations += rep.nviolations;
        if (rep.min_margin < out->min_margin) {
            out->min_margin = rep.min_margin;
            out->min_face = t;
        }
    }
    return OSDM_OK;
}
