/* patch.h (internal): the patch table of the manifold spline (DESIGN 4.10): one
 * patch per evaluable face, its control points, its development into a planar
 * DMS domain, the core-Bezier fast path, and the evaluation of one point.
 * Also declares the internal view of an osdm_spline (implemented in spline.c)
 * that eval.c, the tests and the tools use.
 *
 * Evaluable face I: in the atlas domain, no corner a singular vertex (atlas
 * vertex_order != 0) other than one cone (fill.h), every face of its ring
 * (faces sharing a vertex with I, osdm_atlas_face_ring, less the faces the
 * sector rule drops around a cone corner: osdm_cones_face_ring) with a
 * positively oriented frame and valid knots (every area(Delta^J_beta) > 0),
 * and the ring develops (osdm_atlas_develop) with every vertex landing at one
 * position. A face incident to a cone gets its own development (its sector
 * ring) and is a fill patch once the cone's whole star is evaluable: the spline
 * blended with the cone's fill polynomial (fill.h); otherwise it is not
 * evaluable (OSDM_PATCH_NO_FILL).
 *
 * Charts. Developments are shared: evaluable faces are grouped into charts of
 * at most `chart_faces` faces (BFS-grown, deterministic), each chart developed
 * once into its seed face's frame together with the rings of its faces, and
 * compiled into one osdm_dms_domain (the ring domains of neighbouring faces
 * overlap almost entirely, so one domain per face would store every simplex
 * spline about 13 times: 142 KB per face for n = 3). A chart whose development
 * does not put every vertex at one place (it wraps around a handle) is split
 * until it does; chart_faces = 1 gives one development per face, its ring.
 * The patch of I evaluates exactly the basis functions of I's ring faces in
 * its chart's domain (osdm_dms_eval_faces), so the choice of charts changes
 * the result only by rounding. A saved spline's table (osdm_patch_table_create_saved)
 * is made by the same code but keeps each chart's development and compiles its
 * domain on the first evaluation that needs it (osdm_patch_chart_domain): the
 * patches' geometry and core stencils come from the developments, which the
 * domains copy exactly, so both tables are the same bit for bit.
 *
 * Fast path. With rho the largest cloud radius among the ring's vertices, no
 * basis function of another face and no knot line of I's own reaches a point
 * of I farther than rho from every edge of I (the core: I shrunk about its
 * incentre). There F = sum_beta c^I_beta N^I_beta is one polynomial p, the one
 * whose blossom at X^I_beta is c^I_beta (polynomial reproduction), so its
 * Bezier points over I in (u, v) are b = M^-1 c, M[beta][gamma] = blossom of
 * the Bernstein polynomial B_gamma at X^I_beta: an exact constant stencil per
 * face over I's own (n+1)(n+2)/2 control points (M is close to the identity for
 * small clouds, so well conditioned). Points of the core are evaluated in
 * Bernstein form; all others by the full recurrence.
 *
 * Output layout of the evaluators: 6 rows, P, Du, Dv, Duu, Duv, Dvv, with
 * derivatives in OpenSubdiv's (u, v) of the face (corner 0 at (0,0), 1 at (1,0),
 * 2 at (0,1)); rows beyond nderiv are written as 0.
 */
#ifndef OSDM_INTERNAL_PATCH_H
#define OSDM_INTERNAL_PATCH_H

#include <stddef.h>

#include "atlas.h"
#include "controlnet.h"
#include "dms.h"
#include "fill.h"
#include "forms.h"
#include "knots.h"
#include "osdm/osdm_spline.h"
#include "topology.h"

/* Why a face is not evaluable. */
typedef enum osdm_patch_reason {
    OSDM_PATCH_OK = 0,
    OSDM_PATCH_NOT_COVERED = 1,     /* component outside the atlas */
    OSDM_PATCH_SINGULAR_CORNER = 2, /* a corner is a singular vertex */
    OSDM_PATCH_FLIPPED_RING = 3,    /* a ring face has a flipped frame */
    OSDM_PATCH_INVALID_KNOTS = 4,   /* a ring face has a degenerate or reversed Delta^J_beta */
    OSDM_PATCH_RING_LIMIT = 5,      /* more ring faces than OSDM_PATCH_MAX_RING */
    OSDM_PATCH_DEVELOPMENT = 6,     /* the ring does not develop into one consistent planar domain */
    OSDM_PATCH_NO_FILL = 7,         /* it touches a cone whose star could not all be made into patches */
    OSDM_PATCH_BOUNDARY = 8         /* a corner is on the domain mesh's boundary (outside the phantom strip, phantom.h) */
} osdm_patch_reason;

/* One line of text for a reason ("a corner is a singular point", ...). */
const char *osdm_patch_reason_text(int reason);

#define OSDM_PATCH_MAX_RING 256
#define OSDM_PATCH_MAX_COEF ((OSDM_DMS_MAX_DEGREE + 1) * (OSDM_DMS_MAX_DEGREE + 2) / 2)
#define OSDM_PATCH_DEFAULT_CHART_FACES 512

/* A chart whose DMS domain is compiled on first use (a loaded spline's): its development
 * and the lock that makes the compilation happen once (patch.c). */
typedef struct osdm_chart_lazy osdm_chart_lazy;

typedef struct osdm_chart {
    int nfaces;             /* faces of the domain */
    int *faces;             /* mesh face of each domain face */
    int *cp;                /* nfaces * ncoef: control point of (domain face, beta) */
    osdm_dms_domain *dom;   /* NULL for a lazy chart: use osdm_patch_chart_domain */
    osdm_chart_lazy *lazy;  /* NULL once built eagerly */
    int nodes;              /* its DMS graph's nodes and bytes (of the compiled graph, or for a lazy chart */
    size_t graph_bytes;     /* the saved figures, checked when it compiles) */
} osdm_chart;

typedef struct osdm_patch {
    int face, chart;
    int nring, ring_off;    /* ring[ring_off ..]: the ring's faces as domain faces of the chart (face first);
                               cvmap[(ring_off + j) * ncoef + beta]: local control point of (ring face j, beta) */
    int ncv, cv_off;        /* cv[cv_off ..]: the patch's control points (the face's own ncoef first, in beta order) */
    double q[6];            /* corners in the chart's frame */
    double e[4];            /* q1 - q0, q2 - q0 */
    double rho;             /* largest cloud radius of the ring's vertices */
    double core_lo[3];      /* fast path iff lambda_k > core_lo[k] for k = 0..2 (lambda = (1-u-v, u, v)) */
    double core_ratio;      /* core / face, linear ratio (0: no core) */
    int bez_off;            /* bezier[bez_off ..]: ncoef x ncoef, Bezier point gamma = sum_beta S[gamma][beta] c^I_beta; -1: none */
    int ncv_spline;         /* control points of the spline part: the first ncv_spline of cv (= ncv without a fill) */
    int fillp;              /* fill patch index (fillpatch[]), -1: an ordinary patch */
} osdm_patch;

/* A fill patch: a face incident to a cone, evaluated as the blend of fill.h. */
typedef struct osdm_fill_patch {
    int patch, fill;
    int map_off;            /* fill_map[map_off + l]: the patch-local index of the fill's control point l */
    osdm_fill_geom g;       /* in the patch's chart frame */
} osdm_fill_patch;

/* The fill of one cone's singular disk. */
typedef struct osdm_fill {
    int cone;
    int ncp, cp_off;        /* fill_cp[cp_off ..]: its control points */
    int coef_off;           /* fill_coef[coef_off + m * ncp + l]: monomial m's coefficient on control point l */
} osdm_fill;

typedef struct osdm_patch_options {
    int chart_faces;        /* <= 0: OSDM_PATCH_DEFAULT_CHART_FACES */
    int threads;            /* construction threads, 0 = all */
    int no_cells;           /* 1: no compiled cells (patch_cells.c): less memory, slower evaluation */
    /* Cone vertices whose fill may take up to OSDM_FILL_MAX_RINGS rings around the star
     * instead of OSDM_FILL_RINGS (the flat cone metric's genus >= 2 cones: fertility.off's
     * 14 pi cone needs 4, its first rings being too uneven for a band); beyond the
     * OSDM_FILL_RINGS-th ring the band is the outer r2 / OSDM_FILL_WIDE_RATIO .. r2 of the
     * fill, so that the uneven inner rings take the fill polynomial alone. NULL: none. */
    const int *wide_cones;
    int nwide_cones;
} osdm_patch_options;

typedef struct osdm_patch_table {
    int degree, ncoef, nf;
    int npatches, ncharts;
    int *patch_of_face;     /* nf: patch index, -1 if not evaluable */
    unsigned char *reason;  /* nf: osdm_patch_reason */
    osdm_patch *patch;      /* npatches */
    osdm_chart *chart;      /* ncharts */
    int *ring;
    unsigned short *cvmap;
    int *cv;
    double *bezier;
    int max_ring, max_cv;
    osdm_cones cones;
    int nfills, nfillpatches;
    osdm_fill *fill;
    osdm_fill_patch *fillpatch;
    int *fill_cp, *fill_map;
    double *fill_coef;
    double area, core_area; /* over patches, in the atlas metric */
    size_t graph_bytes, bytes;
    size_t workspace_bytes; /* one thread's scratch once it has touched every chart */
    int max_chart_nodes;
    /* Bernstein index tables of degree n: level n-1 and n-2 neighbours of each gamma (-1 if absent). */
    short dn1[OSDM_PATCH_MAX_COEF][3];
    short dn2[OSDM_PATCH_MAX_COEF][6]; /* pairs (0,0) (0,1) (0,2) (1,1) (1,2) (2,2) */
    double multi[3][OSDM_PATCH_MAX_COEF]; /* multinomial coefficients of levels n, n-1, n-2 */
    int lvl_exp[3][OSDM_PATCH_MAX_COEF][3]; /* exponents of each index of levels n, n-1, n-2 */
    struct osdm_dms_cells **cells; /* npatches: compiled evaluation per patch (dms_cells.h), NULL entries fall back */
    size_t cells_bytes;     /* their size (included in bytes) */
    unsigned long long *cells_chart_saved; /* a saved spline's: its charts' cells bytes (checked as they compile) */
} osdm_patch_table;

osdm_status osdm_patch_table_create(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                                    const osdm_controlnet *cn, const osdm_patch_options *opt,
                                    osdm_patch_table *out, osdm_error *err);
void osdm_patch_table_free(osdm_patch_table *t);

/* What a saved spline keeps of its patch table (spline_io.c): the figures of each chart's
 * DMS graph and the fills' fitted coefficients, the parts that cost evaluations to remake. */
typedef struct osdm_patch_saved_fill {
    int cone, ncp;          /* the cone (osdm_cones index) and the fill's control points */
    double *coef;           /* OSDM_FILL_NMONO * ncp, as osdm_fill's fill_coef block */
} osdm_patch_saved_fill;

typedef struct osdm_patch_saved {
    int ncharts;
    int *chart_faces;       /* ncharts: faces of each chart's domain */
    int *chart_nodes;       /* ncharts: nodes of its DMS graph */
    unsigned long long *chart_graph_bytes; /* ncharts: osdm_dms_graph_bytes of it */
    unsigned long long *chart_cells_bytes; /* ncharts: the cells of its patches (osdm_patch_cells_chart_bytes) */
    int nfills;
    osdm_patch_saved_fill *fill; /* nfills, in the table's order */
} osdm_patch_saved;

/* The patch table of a saved spline: everything osdm_patch_table_create builds, made by the
 * same code from the same parts (so bit-identical), except that (1) the fills take the saved
 * coefficients instead of being fitted (which evaluates the spline around every cone) and
 * (2) each chart's DMS domain is compiled on the first evaluation that needs it
 * (osdm_patch_chart_domain), exactly once whatever the threads; its figures (graph_bytes,
 * workspace_bytes, bytes) are those of the compiled table, from the saved chart figures,
 * which the compilation checks. Saved figures that disagree with the table the parts give
 * fail with OSDM_ERR_PARSE ("saved spline corrupted: ..."). The saved arrays are not kept. */
osdm_status osdm_patch_table_create_saved(const osdm_mesh *m, const osdm_atlas *a, const osdm_knots *k,
                                          const osdm_controlnet *cn, const osdm_patch_options *opt,
                                          const osdm_patch_saved *saved, osdm_patch_table *out,
                                          osdm_error *err);

/* The DMS domain of chart c, compiled now if it is a lazy chart that no evaluation has
 * needed yet (thread-safe: one thread compiles, the others wait for it). Fails on out of
 * memory or, for a saved spline, when the graph's size is not the saved one
 * (OSDM_ERR_PARSE: a corrupted file, or one of a build with other DMS graphs). */
osdm_status osdm_patch_chart_domain(const osdm_patch_table *t, int c, const osdm_dms_domain **dom, osdm_error *err);
/* Charts whose domain is compiled (all of them except a saved spline's not yet used ones). */
int osdm_patch_num_compiled_charts(const osdm_patch_table *t);
/* The per-patch compiled evaluation (patch_cells.c): built last by osdm_patch_table_create
 * (threads as its options), freed by osdm_patch_table_free. A saved spline's table (lazy
 * charts) starts without: osdm_patch_cells_build only allocates the array and takes the
 * cells' size from the saved figures, and osdm_patch_cells_build_chart builds the cells of
 * chart c's patches when the chart compiles (checked against the saved size). */
osdm_status osdm_patch_cells_build(osdm_patch_table *t, int threads, const unsigned long long *saved_chart_bytes,
                                   osdm_error *err);
osdm_status osdm_patch_cells_build_chart(const osdm_patch_table *t, int c, const osdm_dms_domain *dom,
                                         osdm_error *err);
/* The cells' bytes of chart c's patches (what a saved spline records). */
size_t osdm_patch_cells_chart_bytes(const osdm_patch_table *t, int c);
void osdm_patch_cells_free(osdm_patch_table *t);

/* Scratch of one thread: one DMS workspace per chart, made on first use. */
typedef struct osdm_patch_ws osdm_patch_ws;
osdm_status osdm_patch_ws_create(const osdm_patch_table *t, osdm_patch_ws **out, osdm_error *err);
void osdm_patch_ws_destroy(osdm_patch_ws *ws);

/* 1 if (u, v) of patch p lies in its core (evaluated by the fast path): the core
 * test of core_lo, or a compiled cell where the spline is the core polynomial. */
int osdm_patch_in_core(const osdm_patch_table *t, int p, double u, double v);

/* Basis weights of patch p at (u, v): w[d * ncv + i] for control point cv[cv_off + i].
 * force_full: 0 the fastest path; 1 the full recurrence even on the core (the compiled
 * cells, which compute the graph walk's arithmetic exactly, where they apply); 2 the
 * plain graph walk of osdm_dms_eval_faces everywhere (tests). *fast (may be NULL) tells
 * which path ran. (u, v) outside the triangle are evaluated in the same
 * development (meaningful near the face). */
osdm_status osdm_patch_eval_basis(const osdm_patch_table *t, int p, double u, double v, int nderiv,
                                  int force_full, double *w, int *fast, osdm_patch_ws *ws, osdm_error *err);

/* The Bezier points of patch p's core polynomial on control data (control[cp * ncomp + c]),
 * relative to the face's first control point (cv[cv_off], added back by osdm_patch_eval):
 * bez[gamma * ncomp + c]. Nothing is written for a patch without a core. */
void osdm_patch_bezier_points(const osdm_patch_table *t, int p, const double *control, int ncomp, double *bez);

/* The spline on control data at (u, v) of patch p: out[d * ncomp + c]. bez: the
 * patch's Bezier points (osdm_patch_bezier_points) or NULL (then computed here). */
osdm_status osdm_patch_eval(const osdm_patch_table *t, int p, double u, double v, int nderiv, int force_full,
                            const double *control, int ncomp, const double *bez, double *out, int *fast,
                            osdm_patch_ws *ws, osdm_error *err);

/* The fill polynomial's monomial coefficients of fill patch p on control data, relative to the
 * patch's first control point: fc[m * ncomp + c], m < OSDM_FILL_NMONO (nothing for other patches). */
void osdm_patch_fill_points(const osdm_patch_table *t, int p, const double *control, int ncomp, double *fc);
/* osdm_patch_eval with those coefficients given (fc, or NULL: computed here); the same results. */
osdm_status osdm_patch_eval_pre(const osdm_patch_table *t, int p, double u, double v, int nderiv, int force_full,
                                const double *control, int ncomp, const double *bez, const double *fc, double *out,
                                int *fast, osdm_patch_ws *ws, osdm_error *err);

/* Internal view of a spline (spline.c). */
const osdm_mesh *osdm_spline_mesh(const osdm_spline *s);
const osdm_atlas *osdm_spline_atlas(const osdm_spline *s);
const osdm_knots *osdm_spline_knots(const osdm_spline *s);
const osdm_holomorphic *osdm_spline_holomorphic(const osdm_spline *s);
const osdm_controlnet *osdm_spline_controlnet(const osdm_spline *s);
const osdm_patch_table *osdm_spline_patch_table(const osdm_spline *s);
/* The patch workspace inside a spline workspace. */
osdm_patch_ws *osdm_spline_workspace_patch(osdm_spline_workspace *ws);
/* A patch workspace from the spline's pool (kept warm between calls; thread-safe), or a
 * temporary one when all slots are taken (*slot = -1). NULL (err filled) when out of memory. */
osdm_patch_ws *osdm_spline_acquire_ws(const osdm_spline *s, int *slot, osdm_error *err);
void osdm_spline_release_ws(const osdm_spline *s, int slot, osdm_patch_ws *ws);

#endif
