/* compare.h: the C entry points of the comparison harness (osdm_compare), used by
 * the osdm program's compare, bench, render and demo commands.
 *
 * osdm_compare_run measures the manifold spline against OpenSubdiv's Loop limit
 * surface on the same control mesh (DESIGN.md sections 6 and 7): distances
 * (Embree closest points on area-uniform samples and rays along their normals,
 * both directions, relative to the control mesh's bounding-box diagonal),
 * normal and curvature jumps across the mesh edges, non-C2 point counts, and cost
 * (construction time, P + Du + Dv evaluation throughput on one identical point
 * set, one thread and all threads, median of alternating repetitions). When the
 * spline cannot be built (core without it yet, or a failure) the Loop and control
 * figures are still produced, the spline's are null, and
 * osdm_compare_result_spline_error says why. Optionally writes an HTML report.
 *
 * With atlas_pair = 1 (`osdm compare --cone-vs-holomorphic`, closed meshes of genus
 * >= 1) the spline is also built on both atlases, the holomorphic one (the 1-form's
 * zeros) and the flat cone metric (one cone of angle 2 pi (2g - 1)), and the two are
 * measured against each other (atlas_pair_ keys, a report section); when either
 * cannot be built its figures are null and osdm_compare_result_atlas_pair_error
 * says why.
 *
 * Thread counts: 0 means all hardware threads. Progress goes to stderr when asked
 * (progress = 1) or, with progress = -1, when stderr is a terminal.
 */
#ifndef OSDM_COMPARE_H
#define OSDM_COMPARE_H

#include <stdio.h>

#include "osdm/osdm_error.h"
#include "osdm/osdm_mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct osdm_compare_options {
    int rate;                 /* tessellation rate per face for distances (default 8) */
    int samples;              /* area-uniform samples per direction and pair (default 60000) */
    unsigned long long seed;  /* sampling seed (default 1) */
    int isolation;            /* Loop feature-adaptive isolation level (default 3) */
    int degree;               /* spline degree, 2 or 3 (default 3) */
    int atlas;                /* osdm_atlas_kind (default auto) */
    int control;              /* osdm_control_kind (default fit, as the library's) */
    int threads;              /* 0 = all */
    int edge_points;          /* smoothness points per interior edge (default 5) */
    int bench_points;         /* throughput point set size (default 100000) */
    int bench_repeats;        /* repetitions, median reported (default 5) */
    int distances;            /* 1: measure distances (default) */
    int smoothness;           /* 1: measure jumps (default) */
    int bench;                /* 1: measure throughput (default) */
    const char *report_dir;   /* non-NULL: write report_dir/index.html and its images */
    const char *mesh_name;    /* shown in the report and JSON */
    int render_width, render_height; /* report images (default 640 x 480) */
    int progress;             /* -1 auto, 0 off, 1 on */
    int atlas_pair;           /* 1: also compare the holomorphic-atlas and cone-atlas splines (default 0) */
} osdm_compare_options;

void osdm_compare_options_default(osdm_compare_options *opt);

typedef struct osdm_compare_result osdm_compare_result;

/* OSDM_OK with *out set whenever the Loop side could be measured (even when the
 * spline could not: see osdm_compare_result_spline_error). */
osdm_status osdm_compare_run(const osdm_mesh *mesh, const osdm_compare_options *opt, osdm_compare_result **out,
                             osdm_error *err);
void osdm_compare_result_destroy(osdm_compare_result *r);

/* One JSON object with every figure (NaN as null); owned by the result. */
const char *osdm_compare_result_json(const osdm_compare_result *r);
/* A figure by its JSON key; NaN when absent or null. */
double osdm_compare_result_value(const osdm_compare_result *r, const char *key);
/* OSDM_OK when the spline was measured; otherwise its status, with err filled. */
osdm_status osdm_compare_result_spline_error(const osdm_compare_result *r, osdm_error *err);
/* OSDM_OK when the atlas pair was not asked for or both of its splines were built;
 * otherwise the first failure's status, with err filled ("cone atlas: ..."). */
osdm_status osdm_compare_result_atlas_pair_error(const osdm_compare_result *r, osdm_error *err);
/* A short human-readable table (what `osdm demo` prints). */
void osdm_compare_result_print_table(const osdm_compare_result *r, FILE *f);
/* Non-fatal problems (e.g. a report image that could not be written), one per line; "" when none. */
const char *osdm_compare_result_warnings(const osdm_compare_result *r);

typedef enum osdm_render_surface {
    OSDM_RENDER_SPLINE = 0,
    OSDM_RENDER_LOOP = 1,
    OSDM_RENDER_CONTROL = 2
} osdm_render_surface;

typedef struct osdm_render_options {
    int surface;              /* osdm_render_surface (default spline) */
    int width, height;        /* default 800 x 600 */
    double azimuth, elevation;/* degrees (default 25, 20) */
    double distance;          /* factor on the automatic camera distance (default 1) */
    int rate;                 /* tessellation rate (default 6) */
    int isolation;            /* Loop isolation level (default 3) */
    int degree, atlas, threads;
    double checker;           /* > 0: checkerboard of about N x N squares from the holomorphic chart */
    int markers;              /* 1: mark the surface's non-C2 points */
    int progress;             /* -1 auto, 0 off, 1 on */
} osdm_render_options;

void osdm_render_options_default(osdm_render_options *opt);
osdm_status osdm_render_mesh(const osdm_mesh *mesh, const osdm_render_options *opt, const char *png_path,
                             osdm_error *err);

/* 1 when the spline implementation is linked into this build. */
int osdm_compare_spline_available(void);

#ifdef __cplusplus
}
#endif
#endif
