/* forms.c: holomorphic 1-forms of closed components of genus >= 1: cohomology
 * basis, harmonic projection, Hodge star by the wedge system, selection by
 * uniformity, face images, flips and zeros (DESIGN 4.3; see forms.h). */
#include "forms.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "harmonic.h"
#include "zero_sites.h"

#define FORMS_PI 3.14159265358979323846
#define FORMS_PLACE_KEEP 1.0       /* zero placement: the uniform form stays when its zeros score <= this */
#define FORMS_PLACE_CANDIDATES 32  /* random forms tried otherwise */
#define FORMS_PLACE_SEPARATION 4   /* edges between two zeros of a candidate, at least */
#define FORMS_PLACE_GAIN 0.5       /* a candidate replaces the uniform form when it scores at most this share */

static inline double he_sign(const osdm_mesh *m, int h) { return m->edge_he[m->he_edge[h]] == h ? 1.0 : -1.0; }
/* Value of an edge 1-form along half-edge h. */
static inline double form_at(const osdm_mesh *m, const double *w, int h) { return he_sign(m, h) * w[m->he_edge[h]]; }

int osdm_holomorphic_eligible(const osdm_mesh *m, int c)
{
    return c >= 0 && c < m->ncomp && m->comp[c].boundary_loops == 0 && m->comp[c].genus >= 1;
}

void osdm_holomorphic_free(osdm_holomorphic *h)
{
    if (!h) return;
    if (h->basis)
        for (int i = 0; i < h->ncomp; ++i) free(h->basis[i]);
    if (h->conjugate)
        for (int i = 0; i < h->ncomp; ++i) free(h->conjugate[i]);
    free(h->basis);
    free(h->conjugate);
    free(h->stats);
    free(h->coefficients);
    free(h->omega);
    free(h->vertex_order);
    free(h->face_flipped);
    free(h->sing);
    memset(h, 0, sizeof *h);
}

/* Solves the dense n x n system a x = b (b: n x nrhs row-major, overwritten) by
 * Gaussian elimination with partial pivoting; returns |det a|, 0 when singular. */
static double dense_solve(double *a, double *b, int n, int nrhs)
{
    double det = 1;
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int r = c + 1; r < n; ++r)
            if (fabs(a[r * n + c]) > fabs(a[p * n + c])) p = r;
        if (a[p * n + c] == 0) return 0;
        if (p != c) {
            for (int k = 0; k < n; ++k) { double s = a[c * n + k]; a[c * n + k] = a[p * n + k]; a[p * n + k] = s; }
            for (int k = 0; k < nrhs; ++k) { double s = b[c * nrhs + k]; b[c * nrhs + k] = b[p * nrhs + k]; b[p * nrhs + k] = s; }
        }
        det *= a[c * n + c];
        for (int r = c + 1; r < n; ++r) {
            double f = a[r * n + c] / a[c * n + c];
            if (f == 0) continue;
            for (int k = c; k < n; ++k) a[r * n + k] -= f * a[c * n + k];
            for (int k = 0; k < nrhs; ++k) b[r * nrhs + k] -= f * b[c * nrhs + k];
        }
    }
    for (int c = n - 1; c >= 0; --c)
        for (int k = 0; k < nrhs; ++k) {
            double s = b[c * nrhs + k];
            for (int j = c + 1; j < n; ++j) s -= a[c * n + j] * b[j * nrhs + k];
            b[c * nrhs + k] = s / a[c * n + c];
        }
    return fabs(det);
}

/* Corner geometry of triangle t in its own 2-D frame: q[0] = 0, q[1] = (l0, 0), q[2],
 * from the three edge lengths of the domain metric. */
static void face_frame(const osdm_mesh *m, int t, double q[3][2])
{
    double l0 = osdm_mesh_he_length(m, 3 * t), l1 = osdm_mesh_he_length(m, 3 * t + 1),
           l2 = osdm_mesh_he_length(m, 3 * t + 2);
    double x = (l0 * l0 + l2 * l2 - l1 * l1) / (2 * l0);
    q[0][0] = 0; q[0][1] = 0;
    q[1][0] = l0; q[1][1] = 0;
    q[2][0] = x; q[2][1] = sqrt(fmax(l2 * l2 - x * x, 0));
}

static double angle_between(double ax, double ay, double bx, double by)
{
    return atan2(ax * by - ay * bx, ax * bx + ay * by);
}

/* ---- selection by uniformity ----
 * With m_p(c) = c_i c_j over the pairs p = (i <= j), each face's stretch is
 * s_f(c) = sum_p s_fp m_p, so N(c) = sum_f A_f s_f^2 = m' Q m and D(c) = sum_f A_f s_f
 * = d' m with Q and d summed over the faces once: every evaluation of U is then
 * independent of the mesh size. */
typedef struct select_ctx {
    int n, np;
    int pi[136], pj[136]; /* pairs (i <= j) */
    double *Q;            /* np x np */
    double d[136];
    double area;
} select_ctx;

/* U(c) and optionally its gradient. */
static double uniformity_eval(const select_ctx *x, const double *c, double *grad)
{
    const int n = x->n, np = x->np;
    double mv[136], Qm[136], N = 0, D = 0;
    for (int p = 0; p < np; ++p) mv[p] = c[x->pi[p]] * c[x->pj[p]];
    for (int p = 0; p < np; ++p) {
        double v = 0;
        for (int q = 0; q < np; ++q) v += x->Q[p * np + q] * mv[q];
        Qm[p] = v;
        N += mv[p] * v;
        D += x->d[p] * mv[p];
    }
    if (!(D > 0)) return INFINITY;
    if (grad) {
        double gN[16] = {0}, gD[16] = {0};
        for (int p = 0; p < np; ++p) {
            int i = x->pi[p], j = x->pj[p];
            gN[i] += 2 * Qm[p] * c[j];
            gN[j] += 2 * Qm[p] * c[i];
            gD[i] += x->d[p] * c[j];
            gD[j] += x->d[p] * c[i];
        }
        for (int i = 0; i < n; ++i) grad[i] = x->area * (gN[i] * D - 2 * N * gD[i]) / (D * D * D);
    }
    return x->area * N / (D * D) - 1;
}

static void normalise(double *c, int n)
{
    double s = 0;
    for (int i = 0; i < n; ++i) s += c[i] * c[i];
    s = sqrt(s);
    for (int i = 0; i < n; ++i) c[i] /= s;
}

static double select_uniform(const select_ctx *x, double *best)
{
    const int n = x->n;
    double best_u = INFINITY;
    int nstart = n + n * (n - 1) / 2;
    for (int st = 0; st < nstart; ++st) {
        double c[16] = {0}, g[16], trial[16];
        if (st < n) {
            c[st] = 1;
        } else {
            int k = st - n, i = 0;
            while (k >= n - 1 - i) { k -= n - 1 - i; ++i; }
            c[i] = 1;
            c[i + 1 + k] = 1;
        }
        normalise(c, n);
        double u = uniformity_eval(x, c, g), step = 1;
        for (int it = 0; it < 200 && isfinite(u); ++it) {
            /* Project the gradient onto the sphere's tangent plane. */
            double cg = 0, gn = 0;
            for (int i = 0; i < n; ++i) cg += c[i] * g[i];
            for (int i = 0; i < n; ++i) { g[i] -= cg * c[i]; gn += g[i] * g[i]; }
            if (sqrt(gn) < 1e-12) break;
            int accepted = 0;
            for (int ls = 0; ls < 40; ++ls) {
                for (int i = 0; i < n; ++i) trial[i] = c[i] - step * g[i];
                normalise(trial, n);
                double ut = uniformity_eval(x, trial, NULL);
                if (ut < u - 1e-4 * step * gn) {
                    memcpy(c, trial, sizeof(double) * (size_t)n);
                    u = uniformity_eval(x, c, g);
                    step *= 2;
                    accepted = 1;
                    break;
                }
                step *= 0.5;
            }
            if (!accepted) break;
        }
        if (u < best_u) {
            best_u = u;
            memcpy(best, c, sizeof(double) * (size_t)n);
        }
    }
    return best_u;
}

/* Image edge vectors z[k] of face t under the form. */
static void face_image(const osdm_mesh *m, const double *omega, int t, double z[3][2])
{
    for (int c = 0; c < 3; ++c) {
        int h = 3 * t + c;
        double s = he_sign(m, h);
        z[c][0] = s * omega[2 * m->he_edge[h]];
        z[c][1] = s * omega[2 * m->he_edge[h] + 1];
    }
}

/* The k-th smallest of a[0 .. n) (a is reordered): quickselect, middle pivot. */
static double kth_smallest(double *a, int n, int k)
{
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        const double pivot = a[lo + (hi - lo) / 2];
        int i = lo, j = hi;
        while (i <= j) {
            while (a[i] < pivot) ++i;
            while (a[j] > pivot) --j;
            if (i <= j) {
                const double x = a[i];
                a[i++] = a[j];
                a[j--] = x;
            }
        }
        if (k <= j) hi = j;
        else if (k >= i) lo = i;
        else break;
    }
    return a[k];
}

/* Classifies the face images of one component: a face counts as flipped (a zero of
 * the form inside it) when its image is not clearly positively oriented,
 * det <= 1e-10 (|z0|^2 + |z1|^2 + |z2|^2), or when the form nearly vanishes on it,
 * image size below 1e-6 of the component's median. One rule, used by the zeros, the
 * counts and the atlas, so a nearly degenerate image is never treated as regular. */
static osdm_status classify_faces(const osdm_mesh *m, int comp, osdm_holomorphic *out, osdm_error *err)
{
    int nfc = 0;
    double *size = malloc(sizeof *size * (size_t)m->nf + 1);
    if (!size) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int t = 0; t < m->nf; ++t) {
        if (m->tri_comp[t] != comp) continue;
        double z[3][2];
        face_image(m, out->omega, t, z);
        size[nfc++] = fmax(hypot(z[0][0], z[0][1]), fmax(hypot(z[1][0], z[1][1]), hypot(z[2][0], z[2][1])));
    }
    const double tiny = nfc ? 1e-6 * kth_smallest(size, nfc, nfc / 2) : 0;
    free(size);
    for (int t = 0; t < m->nf; ++t) {
        if (m->tri_comp[t] != comp) continue;
        double z[3][2];
        face_image(m, out->omega, t, z);
        double det = z[0][0] * z[1][1] - z[0][1] * z[1][0];
        double n2 = 0, big = 0;
        for (int c = 0; c < 3; ++c) {
            double l2 = z[c][0] * z[c][0] + z[c][1] * z[c][1];
            n2 += l2;
            big = fmax(big, sqrt(l2));
        }
        out->face_flipped[t] = !(det > 1e-10 * n2) || !(big > tiny);
    }
    return OSDM_OK;
}

/* ---- one component ---- */
/* Steps 5-6 for coefficient vector c: the form on the component's edges (out->omega), its
 * face images classified (classify_faces) and each vertex's zero order, from the winding of
 * its outgoing edge images (interior angles of the images, negative on faces classified as
 * flipped, so a flipped face's angles sum to -pi exactly and the index sum identity of
 * merge_zeros holds). */
static osdm_status apply_form(const osdm_mesh *m, int comp, const double *w, const double *conj, int n, const double *c,
                              osdm_holomorphic *out, osdm_error *err)
{
    const int ne = m->ne;
    for (int e = 0; e < ne; ++e) {
        if (m->tri_comp[osdm_he_face(m->edge_he[e])] != comp) continue;
        double re = 0, im = 0;
        for (int i = 0; i < n; ++i) {
            re += c[i] * w[(size_t)i * ne + e];
            im += c[i] * conj[(size_t)i * ne + e];
        }
        out->omega[2 * e] = re;
        out->omega[2 * e + 1] = im;
    }
    osdm_status st = classify_faces(m, comp, out, err);
    if (st) return st;
    for (int v = 0; v < m->nv; ++v) {
        if (m->vert_comp[v] != comp) continue;
        int h0 = m->vert_he[v], h = h0;
        double total = 0;
        do {
            int hp = osdm_he_prev(h);
            double s1 = he_sign(m, h), s2 = -he_sign(m, hp);
            double ax = s1 * out->omega[2 * m->he_edge[h]], ay = s1 * out->omega[2 * m->he_edge[h] + 1];
            double bx = s2 * out->omega[2 * m->he_edge[hp]], by = s2 * out->omega[2 * m->he_edge[hp] + 1];
            double ang = fabs(angle_between(ax, ay, bx, by));
            total += out->face_flipped[h / 3] ? -ang : ang;
            h = osdm_he_rotate_ccw(m, h);
        } while (h >= 0 && h != h0);
        out->vertex_order[v] = (int)lround(total / (2 * FORMS_PI)) - 1;
    }
    return OSDM_OK;
}

/* Zero sites of the form in out (after apply_form): the vertices of nonzero order and the
 * corners of flipped faces. */
static int is_zero_site(const osdm_mesh *m, const osdm_holomorphic *out, int v)
{
    if (out->vertex_order[v] != 0) return 1;
    const int h0 = m->vert_he[v];
    int h = h0;
    do {
        if (out->face_flipped[h / 3]) return 1;
        h = osdm_he_rotate_ccw(m, h);
    } while (h >= 0 && h != h0);
    return 0;
}

/* 1 if two distinct zeros of the form in out (clusters of adjacent zero sites) lie within
 * `rings` edges of each other: their fills would compete for the same faces. label, dist,
 * queue: nv scratch each. */
static int zeros_too_close(const osdm_mesh *m, int comp, const osdm_holomorphic *out, int rings, int *label, int *dist,
                           int *queue)
{
    int head = 0, tail = 0;
    for (int v = 0; v < m->nv; ++v) {
        label[v] = -1;
        dist[v] = -1;
        if (m->vert_comp[v] == comp && is_zero_site(m, out, v)) {
            label[v] = v;
            dist[v] = 0;
            queue[tail++] = v;
        }
    }
    /* clusters: adjacent sites share the smallest label (a few sweeps; clusters are small) */
    for (int changed = 1; changed;) {
        changed = 0;
        for (int q = 0; q < tail; ++q) {
            const int v = queue[q], h0 = m->vert_he[v];
            int h = h0;
            do {
                const int u = osdm_he_dest(m, h);
                if (dist[u] == 0 && label[u] < label[v]) {
                    label[v] = label[u];
                    changed = 1;
                }
                h = osdm_he_rotate_ccw(m, h);
            } while (h >= 0 && h != h0);
        }
    }
    while (head < tail) {
        const int v = queue[head++], h0 = m->vert_he[v];
        int h = h0;
        do {
            const int u = osdm_he_dest(m, h);
            if (dist[u] < 0) {
                if (dist[v] + 1 <= rings) {
                    dist[u] = dist[v] + 1;
                    label[u] = label[v];
                    queue[tail++] = u;
                }
            } else if (label[u] != label[v] && dist[u] + dist[v] + 1 <= rings) {
                return 1;
            }
            h = osdm_he_rotate_ccw(m, h);
        } while (h >= 0 && h != h0);
    }
    return 0;
}

/* The worst zero_sites score over the zero sites of the form in out. */
static double worst_zero_site(const osdm_mesh *m, int comp, const osdm_holomorphic *out, const double *site)
{
    double worst = 0;
    for (int v = 0; v < m->nv; ++v)
        if (m->vert_comp[v] == comp && is_zero_site(m, out, v)) worst = fmax(worst, site[v]);
    return worst;
}

/* Zero placement (forms.h): coef holds the most uniform form; it is replaced by the candidate
 * whose zeros sit where the mesh bends least when the uniform form's worst zero site scores
 * above FORMS_PLACE_KEEP. */
static osdm_status place_zeros(const osdm_mesh *m, int comp, const double *w, const double *conj, int n,
                               const select_ctx *sx, double *coef, osdm_holomorphic *out, osdm_conformal_stats *cs,
                               osdm_error *err)
{
    double *site = malloc(sizeof(double) * (size_t)(m->nv + 1));
    int *scratch = malloc(sizeof(int) * 3 * (size_t)(m->nv + 1));
    if (!site || !scratch) {
        free(site);
        free(scratch);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    osdm_status st = osdm_zero_site_scores(m, comp, site, err);
    if (!st) st = apply_form(m, comp, w, conj, n, coef, out, err);
    double best = st ? 0 : worst_zero_site(m, comp, out, site);
    cs->zero_site_score = best;
    if (st || best <= FORMS_PLACE_KEEP) goto done;
    const double uniform_score = best;
    double bc[16];
    memcpy(bc, coef, sizeof(double) * (size_t)n);
    uint64_t rng = 0x9E3779B97F4A7C15ull ^ (uint64_t)comp;
    for (int k = 0; k < FORMS_PLACE_CANDIDATES && !st; ++k) {
        double c[16];
        for (int i = 0; i < n; ++i) {
            rng ^= rng << 13; /* xorshift64 */
            rng ^= rng >> 7;
            rng ^= rng << 17;
            c[i] = 2.0 * (double)(rng >> 11) / 9007199254740992.0 - 1.0;
        }
        normalise(c, n);
        if (!isfinite(uniformity_eval(sx, c, NULL))) continue;
        if ((st = apply_form(m, comp, w, conj, n, c, out, err))) break;
        const double score = worst_zero_site(m, comp, out, site);
        if (score < best && !zeros_too_close(m, comp, out, FORMS_PLACE_SEPARATION, scratch, scratch + m->nv,
                                              scratch + 2 * (size_t)m->nv)) {
            best = score;
            memcpy(bc, c, sizeof(double) * (size_t)n);
        }
    }
    if (!st && best <= FORMS_PLACE_GAIN * uniform_score) {
        memcpy(coef, bc, sizeof(double) * (size_t)n);
        const double u = uniformity_eval(sx, coef, NULL);
        cs->uniformity = u > 0 ? sqrt(u) : 0;
        cs->zero_site_score = best;
        cs->zeros_placed = 1;
    }
done:
    free(site);
    free(scratch);
    return st;
}

static osdm_status component_forms(const osdm_mesh *m, const osdm_homology *hb, int comp,
                                   const osdm_holomorphic_options *opt, const double *given,
                                   osdm_holomorphic *out, int slot, osdm_error *err)
{
    const int ne = m->ne, nf = m->nf;
    osdm_conformal_stats *cs = &out->stats[slot];
    const int g = m->comp[comp].genus, n = 2 * g;
    cs->component = comp;
    cs->genus = g;
    if (n > 16) return osdm_fail(err, OSDM_ERR_UNSUPPORTED, "component %d: genus %d above the supported 8", comp, g);

    /* 1. Cohomology basis dual to the generators. */
    double *w = calloc((size_t)n * ne, sizeof *w);
    double *conj = calloc((size_t)n * ne, sizeof *conj);
    if (!w || !conj) { free(w); free(conj); return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory"); }
    out->basis[slot] = w;
    out->conjugate[slot] = conj;
    int gi[16], k = 0;
    for (int l = 0; l < hb->nloops; ++l)
        if (hb->loop_comp[l] == comp) gi[k++] = l;
    if (k != n) return osdm_fail(err, OSDM_ERR_NUMERICAL, "component %d: %d generators for genus %d", comp, k, g);
    for (int j = 0; j < n; ++j)
        for (int q = hb->dual_offset[gi[j]]; q < hb->dual_offset[gi[j] + 1]; ++q)
            w[(size_t)j * ne + hb->dual_edge[q]] += hb->dual_sign[q];

    /* 2.-3. Harmonic projection, wedge and inner products (harmonic.h). */
    osdm_harmonic_result hr;
    osdm_status st = osdm_harmonic_project(m, comp, opt ? opt->laplacian : OSDM_LAPLACIAN_AUTO, w, n, &hr, err);
    if (st) return st;
    cs->laplacian = hr.laplacian;
    cs->negative_weights = hr.negative_weights;
    cs->delaunay_flips = hr.flips;
    cs->coclosed_residual = hr.coclosed_residual;
    double periods[256];
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            double s = 0;
            for (int q = hb->loop_offset[gi[i]]; q < hb->loop_offset[gi[i] + 1]; ++q)
                s += hb->loop_sign[q] * w[(size_t)j * ne + hb->loop_edge[q]];
            periods[i * n + j] = s;
        }
    {
        double tmp[256], rhs[16] = {0};
        memcpy(tmp, periods, sizeof(double) * (size_t)(n * n));
        cs->period_det = dense_solve(tmp, rhs, n, 1);
    }
    /* A x_i = G_i: the conjugate *h_i = sum_k J_ki h_k. */
    double Acopy[256], J[256], J2[256];
    memcpy(Acopy, hr.wedge, sizeof(double) * (size_t)(n * n));
    memcpy(J, hr.inner, sizeof(double) * (size_t)(n * n));
    if (dense_solve(Acopy, J, n, n) == 0) {
        osdm_harmonic_result_free(&hr);
        return osdm_fail(err, OSDM_ERR_NUMERICAL, "component %d: wedge-product matrix is singular", comp);
    }
    cs->star_deviation = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            double s = 0;
            for (int q = 0; q < n; ++q) s += J[i * n + q] * J[q * n + j];
            J2[i * n + j] = s + (i == j);
            if (fabs(J2[i * n + j]) > cs->star_deviation) cs->star_deviation = fabs(J2[i * n + j]);
        }
    osdm_harmonic_result_free(&hr);
    for (int i = 0; i < n; ++i)
        for (int q = 0; q < n; ++q) {
            double x = J[q * n + i];
            if (x == 0) continue;
            for (int e = 0; e < ne; ++e) conj[(size_t)i * ne + e] += x * w[(size_t)q * ne + e];
        }
    /* Closedness of every basis and conjugate form. */
    cs->closed_residual = 0;
    for (int t = 0; t < nf; ++t) {
        if (m->tri_comp[t] != comp) continue;
        for (int i = 0; i < 2 * n; ++i) {
            const double *f = i < n ? w + (size_t)i * ne : conj + (size_t)(i - n) * ne;
            double c = form_at(m, f, 3 * t) + form_at(m, f, 3 * t + 1) + form_at(m, f, 3 * t + 2);
            if (fabs(c) > cs->closed_residual) cs->closed_residual = fabs(c);
        }
    }

    /* 4. Selection: per-face stretch forms S_f = (G^T G + G*^T G*) / 2, folded into Q and d. */
    double *coef = out->coefficients + cs->coef_offset;
    select_ctx sx;
    memset(&sx, 0, sizeof sx);
    sx.n = n;
    for (int i = 0; i < n; ++i)
        for (int j = i; j < n; ++j) {
            sx.pi[sx.np] = i;
            sx.pj[sx.np] = j;
            ++sx.np;
        }
    sx.Q = calloc((size_t)sx.np * sx.np, sizeof *sx.Q);
    if (!sx.Q) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int t = 0; t < nf; ++t) {
        if (m->tri_comp[t] != comp) continue;
        double q[3][2];
        face_frame(m, t, q);
        double gr[16][2], gc[16][2], sf[136];
        for (int i = 0; i < 2 * n; ++i) {
            const double *f = i < n ? w + (size_t)i * ne : conj + (size_t)(i - n) * ne;
            double a01 = form_at(m, f, 3 * t), a02 = -form_at(m, f, 3 * t + 2);
            /* g . q1 = a01, g . q2 = a02 */
            double gx = a01 / q[1][0], gy = (a02 - gx * q[2][0]) / q[2][1];
            double *dst = i < n ? gr[i] : gc[i - n];
            dst[0] = gx;
            dst[1] = gy;
        }
        double A = 0.5 * q[1][0] * q[2][1];
        for (int p = 0; p < sx.np; ++p) {
            int i = sx.pi[p], j = sx.pj[p];
            double S = 0.5 * (gr[i][0] * gr[j][0] + gr[i][1] * gr[j][1] + gc[i][0] * gc[j][0] + gc[i][1] * gc[j][1]);
            sf[p] = (i == j ? 1 : 2) * S;
            sx.d[p] += A * sf[p];
        }
        for (int p = 0; p < sx.np; ++p) {
            double ap = A * sf[p];
            for (int r = p; r < sx.np; ++r) sx.Q[p * sx.np + r] += ap * sf[r];
        }
        sx.area += A;
    }
    for (int p = 0; p < sx.np; ++p)
        for (int r = 0; r < p; ++r) sx.Q[p * sx.np + r] = sx.Q[r * sx.np + p];
    if (given) {
        memcpy(coef, given, sizeof(double) * (size_t)n);
        double u = uniformity_eval(&sx, coef, NULL);
        cs->uniformity = isfinite(u) && u > 0 ? sqrt(u) : (isfinite(u) ? 0 : INFINITY);
    } else {
        double u = select_uniform(&sx, coef);
        cs->uniformity = u > 0 ? sqrt(u) : 0;
        if (m->pos && !(opt && opt->uniform_only) && isfinite(u) &&
            (st = place_zeros(m, comp, w, conj, n, &sx, coef, out, cs, err))) {
            free(sx.Q);
            return st;
        }
    }
    free(sx.Q);
    if (!isfinite(cs->uniformity))
        return osdm_fail(err, OSDM_ERR_NUMERICAL, "component %d: the selected holomorphic form vanishes", comp);

    /* The chosen form, its face images and zeros (steps 5-6 in apply_form). */
    if ((st = apply_form(m, comp, w, conj, n, coef, out, err))) return st;
    double dsum = 0;
    long long dn = 0;
    cs->angle_distortion_max = 0;
    cs->flipped_faces = 0;
    for (int t = 0; t < nf; ++t) {
        if (m->tri_comp[t] != comp) continue;
        double z[3][2], q[3][2];
        for (int c = 0; c < 3; ++c) {
            int h = 3 * t + c;
            double s = he_sign(m, h);
            z[c][0] = s * out->omega[2 * m->he_edge[h]];
            z[c][1] = s * out->omega[2 * m->he_edge[h] + 1];
        }
        if (out->face_flipped[t]) cs->flipped_faces++;
        face_frame(m, t, q);
        for (int c = 0; c < 3; ++c) {
            /* Angle at corner c: from edge c (outgoing) to the reverse of edge c-1 (incoming). */
            int p = (c + 2) % 3;
            double ia = angle_between(z[c][0], z[c][1], -z[p][0], -z[p][1]);
            double ex = q[(c + 1) % 3][0] - q[c][0], ey = q[(c + 1) % 3][1] - q[c][1];
            double fx = q[p][0] - q[c][0], fy = q[p][1] - q[c][1];
            double oa = angle_between(ex, ey, fx, fy);
            double d = fabs(ia - oa);
            dsum += d;
            ++dn;
            if (d > cs->angle_distortion_max) cs->angle_distortion_max = d;
        }
    }
    cs->angle_distortion_mean = dn ? dsum / (double)dn : 0;
    return OSDM_OK;
}

static int uf_root(int *p, int x)
{
    while (p[x] != x) {
        p[x] = p[p[x]];
        x = p[x];
    }
    return x;
}

/* Singular points. A vertex's index is the winding of its outgoing edge images
 * minus one. A flipped face image is a zero inside that face: its signed angles sum
 * to -pi instead of pi, which lowers the vertex index sum by exactly one, so each
 * flipped face counts +1 (then the orders sum to 2g - 2 per component). Vertices of
 * nonzero index and flipped faces (with their corners) that touch are merged into
 * one singular point of the summed order, represented by its vertex where the form
 * is smallest (mean |w(e)| / |e| over the vertex's edges). */
static osdm_status merge_zeros(const osdm_mesh *m, osdm_holomorphic *out, osdm_error *err)
{
    const int nv = m->nv, nn = m->nv + m->nf;
    int *p = malloc(sizeof *p * (size_t)nn), *order = calloc((size_t)nn, sizeof *order);
    int *slot = malloc(sizeof *slot * (size_t)nn);
    double *scale = calloc((size_t)nv, sizeof *scale);
    unsigned char *active = calloc((size_t)nn, 1);
    osdm_status st = OSDM_OK;
    if (!p || !order || !slot || !scale || !active) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int x = 0; x < nn; ++x) p[x] = x;
    for (int v = 0; v < nv; ++v) {
        if (out->vertex_order[v] != 0) active[v] = 1;
        order[v] = out->vertex_order[v];
    }
    for (int t = 0; t < m->nf; ++t) {
        if (!out->face_flipped[t]) continue;
        active[nv + t] = 1;
        order[nv + t] = 1;
        for (int c = 0; c < 3; ++c) {
            int v = m->tri[3 * t + c];
            active[v] = 1;
            p[uf_root(p, v)] = uf_root(p, nv + t);
        }
    }
    for (int e = 0; e < m->ne; ++e) {
        int h = m->edge_he[e], a = osdm_he_origin(m, h), b = osdm_he_dest(m, h);
        double len = osdm_mesh_he_length(m, h);
        double r = hypot(out->omega[2 * e], out->omega[2 * e + 1]) / len;
        scale[a] += r;
        scale[b] += r;
        if (active[a] && active[b]) p[uf_root(p, a)] = uf_root(p, b);
    }
    int cap = 16;
    out->sing = malloc(sizeof *out->sing * (size_t)cap);
    if (!out->sing) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    out->nsing = 0;
    for (int x = 0; x < nn; ++x) slot[x] = -1;
    for (int x = 0; x < nn; ++x) {
        if (!active[x]) continue;
        int r = uf_root(p, x);
        if (slot[r] < 0) {
            if (out->nsing == cap) {
                cap *= 2;
                osdm_singular_point *ns = realloc(out->sing, sizeof *ns * (size_t)cap);
                if (!ns) {
                    st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                    goto done;
                }
                out->sing = ns;
            }
            slot[r] = out->nsing;
            osdm_singular_point sp = {-1, 0, x < nv ? m->vert_comp[x] : m->tri_comp[x - nv]};
            out->sing[out->nsing++] = sp;
        }
        osdm_singular_point *sp = &out->sing[slot[r]];
        sp->order += order[x];
        if (x < nv) {
            /* Vertices are visited in increasing order: ties keep the smaller id. */
            double sx = scale[x], sb = sp->vertex >= 0 ? scale[sp->vertex] : INFINITY;
            int deg = 0, h0 = m->vert_he[x], h = h0;
            do { ++deg; h = osdm_he_rotate_ccw(m, h); } while (h >= 0 && h != h0);
            sx /= deg;
            if (sp->vertex >= 0) {
                int db = 0, g0 = m->vert_he[sp->vertex], g = g0;
                do { ++db; g = osdm_he_rotate_ccw(m, g); } while (g >= 0 && g != g0);
                sb /= db;
            }
            if (sx < sb) sp->vertex = x;
        }
    }
    /* Clusters whose orders cancel are regular points. */
    int k = 0;
    for (int i = 0; i < out->nsing; ++i)
        if (out->sing[i].order != 0) out->sing[k++] = out->sing[i];
    out->nsing = k;
done:
    free(p);
    free(order);
    free(slot);
    free(scale);
    free(active);
    return st;
}

osdm_status osdm_holomorphic_compute(const osdm_mesh *m, const osdm_homology *hb,
                                     const osdm_holomorphic_options *opt, osdm_holomorphic *out,
                                     osdm_error *err)
{
    if (!m || !hb || !out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "NULL argument");
    memset(out, 0, sizeof *out);
    int ncoef = 0;
    for (int c = 0; c < m->ncomp; ++c)
        if (osdm_holomorphic_eligible(m, c)) {
            out->ncomp++;
            ncoef += 2 * m->comp[c].genus;
        }
    if (out->ncomp == 0)
        return osdm_fail(err, OSDM_ERR_TOPOLOGY, "holomorphic atlas needs a closed surface of genus >= 1");
    if (opt && opt->coefficients && opt->num_coefficients != ncoef)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "%d holomorphic coefficients given, %d needed",
                         opt->num_coefficients, ncoef);
    out->ncoef = ncoef;
    out->stats = calloc((size_t)out->ncomp, sizeof *out->stats);
    out->coefficients = calloc((size_t)ncoef, sizeof *out->coefficients);
    out->omega = calloc((size_t)2 * m->ne, sizeof *out->omega);
    out->vertex_order = calloc((size_t)m->nv, sizeof *out->vertex_order);
    out->face_flipped = calloc((size_t)m->nf + 1, 1);
    out->basis = calloc((size_t)out->ncomp, sizeof *out->basis);
    out->conjugate = calloc((size_t)out->ncomp, sizeof *out->conjugate);
    osdm_status st = OSDM_OK;
    if (!out->stats || !out->coefficients || !out->omega || !out->vertex_order || !out->face_flipped || !out->basis ||
        !out->conjugate) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int c = 0, slot = 0, off = 0; c < m->ncomp; ++c) {
        if (!osdm_holomorphic_eligible(m, c)) continue;
        out->stats[slot].coef_offset = off;
        const double *given = opt && opt->coefficients ? opt->coefficients + off : NULL;
        if ((st = component_forms(m, hb, c, opt, given, out, slot, err))) goto done;
        off += 2 * m->comp[c].genus;
        ++slot;
    }
    st = merge_zeros(m, out, err);
done:
    if (st) osdm_holomorphic_free(out);
    return st;
}

osdm_status osdm_holomorphic_uv(const osdm_mesh *m, const osdm_homology *hb, const osdm_holomorphic *h,
                                double scale, double *uv, osdm_error *err)
{
    unsigned char *cut = calloc((size_t)m->ne, 1), *done = calloc((size_t)m->nf, 1);
    int *queue = malloc(sizeof *queue * (size_t)m->nf);
    if (!cut || !done || !queue) {
        free(cut); free(done); free(queue);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    for (int q = 0; q < hb->loop_offset[hb->nloops]; ++q) cut[hb->loop_edge[q]] = 1;
    memset(uv, 0, sizeof *uv * 6 * (size_t)m->nf);
    for (int seed = 0; seed < m->nf; ++seed) {
        if (done[seed] || !osdm_holomorphic_eligible(m, m->tri_comp[seed])) continue;
        int head = 0, tail = 0;
        double *u = uv + 6 * seed;
        for (int c = 0; c < 2; ++c) {
            int hh = 3 * seed + c;
            double s = he_sign(m, hh);
            u[2 * (c + 1)] = u[2 * c] + s * h->omega[2 * m->he_edge[hh]];
            u[2 * (c + 1) + 1] = u[2 * c + 1] + s * h->omega[2 * m->he_edge[hh] + 1];
        }
        done[seed] = 1;
        queue[tail++] = seed;
        while (head < tail) {
            int t = queue[head++];
            for (int c = 0; c < 3; ++c) {
                int hh = 3 * t + c, g = m->twin[hh];
                if (g < 0 || cut[m->he_edge[hh]]) continue;
                int t2 = osdm_he_face(g);
                if (done[t2]) continue;
                /* g runs dest(hh) -> origin(hh); copy the shared corners, integrate to the third. */
                int cg = g % 3, cn = (cg + 1) % 3, c3 = (cg + 2) % 3;
                double *a = uv + 6 * t, *b = uv + 6 * t2;
                int c_next = (c + 1) % 3;
                b[2 * cg] = a[2 * c_next];
                b[2 * cg + 1] = a[2 * c_next + 1];
                b[2 * cn] = a[2 * c];
                b[2 * cn + 1] = a[2 * c + 1];
                int hn = 3 * t2 + cn;
                double s = he_sign(m, hn);
                b[2 * c3] = b[2 * cn] + s * h->omega[2 * m->he_edge[hn]];
                b[2 * c3 + 1] = b[2 * cn + 1] + s * h->omega[2 * m->he_edge[hn] + 1];
                done[t2] = 1;
                queue[tail++] = t2;
            }
        }
    }
    for (int i = 0; i < 6 * m->nf; ++i) uv[i] *= scale;
    free(cut);
    free(done);
    free(queue);
    return OSDM_OK;
}
