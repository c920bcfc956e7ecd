/* solver.c: the SPD sparse solver over CHOLMOD (simplicial LL'), the only code
 * in the project that calls CHOLMOD. See solver.h for the contract. */
#include "solver.h"

#include <cholmod.h>

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "error.h"

struct osdm_spd_solver {
    cholmod_common c;     /* owned: no global state */
    cholmod_sparse *A;    /* lower triangle (stype -1), sorted, packed */
    cholmod_factor *L;    /* simplicial LL' */
    cholmod_dense *X, *Y, *E; /* solve2 workspace, reused between calls */
    int n;
    osdm_spd_info info;
};

static double wall_seconds(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *ordering_name(int ord)
{
    switch (ord) {
    case CHOLMOD_NATURAL: return "natural";
    case CHOLMOD_GIVEN: return "given";
    case CHOLMOD_AMD: return "amd";
    case CHOLMOD_METIS: return "metis";
    case CHOLMOD_NESDIS: return "nesdis";
    case CHOLMOD_COLAMD: return "colamd";
    case CHOLMOD_POSTORDERED: return "postordered";
    }
    return "unknown";
}

/* Maps a failed CHOLMOD call to an osdm status. */
static osdm_status cholmod_failure(const cholmod_common *c, osdm_error *err, const char *what)
{
    if (c->status == CHOLMOD_OUT_OF_MEMORY)
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "%s: out of memory", what);
    if (c->status == CHOLMOD_TOO_LARGE)
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "%s: problem too large (integer overflow in CHOLMOD)", what);
    if (c->status == CHOLMOD_INVALID)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "%s: CHOLMOD rejected its input", what);
    return osdm_fail(err, OSDM_ERR_NUMERICAL, "%s failed (CHOLMOD status %d)", what, c->status);
}

void osdm_spd_options_default(osdm_spd_options *opt)
{
    if (!opt) return;
    opt->input = OSDM_SPD_ONE_TRIANGLE;
    opt->ordering = OSDM_SPD_ORDER_AMD;
    opt->pivot_tol = 1e-9;
}

void osdm_spd_solver_destroy(osdm_spd_solver *s)
{
    if (!s) return;
    cholmod_l_free_dense(&s->X, &s->c);
    cholmod_l_free_dense(&s->Y, &s->c);
    cholmod_l_free_dense(&s->E, &s->c);
    cholmod_l_free_factor(&s->L, &s->c);
    cholmod_l_free_sparse(&s->A, &s->c);
    cholmod_l_finish(&s->c);
    free(s);
}

/* Builds s->A (lower triangle) from the triplets. */
static osdm_status build_matrix(osdm_spd_solver *s, size_t nnz, const int *row, const int *col, const double *val,
                                osdm_spd_input input, osdm_error *err)
{
    int n = s->n;
    size_t keep = 0;
    for (size_t k = 0; k < nnz; k++) {
        int i = row[k], j = col[k];
        if (i < 0 || i >= n || j < 0 || j >= n)
            return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "triplet %zu: index (%d, %d) outside a %d x %d matrix",
                             k, i, j, n, n);
        if (!isfinite(val[k]))
            return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "triplet %zu (%d, %d): value is not finite", k, i, j);
        if (input == OSDM_SPD_BOTH_TRIANGLES && i < j) continue;
        keep++;
    }
    size_t cap = keep > 0 ? keep : 1;
    cholmod_triplet *T = cholmod_l_allocate_triplet((size_t)n, (size_t)n, cap, -1, CHOLMOD_REAL, &s->c);
    if (!T) return cholmod_failure(&s->c, err, "allocating the matrix");
    SuiteSparse_long *Ti = T->i, *Tj = T->j;
    double *Tx = T->x;
    size_t m = 0;
    for (size_t k = 0; k < nnz; k++) {
        int i = row[k], j = col[k];
        if (input == OSDM_SPD_BOTH_TRIANGLES && i < j) continue;
        Ti[m] = i > j ? i : j; /* lower triangle */
        Tj[m] = i > j ? j : i;
        Tx[m] = val[k];
        m++;
    }
    T->nnz = m;
    s->A = cholmod_l_triplet_to_sparse(T, m, &s->c); /* sums duplicates, sorts */
    cholmod_l_free_triplet(&T, &s->c);
    if (!s->A) return cholmod_failure(&s->c, err, "assembling the matrix");
    const SuiteSparse_long *Ap = s->A->p;
    s->info.nnz_a = (size_t)Ap[n];
    return OSDM_OK;
}

/* Diagonal of A (0 where absent). */
static double diag_entry(const cholmod_sparse *A, SuiteSparse_long j)
{
    const SuiteSparse_long *Ap = A->p, *Ai = A->i;
    const double *Ax = A->x;
    /* packed, sorted, lower: the diagonal, when stored, is first in column j */
    if (Ap[j] < Ap[j + 1] && Ai[Ap[j]] == j) return Ax[Ap[j]];
    return 0.0;
}

osdm_status osdm_spd_solver_create(int n, size_t nnz, const int *row, const int *col, const double *val,
                                   const osdm_spd_options *opt, osdm_spd_solver **out, osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_spd_solver_create: out is NULL");
    *out = NULL;
    if (n < 1) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_spd_solver_create: n = %d (must be >= 1)", n);
    if (nnz > 0 && (!row || !col || !val))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_spd_solver_create: NULL triplet array");
    osdm_spd_options o;
    osdm_spd_options_default(&o);
    if (opt) o = *opt;
    if (o.input != OSDM_SPD_ONE_TRIANGLE && o.input != OSDM_SPD_BOTH_TRIANGLES)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_spd_solver_create: unknown input mode %d", (int)o.input);
    if (!(o.pivot_tol >= 0.0) || !isfinite(o.pivot_tol))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_spd_solver_create: pivot_tol must be finite and >= 0");

    osdm_spd_solver *s = calloc(1, sizeof *s);
    if (!s) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "osdm_spd_solver_create: out of memory");
    if (!cholmod_l_start(&s->c)) {
        free(s);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "osdm_spd_solver_create: cholmod_l_start failed");
    }
    s->c.print = 0;             /* never print */
    s->c.error_handler = NULL;
    s->c.supernodal = CHOLMOD_SIMPLICIAL;
    s->c.final_ll = 1;          /* LL': detects indefiniteness (LDL' does not) */
    s->c.final_asis = 1;
    switch (o.ordering) {
    case OSDM_SPD_ORDER_AMD:
        s->c.nmethods = 1;
        s->c.method[0].ordering = CHOLMOD_AMD;
        s->c.postorder = 1;
        break;
    case OSDM_SPD_ORDER_NESDIS:
        s->c.nmethods = 1;
        s->c.method[0].ordering = CHOLMOD_NESDIS;
        s->c.postorder = 1;
        break;
    case OSDM_SPD_ORDER_CHOLMOD_DEFAULT:
        s->c.nmethods = 0;
        break;
    default:
        osdm_spd_solver_destroy(s);
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_spd_solver_create: unknown ordering %d", (int)o.ordering);
    }
    s->n = n;
    s->info.n = n;

    osdm_status st = build_matrix(s, nnz, row, col, val, o.input, err);
    if (st != OSDM_OK) {
        osdm_spd_solver_destroy(s);
        return st;
    }

    double t0 = wall_seconds();
    s->L = cholmod_l_analyze(s->A, &s->c);
    double t1 = wall_seconds();
    if (!s->L) {
        st = cholmod_failure(&s->c, err, "analysing the matrix");
        osdm_spd_solver_destroy(s);
        return st;
    }
    int ok = cholmod_l_factorize(s->A, s->L, &s->c);
    double t2 = wall_seconds();
    s->info.analyse_seconds = t1 - t0;
    s->info.factor_seconds = t2 - t1;
    s->info.ordering = ordering_name(s->L->ordering);
    s->info.nnz_l = s->c.lnz;
    s->info.flops = s->c.fl;

    const SuiteSparse_long *perm = s->L->Perm;
    /* TRUE is returned even for an indefinite matrix: check status and minor. */
    if (s->c.status == CHOLMOD_NOT_POSDEF || (ok && (SuiteSparse_long)s->L->minor < (SuiteSparse_long)n)) {
        SuiteSparse_long k = (SuiteSparse_long)s->L->minor;
        SuiteSparse_long r = (perm && k < n) ? perm[k] : k;
        st = osdm_fail(err, OSDM_ERR_NUMERICAL, "matrix not positive definite (pivot %ld of %d, row %ld)",
                       (long)k + 1, n, (long)r);
        osdm_spd_solver_destroy(s);
        return st;
    }
    if (!ok || s->c.status < CHOLMOD_OK) {
        st = cholmod_failure(&s->c, err, "factorising the matrix");
        osdm_spd_solver_destroy(s);
        return st;
    }
    if (s->L->is_super || !s->L->is_ll) {
        osdm_spd_solver_destroy(s);
        return osdm_fail(err, OSDM_ERR_NUMERICAL, "CHOLMOD did not return a simplicial LL' factor");
    }

    /* Pivot check: d_j = L_jj^2 against A_jj (singular to working precision). */
    const SuiteSparse_long *Lp = s->L->p;
    const double *Lx = s->L->x;
    double worst = INFINITY;
    SuiteSparse_long worst_k = 0;
    for (SuiteSparse_long k = 0; k < n; k++) {
        double l = Lx[Lp[k]];
        double d = l * l;
        double a = diag_entry(s->A, perm ? perm[k] : k);
        double ratio = a > 0.0 ? d / a : 0.0;
        if (!isfinite(l)) ratio = NAN;
        if (!(ratio >= worst)) {
            worst = ratio;
            worst_k = k;
            if (isnan(ratio)) break;
        }
    }
    s->info.min_pivot_ratio = worst;
    s->info.min_pivot_row = (int)(perm ? perm[worst_k] : worst_k);
    if (isnan(worst)) {
        osdm_spd_solver_destroy(s);
        return osdm_fail(err, OSDM_ERR_NUMERICAL, "non-finite Cholesky factor (pivot %ld of %d)", (long)worst_k + 1, n);
    }
    if (worst <= o.pivot_tol) {
        st = osdm_fail(err, OSDM_ERR_NUMERICAL,
                       "matrix singular to working precision (pivot %ld of %d, row %ld: pivot/diagonal %.3g <= %.3g)",
                       (long)worst_k + 1, n, (long)(perm ? perm[worst_k] : worst_k), worst, o.pivot_tol);
        osdm_spd_solver_destroy(s);
        return st;
    }
    *out = s;
    return OSDM_OK;
}

int osdm_spd_solver_size(const osdm_spd_solver *s) { return s ? s->n : 0; }

void osdm_spd_solver_get_info(const osdm_spd_solver *s, osdm_spd_info *info)
{
    if (!info) return;
    if (!s) {
        memset(info, 0, sizeof *info);
        return;
    }
    *info = s->info;
}

osdm_status osdm_spd_solver_solve(osdm_spd_solver *s, int nrhs, const double *b, double *x, osdm_error *err)
{
    if (!s) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_spd_solver_solve: solver is NULL");
    if (nrhs < 0) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_spd_solver_solve: nrhs = %d", nrhs);
    if (nrhs == 0) return OSDM_OK;
    if (!b || !x) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_spd_solver_solve: NULL b or x");
    size_t n = (size_t)s->n;
    size_t total = n * (size_t)nrhs;
    for (size_t k = 0; k < total; k++)
        if (!isfinite(b[k]))
            return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT,
                             "osdm_spd_solver_solve: right-hand side %zu, row %zu is not finite", k / n, k % n);

    /* Block of columns: about 4M doubles of workspace, at least 1 column. */
    size_t block = (size_t)4194304 / n;
    if (block < 1) block = 1;
    if (block > (size_t)nrhs) block = (size_t)nrhs;

    for (size_t c0 = 0; c0 < (size_t)nrhs; c0 += block) {
        size_t nc = (size_t)nrhs - c0 < block ? (size_t)nrhs - c0 : block;
        cholmod_dense B;
        memset(&B, 0, sizeof B);
        B.nrow = n;
        B.ncol = nc;
        B.nzmax = n * nc;
        B.d = n;
        B.x = (void *)(uintptr_t)(b + c0 * n); /* read only */
        B.z = NULL;
        B.xtype = CHOLMOD_REAL;
        B.dtype = CHOLMOD_DOUBLE;
        if (!cholmod_l_solve2(CHOLMOD_A, s->L, &B, NULL, &s->X, NULL, &s->Y, &s->E, &s->c))
            return cholmod_failure(&s->c, err, "solving");
        /* B has been consumed into Y before X is written, so x == b is fine. */
        memcpy(x + c0 * n, s->X->x, n * nc * sizeof(double));
    }
    for (size_t k = 0; k < total; k++)
        if (!isfinite(x[k]))
            return osdm_fail(err, OSDM_ERR_NUMERICAL,
                             "solution is not finite (right-hand side %zu, row %zu): matrix too ill-conditioned "
                             "or right-hand side too large", k / n, k % n);
    return OSDM_OK;
}

/* y = A x for one column, A stored as its lower triangle. */
static void symv_lower(const cholmod_sparse *A, const double *x, double *y)
{
    size_t n = A->nrow;
    const SuiteSparse_long *Ap = A->p, *Ai = A->i;
    const double *Ax = A->x;
    memset(y, 0, n * sizeof *y);
    for (size_t j = 0; j < n; j++) {
        double xj = x[j], acc = 0.0;
        for (SuiteSparse_long p = Ap[j]; p < Ap[j + 1]; p++) {
            SuiteSparse_long i = Ai[p];
            double a = Ax[p];
            if ((size_t)i == j) {
                acc += a * xj;
            } else {
                y[i] += a * xj;
                acc += a * x[i];
            }
        }
        y[j] += acc;
    }
}

osdm_status osdm_spd_solver_multiply(const osdm_spd_solver *s, int nrhs, const double *x, double *y, osdm_error *err)
{
    if (!s || nrhs < 0 || (nrhs > 0 && (!x || !y)))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_spd_solver_multiply: invalid argument");
    size_t n = (size_t)s->n;
    for (int c = 0; c < nrhs; c++) symv_lower(s->A, x + (size_t)c * n, y + (size_t)c * n);
    return OSDM_OK;
}

osdm_status osdm_spd_solver_residual(const osdm_spd_solver *s, int nrhs, const double *b, const double *x,
                                     double *max_rel, osdm_error *err)
{
    if (!s || nrhs < 0 || !max_rel || (nrhs > 0 && (!x || !b)))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_spd_solver_residual: invalid argument");
    size_t n = (size_t)s->n;
    double *r = malloc(n * sizeof *r);
    if (!r) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "osdm_spd_solver_residual: out of memory");
    double worst = 0.0;
    for (int c = 0; c < nrhs; c++) {
        const double *bc = b + (size_t)c * n;
        symv_lower(s->A, x + (size_t)c * n, r);
        double rr = 0.0, bb = 0.0;
        for (size_t i = 0; i < n; i++) {
            double d = bc[i] - r[i];
            rr += d * d;
            bb += bc[i] * bc[i];
        }
        double rel = bb > 0.0 ? sqrt(rr / bb) : sqrt(rr);
        if (!(rel <= worst)) worst = rel; /* NaN propagates */
    }
    free(r);
    *max_rel = worst;
    return OSDM_OK;
}

osdm_status osdm_spd_solve_once(int n, size_t nnz, const int *row, const int *col, const double *val,
                                const osdm_spd_options *opt, int nrhs, const double *b, double *x,
                                osdm_error *err)
{
    osdm_spd_solver *s = NULL;
    osdm_status st = osdm_spd_solver_create(n, nnz, row, col, val, opt, &s, err);
    if (st != OSDM_OK) return st;
    st = osdm_spd_solver_solve(s, nrhs, b, x, err);
    osdm_spd_solver_destroy(s);
    return st;
}
