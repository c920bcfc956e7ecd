/* dms_internal.h (internal to dms.c and dms_cells.c): the layout of a compiled
 * DMS domain (its node graph) and of an evaluation workspace, shared by the
 * graph walk (dms.c) and the per-cell compiled evaluation (dms_cells.c). */
#ifndef OSDM_INTERNAL_DMS_INTERNAL_H
#define OSDM_INTERNAL_DMS_INTERNAL_H

#include <stdint.h>

#include "dms.h"
#include "simplex.h"

/* One simplex spline M(u|S) of the graph: one cache line (the array is
 * 64-byte aligned). The corners of W (k > 0) or of the triangle (k == 0,
 * counter-clockwise) are knot ids into the domain's knot array, so that the
 * knot coordinates the recurrence reads are those few of one neighbourhood. */
typedef struct dms_node {
    float bb[4];     /* xmin, xmax, ymin, ymax of S, rounded outwards */
    int child[3];    /* k > 0: node of S \ w_j */
    int k;           /* degree, -1 for a node that is identically 0 */
    int w[3];        /* k > 0: W (osdm_simplex_lambda_coefs's w0, w1, w2); k == 0: the corners */
    int hull_off;    /* k > 0: edges hull[hull_off .. hull_off + hull_n - 1] of the convex hull of S */
    double inv;      /* k > 0: 1 / D of osdm_simplex_lambda_coefs; k == 0: 1 / area */
    int hull_n;
    int pad_;
} dms_node;

/* The coefficients of osdm_simplex_lambda_coefs (k > 0) or the corners and
 * 1 / area (k == 0) of node nd. */
static inline void dms_node_coefs(const double *knots, const dms_node *nd, double c[7])
{
    const double *a = knots + 2 * (size_t)nd->w[0], *b = knots + 2 * (size_t)nd->w[1], *e = knots + 2 * (size_t)nd->w[2];
    c[0] = a[0];
    c[1] = a[1];
    c[2] = b[0];
    c[3] = b[1];
    c[4] = e[0];
    c[5] = e[1];
    c[6] = nd->inv;
}

#define DMS_MAX_LOCAL (3 * (OSDM_DMS_MAX_DEGREE + 1))

struct osdm_dms_domain {
    int n, nv, nf, ncoef;
    double *verts;   /* 2 nv */
    int *faces;      /* 3 nf */
    double *knots;   /* 2 nv (n+1): all t_{v,j}, j = 0..n */
    int nnodes;
    dms_node *nodes; /* 64-byte aligned */
    double *hull;    /* 3 per hull edge */
    int nhull, hull_cap;
    int *top;        /* nf ncoef: node of V^I_beta */
    double *top_area;/* nf ncoef: area(Delta^I_beta) */
    double *face_bb; /* 4 nf */
};

struct osdm_dms_workspace {
    const osdm_dms_domain *d;
    uint32_t cur;
    uint32_t *stamp; /* nnodes */
    double *val;     /* 6 nnodes: the graph walk's memo (valid where stamp == cur) */
    double *zval;    /* 6 nnodes: the compiled cells' values, all 0 between evaluations (dms_cells.c) */
};

#endif
