/* mesh.h (internal): the half-edge layout of a validated triangle mesh.
 *
 * Half-edge h = 3*t + k is corner k of triangle t going to corner k+1, so next,
 * prev and face are arithmetic; twin, edge and the per-vertex outgoing half-edge
 * are arrays. Triangles are consistently oriented (CCW seen from outside).
 */
#ifndef OSDM_INTERNAL_MESH_H
#define OSDM_INTERNAL_MESH_H

#include <math.h>
#include <stddef.h>

#include "osdm/osdm_mesh.h"

struct osdm_mesh {
    int nv;              /* vertices as given */
    int nv_used;
    int nf;              /* triangles */
    int ne;              /* undirected edges */
    int npoly;           /* input faces */
    int nreoriented;     /* triangles whose orientation was flipped on input */
    double *pos;         /* 3 * nv; NULL: no positions, the domain metric is equilateral */
    int *tri;            /* 3 * nf */
    int *tri_poly;       /* nf: input face */
    int *twin;           /* 3 * nf: opposite half-edge, -1 on the boundary */
    int *he_edge;        /* 3 * nf: undirected edge id */
    int *edge_he;        /* ne: one half-edge; the boundary one when the edge is on the boundary */
    int *vert_he;        /* nv: outgoing half-edge; for a boundary vertex the one with twin -1; -1 if unused */
    int ncomp;
    int *tri_comp;       /* nf */
    int *vert_comp;      /* nv, -1 for unused */
    osdm_component_info *comp; /* ncomp */
    int nloops;          /* boundary loops */
    int *loop_offset;    /* nloops + 1 */
    int *loop_he;        /* boundary half-edges (twin -1), each loop in order: dest of one is origin of the next */
    int *loop_comp;      /* nloops */
};

static inline int osdm_he_next(int h) { return h - h % 3 + (h % 3 + 1) % 3; }
static inline int osdm_he_prev(int h) { return h - h % 3 + (h % 3 + 2) % 3; }
static inline int osdm_he_face(int h) { return h / 3; }
static inline int osdm_he_origin(const osdm_mesh *m, int h) { return m->tri[h]; }
static inline int osdm_he_dest(const osdm_mesh *m, int h) { return m->tri[osdm_he_next(h)]; }
/* Next outgoing half-edge of the same vertex, counter-clockwise; -1 past a boundary. */
static inline int osdm_he_rotate_ccw(const osdm_mesh *m, int h) { return m->twin[osdm_he_prev(h)]; }

/* (b - a) x (c - a) for the positions of vertices a, b, c: the normal of triangle a, b, c times
 * twice its area. */
static inline void osdm_mesh_tri_cross(const double *pos, int a, int b, int c, double n[3])
{
    const double *p = pos + 3 * (size_t)a, *q = pos + 3 * (size_t)b, *r = pos + 3 * (size_t)c;
    const double x[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, y[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    n[0] = x[1] * y[2] - x[2] * y[1];
    n[1] = x[2] * y[0] - x[0] * y[2];
    n[2] = x[0] * y[1] - x[1] * y[0];
}

/* Length of half-edge h in the domain metric (1 for the equilateral metric). */
static inline double osdm_mesh_he_length(const osdm_mesh *m, int h)
{
    if (!m->pos) return 1.0;
    const double *a = m->pos + 3 * osdm_he_origin(m, h), *b = m->pos + 3 * osdm_he_dest(m, h);
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

#endif
