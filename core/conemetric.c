/* conemetric.c: flat cone metrics by discrete conformal equivalence (Newton on
 * the Springborn-Schroeder-Pinkall energy with the Bobenko-Pinkall-Springborn
 * extension to degenerate triangles), the Lobachevsky function, the placement
 * of the single cone of a genus >= 2 surface, the star refinement that makes
 * room for it, and the cone-metric atlas (osdm_atlas_from_cone_metric). See
 * conemetric.h for the contract. */
#include "conemetric.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "error.h"
#include "solver.h"

#define CM_PI 3.14159265358979323846
#define CM_MAX_HALVINGS 60
#define CM_ARMIJO 1e-4
#define CM_DEGEN_COT 0.1 /* Hessian weight stand-in of a degenerate triangle's edges */
#define CM_MAX_STEP 2.0  /* largest change of any u_i in one Newton step */
#define CM_NOISE 1e4      /* energy decreases below CM_NOISE ulps of sum |E_t| are judged by the gradient */
#define CM_MAX_U 30.0    /* |u_i - u_initial_i| beyond this (lengths scaled by e^30): diverging */

static double now_s(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- Lobachevsky function --------------------------------------------------- */

/* c_n = zeta(2n) / (n (2n + 1)): Lob(a) = a (1 - log(2a) + sum_n c_n (a / pi)^(2n)) on
 * (0, pi/2] (from Clausen's Cl2(x) = x - x log x + sum_n zeta(2n) x^(2n+1) / (n (2n+1) (2 pi)^(2n)),
 * Lob(a) = Cl2(2a) / 2); with a / pi <= 1/2 the 24th term is below 3e-18. */
static const double lob_coef[24] = {
    0.5483113556160755,    0.10823232337111383,   0.0484449077135452,    0.02789103767216512,
    0.01819990136596033,   0.012823667776324462,  0.009524392839381512,  0.007353053546025064,
    0.005847975539726696,  0.004761909304581114,  0.00395257011245258,   0.0033333335320272967,
    0.002849002891457421,  0.002463054196367818,  0.0021505376364114566, 0.001893939394380362,
    0.0016806722690053911, 0.0015015015015233512, 0.0013495276653220486, 0.0012195121951230604,
    0.0011074197120711266, 0.0010101010101010676, 0.0009250693802035284, 0.0008503401360544248};

double osdm_lobachevsky(double a)
{
    if (!isfinite(a)) return NAN;
    /* pi-periodic and odd: reduce to [0, pi/2]. */
    double r = a - CM_PI * floor(a / CM_PI); /* [0, pi) */
    double sign = 1;
    if (r > 0.5 * CM_PI) {
        r = CM_PI - r;
        sign = -1;
    }
    if (r <= 0) return 0;
    double z = (r / CM_PI) * (r / CM_PI), s = 0;
    for (int n = 23; n >= 0; --n) s = (s + lob_coef[n]) * z;
    return sign * r * (1 - log(2 * r) + s);
}

/* ---- one triangle ------------------------------------------------------------ */

/* Face terms at log lengths x[k] of edge k (corner k to corner k+1, opposite corner k+2):
 * ang[k] = the angle at corner k, cot[k] = the cotangent of the angle opposite edge k
 * (0 for a degenerate triangle), *F = 2 f(x) - pi sum x, *Fabs a bound on the magnitude
 * of its terms (for roundoff). Returns 1 for a degenerate triangle (angles 0, 0, pi). */
static int face_terms(const double x[3], double ang[3], double cot[3], double *F, double *Fabs)
{
    double xm = fmax(x[0], fmax(x[1], x[2]));
    double l[3] = {exp(x[0] - xm), exp(x[1] - xm), exp(x[2] - xm)};
    /* s[k] = (sum of the other two) - l[k]: positive for a strict triangle. */
    double s[3] = {l[1] + l[2] - l[0], l[2] + l[0] - l[1], l[0] + l[1] - l[2]};
    double P = l[0] + l[1] + l[2];
    double sx = x[0] + x[1] + x[2];
    if (!(s[0] > 0 && s[1] > 0 && s[2] > 0)) {
        int k = x[0] >= x[1] ? (x[0] >= x[2] ? 0 : 2) : (x[1] >= x[2] ? 1 : 2);
        /* angle opposite edge k (at corner k+2) is pi */
        for (int j = 0; j < 3; ++j) {
            ang[j] = 0;
            cot[j] = 0;
        }
        ang[(k + 2) % 3] = CM_PI;
        *F = 2 * CM_PI * x[k] - CM_PI * sx;
        *Fabs = 2 * CM_PI * fabs(x[k]) + CM_PI * (fabs(x[0]) + fabs(x[1]) + fabs(x[2]));
        return 1;
    }
    double f = 0, fa = 0;
    double area4 = sqrt(P * s[0] * s[1] * s[2]); /* 4 area */
    for (int k = 0; k < 3; ++k) {
        /* angle opposite edge k: tan(alpha / 2) = sqrt(s[k+1] s[k+2] / (P s[k])) */
        int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        double alpha = 2 * atan2(sqrt(s[k1] * s[k2]), sqrt(P * s[k]));
        ang[k2] = alpha;
        cot[k] = (l[k1] * l[k1] + l[k2] * l[k2] - l[k] * l[k]) / area4;
        double lob = osdm_lobachevsky(alpha);
        f += alpha * x[k] + lob;
        fa += fabs(alpha * x[k]) + fabs(lob);
    }
    *F = 2 * f - CM_PI * sx;
    *Fabs = 2 * fa + CM_PI * (fabs(x[0]) + fabs(x[1]) + fabs(x[2]));
    return 0;
}

/* ---- the problem ------------------------------------------------------------- */

typedef struct cm_problem {
    const osdm_mesh *m;
    const double *target;    /* nv or NULL */
    const unsigned char *dom;/* nf or NULL */
    double *x0;              /* ne: log l0 */
    double degen_cot;        /* cotangent stored for the edges of a degenerate triangle (see newton_direction) */
} cm_problem;

static int in_dom(const cm_problem *P, int t) { return !P->dom || P->dom[t]; }

/* Energy, angle sums (nv), per-half-edge cotangents (3 nf, may be NULL) at u. */
static void evaluate(const cm_problem *P, const double *u, double *E, double *Eabs, double *angle_sum, double *cot,
                     int *ndegen, int *first_degen)
{
    const osdm_mesh *m = P->m;
    double e = 0, ea = 0;
    int nd = 0, fd = -1;
    memset(angle_sum, 0, (size_t)m->nv * sizeof *angle_sum);
    for (int t = 0; t < m->nf; ++t) {
        if (!in_dom(P, t)) {
            if (cot) cot[3 * t] = cot[3 * t + 1] = cot[3 * t + 2] = 0;
            continue;
        }
        const int *c = m->tri + 3 * t;
        double x[3], ang[3], ct[3], F, Fa;
        for (int k = 0; k < 3; ++k) x[k] = P->x0[m->he_edge[3 * t + k]] + 0.5 * (u[c[k]] + u[c[(k + 1) % 3]]);
        if (face_terms(x, ang, ct, &F, &Fa)) {
            if (fd < 0) fd = t;
            ++nd;
            ct[0] = ct[1] = ct[2] = P->degen_cot;
        }
        e += F;
        ea += Fa;
        for (int k = 0; k < 3; ++k) {
            angle_sum[c[k]] += ang[k];
            if (cot) cot[3 * t + k] = ct[k];
        }
    }
    if (P->target)
        for (int v = 0; v < m->nv; ++v)
            if (isfinite(P->target[v])) {
                e += P->target[v] * u[v];
                ea += fabs(P->target[v] * u[v]);
            }
    *E = e;
    if (Eabs) *Eabs = ea;
    if (ndegen) *ndegen = nd;
    if (first_degen) *first_degen = fd;
}

static osdm_status log_lengths(const osdm_mesh *m, const double *length0, double **x0, osdm_error *err)
{
    *x0 = malloc((size_t)(m->ne > 0 ? m->ne : 1) * sizeof **x0);
    if (!*x0) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int e = 0; e < m->ne; ++e) {
        double l = length0 ? length0[e] : osdm_mesh_he_length(m, m->edge_he[e]);
        if (!(l > 0) || !isfinite(l)) {
            free(*x0);
            *x0 = NULL;
            return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "flat metric: edge %d has length %g", e, l);
        }
        (*x0)[e] = log(l);
    }
    return OSDM_OK;
}

osdm_status osdm_conemetric_energy(const osdm_mesh *m, const double *length0, const unsigned char *in_domain,
                                   const double *target, const double *u, double *energy, double *gradient,
                                   const double *x, double *hx, int *degenerate, osdm_error *err)
{
    if (!m || !u || !energy) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "flat metric: missing argument");
    cm_problem P = {m, target, in_domain, NULL, 0};
    osdm_status st = log_lengths(m, length0, &P.x0, err);
    if (st) return st;
    double *as = malloc((size_t)(m->nv + 1) * sizeof *as), *cot = malloc((size_t)(3 * m->nf + 1) * sizeof *cot);
    if (!as || !cot) {
        free(as);
        free(cot);
        free(P.x0);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    evaluate(&P, u, energy, NULL, as, cot, degenerate, NULL);
    if (gradient) {
        unsigned char *used = calloc((size_t)m->nv + 1, 1);
        if (!used) {
            free(as);
            free(cot);
            free(P.x0);
            return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        }
        for (int t = 0; t < m->nf; ++t)
            if (in_dom(&P, t))
                for (int k = 0; k < 3; ++k) used[m->tri[3 * t + k]] = 1;
        for (int v = 0; v < m->nv; ++v) {
            double th = target && isfinite(target[v]) ? target[v] : 0;
            gradient[v] = used[v] ? th - as[v] : 0;
        }
        free(used);
    }
    if (x && hx) {
        memset(hx, 0, (size_t)m->nv * sizeof *hx);
        for (int h = 0; h < 3 * m->nf; ++h) {
            int i = m->tri[h], j = m->tri[osdm_he_next(h)];
            double w = 0.5 * cot[h];
            hx[i] += w * (x[i] - x[j]);
            hx[j] += w * (x[j] - x[i]);
        }
    }
    free(as);
    free(cot);
    free(P.x0);
    return OSDM_OK;
}

/* ---- Newton -------------------------------------------------------------------- */

void osdm_conemetric_options_default(osdm_conemetric_options *opt)
{
    if (!opt) return;
    memset(opt, 0, sizeof *opt);
    opt->tolerance = 1e-10;
    opt->max_iterations = 200;
}

void osdm_conemetric_result_free(osdm_conemetric_result *r)
{
    if (!r) return;
    free(r->u);
    free(r->length);
    free(r->angle_sum);
    r->u = r->length = r->angle_sum = NULL;
}

static int uf_find(int *p, int a)
{
    while (p[a] != a) {
        p[a] = p[p[a]];
        a = p[a];
    }
    return a;
}

/* Scratch of one solve; everything freed by work_free. */
typedef struct cm_work {
    cm_problem P;
    double *target;      /* nv: the effective targets (NaN = fixed or pinned) */
    double *pin_target;  /* nv: the target of a pinned vertex (NaN elsewhere), for the residual */
    int *cflag;          /* nv, by component root: 1 has a fixed vertex, 2 pinned */
    unsigned char *used; /* nv: in some domain face */
    unsigned char *bnd;  /* nv: on the domain's boundary */
    int *comp;           /* nv: domain component (union-find root), -1 unused */
    int *red;            /* nv: reduced index of a free vertex, -1 otherwise */
    int *vert;           /* n: vertex of each reduced index */
    double *u, *u_new, *as, *as_new, *cot;
    double *g, *d;       /* n */
    double *diag;        /* n */
    int *row, *col;
    double *val;
} cm_work;

static void work_free(cm_work *w)
{
    free(w->P.x0);
    free(w->target);
    free(w->pin_target);
    free(w->cflag);
    free(w->used);
    free(w->bnd);
    free(w->comp);
    free(w->red);
    free(w->vert);
    free(w->u);
    free(w->u_new);
    free(w->as);
    free(w->as_new);
    free(w->cot);
    free(w->g);
    free(w->d);
    free(w->diag);
    free(w->row);
    free(w->col);
    free(w->val);
}

/* Max |angle sum - target| over free vertices (and pinned ones, with their own targets). */
static double residual_of(const cm_work *w, int nv, int n, const double *as, int with_pinned, int *where)
{
    double r = 0;
    int at = -1;
    for (int i = 0; i < n; ++i) {
        int v = w->vert[i];
        double e = fabs(as[v] - w->target[v]);
        if (e > r || at < 0) {
            r = e;
            at = v;
        }
    }
    if (with_pinned)
        for (int v = 0; v < nv; ++v) {
            if (isnan(w->pin_target[v])) continue;
            double e = fabs(as[v] - w->pin_target[v]);
            if (e > r || at < 0) {
                r = e;
                at = v;
            }
        }
    if (where) *where = at;
    return r;
}

/* Factorises the reduced Hessian (from w->cot), shifting its diagonal when refused. */
static osdm_status newton_direction(const osdm_mesh *m, cm_work *w, int n, int *shifted, osdm_error *err)
{
    size_t nnz = 0;
    memset(w->diag, 0, (size_t)n * sizeof *w->diag);
    for (int h = 0; h < 3 * m->nf; ++h) {
        double c = w->cot[h];
        if (c == 0) continue;
        int i = w->red[m->tri[h]], j = w->red[m->tri[osdm_he_next(h)]];
        double wt = 0.5 * c;
        if (i >= 0) w->diag[i] += wt;
        if (j >= 0) w->diag[j] += wt;
        if (i >= 0 && j >= 0 && i != j) {
            w->row[nnz] = i > j ? i : j;
            w->col[nnz] = i > j ? j : i;
            w->val[nnz] = -wt;
            ++nnz;
        }
    }
    double dmax = 0;
    for (int i = 0; i < n; ++i) dmax = fmax(dmax, fabs(w->diag[i]));

    size_t noff = nnz;
    osdm_spd_options so;
    osdm_spd_options_default(&so);
    double shift = 0;
    for (int attempt = 0;; ++attempt) {
        nnz = noff;
        for (int i = 0; i < n; ++i) {
            w->row[nnz] = w->col[nnz] = i;
            w->val[nnz] = w->diag[i] + shift;
            ++nnz;
        }
        osdm_spd_solver *s = NULL;
        osdm_error e2;
        osdm_status st = osdm_spd_solver_create(n, nnz, w->row, w->col, w->val, &so, &s, &e2);
        if (st == OSDM_OK) {
            for (int i = 0; i < n; ++i) w->d[i] = -w->g[i];
            st = osdm_spd_solver_solve(s, 1, w->d, w->d, &e2);
            osdm_spd_solver_destroy(s);
            if (st) return osdm_fail(err, st, "flat metric: Newton step: %s", e2.message);
            if (shift > 0) ++*shifted;
            return OSDM_OK;
        }
        if (st != OSDM_ERR_NUMERICAL || attempt >= 6)
            return osdm_fail(err, st, "flat metric: Newton step: %s", e2.message);
        shift = (attempt == 0 ? 1e-12 : shift * 100) * (dmax > 0 ? dmax : 1);
    }
}

osdm_status osdm_conemetric_solve(const osdm_mesh *m, const double *length0, const osdm_conemetric_options *opt,
                                  osdm_conemetric_result *out, osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "flat metric: no output");
    memset(out, 0, sizeof *out);
    out->residual_vertex = out->first_degenerate = -1;
    if (!m) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "flat metric: no mesh");
    double t0 = now_s();
    osdm_conemetric_options o;
    osdm_conemetric_options_default(&o);
    if (opt) o = *opt;
    if (!(o.tolerance > 0)) o.tolerance = 1e-10;
    if (o.max_iterations <= 0) o.max_iterations = 200;
    const int nv = m->nv, nf = m->nf;
    out->nv = nv;
    out->ne = m->ne;

    cm_work w;
    memset(&w, 0, sizeof w);
    w.P.m = m;
    w.P.dom = o.in_domain;
    w.P.degen_cot = CM_DEGEN_COT;
    osdm_status st = log_lengths(m, length0, &w.P.x0, err);
    if (st) return st;
    size_t nvs = (size_t)nv + 1, hs = (size_t)3 * nf + 1;
    w.target = malloc(nvs * sizeof *w.target);
    w.pin_target = malloc(nvs * sizeof *w.pin_target);
    w.cflag = calloc(nvs, sizeof *w.cflag);
    w.used = calloc(nvs, 1);
    w.bnd = calloc(nvs, 1);
    w.comp = malloc(nvs * sizeof *w.comp);
    w.red = malloc(nvs * sizeof *w.red);
    w.vert = malloc(nvs * sizeof *w.vert);
    w.u = malloc(nvs * sizeof *w.u);
    w.u_new = malloc(nvs * sizeof *w.u_new);
    w.as = malloc(nvs * sizeof *w.as);
    w.as_new = malloc(nvs * sizeof *w.as_new);
    w.cot = malloc(hs * sizeof *w.cot);
    w.g = malloc(nvs * sizeof *w.g);
    w.d = malloc(nvs * sizeof *w.d);
    w.diag = malloc(nvs * sizeof *w.diag);
    w.row = malloc((hs + nvs) * sizeof *w.row);
    w.col = malloc((hs + nvs) * sizeof *w.col);
    w.val = malloc((hs + nvs) * sizeof *w.val);
    if (!w.target || !w.pin_target || !w.cflag || !w.used || !w.bnd || !w.comp || !w.red || !w.vert || !w.u ||
        !w.u_new || !w.as || !w.as_new || !w.cot || !w.g || !w.d || !w.diag || !w.row || !w.col || !w.val) {
        work_free(&w);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    w.P.target = w.target;
    const cm_problem *P = &w.P;

    /* Domain vertices, boundary, components (faces joined through shared vertices). */
    for (int v = 0; v < nv; ++v) w.comp[v] = v;
    for (int t = 0; t < nf; ++t) {
        if (!in_dom(P, t)) continue;
        const int *c = m->tri + 3 * t;
        for (int k = 0; k < 3; ++k) {
            w.used[c[k]] = 1;
            int h = 3 * t + k, g = m->twin[h];
            if (g < 0 || !in_dom(P, g / 3)) w.bnd[c[k]] = w.bnd[c[(k + 1) % 3]] = 1;
        }
        int a = uf_find(w.comp, c[0]), b = uf_find(w.comp, c[1]), d = uf_find(w.comp, c[2]);
        int r = a < b ? (a < d ? a : d) : (b < d ? b : d);
        w.comp[a] = w.comp[b] = w.comp[d] = r;
    }
    for (int v = 0; v < nv; ++v) w.comp[v] = w.used[v] ? uf_find(w.comp, v) : -1;

    /* Targets and fixed vertices. */
    for (int v = 0; v < nv; ++v) {
        w.u[v] = o.u_initial ? o.u_initial[v] : 0;
        w.pin_target[v] = NAN;
        if (!w.used[v]) {
            w.target[v] = NAN;
            continue;
        }
        if (!isfinite(w.u[v])) {
            double bad = w.u[v];
            work_free(&w);
            return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "flat metric: initial u of vertex %d is %g", v, bad);
        }
        if (o.target) {
            double th = o.target[v];
            w.target[v] = th;
            if (!isnan(th) && !(th > 0 && isfinite(th))) {
                work_free(&w);
                return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "flat metric: target angle %g at vertex %d", th, v);
            }
        } else {
            w.target[v] = w.bnd[v] ? NAN : 2 * CM_PI;
        }
    }
    /* Per domain component (by root): faces, target sum, a fixed vertex? (scratch in diag / d) */
    double *tsum = w.diag, *fcount = w.d;
    int *has_fixed = w.cflag;
    for (int v = 0; v < nv; ++v) tsum[v] = fcount[v] = 0;
    for (int t = 0; t < nf; ++t)
        if (in_dom(P, t)) fcount[w.comp[m->tri[3 * t]]] += 1;
    int pinned = 0, ncomp = 0;
    for (int v = 0; v < nv; ++v) {
        if (!w.used[v]) continue;
        int r = w.comp[v];
        if (r == v) ++ncomp;
        if (isnan(w.target[v]))
            has_fixed[r] = 1;
        else
            tsum[r] += w.target[v];
    }
    for (int v = 0; v < nv; ++v) {
        if (!w.used[v] || w.comp[v] != v || has_fixed[v]) continue;
        /* Gauss-Bonnet: sum Theta = pi F (closed: sum (2 pi - Theta) = 2 pi chi). */
        double need = CM_PI * fcount[v];
        if (!(fabs(tsum[v] - need) <= 1e-9 * (1 + need))) {
            osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT,
                      "flat metric: Gauss-Bonnet fails on the domain component of vertex %d: target angles sum to "
                      "%.12g, its %.0f faces need pi F = %.12g",
                      v, tsum[v], fcount[v], need);
            work_free(&w);
            return OSDM_ERR_INVALID_ARGUMENT;
        }
        /* pin the smallest free vertex: v is the root = the smallest vertex of its component */
        w.pin_target[v] = w.target[v];
        w.target[v] = NAN;
        has_fixed[v] = 2;
        ++pinned;
    }
    int n = 0, nfixed = 0;
    for (int v = 0; v < nv; ++v) {
        w.red[v] = -1;
        if (!w.used[v]) continue;
        if (isnan(w.target[v])) {
            ++nfixed;
            continue;
        }
        w.red[v] = n;
        w.vert[n++] = v;
    }
    out->free_vertices = n;
    out->fixed_vertices = nfixed - pinned;
    out->pinned_vertices = pinned;
    out->domain_components = ncomp;

    double E, Eabs;
    int nd, fd;
    evaluate(P, w.u, &E, &Eabs, w.as, w.cot, &nd, &fd);
    int it = 0;
    for (;;) {
        int where;
        double res = residual_of(&w, nv, n, w.as, 0, &where);
        out->residual = res;
        out->residual_vertex = where;
        out->iterations = it;
        if (res <= o.tolerance) break;
        double du = 0;
        int dv = -1;
        for (int i = 0; i < n; ++i) {
            int v = w.vert[i];
            double d0 = fabs(w.u[v] - (o.u_initial ? o.u_initial[v] : 0));
            if (d0 > du) {
                du = d0;
                dv = v;
            }
        }
        if (du > CM_MAX_U) {
            osdm_fail(err, OSDM_ERR_NUMERICAL,
                      "flat metric diverges: log scale factor of vertex %d moved by %.3g after %d Newton steps "
                      "(residual %.3g, %d degenerate faces: no such metric on this triangulation; refine around "
                      "the cones)",
                      dv, du, it, res, nd);
            work_free(&w);
            out->seconds = now_s() - t0;
            return OSDM_ERR_NUMERICAL;
        }
        if (!isfinite(res) || it >= o.max_iterations) {
            osdm_fail(err, OSDM_ERR_NUMERICAL, "flat metric did not converge: residual %.3g after %d Newton steps", res,
                      it);
            work_free(&w);
            out->seconds = now_s() - t0;
            return OSDM_ERR_NUMERICAL;
        }
        for (int i = 0; i < n; ++i) w.g[i] = w.target[w.vert[i]] - w.as[w.vert[i]];
        st = newton_direction(m, &w, n, &out->shifted_steps, err);
        if (st) {
            work_free(&w);
            out->seconds = now_s() - t0;
            return st;
        }
        double gd = 0;
        for (int i = 0; i < n; ++i) gd += w.g[i] * w.d[i];
        double dmax = 0;
        for (int i = 0; i < n; ++i) dmax = fmax(dmax, fabs(w.d[i]));
        double step = dmax > CM_MAX_STEP ? CM_MAX_STEP / dmax : 1, E1 = 0, Eabs1 = 0;
        int nd1 = 0, fd1 = -1, ok = 0;
        memcpy(w.u_new, w.u, (size_t)nv * sizeof *w.u);
        double g2 = 0;
        for (int i = 0; i < n; ++i) g2 += w.g[i] * w.g[i];
        for (int halving = 0; halving <= CM_MAX_HALVINGS; ++halving) {
            for (int i = 0; i < n; ++i) w.u_new[w.vert[i]] = w.u[w.vert[i]] + step * w.d[i];
            evaluate(P, w.u_new, &E1, &Eabs1, w.as_new, w.cot, &nd1, &fd1);
            double scale = DBL_EPSILON * fmax(Eabs, Eabs1);
            if (E1 <= E + CM_ARMIJO * step * gd + 32 * scale) {
                ok = 1;
                break;
            }
            /* The predicted decrease is lost in the roundoff of E: judge by the gradient norm. */
            if (-step * gd <= CM_NOISE * scale) {
                double h2 = 0;
                for (int i = 0; i < n; ++i) {
                    double e = w.target[w.vert[i]] - w.as_new[w.vert[i]];
                    h2 += e * e;
                }
                if (h2 < (1 - CM_ARMIJO * step) * (1 - CM_ARMIJO * step) * g2) {
                    ok = 1;
                    break;
                }
            }
            step *= 0.5;
            ++out->line_search_halvings;
        }
        ++it;
        if (!ok) {
            osdm_fail(err, OSDM_ERR_NUMERICAL,
                      "flat metric: line search failed at Newton step %d (residual %.3g, directional derivative %.3g)",
                      it, res, gd);
            out->iterations = it;
            work_free(&w);
            out->seconds = now_s() - t0;
            return OSDM_ERR_NUMERICAL;
        }
        double *tmp = w.u;
        w.u = w.u_new;
        w.u_new = tmp;
        tmp = w.as;
        w.as = w.as_new;
        w.as_new = tmp;
        E = E1;
        Eabs = Eabs1;
        nd = nd1;
        fd = fd1;
    }

    /* Area normalisation of the components without Dirichlet vertices (has_fixed == 2). */
    {
        double *A0 = malloc(nvs * sizeof *A0), *A1 = malloc(nvs * sizeof *A1);
        if (!A0 || !A1) {
            free(A0);
            free(A1);
            work_free(&w);
            return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        }
        for (int v = 0; v < nv; ++v) A0[v] = A1[v] = 0;
        for (int t = 0; t < nf; ++t) {
            if (!in_dom(P, t)) continue;
            const int *c = m->tri + 3 * t;
            double l0[3], l1[3];
            for (int k = 0; k < 3; ++k) {
                double x = P->x0[m->he_edge[3 * t + k]];
                l0[k] = exp(x);
                l1[k] = exp(x + 0.5 * (w.u[c[k]] + w.u[c[(k + 1) % 3]]));
            }
            double p0 = l0[0] + l0[1] + l0[2], p1 = l1[0] + l1[1] + l1[2];
            double q0 = p0 * (p0 - 2 * l0[0]) * (p0 - 2 * l0[1]) * (p0 - 2 * l0[2]);
            double q1 = p1 * (p1 - 2 * l1[0]) * (p1 - 2 * l1[1]) * (p1 - 2 * l1[2]);
            A0[w.comp[c[0]]] += q0 > 0 ? 0.25 * sqrt(q0) : 0;
            A1[w.comp[c[0]]] += q1 > 0 ? 0.25 * sqrt(q1) : 0;
        }
        for (int v = 0; v < nv; ++v) {
            if (!w.used[v]) continue;
            int r = w.comp[v];
            if (has_fixed[r] == 2 && A0[r] > 0 && A1[r] > 0) w.u[v] += 0.5 * log(A0[r] / A1[r]);
        }
        free(A0);
        free(A1);
    }

    out->u = malloc(nvs * sizeof *out->u);
    out->length = malloc((size_t)(m->ne + 1) * sizeof *out->length);
    out->angle_sum = malloc(nvs * sizeof *out->angle_sum);
    if (!out->u || !out->length || !out->angle_sum) {
        osdm_conemetric_result_free(out);
        work_free(&w);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    memcpy(out->u, w.u, (size_t)nv * sizeof *w.u);
    for (int e = 0; e < m->ne; ++e) {
        int h = m->edge_he[e];
        out->length[e] = exp(P->x0[e] + 0.5 * (w.u[m->tri[h]] + w.u[m->tri[osdm_he_next(h)]]));
    }
    evaluate(P, w.u, &E, NULL, out->angle_sum, NULL, &nd, &fd);
    out->degenerate_faces = nd;
    out->first_degenerate = fd;
    out->residual = residual_of(&w, nv, n, out->angle_sum, 1, &out->residual_vertex);
    work_free(&w);
    out->seconds = now_s() - t0;
    return OSDM_OK;
}

/* ---- cone placement ------------------------------------------------------------ */

int osdm_conemetric_choose_cone(const osdm_mesh *m, int component, const unsigned char *in_domain, int *valence)
{
    if (valence) *valence = 0;
    if (!m || component < 0 || component >= m->ncomp) return -1;
    int *val = calloc((size_t)m->nv + 1, sizeof *val);
    if (!val) return -1;
    double cx = 0, cy = 0, cz = 0, area = 0;
    for (int t = 0; t < m->nf; ++t) {
        if (m->tri_comp[t] != component || (in_domain && !in_domain[t])) continue;
        const int *c = m->tri + 3 * t;
        for (int k = 0; k < 3; ++k) val[c[k]]++;
        if (m->pos) {
            const double *a = m->pos + 3 * c[0], *b = m->pos + 3 * c[1], *d = m->pos + 3 * c[2];
            double n[3];
            osdm_mesh_tri_cross(m->pos, c[0], c[1], c[2], n);
            const double A = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            cx += A * (a[0] + b[0] + d[0]) / 3;
            cy += A * (a[1] + b[1] + d[1]) / 3;
            cz += A * (a[2] + b[2] + d[2]) / 3;
            area += A;
        }
    }
    if (area > 0) {
        cx /= area;
        cy /= area;
        cz /= area;
    }
    int best = -1;
    double bestd = 0;
    for (int v = 0; v < m->nv; ++v) {
        if (val[v] == 0) continue;
        double dist = 0;
        if (m->pos && area > 0) {
            const double *p = m->pos + 3 * v;
            dist = (p[0] - cx) * (p[0] - cx) + (p[1] - cy) * (p[1] - cy) + (p[2] - cz) * (p[2] - cz);
        }
        if (best < 0 || val[v] > val[best] || (val[v] == val[best] && dist < bestd)) {
            best = v;
            bestd = dist;
        }
    }
    if (valence && best >= 0) *valence = val[best];
    free(val);
    return best;
}

int osdm_conemetric_split_rounds(int valence, int genus)
{
    if (genus < 2 || valence < 1) return -1;
    int r = 0;
    while ((long long)valence << r < 4ll * (2 * genus - 1)) ++r;
    return r;
}

osdm_status osdm_conemetric_split_star(int nv, const double *pos, int nf, const int *tri, int p, int rounds,
                                       int *nv_out, double **pos_out, int *nf_out, int **tri_out,
                                       int **parent_out, double **bary_out, osdm_error *err)
{
    if (!nv_out || !nf_out || !tri_out || !parent_out || !bary_out)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "split star: missing output");
    if (pos_out) *pos_out = NULL;
    *tri_out = *parent_out = NULL;
    *bary_out = NULL;
    *nv_out = *nf_out = 0;
    if (nv < 1 || nf < 1 || !tri || p < 0 || p >= nv || rounds < 0 || rounds > 16)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "split star: bad arguments (vertex %d, %d rounds)", p, rounds);
    int d = 0;
    for (int i = 0; i < 3 * nf; ++i) {
        if (tri[i] < 0 || tri[i] >= nv) return osdm_fail(err, OSDM_ERR_INDEX_RANGE, "split star: index %d", tri[i]);
        d += tri[i] == p;
    }
    if (d == 0) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "split star: vertex %d is in no triangle", p);
    long long splits = (long long)d * ((1ll << rounds) - 1);
    if (splits > 100000000ll) return osdm_fail(err, OSDM_ERR_LIMIT, "split star: %lld splits", splits);
    int NV = nv + (int)splits, NF = nf + 2 * (int)splits;
    int *T = malloc((size_t)3 * NF * sizeof *T), *par = malloc((size_t)NF * sizeof *par);
    double *B = malloc((size_t)9 * NF * sizeof *B), *X = pos ? malloc((size_t)3 * NV * sizeof *X) : NULL;
    int *star = malloc((size_t)d * ((size_t)1 << rounds) * sizeof *star);
    if (!T || !par || !B || (pos && !X) || !star) {
        free(T);
        free(par);
        free(B);
        free(X);
        free(star);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    memcpy(T, tri, (size_t)3 * nf * sizeof *T);
    if (X) memcpy(X, pos, (size_t)3 * nv * sizeof *X);
    for (int t = 0; t < nf; ++t) {
        par[t] = t;
        for (int k = 0; k < 9; ++k) B[9 * t + k] = (k % 4 == 0) ? 1 : 0; /* identity: corner k at e_k */
    }
    int cv = nv, cf = nf;
    for (int r = 0; r < rounds; ++r) {
        int ns = 0;
        for (int t = 0; t < cf; ++t)
            for (int k = 0; k < 3; ++k)
                if (T[3 * t + k] == p) star[ns++] = 3 * t + k; /* corner of p */
        for (int i = 0; i < ns; ++i) {
            int t = star[i] / 3, k = star[i] % 3, k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            int a = T[3 * t + k1], b = T[3 * t + k2];
            /* the face across a -> b holds b -> a */
            int s = -1, sk = -1;
            for (int u = 0; u < cf && s < 0; ++u)
                for (int j = 0; j < 3; ++j)
                    if (T[3 * u + j] == b && T[3 * u + (j + 1) % 3] == a) {
                        s = u;
                        sk = j;
                        break;
                    }
            int mv = cv++;
            if (X)
                for (int q = 0; q < 3; ++q) X[3 * mv + q] = 0.5 * (X[3 * a + q] + X[3 * b + q]);
            /* t = (p, a, b) -> t = (p, a, m), new = (p, m, b) */
            double bp[3], ba[3], bb[3], bm[3];
            for (int q = 0; q < 3; ++q) {
                bp[q] = B[9 * t + 3 * k + q];
                ba[q] = B[9 * t + 3 * k1 + q];
                bb[q] = B[9 * t + 3 * k2 + q];
                bm[q] = 0.5 * (ba[q] + bb[q]);
            }
            int nt = cf++;
            T[3 * t + 0] = p, T[3 * t + 1] = a, T[3 * t + 2] = mv;
            T[3 * nt + 0] = p, T[3 * nt + 1] = mv, T[3 * nt + 2] = b;
            par[nt] = par[t];
            for (int q = 0; q < 3; ++q) {
                B[9 * t + q] = bp[q], B[9 * t + 3 + q] = ba[q], B[9 * t + 6 + q] = bm[q];
                B[9 * nt + q] = bp[q], B[9 * nt + 3 + q] = bm[q], B[9 * nt + 6 + q] = bb[q];
            }
            if (s < 0) continue; /* a -> b on the boundary */
            /* s = (b, a, c) -> s = (b, m, c), new = (m, a, c) */
            int j1 = (sk + 1) % 3, j2 = (sk + 2) % 3, c = T[3 * s + j2];
            double sb[3], sa[3], sc[3], sm[3];
            for (int q = 0; q < 3; ++q) {
                sb[q] = B[9 * s + 3 * sk + q];
                sa[q] = B[9 * s + 3 * j1 + q];
                sc[q] = B[9 * s + 3 * j2 + q];
                sm[q] = 0.5 * (sa[q] + sb[q]);
            }
            int ns2 = cf++;
            T[3 * s + 0] = b, T[3 * s + 1] = mv, T[3 * s + 2] = c;
            T[3 * ns2 + 0] = mv, T[3 * ns2 + 1] = a, T[3 * ns2 + 2] = c;
            par[ns2] = par[s];
            for (int q = 0; q < 3; ++q) {
                B[9 * s + q] = sb[q], B[9 * s + 3 + q] = sm[q], B[9 * s + 6 + q] = sc[q];
                B[9 * ns2 + q] = sm[q], B[9 * ns2 + 3 + q] = sa[q], B[9 * ns2 + 6 + q] = sc[q];
            }
        }
    }
    free(star);
    *nv_out = cv;
    *nf_out = cf;
    *tri_out = T;
    *parent_out = par;
    *bary_out = B;
    if (pos_out)
        *pos_out = X;
    else
        free(X);
    return OSDM_OK;
}

/* ---- the existence condition around a cone ------------------------------------- */

void osdm_cone_obstruction_free(osdm_cone_obstruction *o)
{
    if (!o) return;
    free(o->edge);
    o->edge = NULL;
    o->nedges = 0;
}

/* Max flow (Dinic) on the bipartite network S -> vertex (cap w_v) -> face (cap oo) -> T (cap 1). */
typedef struct cm_arc {
    int to, next, cap;
} cm_arc;

typedef struct cm_net {
    cm_arc *arc;
    int narc, nnode;
    int *head, *level, *it, *queue, *path;
} cm_net;

static void net_arc(cm_net *g, int a, int b, int cap)
{
    g->arc[g->narc] = (cm_arc){b, g->head[a], cap};
    g->head[a] = g->narc++;
    g->arc[g->narc] = (cm_arc){a, g->head[b], 0};
    g->head[b] = g->narc++;
}

/* Levels from the source (node 0); returns 1 if the sink (node 1) is reached. */
static int net_levels(cm_net *g)
{
    for (int i = 0; i < g->nnode; ++i) g->level[i] = -1;
    int qh = 0, qt = 0;
    g->queue[qt++] = 0;
    g->level[0] = 0;
    while (qh < qt) {
        const int v = g->queue[qh++];
        for (int a = g->head[v]; a >= 0; a = g->arc[a].next)
            if (g->arc[a].cap > 0 && g->level[g->arc[a].to] < 0) {
                g->level[g->arc[a].to] = g->level[v] + 1;
                g->queue[qt++] = g->arc[a].to;
            }
    }
    return g->level[1] >= 0;
}

static void net_maxflow(cm_net *g)
{
    while (net_levels(g)) {
        for (int i = 0; i < g->nnode; ++i) g->it[i] = g->head[i];
        int top = 0; /* g->queue: the nodes of the current path, g->path: its arcs */
        g->queue[0] = 0;
        while (top >= 0) {
            const int v = g->queue[top];
            if (v == 1) {
                int b = INT_MAX, first = 0;
                for (int i = 0; i < top; ++i)
                    if (g->arc[g->path[i]].cap < b) b = g->arc[g->path[i]].cap, first = i;
                for (int i = 0; i < top; ++i) {
                    g->arc[g->path[i]].cap -= b;
                    g->arc[g->path[i] ^ 1].cap += b;
                }
                top = first; /* back to the tail of the first saturated arc */
                continue;
            }
            int a = g->it[v];
            while (a >= 0 && !(g->arc[a].cap > 0 && g->level[g->arc[a].to] == g->level[v] + 1)) a = g->arc[a].next;
            g->it[v] = a;
            if (a < 0) { /* dead end */
                g->level[v] = -1;
                --top;
                continue;
            }
            g->path[top] = a;
            g->queue[++top] = g->arc[a].to;
        }
    }
}

osdm_status osdm_conemetric_cone_slack(int nv, int nf, const int *tri, int cone, int theta_pi, int rings,
                                       osdm_cone_obstruction *out, osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "cone slack: no output");
    memset(out, 0, sizeof *out);
    if (nv < 1 || nf < 1 || !tri || cone < 0 || cone >= nv || theta_pi < 1 || rings < 1)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "cone slack: bad arguments (cone %d, %d rings)", cone, rings);
    for (int i = 0; i < 3 * nf; ++i)
        if (tri[i] < 0 || tri[i] >= nv) return osdm_fail(err, OSDM_ERR_INDEX_RANGE, "cone slack: index %d", tri[i]);
    /* vertex -> faces (CSR) */
    int *voff = calloc((size_t)nv + 1, sizeof *voff), *vfac = malloc((size_t)3 * nf * sizeof *vfac);
    int *dist = malloc((size_t)nv * sizeof *dist), *bfs = malloc((size_t)nv * sizeof *bfs);
    int *node = malloc((size_t)nv * sizeof *node), *fnode = malloc((size_t)nf * sizeof *fnode);
    unsigned char *in = calloc((size_t)nv, 1), *fin = calloc((size_t)nf, 1);
    cm_net g;
    memset(&g, 0, sizeof g);
    osdm_status st = OSDM_OK;
    if (!voff || !vfac || !dist || !bfs || !node || !fnode || !in || !fin) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int i = 0; i < 3 * nf; ++i) voff[tri[i] + 1]++;
    for (int v = 0; v < nv; ++v) voff[v + 1] += voff[v];
    for (int i = 0; i < 3 * nf; ++i) vfac[voff[tri[i]]++] = i / 3;
    for (int v = nv; v > 0; --v) voff[v] = voff[v - 1];
    voff[0] = 0;
    if (voff[cone + 1] == voff[cone]) {
        st = osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "cone slack: vertex %d is in no triangle", cone);
        goto done;
    }
    /* rings around the cone */
    for (int v = 0; v < nv; ++v) dist[v] = -1;
    int nb = 0;
    dist[cone] = 0;
    bfs[nb++] = cone;
    for (int q = 0; q < nb; ++q) {
        const int v = bfs[q];
        for (int i = voff[v]; i < voff[v + 1]; ++i)
            for (int k = 0; k < 3; ++k) {
                const int u = tri[3 * vfac[i] + k];
                if (dist[u] < 0) {
                    dist[u] = dist[v] + 1;
                    bfs[nb++] = u;
                }
            }
    }
    /* the sink side: ring `rings` and beyond (at least the farthest ring: V1 = the whole component,
     * slack 0 by Gauss-Bonnet, does not count) */
    const int far = dist[bfs[nb - 1]] < rings ? dist[bfs[nb - 1]] : rings;
    int nn = 2, nwt = 0;
    for (int q = 0; q < nb; ++q) {
        const int v = bfs[q];
        node[v] = -1;
        if (dist[v] >= far) continue;
        node[v] = nn++;
        for (int i = voff[v]; i < voff[v + 1]; ++i) fin[vfac[i]] = 1;
    }
    if (far < 1) {
        st = osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "cone slack: vertex %d has no neighbours", cone);
        goto done;
    }
    int nfn = 0;
    for (int t = 0; t < nf; ++t) fnode[t] = fin[t] ? nn + nfn++ : -1;
    g.nnode = nn + nfn;
    const int narcs = 2 * (nn - 2 + nfn + 3 * nfn);
    g.arc = malloc((size_t)narcs * sizeof *g.arc);
    g.head = malloc((size_t)g.nnode * sizeof *g.head);
    g.level = malloc((size_t)g.nnode * sizeof *g.level);
    g.it = malloc((size_t)g.nnode * sizeof *g.it);
    g.queue = malloc((size_t)g.nnode * sizeof *g.queue);
    g.path = malloc((size_t)g.nnode * sizeof *g.path);
    if (!g.arc || !g.head || !g.level || !g.it || !g.queue || !g.path) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int i = 0; i < g.nnode; ++i) g.head[i] = -1;
    const int oo = INT_MAX / 4;
    for (int q = 0; q < nb; ++q) {
        const int v = bfs[q];
        if (node[v] < 0) continue;
        net_arc(&g, 0, node[v], v == cone ? oo : 2);
        nwt += v == cone ? 0 : 2;
        for (int i = voff[v]; i < voff[v + 1]; ++i) net_arc(&g, node[v], fnode[vfac[i]], oo);
    }
    for (int t = 0; t < nf; ++t)
        if (fnode[t] >= 0) net_arc(&g, fnode[t], 1, 1);
    net_maxflow(&g);
    /* V1: the ball vertices still reached from the source (the smallest minimiser) */
    net_levels(&g);
    int size = 0, faces = 0;
    for (int q = 0; q < nb; ++q) {
        const int v = bfs[q];
        in[v] = node[v] >= 0 && g.level[node[v]] >= 0;
        size += in[v];
    }
    memset(fin, 0, (size_t)nf);
    for (int t = 0; t < nf; ++t) {
        const int *c = tri + 3 * t;
        fin[t] = in[c[0]] || in[c[1]] || in[c[2]];
        faces += fin[t];
    }
    out->slack = faces - 2 * (size - 1) - theta_pi;
    out->set_size = size;
    out->set_faces = faces;
    (void)nwt;
    /* the boundary of F(V1): edges a -> b of its faces with a, b outside V1 whose other face b -> a
     * (if any) is not in F(V1) */
    int cap = 0;
    for (int t = 0; t < nf; ++t)
        if (fin[t]) cap += 3;
    out->edge = malloc((size_t)(2 * cap + 2) * sizeof *out->edge);
    if (!out->edge) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int t = 0; t < nf; ++t) {
        if (!fin[t]) continue;
        for (int k = 0; k < 3; ++k) {
            const int a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
            if (in[a] || in[b]) continue;
            int across = -1;
            for (int i = voff[a]; i < voff[a + 1] && across < 0; ++i) {
                const int *c = tri + 3 * vfac[i];
                for (int j = 0; j < 3; ++j)
                    if (c[j] == b && c[(j + 1) % 3] == a) across = vfac[i];
            }
            if (across >= 0 && fin[across]) continue;
            out->edge[2 * out->nedges] = a;
            out->edge[2 * out->nedges + 1] = b;
            out->nedges++;
        }
    }
done:
    free(voff);
    free(vfac);
    free(dist);
    free(bfs);
    free(node);
    free(fnode);
    free(in);
    free(fin);
    free(g.arc);
    free(g.head);
    free(g.level);
    free(g.it);
    free(g.queue);
    free(g.path);
    if (st) osdm_cone_obstruction_free(out);
    return st;
}

/* ---- the cone-metric atlas ------------------------------------------------------- */

void osdm_cone_report_free(osdm_cone_report *r)
{
    if (!r) return;
    free(r->cone_vertex);
    free(r->cone_angle);
    free(r->cone_component);
    free(r->edge_length);
    free(r->u);
    osdm_conemetric_result_free(&r->solve);
    memset(r, 0, sizeof *r);
}

/* Targets of the free cut boundary (osdm_conemetric_options.free_cut_boundary): on each
 * closed component, the vertices on the boundary of its domain part. */
static osdm_status free_cut_targets(const osdm_mesh *m, const unsigned char *dom, double *target, osdm_error *err)
{
    const int nc = m->ncomp;
    double *half = calloc((size_t)m->nv + 1, sizeof *half), *total = calloc((size_t)nc + 1, sizeof *total);
    int *chi = calloc((size_t)nc + 1, sizeof *chi);
    unsigned char *vin = calloc((size_t)m->nv + 1, 1), *ein = calloc((size_t)m->ne + 1, 1);
    if (!half || !total || !chi || !vin || !ein) {
        free(half);
        free(total);
        free(chi);
        free(vin);
        free(ein);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    for (int t = 0; t < m->nf; ++t) {
        if (!dom[t]) continue;
        const int c = m->tri_comp[t];
        chi[c] += 1;
        for (int k = 0; k < 3; ++k) {
            const int h = 3 * t + k, g = m->twin[h], v = m->tri[h];
            if (!vin[v]) chi[c] += 1;
            vin[v] = 1;
            if (!ein[m->he_edge[h]]) chi[c] -= 1;
            ein[m->he_edge[h]] = 1;
            if (g >= 0 && !dom[g / 3] && m->comp[c].boundary_loops == 0) { /* a cut edge */
                const double l = osdm_mesh_he_length(m, h);
                half[v] += 0.5 * l;
                half[m->tri[osdm_he_next(h)]] += 0.5 * l;
                total[c] += l;
            }
        }
    }
    for (int v = 0; v < m->nv; ++v) {
        const int c = m->vert_comp[v];
        if (c >= 0 && half[v] > 0 && total[c] > 0) target[v] = CM_PI - 2 * CM_PI * chi[c] * half[v] / total[c];
    }
    free(half);
    free(total);
    free(chi);
    free(vin);
    free(ein);
    return OSDM_OK;
}

osdm_status osdm_atlas_from_cone_metric(const osdm_mesh *m, const unsigned char *in_domain,
                                        const osdm_conemetric_options *opt, osdm_atlas *out,
                                        osdm_cone_report *report, osdm_error *err)
{
    osdm_cone_report local;
    osdm_cone_report *rep = report ? report : &local;
    memset(rep, 0, sizeof *rep);
    rep->solve.residual_vertex = rep->solve.first_degenerate = -1;
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "cone metric: no output");
    memset(out, 0, sizeof *out);
    if (!m) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "cone metric: no mesh");
    const int nv = m->nv, nf = m->nf, nc = m->ncomp;
    unsigned char *dom = malloc((size_t)nf + 1), *open = calloc((size_t)nc + 1, 1);
    int *order = calloc((size_t)nv + 1, sizeof *order);
    double *target = malloc((size_t)(nv + 1) * sizeof *target), *uinit = NULL;
    rep->cone_vertex = malloc((size_t)(nc + 1) * sizeof *rep->cone_vertex);
    rep->cone_angle = malloc((size_t)(nc + 1) * sizeof *rep->cone_angle);
    rep->cone_component = malloc((size_t)(nc + 1) * sizeof *rep->cone_component);
    osdm_status st = OSDM_OK;
    if (!dom || !open || !order || !target || !rep->cone_vertex || !rep->cone_angle ||
        !rep->cone_component) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    for (int t = 0; t < nf; ++t) dom[t] = !in_domain || in_domain[t];
    /* A component is open when it has boundary loops or a face outside the domain. */
    for (int c = 0; c < nc; ++c) open[c] = m->comp[c].boundary_loops > 0;
    for (int t = 0; t < nf; ++t)
        if (!dom[t]) open[m->tri_comp[t]] = 1;
    int covered = 0;
    for (int c = 0; c < nc; ++c) {
        int g = m->comp[c].genus;
        if (open[c] || g == 1) continue;
        if (g == 0) {
            rep->uncovered_components++;
            for (int t = 0; t < nf; ++t)
                if (m->tri_comp[t] == c) dom[t] = 0;
            continue;
        }
        int val = 0, v = osdm_conemetric_choose_cone(m, c, dom, &val);
        if (v < 0) {
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "cone metric: no vertex for the cone of component %d", c);
            goto done;
        }
        if (val < 4 * g - 1) {
            st = osdm_fail(err, OSDM_ERR_UNSUPPORTED,
                           "cone metric: component %d (genus %d) needs a vertex of valence >= %d for its %d pi cone; "
                           "the largest valence is %d (refine around a vertex)",
                           c, g, 4 * g - 1, 2 * (2 * g - 1), val);
            goto done;
        }
        rep->cone_vertex[rep->ncones] = v;
        rep->cone_angle[rep->ncones] = 2 * CM_PI * (2 * g - 1);
        rep->cone_component[rep->ncones] = c;
        rep->ncones++;
        order[v] = 2 * g - 2;
    }
    for (int t = 0; t < nf; ++t) covered += dom[t];
    if (covered == 0) {
        st = osdm_fail(err, OSDM_ERR_TOPOLOGY,
                       "cone metric: no component to cover (closed genus-0 components need a removed vertex star)");
        goto done;
    }
    /* Targets: 2 pi inside, the cones, u = 0 (NaN) on the domain boundary. */
    for (int v = 0; v < nv; ++v) target[v] = 2 * CM_PI;
    for (int t = 0; t < nf; ++t) {
        if (!dom[t]) continue;
        for (int k = 0; k < 3; ++k) {
            int h = 3 * t + k, g = m->twin[h];
            if (g < 0 || !dom[g / 3]) target[m->tri[h]] = target[m->tri[osdm_he_next(h)]] = NAN;
        }
    }
    for (int i = 0; i < rep->ncones; ++i) target[rep->cone_vertex[i]] = rep->cone_angle[i];
    if (opt && opt->free_cut_boundary && (st = free_cut_targets(m, dom, target, err))) goto done;
    osdm_conemetric_options so;
    osdm_conemetric_options_default(&so);
    if (opt) {
        so.tolerance = opt->tolerance;
        so.max_iterations = opt->max_iterations;
    }
    so.target = target;
    so.u_initial = NULL;
    so.in_domain = dom;
    if (opt && opt->u_initial) { /* a warm start for the free vertices; the fixed ones stay at u = 0 */
        if (!(uinit = malloc((size_t)(nv + 1) * sizeof *uinit))) {
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            goto done;
        }
        for (int v = 0; v < nv; ++v) uinit[v] = isnan(target[v]) ? 0 : opt->u_initial[v];
        so.u_initial = uinit;
    }
    if ((st = osdm_conemetric_solve(m, NULL, &so, &rep->solve, err))) goto done;
    if (rep->solve.degenerate_faces > 0 && !(opt && opt->allow_degenerate)) {
        st = osdm_fail(err, OSDM_ERR_NUMERICAL,
                       "flat metric: triangle inequality fails at face %d after convergence (%d faces)",
                       rep->solve.first_degenerate, rep->solve.degenerate_faces);
        goto done;
    }
    if ((st = osdm_atlas_from_metric(m, rep->solve.length, dom, order, out, err))) goto done;
    for (int i = 0; i < rep->ncones; ++i)
        rep->max_cone_error =
            fmax(rep->max_cone_error, fabs(out->angle_sum[rep->cone_vertex[i]] - rep->cone_angle[i]));
    rep->edge_length = rep->solve.length; /* kept */
    rep->solve.length = NULL;
    rep->u = rep->solve.u;
    rep->solve.u = NULL;
done:
    free(uinit);
    osdm_conemetric_result_free(&rep->solve);
    if (st && out) osdm_atlas_free(out);
    free(dom);
    free(open);
    free(order);
    free(target);
    if (!report) osdm_cone_report_free(&local);
    return st;
}

osdm_status osdm_atlas_merge_components(osdm_atlas *dst, const osdm_atlas *src, const osdm_mesh *m,
                                        osdm_error *err)
{
    if (!dst || !src || !m) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "atlas merge: missing argument");
    if (dst->nf != m->nf || src->nf != m->nf || dst->nv != m->nv || src->nv != m->nv)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "atlas merge: atlases of different meshes");
    for (int t = 0; t < m->nf; ++t)
        if (src->in_domain[t] && dst->in_domain[t])
            return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "atlas merge: face %d is in both atlases", t);
    int any = 0;
    for (int t = 0; t < m->nf; ++t) {
        if (!src->in_domain[t]) continue;
        any = 1;
        dst->in_domain[t] = 1;
        dst->flipped[t] = src->flipped[t];
        memcpy(dst->corner + 6 * t, src->corner + 6 * t, 6 * sizeof *dst->corner);
        memcpy(dst->to_face + 3 * t, src->to_face + 3 * t, 3 * sizeof *dst->to_face);
        for (int k = 0; k < 3; ++k) {
            int v = m->tri[3 * t + k];
            dst->angle_sum[v] = src->angle_sum[v];
            dst->vertex_order[v] = src->vertex_order[v];
        }
    }
    if (any) dst->translation_only = 0;
    return OSDM_OK;
}
