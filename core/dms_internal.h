/* dms_internal.h (internal to dms.c and dms_cells.c): the layout of a compiled
 * DMS domain (its node graph) and of an evaluation workspace, shared by the
 * graph walk (dms.c) and the per-cell compiled evaluation (dms_cells.c). */
#ifndef OSDM_INTERNAL_DMS_INTERNAL_H
#define OSDM_INTERNAL_DMS_INTERNAL_H

#include <stdint.h>

#include "dms.h"
#include "simplex.h"

/* One simplex spline M(u|S) of the graph, split in the part every visit reads
 * (32 bytes: the box test and the links) and the part only evaluated nodes read. */
typedef struct dms_node {
    float bb[4];     /* xmin, xmax, ymin, ymax of S, rounded outwards */
    int child[3];    /* k > 0: node of S \ w_j */
    int k;           /* degree, -1 for a node that is identically 0 */
} dms_node;

typedef struct dms_coef {
    double p[OSDM_SIMPLEX_NCOEF]; /* k > 0: lambda coefficients (simplex_lambda_coefs);
                                     k == 0: the corners, counter-clockwise, then 1 / area */
    int hull_off;    /* k > 0: edges hull[hull_off .. hull_off + hull_n - 1] of the convex hull of S */
    int hull_n;
} dms_coef;

#define DMS_MAX_LOCAL (3 * (OSDM_DMS_MAX_DEGREE + 1))

struct osdm_dms_domain {
    int n, nv, nf, ncoef;
    double *verts;   /* 2 nv */
    int *faces;      /* 3 nf */
    double *knots;   /* 2 nv (n+1): all t_{v,j}, j = 0..n */
    int nnodes;
    dms_node *nodes;
    dms_coef *coefs;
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
