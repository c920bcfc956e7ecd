/* zero_sites.h (internal): how well each vertex suits a zero of the holomorphic form
 * (forms.h, zero placement). Near a zero the spline is the singular disk's fill blended
 * into Greville control points, which follow the mesh: the surface there is as smooth as
 * the mesh is gentle. A vertex's score is the sharpest bend of the mesh in its star:
 * over the edges of its star's faces, the dihedral angle over the smaller height of the
 * two faces onto the edge (the spline turns across an edge within a strip about that
 * wide, so this is a curvature), relative to the 95th percentile of that figure over the
 * component's edges. 1 means "bends like the mesh's sharper edges", 0 flat. */
#ifndef OSDM_INTERNAL_ZERO_SITES_H
#define OSDM_INTERNAL_ZERO_SITES_H

#include "error.h"
#include "mesh.h"

/* score[v] for the vertices of component comp (others untouched); the mesh needs
 * positions. */
osdm_status osdm_zero_site_scores(const osdm_mesh *m, int comp, double *score, osdm_error *err);

#endif
