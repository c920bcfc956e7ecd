/* atlas.h (internal): the affine atlas of the spline domain (DESIGN 4.5): a 2-D
 * frame per face with its three corners laid out, the rigid (for the holomorphic
 * atlas: translation-only) map between the frames of the two faces of each
 * interior edge, and local development of a set of faces into one face's frame
 * by composing those maps. One representation serves the holomorphic atlas and
 * flat (cone) metrics given by edge lengths (osdm_atlas_from_metric). */
#ifndef OSDM_INTERNAL_ATLAS_H
#define OSDM_INTERNAL_ATLAS_H

#include "forms.h"
#include "mesh.h"

/* x' = R x + t with R = [[c, -s], [s, c]]. */
typedef struct osdm_rigid2 {
    double c, s, tx, ty;
} osdm_rigid2;

static inline void osdm_rigid2_apply(const osdm_rigid2 *m, const double x[2], double y[2])
{
    double a = m->c * x[0] - m->s * x[1] + m->tx, b = m->s * x[0] + m->c * x[1] + m->ty;
    y[0] = a;
    y[1] = b;
}
/* Rotation part only (vectors). */
static inline void osdm_rigid2_rotate(const osdm_rigid2 *m, const double x[2], double y[2])
{
    double a = m->c * x[0] - m->s * x[1], b = m->s * x[0] + m->c * x[1];
    y[0] = a;
    y[1] = b;
}
/* (a o b)(x) = a(b(x)). */
osdm_rigid2 osdm_rigid2_compose(const osdm_rigid2 *a, const osdm_rigid2 *b);
osdm_rigid2 osdm_rigid2_identity(void);

typedef struct osdm_atlas {
    int nf, nv;
    int translation_only;   /* 1 for the holomorphic atlas */
    double *corner;         /* 6 nf: corner k of face t at corner[6t + 2k], in t's frame */
    osdm_rigid2 *to_face;   /* 3 nf: for interior half-edge h, the map from face(twin h)'s frame into face(h)'s */
    unsigned char *in_domain; /* nf: face belongs to a component the atlas covers */
    unsigned char *flipped;   /* nf: the frame is not a valid chart (a zero of the form inside it, forms.c) */
    int *vertex_order;      /* nv: cone excess in units of 2 pi (0 regular, k for angle 2 pi (k+1)) */
    double *angle_sum;      /* nv: total angle of the frames at each vertex */
} osdm_atlas;

/* The atlas of the chosen holomorphic form: face t's frame puts corner 0 at the
 * origin and integrates the form along its edges. Faces of components the form
 * does not cover are outside the domain. */
osdm_status osdm_atlas_from_holomorphic(const osdm_mesh *m, const osdm_holomorphic *h, osdm_atlas *out,
                                        osdm_error *err);
/* The atlas of a flat metric given by its edge lengths (edge_length[e], ne,
 * e.g. osdm_conemetric_solve's): rigid transitions (translation_only = 0).
 * Face t's frame puts corner 0 at the origin, corner 1 on the +x axis at the
 * length of edge 01, corner 2 above the axis (y = 2 area / l01, Kahan's Heron
 * formula). to_face[h], for an interior half-edge whose two faces are both in
 * the domain, is the rigid map from face(twin h)'s frame into face(h)'s that
 * takes the shared edge's endpoints onto each other (rotation from the two
 * edge directions, normalised; translation matching the edge midpoints); the
 * identity elsewhere. flipped[t]: the lengths of domain face t violate the
 * (strict) triangle inequality (its corner 2 is then put on the axis).
 * angle_sum: total frame angle at each vertex over the domain faces.
 * vertex_order: copied when given (nv), else lround(angle_sum / 2 pi) - 1 at
 * vertices interior to the domain and 0 at its boundary. in_domain (nf) may be
 * NULL (every face). Errors: OSDM_ERR_INVALID_ARGUMENT for a length that is
 * not positive and finite on a domain face, OSDM_ERR_OUT_OF_MEMORY. */
osdm_status osdm_atlas_from_metric(const osdm_mesh *m, const double *edge_length, const unsigned char *in_domain,
                                   const int *vertex_order, osdm_atlas *out, osdm_error *err);
void osdm_atlas_free(osdm_atlas *a);

/* Total frame angle at each vertex over the domain faces (a->angle_sum, a->nv entries). */
void osdm_atlas_angle_sums(const osdm_mesh *m, osdm_atlas *a);

/* The signed angle at corner k of the frame triangle q (6 doubles): negative on a flipped face. */
double osdm_atlas_corner_angle(const double *q, int k);

/* The rigid map from face(g)'s frame into face(h)'s frame (g = twin h, two faces of
 * one edge, their corners already laid out) taking the shared edge's endpoints onto
 * each other: rotation from the two edge directions, translation matching the midpoints. */
osdm_rigid2 osdm_atlas_rigid_across(const osdm_atlas *a, int h, int g);

/* Lays the neighbourhood of each singular point (vertex[i], order[i] >= 1) of a
 * translation atlas out again as one clean cone of angle 2 pi (order + 1) at that
 * vertex or a neighbour (singular_layout.c; vertex[i] is updated to the cone's
 * vertex): no flipped faces, no other singular vertex, the cone's neighbours
 * evenly around it. Points where that fails are left as they were.
 * *regularized (may be NULL): how many were laid out. */
osdm_status osdm_atlas_regularize_singular(const osdm_mesh *m, osdm_atlas *a, int *vertex, const int *order,
                                           int n, int *regularized, osdm_error *err);

/* Faces sharing a vertex with `face` (itself first, then in a deterministic
 * order); writes at most cap ids, returns the count (which may exceed cap). */
int osdm_atlas_face_ring(const osdm_mesh *m, int face, int *faces, int cap);

/* Develops `faces` (a list that contains `face` and is connected through shared
 * edges) into face's frame: maps[i] takes faces[i]'s frame into face's frame.
 * Fails (OSDM_ERR_INVALID_ARGUMENT) if some face cannot be reached. */
osdm_status osdm_atlas_develop(const osdm_mesh *m, const osdm_atlas *a, int face, const int *faces, int nfaces,
                               osdm_rigid2 *maps, osdm_error *err);

#endif
