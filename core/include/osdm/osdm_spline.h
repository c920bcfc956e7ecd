/* osdm_spline.h: the manifold spline over a validated mesh: construction, its
 * control net (reduced control points made from base vertices by a stencil
 * table), one patch per evaluable face, basis weights with derivatives, and
 * batched evaluation.
 *
 * Parameters follow OpenSubdiv's triangle convention: on face f (triangle index
 * after fan triangulation), corner 0 is (u, v) = (0, 0), corner 1 is (1, 0),
 * corner 2 is (0, 1); derivatives are with respect to that u and v.
 *
 * A face is evaluable when the spline covers it (faces touching a singular point
 * may not be, until singular regions are filled). Evaluating a point of a
 * non-evaluable face gives NaN outputs for that point and the call returns
 * OSDM_ERR_NOT_EVALUABLE naming the first such face, after all other points are done.
 * Faces of components the atlas does not cover (closed genus 0 for now) are
 * not evaluable either.
 *
 * (u, v) outside the triangle (a few ulps, or a little more) are evaluated in
 * the same face's development of its neighbourhood: meaningful near the face,
 * not far from it.
 *
 * Thread safety: a spline is immutable after creation. Concurrent calls are safe;
 * calls that need scratch memory take an osdm_spline_workspace (one per thread),
 * or, given NULL, borrow one from a small pool inside the spline that keeps scratch
 * warm between calls (guarded by atomic flags; osdm_spline_evaluate uses it too).
 */
#ifndef OSDM_SPLINE_H
#define OSDM_SPLINE_H

#include "osdm/osdm_error.h"
#include "osdm/osdm_mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct osdm_spline osdm_spline;
typedef struct osdm_spline_workspace osdm_spline_workspace;

typedef enum osdm_atlas_kind {
    OSDM_ATLAS_AUTO = 0,        /* holomorphic for closed genus >= 1, cone metric otherwise */
    OSDM_ATLAS_HOLOMORPHIC = 1,
    OSDM_ATLAS_CONE = 2
} osdm_atlas_kind;

/* Where control points come from (the stencils from base vertices). */
typedef enum osdm_control_kind {
    OSDM_CONTROL_GREVILLE = 0, /* the mesh (piecewise linear) at each control point's Greville site:
                                  the spline hugs the polyhedron and bends in narrow strips along
                                  its edges (smooth, but faceted: curvature spikes there) */
    OSDM_CONTROL_FIT = 1       /* a moving-least-squares polynomial through the nearby vertices, taken
                                  at each control point's knots (its blossom): a fair surface that
                                  approximates the vertices, as Loop's does. On components without
                                  singular points and of Euler characteristic >= 0 (tori, disks,
                                  annuli) a cubic in the chart; on components with zeros of the
                                  holomorphic form or a boundary of negative Euler characteristic a
                                  quadratic in the tangent plane at each control point's site,
                                  on genus-0 components the same blended into the Greville
                                  points between 5 and 10 edge lengths from the pole (Greville
                                  nearer); components with a cone of the flat metric keep the
                                  Greville points (fills at cones and poles took fitted
                                  positions badly) */
} osdm_control_kind;

typedef struct osdm_spline_options {
    int degree;                   /* 2 or 3; 0 selects 3 (1 and 4..8 work, untested) */
    osdm_atlas_kind atlas;
    double knot_fraction;         /* knot cloud radius / distance to the nearest opposite edge; <= 0: 0.2 */
    const double *holomorphic_coefficients; /* optional explicit choice of form (see forms.h) */
    int num_holomorphic_coefficients;
    int threads;                  /* construction threads; 0 = all available */
    int chart_faces;              /* faces per shared development (memory / speed trade-off, see
                                     core/patch.h); 0 = default, 1 = one development per face */
    int singular_refinement;      /* holomorphic atlas: rounds of 1-to-4 refinement of the star of
                                     each singular point, its new vertices placed at their edges'
                                     midpoints in the uniformising coordinate (the zeros stay
                                     put): smaller singular disks; 0 = none; default
                                     OSDM_SPLINE_DEFAULT_SINGULAR_REFINEMENT. Ignored on meshes
                                     that also take the cone metric. */
    int compact;                  /* 1: no compiled evaluation cells (core/dms_cells.h): about half
                                     the memory per patch, evaluation 2-3x slower; same results
                                     up to rounding (the cells' core polynomial vs the recurrence).
                                     0 (default): cells up to OSDM_SPLINE_CELLS_MAX_FACES faces,
                                     none above (a 10^6-face mesh would need ~30 GB with them) */
    osdm_control_kind control_points; /* default OSDM_CONTROL_FIT (Greville where it does not apply) */
    int uniform_form;             /* holomorphic atlas: 1 takes the most uniform form wherever its zeros
                                     fall; 0 (default) moves the zeros off sharp bends of the mesh
                                     when the uniform form puts one there (zero placement, see
                                     core/forms.h). Ignored with explicit coefficients. */
} osdm_spline_options;

#define OSDM_SPLINE_CELLS_MAX_FACES 250000
#define OSDM_SPLINE_DEFAULT_SINGULAR_REFINEMENT 1

void osdm_spline_options_default(osdm_spline_options *opt);

/* Builds the spline: homology, affine atlas, knot clouds, control net, patch
 * table. The atlas: OSDM_ATLAS_HOLOMORPHIC integrates a holomorphic 1-form
 * (explicit coefficients or the uniformity criterion, see core/forms.h) on the
 * closed components of genus >= 1 (a mesh without one fails with
 * OSDM_ERR_TOPOLOGY); OSDM_ATLAS_CONE solves for a flat metric conformal to the
 * mesh's (core/conemetric.h) on every component: none of genus 1, one cone of
 * angle 2 pi (2g - 1) on genus g >= 2, the boundary's own curvature on a
 * component with boundary; OSDM_ATLAS_AUTO takes the holomorphic atlas where it
 * exists and the cone metric on the other components. Components with boundary
 * get a phantom strip beyond it (core/phantom.h) so that the spline reaches the
 * boundary. Closed genus-0 components are not covered yet (OSDM_ERR_TOPOLOGY
 * when nothing else is). The mesh must outlive the spline. */
osdm_status osdm_spline_create(const osdm_mesh *mesh, const osdm_spline_options *opt, osdm_spline **out,
                               osdm_error *err);
void osdm_spline_destroy(osdm_spline *s);

int osdm_spline_degree(const osdm_spline *s);
int osdm_spline_num_faces(const osdm_spline *s);            /* triangles of the mesh */
int osdm_spline_num_base_vertices(const osdm_spline *s);    /* vertices of the mesh */
int osdm_spline_num_control_points(const osdm_spline *s);
int osdm_spline_num_patches(const osdm_spline *s);          /* evaluable faces */
int osdm_spline_face_evaluable(const osdm_spline *s, int face);

/* Control points from base vertices, a stencil table in CSR form:
 * control point i = sum_{k = offsets[i]}^{offsets[i+1]-1} weights[k] * base[indices[k]].
 * The arrays belong to the spline. */
void osdm_spline_control_stencils(const osdm_spline *s, const int **offsets, const int **indices,
                                  const double **weights);
/* control[i * ncomp + c] from base[v * ncomp + c], any ncomp >= 1. */
osdm_status osdm_spline_control_values(const osdm_spline *s, const double *base, int ncomp, double *control,
                                       osdm_error *err);

/* The patch of a face: its control points (indices into the control net); the
 * count is the patch's true size. Returns 0 for a non-evaluable face. */
int osdm_spline_patch_vertices(const osdm_spline *s, int face, const int **cvs);
/* Patch type of a face: OSDM_PATCH_SPLINE (the manifold spline), OSDM_PATCH_FILL
 * (a face at a singular point: the spline blended with the singular disk's fill,
 * core/fill.h), or -1 for a non-evaluable face. */
#define OSDM_PATCH_SPLINE 0
#define OSDM_PATCH_FILL 1
int osdm_spline_patch_type(const osdm_spline *s, int face);
/* Largest patch size over all faces (for sizing weight arrays). */
int osdm_spline_max_patch_size(const osdm_spline *s);
/* 1 if (u, v) of the face is evaluated by the core fast path (one Bezier
 * triangle, no knot line nearby), 0 otherwise (full DMS recurrence, or not evaluable). */
int osdm_spline_fast_path(const osdm_spline *s, int face, double u, double v);

osdm_status osdm_spline_workspace_create(const osdm_spline *s, osdm_spline_workspace **out, osdm_error *err);
void osdm_spline_workspace_destroy(osdm_spline_workspace *ws);

/* Basis weights of the face's patch at (u, v): each non-NULL array receives
 * osdm_spline_patch_vertices(face) weights. ws may be NULL. */
osdm_status osdm_spline_evaluate_basis(const osdm_spline *s, int face, double u, double v, double *wP, double *wDu,
                                       double *wDv, double *wDuu, double *wDuv, double *wDvv,
                                       osdm_spline_workspace *ws, osdm_error *err);

/* Batched evaluation of npoints (faces[i], uv[2i], uv[2i+1]) on control-point data
 * control[cp * ncomp + c]. Each non-NULL output gets npoints * ncomp values. Runs
 * on `threads` threads (0 = all); results do not depend on the thread count. */
typedef struct osdm_eval_output {
    double *P, *Du, *Dv, *Duu, *Duv, *Dvv;
} osdm_eval_output;

osdm_status osdm_spline_evaluate(const osdm_spline *s, int npoints, const int *faces, const double *uv,
                                 const double *control, int ncomp, const osdm_eval_output *out, int threads,
                                 osdm_error *err);

/* Singular points of the atlas (zeros of the holomorphic form, cones). */
typedef struct osdm_spline_singular_point {
    int vertex;
    int order;          /* k: the total angle there is 2 pi (k + 1) */
    int component;
    double cone_angle;  /* 2 pi (k + 1) */
} osdm_spline_singular_point;

int osdm_spline_num_singular_points(const osdm_spline *s);
osdm_spline_singular_point osdm_spline_singular_point_at(const osdm_spline *s, int i);

/* Share of the surface area (measured on the spline of the mesh's own positions)
 * inside the singular disks (the fills' radius r2, see core/fill.h). Costs a few
 * evaluations per face. 0 for a mesh without positions. */
osdm_status osdm_spline_singular_area_fraction(const osdm_spline *s, double *fraction, osdm_error *err);

/* Figures for `osdm info`. */
typedef struct osdm_spline_info {
    int degree;
    int control_points;
    int patches;
    int fill_patches;
    int max_patch_size;
    double knot_min_margin;       /* min area(Delta^I_beta) / area(I) */
    int knot_violations;          /* margins <= 1e-3 */
    double knot_fraction;         /* the knot radius fraction used */
    double core_area_fraction;    /* share of the patches' area evaluated by the Bezier fast path */
    int charts;                   /* shared developments (DMS domains) */
    double memory_bytes;          /* everything evaluation needs (control net, patches, DMS graphs) */
    double memory_bytes_graph;    /* of which the compiled DMS graphs */
    double workspace_bytes;       /* evaluation scratch of one thread that has touched every face */
    int compiled_cells;           /* 1: evaluation uses the compiled cells (see osdm_spline_options.compact) */
    int holomorphic_components;   /* components covered by the holomorphic atlas */
    int cone_components;          /* components covered by the flat cone-metric atlas */
    int uncovered_components;     /* components neither covers (closed genus 0 for now) */
    int phantom_faces;            /* faces of the phantom strip beyond the boundary (core/phantom.h) */
    int boundary_weak_vertices;   /* boundary vertices the strip could not extend (their faces not evaluable) */
    double cone_metric_residual;  /* max |angle sum - target| of the flat metric (0 without one) */
    double cone_angle_error;      /* max |total angle - 2 pi (2g - 1)| at its cones, in the atlas frames */
    int cone_metric_iterations;   /* its Newton steps */
    int control_kind;             /* osdm_control_kind the control points were made with */
    int control_fitted;           /* control points with fitted stencils (OSDM_CONTROL_FIT; 0 for a saved spline) */
    double seconds_homology, seconds_conformal, seconds_atlas, seconds_knots, seconds_control_net,
        seconds_patches;
} osdm_spline_info;

void osdm_spline_get_info(const osdm_spline *s, osdm_spline_info *info);

#ifdef __cplusplus
}
#endif
#endif
