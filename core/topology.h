/* topology.h (internal): homology generators by tree-cotree (Eppstein 2003).
 *
 * Per component: a Dijkstra shortest-path tree T of the vertices (edge lengths),
 * then a maximum spanning tree of the dual graph over edges not in T, weighted by
 * the length of the loop each edge would close (greedy short basis, Erickson and
 * Whittlesey). For surfaces with boundary the dual graph has one extra node, the
 * outside, reached across boundary edges. The edges in neither tree close the
 * generators: 2g per closed component, 2g + b - 1 with b > 0 boundary loops.
 * Generator i's loop crosses dual cycle j only if i == j, once: the closed 1-form
 * that is dual_sign on dual cycle j's edges (and 0 elsewhere) has period +-delta_ij
 * on loop i. A dual cycle of an open component may pass through the outside node:
 * it then leaves across one boundary edge and comes back across another.
 */
#ifndef OSDM_INTERNAL_TOPOLOGY_H
#define OSDM_INTERNAL_TOPOLOGY_H

#include "mesh.h"

typedef struct osdm_homology {
    int nloops;
    int *loop_comp;        /* nloops: component of each generator */
    int *loop_offset;      /* nloops + 1, into loop_vert / loop_edge / loop_sign */
    int *loop_vert;        /* closed vertex path: edge k joins loop_vert[k] to loop_vert[k+1] (cyclically) */
    int *loop_edge;        /* the edges of the path */
    signed char *loop_sign;/* +1: edge k is walked along edge_he[edge]'s direction, -1: against it */
    int *dual_offset;      /* nloops + 1, into dual_edge / dual_sign */
    int *dual_edge;        /* edges the dual cycle crosses, in order */
    signed char *dual_sign;/* +1: crossed from face(edge_he[e]) (its left) to the other side, -1: the reverse */
} osdm_homology;

osdm_status osdm_homology_compute(const osdm_mesh *m, osdm_homology *out, osdm_error *err);
void osdm_homology_free(osdm_homology *h);

#endif
