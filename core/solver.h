/* solver.h (internal): sparse symmetric positive definite solves. This is the
 * ONE module of the project that talks to CHOLMOD; nothing else includes
 * <cholmod.h>.
 *
 * An osdm_spd_solver holds one Cholesky factorisation A = P' L L' P of a
 * symmetric positive definite matrix A (n up to 10^6 and beyond), computed once
 * (analyse + factorise) at creation, and then solves A X = B for any number of
 * right-hand sides.
 *
 * Method: CHOLMOD (SuiteSparse 5.x, cholmod_l_* 64-bit-index API), simplicial
 * LL' factorisation (common.supernodal = CHOLMOD_SIMPLICIAL, common.final_ll =
 * TRUE), AMD ordering by default. The supernodal path is never used (Debian's
 * Supernodal module is GPL), nor are the GPL MatrixOps / Modify modules: the
 * products A x of this module are our own code.
 *
 * Why LL' and not CHOLMOD's default simplicial LDL': the LDL' factorisation of
 * an indefinite matrix silently "succeeds" (negative entries in D, status OK),
 * whereas LL' stops at the first non-positive pivot with common.status =
 * CHOLMOD_NOT_POSDEF and L->minor < n. cholmod_factorize returns TRUE in both
 * cases; this module checks status and minor itself.
 *
 * Singular matrices: a positive semidefinite singular matrix (e.g. a cotangent
 * Laplacian with no vertex pinned) has an exactly zero pivot in exact
 * arithmetic, but in floating point its last pivot is roundoff of either sign
 * (measured on grid Laplacians: |d|/A_jj up to ~2e-13 for n = 10^4, ~1e-12
 * for n = 10^5, 1.4e-11 for n = 10^6; positive about half of the time, and
 * then CHOLMOD reports success). Hence, besides CHOLMOD's own test d <= 0, every pivot
 * d_j = L_jj^2 is compared with the diagonal entry of A in the same row: the
 * matrix is refused as singular to working precision when
 *     d_j <= pivot_tol * A_jj          (pivot_tol default 1e-9).
 * For an SPD matrix d_j >= lambda_min(A) >= A_jj / cond(A), so only matrices
 * with a condition number beyond ~1e9 in that pivot can be refused; a pinned
 * mesh Laplacian has ratios ~0.05-1.
 *
 * Errors: OSDM_ERR_INVALID_ARGUMENT (NULL, n < 1, index out of range, non-finite
 * value), OSDM_ERR_OUT_OF_MEMORY (allocation or CHOLMOD_TOO_LARGE),
 * OSDM_ERR_NUMERICAL ("matrix not positive definite (pivot k of n, row r)",
 * "matrix singular to working precision (...)", non-finite solution).
 * CHOLMOD never prints (common.print = 0, no error handler).
 *
 * Thread safety: each solver owns its cholmod_common; there is no global
 * state, so separate solver objects may be created, used and destroyed from
 * separate threads concurrently. One solver object must not be used by two
 * threads at the same time (solve reuses workspace inside the object). The
 * METIS-based orderings (NESDIS, CHOLMOD_DEFAULT) call METIS, whose thread
 * safety is not documented: prefer AMD (the default) for concurrent use.
 */
#ifndef OSDM_INTERNAL_SOLVER_H
#define OSDM_INTERNAL_SOLVER_H

#include <stddef.h>

#include "osdm/osdm_error.h"

/* How the triplets describe the symmetric matrix. In both modes entries are
 * summed: A_ij is the sum of all triplets that land on (i, j). */
typedef enum osdm_spd_input {
    /* Each off-diagonal value is given ONCE, in either triangle ((i, j) with
     * i > j or i < j, mixed freely): a triplet (i, j, v) with i != j adds v to
     * both A_ij and A_ji. This is the format of laplacian.h. */
    OSDM_SPD_ONE_TRIANGLE = 0,
    /* Both (i, j) and (j, i) are given (a full symmetric matrix): only the
     * triplets with i >= j are read, those with i < j are ignored (symmetry is
     * not checked). */
    OSDM_SPD_BOTH_TRIANGLES = 1
} osdm_spd_input;

typedef enum osdm_spd_ordering {
    OSDM_SPD_ORDER_AMD = 0,            /* default: AMD (fast analysis, thread safe) */
    OSDM_SPD_ORDER_NESDIS = 1,         /* CHOLMOD nested dissection (METIS): less fill on large 2-D meshes, slower analysis */
    OSDM_SPD_ORDER_CHOLMOD_DEFAULT = 2 /* CHOLMOD's own choice (nmethods = 0: AMD, METIS if AMD fills badly) */
} osdm_spd_ordering;

typedef struct osdm_spd_options {
    osdm_spd_input input;       /* default OSDM_SPD_ONE_TRIANGLE */
    osdm_spd_ordering ordering; /* default OSDM_SPD_ORDER_AMD */
    double pivot_tol;           /* relative singularity threshold (see above); default 1e-9; 0 = CHOLMOD's d <= 0 only */
} osdm_spd_options;

/* What the factorisation cost; for reports. */
typedef struct osdm_spd_info {
    int n;
    size_t nnz_a;            /* stored entries of the lower triangle of A (after summing) */
    double nnz_l;            /* entries of L */
    double flops;            /* floating-point operations of the factorisation */
    const char *ordering;    /* "amd", "metis", "nesdis", "natural", ... (static string) */
    double analyse_seconds;  /* wall clock */
    double factor_seconds;
    double min_pivot_ratio;  /* min_j d_j / A_jj */
    int min_pivot_row;       /* original row of that pivot */
} osdm_spd_info;

typedef struct osdm_spd_solver osdm_spd_solver;

void osdm_spd_options_default(osdm_spd_options *opt);

/* Builds A (n x n) from nnz triplets (row[k], col[k], val[k]), 0-based,
 * interpreted as opt->input says (opt NULL = defaults), and factorises it.
 * row, col, val may be NULL when nnz == 0 (which is then refused as not
 * positive definite). On success *out is a new solver (free it with
 * osdm_spd_solver_destroy); on failure *out is NULL and err says why. */
osdm_status osdm_spd_solver_create(int n, size_t nnz, const int *row, const int *col, const double *val,
                                   const osdm_spd_options *opt, osdm_spd_solver **out, osdm_error *err);

/* Solves A X = B for nrhs >= 0 right-hand sides. b and x are n x nrhs,
 * column-major, leading dimension n. x == b solves in place; otherwise the two
 * must not overlap. b must be finite (else OSDM_ERR_INVALID_ARGUMENT); a
 * non-finite solution gives OSDM_ERR_NUMERICAL (x then holds it as computed).
 * Columns are solved in blocks that bound the workspace to about 32 MB. */
osdm_status osdm_spd_solver_solve(osdm_spd_solver *s, int nrhs, const double *b, double *x, osdm_error *err);

/* y = A x for nrhs columns (n x nrhs column-major each; y must not overlap x). */
osdm_status osdm_spd_solver_multiply(const osdm_spd_solver *s, int nrhs, const double *x, double *y, osdm_error *err);

/* Residual check: *max_rel = max over columns c of ||b_c - A x_c||_2 / ||b_c||_2
 * (the absolute norm ||A x_c||_2 for a zero column b_c). */
osdm_status osdm_spd_solver_residual(const osdm_spd_solver *s, int nrhs, const double *b, const double *x,
                                     double *max_rel, osdm_error *err);

int osdm_spd_solver_size(const osdm_spd_solver *s);
void osdm_spd_solver_get_info(const osdm_spd_solver *s, osdm_spd_info *info);

/* NULL is a no-op. */
void osdm_spd_solver_destroy(osdm_spd_solver *s);

/* create + solve + destroy. x == b allowed. */
osdm_status osdm_spd_solve_once(int n, size_t nnz, const int *row, const int *col, const double *val,
                                const osdm_spd_options *opt, int nrhs, const double *b, double *x,
                                osdm_error *err);

#endif
