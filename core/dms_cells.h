/* dms_cells.h (internal): the DMS basis of a few faces of a domain compiled
 * per cell of a quadtree over a triangle (DESIGN 4.10), for fast evaluation
 * of one patch.
 *
 * The triangle is given by its corners q0, q1, q2 in the domain's plane and
 * parametrised as x = (1-u-v) q0 + u q1 + v q2 (OpenSubdiv's (u, v), computed
 * exactly so by the evaluator). A quadtree over the (u, v) unit square,
 * clipped to u + v <= 1, is refined where knot lines cross it. Every leaf
 * lists, in evaluation order, only the simplex splines (graph nodes) whose
 * support meets the leaf, and for each degree-0 node only the half-open edge
 * tests that are not settled on the whole leaf (with a margin far above
 * rounding). A node whose children are all zero on a leaf is dropped; a live
 * node records which of its children are live. So a point of the leaf
 * computes exactly the arithmetic of the graph walk (dms.c) minus the work
 * whose result is known to be 0 or a constant: the values are the same bit
 * for bit (up to the sign of a zero).
 *
 * A leaf crossed by no knot line where the same degree-0 pieces are inside as
 * at a given core point is marked `core`: there the spline is the core
 * polynomial, which the patch layer evaluates in Bezier form instead.
 *
 * Memory: a leaf costs 4 bytes per live node and 2 per live basis function;
 * the refinement trades expected time per point (uniform points over the
 * triangle) against bytes, with a fixed exchange rate, and stops at a fixed
 * depth, so the size per patch is bounded.
 *
 * Thread safety: a cells object is immutable after creation; evaluation uses
 * the caller's osdm_dms_workspace (its value array) only.
 */
#ifndef OSDM_INTERNAL_DMS_CELLS_H
#define OSDM_INTERNAL_DMS_CELLS_H

#include <stddef.h>
#include <stdint.h>

#include "dms.h"
#include "osdm/osdm_error.h"

typedef struct osdm_dms_cells osdm_dms_cells;
typedef struct osdm_dms_cells_scratch osdm_dms_cells_scratch;

/* Leaf kinds. */
#define OSDM_DMS_CELL_PROGRAM 0 /* evaluate the leaf's program */
#define OSDM_DMS_CELL_CORE 1    /* the core polynomial (and the program is empty) */

/* Scratch of one building thread, for domains of up to max_nodes nodes. */
osdm_status osdm_dms_cells_scratch_create(int max_nodes, osdm_dms_cells_scratch **out, osdm_error *err);
void osdm_dms_cells_scratch_destroy(osdm_dms_cells_scratch *s);

/* Compiles the basis functions of faces[0 .. nfaces-1] of d (nfaces <= 1024, the
 * degree's ncoef <= 64) over the triangle q (6 doubles). core_uv: a point (u, v)
 * of the patch's core, or NULL when there is none. basis_cp: the control point
 * of each basis function (i, beta) at [i * ncoef + beta] (for
 * osdm_dms_cells_eval_data), or NULL. *out is NULL (and OSDM_OK
 * returned) when the domain is too large for the encoding; then callers fall
 * back to the graph walk. */
osdm_status osdm_dms_cells_create(const osdm_dms_domain *d, int nfaces, const int *faces, const double q[6],
                                  const double *core_uv, const int *basis_cp, osdm_dms_cells_scratch *s,
                                  osdm_dms_cells **out, osdm_error *err);
void osdm_dms_cells_destroy(osdm_dms_cells *c);
size_t osdm_dms_cells_bytes(const osdm_dms_cells *c);
int osdm_dms_cells_num_leaves(const osdm_dms_cells *c);

/* The leaf holding (u, v), or -1 outside the compiled region (0 <= u, v <= 1, u + v <= 1 + 1e-12). */
static inline int osdm_dms_cells_locate_tree(const int32_t *tree, int32_t root, double u, double v)
{
    if (!(u >= 0.0 && v >= 0.0 && u <= 1.0 && v <= 1.0 && u + v <= 1.0 + 1e-12)) return -1;
    int32_t r = root;
    double cu = 0.0, cv = 0.0, s = 1.0;
    while (r >= 0) {
        s *= 0.5;
        int qi = (u >= cu + s) | ((v >= cv + s) << 1);
        if (qi & 1) cu += s;
        if (qi & 2) cv += s;
        r = tree[4 * r + qi];
    }
    return r == INT32_MIN ? -1 : -(r + 1);
}
/* The same on a cells object; *kind gets the leaf's kind (OSDM_DMS_CELL_PROGRAM or
 * OSDM_DMS_CELL_CORE), -1 with no leaf. */
int osdm_dms_cells_locate(const osdm_dms_cells *c, double u, double v, int *kind);

/* Evaluates leaf `leaf` (a program leaf) at the domain point x (x computed
 * from (u, v) as above): the basis functions that may be nonzero there, as
 * *ntop entries top[k] = (i << 6) | beta (i indexes faces[] given at
 * creation, beta the basis index), in increasing order, with values
 * vals[6 * k + c] (the layout of osdm_dms_eval_faces: N, Nx, Ny, Nxx, Nxy,
 * Nyy; derivatives beyond nderiv are 0). Every other basis function of the
 * faces is 0 at x. */
void osdm_dms_cells_eval(const osdm_dms_domain *d, const osdm_dms_cells *c, int leaf, const double x[2], int nderiv,
                         double *vals, const uint16_t **top, int *ntop, osdm_dms_workspace *ws);

/* The same summed on control data (created with basis_cp): out[r * ncomp + k] =
 * sum over the listed basis functions, in their order, of value_r * (control[cp *
 * ncomp + k] - ref[k]), skipping those whose rows 0 .. 5 are all 0 (the sums of
 * osdm_patch_eval), rows r < 1, 3 or 6 for nderiv 0, 1, 2. */
void osdm_dms_cells_eval_data(const osdm_dms_domain *d, const osdm_dms_cells *c, int leaf, const double x[2],
                              int nderiv, const double *control, int ncomp, const double *ref, double *out,
                              osdm_dms_workspace *ws);

#endif
