/* spline_face.h (internal): the face layer of a spline (spline.c). An input face
 * is its own domain face, evaluated by the patch table or, on a genus-0 pole's
 * disk, by the pole's fill (pole.h); where the domain was refined (refine.h) it
 * is the union of its children: the child holding the point is evaluated and its
 * derivatives mapped back, and the face's control points are the union of the
 * children's. eval.c and singular_area.c go through it. */
#ifndef OSDM_INTERNAL_SPLINE_FACE_H
#define OSDM_INTERNAL_SPLINE_FACE_H

#include "patch.h"

/* 1 if input face f is an ordinary patch of the patch table with the same id (no
 * refinement, no pole): osdm_patch_eval applies to it directly. */
int osdm_spline_face_direct(const osdm_spline *s, int f);

/* Basis weights of evaluable input face f at (u, v): w[d * ncv + i] for control point
 * i of osdm_spline_patch_vertices(f) (ncv of them), rows P, Du, Dv, Duu, Duv, Dvv (rows
 * beyond nderiv: 0). w holds 6 * osdm_spline_max_patch_size(s). */
osdm_status osdm_spline_face_basis(const osdm_spline *s, int f, double u, double v, int nderiv, double *w,
                                   osdm_patch_ws *ws, osdm_error *err);

/* 1 if (u, v) of input face f lies in a singular disk (a cone's fill within r2, a pole's
 * disk beyond r_in). */
int osdm_spline_face_in_disk(const osdm_spline *s, int f, double u, double v);

#endif
