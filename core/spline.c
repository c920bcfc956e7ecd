/* spline.c: osdm_spline: construction (homology, holomorphic form or flat cone
 * metric per component, atlas, phantom strip, knots, control net, patch table),
 * accessors, control values, basis weights of one point, singular points and
 * figures (osdm_spline.h). Batched evaluation is in eval.c. */
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "conemetric.h"
#include "error.h"
#include "patch.h"
#include "phantom.h"
#include "pole.h"
#include "refine.h"
#include "spline_face.h"
#include "spline_parts.h"

#define SPLINE_PI 3.14159265358979323846
#define SPLINE_POOL 64 /* evaluation workspaces kept warm between calls */

struct osdm_spline {
    const osdm_mesh *m;     /* the input mesh: faces and base vertices of the API */
    const osdm_mesh *base;  /* m, or m refined (rm): the faces the patches and fills belong to */
    const osdm_mesh *dm;    /* the domain mesh the atlas and everything after it live on: base, cut or ph.dm */
    osdm_mesh *rm;          /* the refined mesh (refine.h), or NULL */
    osdm_refinement ref;
    osdm_facemap fm;        /* input face -> children of base (empty without refinement) */
    int *fcv_off, *fcv_n, *fcv; /* per input face with several children: the union of their control points */
    int *fpos_off, *fpos;   /* per child entry k of fm: composite index of the child's control points */
    int fmax_cv;
    osdm_phantom ph;        /* the phantom strip beyond m's boundary (empty without one) */
    osdm_mesh *cut;         /* m with the poles' stars cut off onto vertex copies (genus 0), or NULL */
    int *copy_of;           /* cut->nv - base->nv: the base vertex of each copy */
    int ncopies;
    int npoles;             /* closed genus-0 components' removed stars (pole.h) */
    int *pole_vertex;
    osdm_poles poles;
    int ncones;             /* singular points of the cone-metric atlas */
    osdm_spline_singular_point *cones;
    osdm_mesh *owned_mesh;  /* a loaded spline's own copy of its (domain) mesh (spline_parts.h), else NULL */
    osdm_mesh *owned_input; /* a loaded spline's input mesh when it differs from the domain's, else NULL */
    int chart_faces, atlas_kind; /* as built (osdm_spline_used_options) */
    int degree;
    double knot_fraction;
    int control_kind;       /* osdm_control_kind */
    int control_fitted;     /* control points whose stencils were fitted (0 when loaded) */
    osdm_homology hb;
    osdm_holomorphic h;
    osdm_atlas at;
    osdm_knots kn;
    osdm_controlnet cn;
    osdm_patch_table pt;
    int nsing;
    osdm_spline_singular_point *sing;
    osdm_spline_info info;
    /* Scratch kept between evaluation calls (allocating and first-touching a workspace costs more
     * than evaluating a few thousand points): slot i is taken by whoever sets busy[i]. */
    atomic_flag busy[SPLINE_POOL];
    osdm_patch_ws *pool[SPLINE_POOL];
};

struct osdm_spline_workspace {
    const osdm_spline *s;
    osdm_patch_ws *pw;
    double *w; /* 6 * max_cv */
};

static double now_s(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int vertex_stencil(const osdm_spline *s, int v, int *idx, double *w, int cap);

/* Components with a pole (pole_comp[c] for the domain's components): the weight of each
 * control point's tangent-plane fit against its Greville row (osdm_controlnet_fit_tangent's
 * blend), rising smoothly (C^2) from 0 at POLE_BLEND_INNER to 1 at POLE_BLEND_OUTER mean edge
 * lengths (of the pole's star) from the nearest pole, measured from the Greville site: the
 * pole's fill keeps the data it was made for, the rest of the surface is as fair as the fit
 * makes it. 1 on the other components. */
#define POLE_BLEND_INNER 5.0
#define POLE_BLEND_OUTER 10.0
static osdm_status pole_blend(const osdm_spline *s, const osdm_mesh *mesh, const unsigned char *pole_comp,
                              double *blend, osdm_error *err)
{
    const osdm_controlnet *cn = &s->cn;
    const osdm_mesh *dm = s->dm;
    double *plen = malloc(sizeof(double) * (size_t)(s->npoles + 1));
    if (!plen) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int p = 0; p < s->npoles; ++p) {
        double sum = 0;
        int cnt = 0;
        for (int h = mesh->vert_he[s->pole_vertex[p]], h0 = h; h >= 0;) {
            sum += osdm_mesh_he_length(mesh, h);
            ++cnt;
            h = osdm_he_rotate_ccw(mesh, h);
            if (h == h0) break;
        }
        plen[p] = cnt ? sum / cnt : 0;
    }
    for (int i = 0; i < cn->ncp; ++i) {
        const int r0 = cn->stencil_offset[i], r1 = cn->stencil_offset[i + 1];
        blend[i] = 1;
        if (r1 == r0 || !pole_comp[dm->vert_comp[cn->stencil_index[r0]]]) continue;
        double site[3] = {0, 0, 0}, d = INFINITY;
        for (int q = r0; q < r1; ++q)
            for (int c = 0; c < 3; ++c) site[c] += cn->stencil_weight[q] * dm->pos[3 * (size_t)cn->stencil_index[q] + c];
        for (int p = 0; p < s->npoles; ++p) {
            const double *z = mesh->pos + 3 * (size_t)s->pole_vertex[p];
            const double e[3] = {site[0] - z[0], site[1] - z[1], site[2] - z[2]};
            if (plen[p] > 0) d = fmin(d, sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) / plen[p]);
        }
        double t = (d - POLE_BLEND_INNER) / (POLE_BLEND_OUTER - POLE_BLEND_INNER);
        t = t < 0 ? 0 : (t > 1 ? 1 : t);
        blend[i] = t * t * t * (t * (6 * t - 15) + 10);
    }
    free(plen);
    return OSDM_OK;
}

/* OSDM_CONTROL_FIT: the control net's stencils fitted (controlnet.h) from the domain vertices
 * that carry data of their own (input vertices and their copies, not refinement midpoints or
 * phantoms): by the chart fit on the components without singular points (zeros, cones, poles)
 * and of Euler characteristic >= 0, by the tangent-plane fit on those with zeros of the form
 * or a boundary of negative Euler characteristic, and on those with a pole blended into the
 * Greville points around it (pole_blend); components with a cone of the flat metric keep
 * Greville points (fills at cones and poles took fitted positions badly: |H| 200 x the 95th
 * percentile in bunny.off's pole fill, where the Greville spline's largest anywhere is 53 x;
 * 8,200 x at fertility.off's 14 pi cone). */
static osdm_status fit_control_points(osdm_spline *s, const osdm_mesh *mesh, osdm_error *err)
{
    const osdm_mesh *dm = s->dm;
    unsigned char *data = malloc((size_t)dm->nv + 1), *chart = malloc((size_t)dm->nf + 1);
    unsigned char *tangent = malloc((size_t)dm->nf + 1);
    unsigned char *kind_in = calloc((size_t)mesh->ncomp + 1, 1), *kind_dom = calloc((size_t)dm->ncomp + 1, 1);
    const int blended = s->npoles > 0 && mesh->pos && dm->pos; /* pole_blend measures in 3-D */
    double *blend = blended ? malloc(sizeof(double) * (size_t)(s->cn.ncp + 1)) : NULL;
    osdm_status st = OSDM_OK;
    if (!data || !chart || !tangent || !kind_in || !kind_dom || (blended && !blend))
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int v = 0; !st && v < dm->nv; ++v) {
        int idx[2];
        double w[2];
        data[v] = vertex_stencil(s, v, idx, w, 2) == 1;
    }
    if (!st) {
        /* per input component: 0 chart fit, 1 tangent-plane fit, 2 Greville, 3 tangent-plane fit
         * away from the pole */
        for (int i = 0; i < s->h.nsing; ++i) kind_in[s->h.sing[i].component] = 1;
        /* a boundary of negative Euler characteristic carries its curvature on the boundary:
         * the flat development overlaps itself there */
        for (int c = 0; c < mesh->ncomp; ++c)
            if (2 - 2 * mesh->comp[c].genus - mesh->comp[c].boundary_loops < 0) kind_in[c] = 1;
        for (int i = 0; i < s->ncones; ++i) kind_in[s->cones[i].component] = 2;
        for (int i = 0; i < s->npoles; ++i) kind_in[mesh->vert_comp[s->pole_vertex[i]]] = blended ? 3 : 2;
        for (int f = 0; f < mesh->nf && f < dm->nf; ++f) kind_dom[dm->tri_comp[f]] = kind_in[mesh->tri_comp[f]];
        for (int f = 0; f < dm->nf; ++f) {
            chart[f] = kind_dom[dm->tri_comp[f]] == 0;
            tangent[f] = kind_dom[dm->tri_comp[f]] == 1 || kind_dom[dm->tri_comp[f]] == 3;
        }
        st = osdm_controlnet_fit(dm, &s->at, &s->kn, data, chart, &s->cn, &s->control_fitted, err);
    }
    if (!st && blend) {
        for (int c = 0; c < dm->ncomp; ++c) kind_dom[c] = kind_dom[c] == 3;
        st = pole_blend(s, mesh, kind_dom, blend, err);
    }
    int nt = 0;
    if (!st) st = osdm_controlnet_fit_tangent(dm, &s->at, &s->kn, data, tangent, blend, &s->cn, &nt, err);
    s->control_fitted += nt;
    free(data);
    free(chart);
    free(tangent);
    free(kind_in);
    free(kind_dom);
    free(blend);
    return st;
}

/* A genus >= 2 cone's neighbourhood must come out continuous: positions evaluated from both
 * faces at three points of every edge within CONE_CHECK_RINGS rings of the cone agree to
 * 1e-9 of the bounding-box diagonal, or the build fails (a surface with cracks near the cone
 * would be a silent wrong answer). Meshes without positions are not checked. */
#define CONE_CHECK_RINGS 3
static osdm_status check_cone_continuity(const osdm_spline *s, osdm_error *err)
{
    const osdm_mesh *m = s->m;
    if (!m->pos) return OSDM_OK;
    int any = 0;
    for (int i = 0; i < s->ncones; ++i) any |= s->cones[i].order >= 1 && s->cones[i].vertex < m->nv;
    if (!any) return OSDM_OK;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int v = 0; v < m->nv; ++v)
        for (int k = 0; k < 3; ++k) {
            lo[k] = fmin(lo[k], m->pos[3 * v + k]);
            hi[k] = fmax(hi[k], m->pos[3 * v + k]);
        }
    const double diag = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                             (hi[2] - lo[2]) * (hi[2] - lo[2]));
    const int ncp = osdm_spline_num_control_points(s);
    int *dist = malloc(sizeof(int) * (size_t)m->nv);
    double *ctrl = malloc(sizeof(double) * 3 * (size_t)(ncp > 0 ? ncp : 1));
    int *faces = malloc(sizeof(int) * 6 * (size_t)m->nf);
    double *uv = malloc(sizeof(double) * 12 * (size_t)m->nf), *P = malloc(sizeof(double) * 18 * (size_t)m->nf);
    osdm_status st = OSDM_OK;
    if (!dist || !ctrl || !faces || !uv || !P) st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    if (!st) st = osdm_spline_control_values(s, m->pos, 3, ctrl, err);
    for (int i = 0; !st && i < s->ncones; ++i) {
        const int z = s->cones[i].vertex;
        if (s->cones[i].order < 1 || z >= m->nv) continue;
        for (int v = 0; v < m->nv; ++v) dist[v] = CONE_CHECK_RINGS + 1;
        dist[z] = 0;
        for (int r = 0; r < CONE_CHECK_RINGS; ++r) /* vertex rings through the faces */
            for (int f = 0; f < m->nf; ++f) {
                int d = CONE_CHECK_RINGS + 1;
                for (int k = 0; k < 3; ++k) d = dist[m->tri[3 * f + k]] < d ? dist[m->tri[3 * f + k]] : d;
                for (int k = 0; k < 3; ++k)
                    if (dist[m->tri[3 * f + k]] > d + 1) dist[m->tri[3 * f + k]] = d + 1;
            }
        /* three points of each interior edge of the faces within the rings, from both sides */
        int n = 0;
        for (int h = 0; h < 3 * m->nf; ++h) {
            const int g = m->twin[h];
            if (g < h) continue; /* each edge once (and none on a boundary) */
            const int a = m->tri[h], b = osdm_he_dest(m, h);
            if (dist[a] >= CONE_CHECK_RINGS && dist[b] >= CONE_CHECK_RINGS) continue;
            if (!osdm_spline_face_evaluable(s, h / 3) || !osdm_spline_face_evaluable(s, g / 3))
                continue; /* (info counts those faces; the surface has a hole there, not a crack) */
            for (int j = 1; j <= 3; ++j) {
                const double t = 0.25 * j;
                const int hs[2] = {h, g};
                for (int side = 0; side < 2; ++side) {
                    const int e = hs[side], f = e / 3, c0 = e % 3, c1 = (c0 + 1) % 3;
                    const double tt = side ? 1 - t : t; /* the twin runs the other way */
                    double l[3] = {0, 0, 0};
                    l[c0] = 1 - tt;
                    l[c1] = tt;
                    faces[n] = f;
                    uv[2 * n] = l[1];
                    uv[2 * n + 1] = l[2];
                    ++n;
                }
            }
        }
        osdm_eval_output out = {P, NULL, NULL, NULL, NULL, NULL};
        st = osdm_spline_evaluate(s, n, faces, uv, ctrl, 3, &out, 1, err);
        for (int q = 0; !st && q < n; q += 2) {
            const double d = sqrt((P[3 * q] - P[3 * q + 3]) * (P[3 * q] - P[3 * q + 3]) +
                                  (P[3 * q + 1] - P[3 * q + 4]) * (P[3 * q + 1] - P[3 * q + 4]) +
                                  (P[3 * q + 2] - P[3 * q + 5]) * (P[3 * q + 2] - P[3 * q + 5])) /
                             diag;
            if (d > 1e-9)
                st = osdm_fail(err, OSDM_ERR_NUMERICAL,
                               "cone of %.0f pi at vertex %d: the spline is not continuous near it (gap %.1e of the "
                               "diagonal between faces %d and %d): its fill does not cover the region the cone "
                               "disturbs; the holomorphic atlas (--atlas auto) covers this mesh",
                               s->cones[i].cone_angle / SPLINE_PI, z, d, faces[q], faces[q + 1]);
        }
    }
    free(dist);
    free(ctrl);
    free(faces);
    free(uv);
    free(P);
    return st;
}

void osdm_spline_options_default(osdm_spline_options *opt)
{
    if (!opt) return;
    memset(opt, 0, sizeof *opt);
    opt->degree = 3;
    opt->atlas = OSDM_ATLAS_AUTO;
    opt->knot_fraction = OSDM_KNOTS_DEFAULT_FRACTION;
    opt->singular_refinement = OSDM_SPLINE_DEFAULT_SINGULAR_REFINEMENT;
    opt->control_points = OSDM_CONTROL_FIT;
}

void osdm_spline_destroy(osdm_spline *s)
{
    if (!s) return;
    for (int i = 0; i < SPLINE_POOL; ++i) osdm_patch_ws_destroy(s->pool[i]);
    osdm_patch_table_free(&s->pt);
    osdm_controlnet_free(&s->cn);
    osdm_knots_free(&s->kn);
    osdm_atlas_free(&s->at);
    osdm_holomorphic_free(&s->h);
    osdm_homology_free(&s->hb);
    osdm_phantom_free(&s->ph);
    osdm_poles_free(&s->poles);
    osdm_mesh_destroy(s->cut);
    osdm_mesh_destroy(s->rm);
    osdm_refinement_free(&s->ref);
    osdm_facemap_free(&s->fm);
    free(s->fcv_off);
    free(s->fcv_n);
    free(s->fcv);
    free(s->fpos_off);
    free(s->fpos);
    free(s->copy_of);
    free(s->pole_vertex);
    free(s->cones);
    free(s->sing);
    osdm_mesh_destroy(s->owned_mesh);
    osdm_mesh_destroy(s->owned_input);
    free(s);
}

/* The singular points and the figures of a spline whose stages are all built. */
static osdm_status finish_figures(osdm_spline *s, osdm_error *err)
{
    s->nsing = s->h.nsing + s->ncones;
    s->sing = calloc((size_t)(s->nsing > 0 ? s->nsing : 1), sizeof *s->sing);
    if (!s->sing) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int i = 0; i < s->h.nsing; ++i) {
        s->sing[i].vertex = s->h.sing[i].vertex;
        while (s->sing[i].vertex >= s->m->nv) s->sing[i].vertex = s->ref.vedge[2 * (s->sing[i].vertex - s->m->nv)];
        s->sing[i].order = s->h.sing[i].order;
        s->sing[i].component = s->h.sing[i].component;
        s->sing[i].cone_angle = 2 * SPLINE_PI * (s->h.sing[i].order + 1);
    }
    for (int i = 0; i < s->ncones; ++i) {
        s->sing[s->h.nsing + i] = s->cones[i];
        int *v = &s->sing[s->h.nsing + i].vertex; /* a refined vertex: report an end of its edge */
        while (*v >= s->m->nv) *v = s->ref.vedge[2 * (*v - s->m->nv)];
    }
    osdm_spline_info *in = &s->info;
    /* components by atlas: the holomorphic form's, the rest of those the atlas covers */
    int *covered = calloc((size_t)s->m->ncomp + 1, sizeof *covered);
    if (!covered) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int t = 0; t < s->m->nf; ++t) covered[s->m->tri_comp[t]] |= s->at.in_domain[t];
    in->holomorphic_components = s->h.ncomp;
    in->cone_components = -s->h.ncomp;
    in->uncovered_components = 0;
    for (int c = 0; c < s->m->ncomp; ++c) {
        in->cone_components += covered[c] != 0;
        in->uncovered_components += covered[c] == 0;
    }
    free(covered);
    in->degree = s->degree;
    in->compiled_cells = s->pt.cells != NULL;
    in->control_points = s->cn.ncp;
    in->patches = in->fill_patches = 0;
    for (int f = 0; f < s->m->nf; ++f) {
        in->patches += osdm_spline_face_evaluable(s, f);
        in->fill_patches += osdm_spline_patch_type(s, f) == OSDM_PATCH_FILL;
    }
    in->max_patch_size = osdm_spline_max_patch_size(s);
    in->knot_min_margin = s->kn.min_margin;
    in->knot_violations = s->kn.violations;
    in->knot_fraction = s->knot_fraction;
    in->control_kind = s->control_kind;
    in->control_fitted = s->control_fitted;
    in->core_area_fraction = s->pt.area > 0 ? s->pt.core_area / s->pt.area : 0;
    in->charts = s->pt.ncharts;
    in->memory_bytes = (double)(s->pt.bytes + s->poles.bytes + osdm_controlnet_bytes(&s->cn, s->dm));
    in->phantom_faces = s->ph.nphantom_faces;
    in->boundary_weak_vertices = s->ph.weak_vertices;
    in->memory_bytes_graph = (double)s->pt.graph_bytes;
    in->workspace_bytes = (double)s->pt.workspace_bytes;
    return OSDM_OK;
}

/* The holomorphic atlas's singular points laid out again as clean cones (atlas.h). */
static osdm_status regularize(osdm_spline *s, osdm_error *err)
{
    int *sv = malloc(sizeof(int) * (size_t)(2 * s->h.nsing + 1));
    if (!sv) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int i = 0; i < s->h.nsing; ++i) {
        sv[i] = s->h.sing[i].vertex;
        sv[s->h.nsing + i] = s->h.sing[i].order;
    }
    osdm_status st = osdm_atlas_regularize_singular(s->base, &s->at, sv, sv + s->h.nsing, s->h.nsing, NULL, err);
    for (int i = 0; i < s->h.nsing; ++i) s->h.sing[i].vertex = sv[i]; /* where the cone went */
    free(sv);
    return st;
}

/* Grows the atlas of mesh m to the sizes of its refinement (new faces outside the domain,
 * new vertices regular): the holomorphic part before it is merged with the refined cone part. */
static osdm_status grow_atlas(osdm_atlas *a, int nf, int nv, osdm_error *err)
{
    double *c = realloc(a->corner, sizeof(double) * 6 * (size_t)nf);
    if (c) a->corner = c;
    osdm_rigid2 *t = realloc(a->to_face, sizeof(osdm_rigid2) * 3 * (size_t)nf);
    if (t) a->to_face = t;
    unsigned char *d = realloc(a->in_domain, (size_t)nf), *fl = realloc(a->flipped, (size_t)nf + 1);
    if (d) a->in_domain = d;
    if (fl) a->flipped = fl;
    int *vo = realloc(a->vertex_order, sizeof(int) * (size_t)nv);
    if (vo) a->vertex_order = vo;
    double *as = realloc(a->angle_sum, sizeof(double) * (size_t)nv);
    if (as) a->angle_sum = as;
    if (!c || !t || !d || !fl || !vo || !as) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int f = a->nf; f < nf; ++f) {
        memset(a->corner + 6 * f, 0, 6 * sizeof(double));
        for (int k = 0; k < 3; ++k) a->to_face[3 * f + k] = osdm_rigid2_identity();
        a->in_domain[f] = 0;
        a->flipped[f] = 0;
    }
    for (int v = a->nv; v < nv; ++v) {
        a->vertex_order[v] = 0;
        a->angle_sum[v] = 0;
    }
    a->nf = nf;
    a->nv = nv;
    return OSDM_OK;
}

#define SPLINE_REFINE_ROUNDS 8
#define SPLINE_ROUGH_TOLERANCE 1e-6 /* of the solves between refinements */
/* Margin of the existence condition around a cone, in units of pi (conemetric.h). At most 2:
 * a set V1 = all but one vertex x has slack Theta(x) / pi - 0 = 2, so no margin above 2 can be
 * had on a small component. */
#define SPLINE_CONE_SLACK 2
#define SPLINE_CONE_SLACK_RINGS 16 /* the sets examined: within this many rings of the cone */
#define SPLINE_CONE_SLACK_ROUNDS 16 /* of boundary edge splits */
#define SPLINE_POLE_STAR_AREA 2e-4 /* a pole's star is refined until at most this share of its component */
#define SPLINE_POLE_ROUNDS 3

/* Splits pole vertex v's star (osdm_refinement_split_star by bisections: the red split measured
 * worse in decimated-knight's pole disk, 3.5 against 1.6 x the 95th percentile of |H|) until it
 * holds at most SPLINE_POLE_STAR_AREA of its component's area (3-D; SPLINE_POLE_ROUNDS at most):
 * the removed star, and with it the fill, gets small. */
static double tri_area3(const double *pos, int a, int b, int c)
{
    double n[3];
    osdm_mesh_tri_cross(pos, a, b, c, n);
    return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

static osdm_status refine_pole_star(osdm_spline *s, const osdm_mesh *m0, int v, osdm_error *err)
{
    osdm_refinement *r = &s->ref;
    if (!r->pos) return OSDM_OK;
    double total = 0;
    for (int t = 0; t < m0->nf; ++t)
        if (m0->tri_comp[t] == m0->vert_comp[v]) total += tri_area3(r->pos, m0->tri[3 * t], m0->tri[3 * t + 1], m0->tri[3 * t + 2]);
    for (int round = 0; round < SPLINE_POLE_ROUNDS; ++round) {
        int nb[64], ln[128], nl;
        osdm_refinement_star(r, v, nb, ln, 64, &nl);
        double star = 0;
        for (int i = 0; i < nl / 2; ++i) star += tri_area3(r->pos, v, ln[2 * i], ln[2 * i + 1]);
        if (star <= SPLINE_POLE_STAR_AREA * total) break;
        if (osdm_refinement_split_star(r, v, 0, err)) return OSDM_ERR_OUT_OF_MEMORY;
    }
    return OSDM_OK;
}

/* The stars of the holomorphic atlas's singular points split 1-to-4 (red), `rounds` times, and the
 * atlas's frames subdivided with them (refine.h), the refined vertices placed at their edges'
 * midpoints in the uniformising coordinate (osdm_atlas_zeta_midpoints): the zeros stay where
 * they are, their stars and so their fills get smaller. */
static osdm_status refine_singular(osdm_spline *s, int rounds, osdm_error *err)
{
    osdm_status st = osdm_refinement_init(s->m, &s->ref, err);
    for (int i = 0; i < s->h.nsing && !st; ++i)
        for (int r = 0; r < rounds && !st; ++r)
            if (osdm_refinement_split_star(&s->ref, s->h.sing[i].vertex, 1, err)) st = OSDM_ERR_OUT_OF_MEMORY;
    if (st || (st = osdm_refinement_mesh(&s->ref, &s->rm, err))) return st;
    osdm_atlas ra;
    if ((st = osdm_atlas_refine(&s->ref, s->rm, &s->at, &ra, err))) return st;
    osdm_atlas_free(&s->at);
    s->at = ra;
    int *zero = malloc(sizeof(int) * (size_t)(s->h.nsing + 1));
    if (!zero) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int i = 0; i < s->h.nsing; ++i) zero[i] = s->h.sing[i].vertex;
    st = osdm_atlas_zeta_midpoints(&s->ref, s->rm, &s->at, zero, s->h.nsing, NULL, err);
    free(zero);
    return st;
}

static double edge_len(const osdm_mesh *m, const osdm_cone_report *rep, int h)
{
    return rep->edge_length ? rep->edge_length[m->he_edge[h]] : osdm_mesh_he_length(m, h);
}

/* The flat cone-metric atlas (conemetric.h) on the components the holomorphic atlas
 * does not cover (all of them when there is none), merged into s->at. A closed genus-0
 * component loses the star of its pole vertex (pole.h), with a free rim. A closed
 * genus g >= 2 component gets one cone of 2 pi (2g - 1): its star split until the
 * valence suffices (osdm_conemetric_split_rounds), then the existence condition around
 * it restored (osdm_conemetric_cone_slack: the boundary edges of the worst vertex set's
 * faces halved until its slack is SPLINE_CONE_SLACK; fertility.off: 12 edges, one
 * round). Where the flat metric's triangle inequality fails on a few faces, or a
 * boundary vertex's angle leaves no room for the phantom strip, the domain is refined
 * there (refine.h: each such face's longest edge in the flat metric, the boundary edges
 * at each such vertex) and the metric solved again, up to SPLINE_REFINE_ROUNDS times;
 * those solves start from the last u and stop at SPLINE_ROUGH_TOLERANCE until one
 * needs no refinement, which is solved again to the full tolerance. Measured on
 * fertility.off: 59, 32, 23, 20, 8, 2, 1, 0 degenerate faces over 7 refinements (+290
 * faces); its 14 pi cone needs them all (the longest 3-D edge, the rule before, gives
 * the same there; the flat one is the edge that breaks the triangle inequality). */
static osdm_status add_cone_atlas(osdm_spline *s, int have_holo, osdm_error *err)
{
    const osdm_mesh *m0 = s->m;
    osdm_status st = osdm_refinement_init(m0, &s->ref, err);
    if (st) return st;
    s->pole_vertex = malloc(sizeof(int) * (size_t)(m0->ncomp + 1));
    if (!s->pole_vertex) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    osdm_atlas ca;
    osdm_cone_report rep;
    memset(&ca, 0, sizeof ca);
    memset(&rep, 0, sizeof rep);
    osdm_mesh *rm = NULL;
    /* poles: chosen on the input, their stars refined (spokes halved) until small */
    s->npoles = 0;
    for (int c = 0; c < m0->ncomp; ++c) {
        if (m0->comp[c].boundary_loops != 0 || m0->comp[c].genus != 0) continue;
        const int v = osdm_pole_choose(m0, c, NULL);
        if (v < 0 || (have_holo && s->at.in_domain[m0->vert_he[v] / 3])) continue;
        s->pole_vertex[s->npoles++] = v;
        if ((st = refine_pole_star(s, m0, v, err))) return st;
    }
    /* genus >= 2: the one cone needs valence >= 4g - 1 and a mean angle <= pi / 2 there
     * (conemetric.h): the edges opposite its vertex are halved, round after round */
    for (int c = 0; c < m0->ncomp; ++c) {
        const int g = m0->comp[c].genus;
        if (m0->comp[c].boundary_loops != 0 || g < 2) continue;
        int val = 0;
        const int v = osdm_conemetric_choose_cone(m0, c, NULL, &val);
        if (v < 0 || (have_holo && s->at.in_domain[m0->vert_he[v] / 3])) continue;
        const int rounds = osdm_conemetric_split_rounds(val, g);
        for (int r = 0; r < rounds && !st; ++r) {
            int ln[512], nl = 0;
            for (int t = 0; t < s->ref.nf && nl + 2 <= 512; ++t)
                for (int k = 0; k < 3; ++k)
                    if (s->ref.tri[3 * t + k] == v) {
                        ln[nl++] = s->ref.tri[3 * t + (k + 1) % 3];
                        ln[nl++] = s->ref.tri[3 * t + (k + 2) % 3];
                    }
            for (int i = 0; i < nl / 2; ++i)
                if (osdm_refinement_split(&s->ref, ln[2 * i], ln[2 * i + 1], err) == -2) return OSDM_ERR_OUT_OF_MEMORY;
        }
        /* the rings beyond the star: the existence condition (conemetric.h) on every set of
         * vertices around the cone, with a margin; the boundary edges of the worst set's
         * faces halved until it holds */
        for (int r = 0; r < SPLINE_CONE_SLACK_ROUNDS && !st; ++r) {
            osdm_cone_obstruction ob;
            if ((st = osdm_conemetric_cone_slack(s->ref.nv, s->ref.nf, s->ref.tri, v, 2 * (2 * g - 1),
                                                 SPLINE_CONE_SLACK_RINGS, &ob, err)))
                return st;
            for (int i = 0; ob.slack < SPLINE_CONE_SLACK && i < ob.nedges; ++i)
                if (osdm_refinement_split(&s->ref, ob.edge[2 * i], ob.edge[2 * i + 1], err) == -2)
                    st = OSDM_ERR_OUT_OF_MEMORY;
            const int done = ob.slack >= SPLINE_CONE_SLACK || ob.nedges == 0;
            osdm_cone_obstruction_free(&ob);
            if (done) break;
        }
        if (st) return st;
    }
    if (s->ref.nf > m0->nf && (st = osdm_refinement_mesh(&s->ref, &rm, err))) return st;
    double *uwarm = NULL;
    int nref = 0, rough = 0, steps = 0;
    for (int round = 0;; ++round) {
        const osdm_mesh *m = rm ? rm : m0;
        unsigned char *dom = malloc((size_t)m->nf + 1);
        if (!dom) {
            free(uwarm);
            return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        }
        for (int t = 0; t < m->nf; ++t) dom[t] = !(have_holo && t < m0->nf && s->at.in_domain[t]);
        for (int i = 0; i < s->npoles; ++i) {
            const int v = s->pole_vertex[i];
            for (int h = m->vert_he[v];;) {
                dom[h / 3] = 0;
                h = osdm_he_rotate_ccw(m, h);
                if (h == m->vert_he[v]) break;
            }
        }
        osdm_conemetric_options co;
        osdm_conemetric_options_default(&co);
        co.free_cut_boundary = 1;
        co.allow_degenerate = 1;
        co.u_initial = uwarm;
        if (rough) co.tolerance = SPLINE_ROUGH_TOLERANCE;
        st = osdm_atlas_from_cone_metric(m, dom, &co, &ca, &rep, err);
        steps += rep.solve.iterations;
        free(dom);
        if (st) break;
        /* what to refine: degenerate faces, boundary vertices with too small an outer angle */
        int nsplit = 0;
        for (int t = 0; t < m->nf && nref < SPLINE_REFINE_ROUNDS && !st; ++t) {
            if (!ca.in_domain[t] || !ca.flipped[t]) continue;
            /* the edge that is too long in the flat metric (the longest 3-D edge when the flat
             * lengths are missing) */
            int best = 0;
            for (int k = 1; k < 3; ++k)
                if (edge_len(m, &rep, 3 * t + k) > edge_len(m, &rep, 3 * t + best)) best = k;
            const int r = osdm_refinement_split(&s->ref, m->tri[3 * t + best], m->tri[3 * t + (best + 1) % 3], err);
            if (r == -2) st = OSDM_ERR_OUT_OF_MEMORY;
            nsplit += r >= 0;
        }
        for (int l = 0; l < m->nloops && !st && nref < SPLINE_REFINE_ROUNDS; ++l)
            for (int i = m->loop_offset[l]; i < m->loop_offset[l + 1]; ++i) {
                const int h = m->loop_he[i], v = m->tri[h];
                if (!ca.in_domain[h / 3] || 2 * SPLINE_PI - ca.angle_sum[v] >= OSDM_PHANTOM_MIN_ANGLE) continue;
                const int hp = m->loop_he[i > m->loop_offset[l] ? i - 1 : m->loop_offset[l + 1] - 1];
                /* both boundary edges at v (one may be split already, from its other end) */
                const int r1 = osdm_refinement_split(&s->ref, v, m->tri[osdm_he_next(h)], err);
                const int r2 = osdm_refinement_split(&s->ref, m->tri[hp], v, err);
                if (r1 == -2 || r2 == -2) st = OSDM_ERR_OUT_OF_MEMORY;
                nsplit += (r1 >= 0) + (r2 >= 0);
            }
        if (st || (nsplit == 0 && !rough)) break;
        /* after a refinement the next solves stop at SPLINE_ROUGH_TOLERANCE (enough to tell
         * the degenerate faces) until one needs no refinement: that one is solved again to
         * the full tolerance */
        nref += nsplit > 0;
        rough = nsplit > 0;
        /* the next solve starts from this one's u, a new vertex at the mean of its edge's ends */
        double *uw = rep.u ? realloc(uwarm, sizeof(double) * (size_t)s->ref.nv) : NULL;
        if (uw) {
            uwarm = uw;
            for (int v = 0; v < s->ref.nv; ++v)
                uwarm[v] = v < m->nv ? rep.u[v]
                                     : 0.5 * (uwarm[s->ref.vedge[2 * (v - s->ref.nv_in)]] +
                                              uwarm[s->ref.vedge[2 * (v - s->ref.nv_in) + 1]]);
        } else {
            free(uwarm); /* (out of memory: a cold start) */
            uwarm = NULL;
        }
        osdm_atlas_free(&ca);
        osdm_cone_report_free(&rep);
        if (nsplit == 0) continue; /* the same mesh, to the full tolerance */
        osdm_mesh_destroy(rm);
        rm = NULL;
        if ((st = osdm_refinement_mesh(&s->ref, &rm, err))) break;
    }
    free(uwarm);
    s->rm = rm;
    if (st == OSDM_ERR_TOPOLOGY) { /* nothing left to cover */
        osdm_cone_report_free(&rep);
        s->npoles = 0;
        if (have_holo) return OSDM_OK;
        return osdm_fail(err, OSDM_ERR_TOPOLOGY, "spline: no component to cover (%s)", err ? err->message : "");
    }
    if (!st && rep.solve.degenerate_faces > 0)
        st = osdm_fail(err, OSDM_ERR_NUMERICAL,
                       "flat metric: triangle inequality fails at face %d after convergence (%d faces, after %d "
                       "refinements)",
                       rep.solve.first_degenerate, rep.solve.degenerate_faces, SPLINE_REFINE_ROUNDS);
    if (!st) {
        s->info.cone_metric_residual = rep.solve.residual;
        s->info.cone_metric_iterations = steps; /* all the solves' */
        s->info.cone_angle_error = rep.max_cone_error;
        s->cones = calloc((size_t)(rep.ncones + s->npoles) + 1, sizeof *s->cones);
        if (!s->cones) st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        const osdm_mesh *m = rm ? rm : m0;
        for (int i = 0; !st && i < rep.ncones; ++i) {
            osdm_spline_singular_point *c = &s->cones[s->ncones++];
            c->vertex = rep.cone_vertex[i];
            c->component = rep.cone_component[i];
            c->cone_angle = rep.cone_angle[i];
            c->order = (int)lround(rep.cone_angle[i] / (2 * SPLINE_PI)) - 1;
        }
        for (int i = 0; !st && i < s->npoles; ++i) { /* the pole: a cone of angle -2 pi at infinity */
            osdm_spline_singular_point *c = &s->cones[s->ncones++];
            c->vertex = s->pole_vertex[i];
            c->component = m->vert_comp[s->pole_vertex[i]];
            c->order = -2;
            c->cone_angle = -2 * SPLINE_PI;
        }
    }
    osdm_cone_report_free(&rep);
    if (st) {
        osdm_atlas_free(&ca);
        return st;
    }
    if (have_holo) {
        if (rm && (st = grow_atlas(&s->at, rm->nf, rm->nv, err))) {
            osdm_atlas_free(&ca);
            return st;
        }
        st = osdm_atlas_merge_components(&s->at, &ca, rm ? rm : m0, err);
        osdm_atlas_free(&ca);
    } else {
        s->at = ca;
    }
    return st;
}

/* The poles' stars cut off the rest of the mesh (s->cut): each star face keeps its id but
 * takes copies of the pole and of its rim vertices, so that the rim becomes a boundary
 * loop of the domain (for the phantom strip); the atlas grows zero vertex data for them. */
static osdm_status cut_stars(osdm_spline *s, osdm_error *err)
{
    const osdm_mesh *m = s->base;
    int ncopy = 0;
    for (int i = 0; i < s->npoles; ++i) {
        const int v = s->pole_vertex[i];
        for (int h = m->vert_he[v];;) {
            ++ncopy;
            h = osdm_he_rotate_ccw(m, h);
            if (h == m->vert_he[v]) break;
        }
        ++ncopy;
    }
    const int nv = m->nv + ncopy;
    int *tri = malloc(sizeof(int) * 3 * (size_t)m->nf);
    double *pos = m->pos ? malloc(sizeof(double) * 3 * (size_t)nv) : NULL;
    s->copy_of = malloc(sizeof(int) * (size_t)(ncopy + 1));
    int *vo = realloc(s->at.vertex_order, sizeof(int) * (size_t)nv);
    if (vo) s->at.vertex_order = vo;
    double *as = realloc(s->at.angle_sum, sizeof(double) * (size_t)nv);
    if (as) s->at.angle_sum = as;
    osdm_status st = OSDM_OK;
    if (!tri || (m->pos && !pos) || !s->copy_of || !vo || !as) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    memcpy(tri, m->tri, sizeof(int) * 3 * (size_t)m->nf);
    if (pos) memcpy(pos, m->pos, sizeof(double) * 3 * (size_t)m->nv);
    for (int v = m->nv; v < nv; ++v) {
        s->at.vertex_order[v] = 0;
        s->at.angle_sum[v] = 0;
    }
    s->at.nv = nv;
    int next = m->nv;
    for (int i = 0; i < s->npoles; ++i) {
        const int p = s->pole_vertex[i], first = next;
        for (int h = m->vert_he[p];;) { /* copies: p, then the rim vertices in order */
            const int f = h / 3;
            for (int k = 0; k < 3; ++k) {
                const int u = m->tri[3 * f + k];
                int j = first;
                while (j < next && s->copy_of[j - m->nv] != u) ++j;
                if (j == next) {
                    s->copy_of[next - m->nv] = u;
                    if (pos) memcpy(pos + 3 * next, m->pos + 3 * u, 3 * sizeof(double));
                    ++next;
                }
                tri[3 * f + k] = j;
            }
            h = osdm_he_rotate_ccw(m, h);
            if (h == m->vert_he[p]) break;
        }
    }
    s->ncopies = ncopy;
    osdm_mesh_desc d = {nv, pos, m->nf, NULL, tri};
    if ((st = osdm_mesh_create(&d, &s->cut, err))) goto done;
    if (s->cut->nreoriented || memcmp(s->cut->tri, tri, sizeof(int) * 3 * (size_t)m->nf))
        st = osdm_fail(err, OSDM_ERR_NUMERICAL, "spline: cutting the pole's star changed the triangles");
done:
    free(tri);
    free(pos);
    return st;
}

/* A domain vertex as a combination of input vertices (idx, w, at most cap; equal indices
 * merged): input vertices are themselves, refined ones their refinement stencil, copies of
 * a cut star their base vertex, phantoms their stencil over the cut mesh. Returns the
 * count, -1 if cap is too small. */
static int vertex_stencil(const osdm_spline *s, int v, int *idx, double *w, int cap)
{
    const int nbase = s->base->nv, ncut = s->cut ? s->cut->nv : nbase;
    if (v < s->m->nv) {
        idx[0] = v;
        w[0] = 1;
        return 1;
    }
    if (v < nbase) return osdm_refinement_vertex_stencil(&s->ref, v, idx, w, cap);
    if (v < ncut) return vertex_stencil(s, s->copy_of[v - nbase], idx, w, cap);
    int n = 0;
    const int i = v - ncut;
    for (int k = s->ph.st_off[i]; k < s->ph.st_off[i + 1]; ++k) {
        int si[64];
        double sw[64];
        const int ns = vertex_stencil(s, s->ph.st_idx[k], si, sw, 64);
        if (ns < 0) return -1;
        for (int j = 0; j < ns; ++j) {
            int q = 0;
            while (q < n && idx[q] != si[j]) ++q;
            if (q == n) {
                if (n == cap) return -1;
                idx[n] = si[j];
                w[n++] = 0;
            }
            w[q] += s->ph.st_w[k] * sw[j];
        }
    }
    return n;
}

/* Control-point stencils over the domain mesh's vertices made stencils over the input's
 * (vertex_stencil), equal indices merged. */
static osdm_status compose_stencils(osdm_spline *s, osdm_error *err)
{
    osdm_controlnet *cn = &s->cn;
    enum { CAP = 256 };
    const int n = cn->stencil_offset[cn->ncp];
    int *off = malloc(sizeof(int) * (size_t)(cn->ncp + 1)), cap = 2 * n + 16, len = 0;
    int *idx = malloc(sizeof(int) * (size_t)cap);
    double *w = malloc(sizeof(double) * (size_t)cap);
    osdm_status st = OSDM_OK;
    if (!off || !idx || !w) st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    if (off) off[0] = 0;
    for (int i = 0; i < cn->ncp && !st; ++i) {
        const int start = len;
        for (int k = cn->stencil_offset[i]; k < cn->stencil_offset[i + 1] && !st; ++k) {
            int si[CAP];
            double sw[CAP];
            const int ns = vertex_stencil(s, cn->stencil_index[k], si, sw, CAP);
            if (ns < 0) {
                st = osdm_fail(err, OSDM_ERR_NUMERICAL, "control net: stencil of vertex %d too long",
                               cn->stencil_index[k]);
                break;
            }
            for (int j = 0; j < ns; ++j) {
                int q = start;
                while (q < len && idx[q] != si[j]) ++q;
                if (q == len) {
                    if (len == cap) {
                        cap *= 2;
                        int *i2 = realloc(idx, sizeof(int) * (size_t)cap);
                        if (i2) idx = i2;
                        double *w2 = realloc(w, sizeof(double) * (size_t)cap);
                        if (w2) w = w2;
                        if (!i2 || !w2) {
                            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
                            break;
                        }
                    }
                    idx[len] = si[j];
                    w[len++] = 0;
                }
                w[q] += cn->stencil_weight[k] * sw[j];
            }
        }
        off[i + 1] = len;
    }
    if (st) {
        free(off);
        free(idx);
        free(w);
        return st;
    }
    osdm_controlnet_set_stencils(cn, off, idx, w);
    return OSDM_OK;
}

/* Per input face with several children: the union of their control points, and where each
 * child's land in it. */
static osdm_status build_face_lists(osdm_spline *s, osdm_error *err);

/* The patch options' wide_cones: the vertices of the flat metric's cones (order >= 1, not the
 * poles), whose fills may take more rings (patch.h); *out is NULL when there are none. */
static osdm_status wide_cone_list(const osdm_spline *s, int **out, int *n, osdm_error *err)
{
    *out = NULL;
    *n = 0;
    int k = 0;
    for (int i = 0; i < s->ncones; ++i) k += s->cones[i].order >= 1;
    if (!k) return OSDM_OK;
    if (!(*out = malloc(sizeof(int) * (size_t)k))) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int i = 0; i < s->ncones; ++i)
        if (s->cones[i].order >= 1) (*out)[(*n)++] = s->cones[i].vertex;
    return OSDM_OK;
}

osdm_status osdm_spline_create(const osdm_mesh *mesh, const osdm_spline_options *opt, osdm_spline **out,
                               osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "spline: no output pointer");
    *out = NULL;
    if (!mesh) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "spline: no mesh");
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    if (opt) o = *opt;
    if (o.degree == 0) o.degree = 3;
    if (o.degree < 1 || o.degree > OSDM_DMS_MAX_DEGREE)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "spline: degree %d outside [1, %d] (2 or 3 expected)",
                         o.degree, OSDM_DMS_MAX_DEGREE);
    if (!(o.knot_fraction > 0)) o.knot_fraction = OSDM_KNOTS_DEFAULT_FRACTION;
    if (!(o.knot_fraction < 0.5))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "spline: knot radius fraction %g not below 0.5",
                         o.knot_fraction);
    if (o.atlas != OSDM_ATLAS_AUTO && o.atlas != OSDM_ATLAS_HOLOMORPHIC && o.atlas != OSDM_ATLAS_CONE)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "spline: unknown atlas kind %d", (int)o.atlas);
    if (o.chart_faces < 0) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "spline: chart_faces %d < 0", o.chart_faces);
    if (o.control_points != OSDM_CONTROL_GREVILLE && o.control_points != OSDM_CONTROL_FIT)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "spline: unknown control point kind %d", (int)o.control_points);

    osdm_spline *s = calloc(1, sizeof *s);
    if (!s) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int i = 0; i < SPLINE_POOL; ++i) atomic_flag_clear(&s->busy[i]);
    s->m = mesh;
    s->degree = o.degree;
    s->knot_fraction = o.knot_fraction;
    s->control_kind = (int)o.control_points;
    s->chart_faces = o.chart_faces > 0 ? o.chart_faces : OSDM_PATCH_DEFAULT_CHART_FACES;
    s->atlas_kind = (int)o.atlas;
    s->base = s->dm = mesh;
    osdm_status st;
    double t0 = now_s();
    if ((st = osdm_homology_compute(mesh, &s->hb, err))) goto fail;
    double t1 = now_s();
    /* which components take which atlas */
    int nholo = 0, nother = 0;
    for (int c = 0; c < mesh->ncomp; ++c) {
        if (mesh->comp[c].boundary_loops == 0 && mesh->comp[c].genus >= 1) ++nholo;
        else ++nother;
    }
    const int use_holo = o.atlas == OSDM_ATLAS_HOLOMORPHIC || (o.atlas == OSDM_ATLAS_AUTO && nholo > 0);
    const int use_cone = o.atlas == OSDM_ATLAS_CONE || (o.atlas == OSDM_ATLAS_AUTO && nother > 0);
    if (use_holo) {
        osdm_holomorphic_options ho = {OSDM_LAPLACIAN_AUTO, o.holomorphic_coefficients,
                                       o.num_holomorphic_coefficients, o.uniform_form};
        if ((st = osdm_holomorphic_compute(mesh, &s->hb, &ho, &s->h, err))) goto fail;
    }
    double t2 = now_s();
    if (use_holo) {
        if ((st = osdm_atlas_from_holomorphic(mesh, &s->h, &s->at, err))) goto fail;
        if ((st = regularize(s, err))) goto fail;
    }
    if (use_holo && !use_cone && o.singular_refinement > 0 && s->h.nsing > 0 &&
        (st = refine_singular(s, o.singular_refinement, err)))
        goto fail;
    if (use_cone && (st = add_cone_atlas(s, use_holo, err))) goto fail;
    s->base = s->dm = s->rm ? s->rm : mesh;
    if (s->npoles > 0 && (st = cut_stars(s, err))) goto fail;
    if (s->cut) s->dm = s->cut;
    if ((st = osdm_phantom_extend(s->dm, &s->at, &s->ph, err))) goto fail;
    if (s->ph.dm) { /* the atlas and everything after it live on the domain mesh */
        osdm_atlas_free(&s->at);
        s->at = s->ph.at;
        memset(&s->ph.at, 0, sizeof s->ph.at);
        s->dm = s->ph.dm;
    }
    double t3 = now_s();
    if ((st = osdm_knots_create_threads(s->dm, &s->at, o.degree, o.knot_fraction, NULL, o.threads, &s->kn, err)))
        goto fail;
    double t4 = now_s();
    if ((st = osdm_controlnet_create(s->dm, &s->at, &s->kn, &s->cn, err))) goto fail;
    if (s->control_kind == OSDM_CONTROL_FIT && (st = fit_control_points(s, mesh, err))) goto fail;
    if (s->dm->nv > mesh->nv && (st = compose_stencils(s, err))) goto fail;
    double t5 = now_s();
    osdm_patch_options po = {o.chart_faces, o.threads, o.compact != 0 || mesh->nf > OSDM_SPLINE_CELLS_MAX_FACES,
                             NULL, 0};
    int *wide = NULL;
    if ((st = wide_cone_list(s, &wide, &po.nwide_cones, err))) goto fail;
    po.wide_cones = wide;
    st = osdm_patch_table_create(s->dm, &s->at, &s->kn, &s->cn, &po, &s->pt, err);
    free(wide);
    if (st) goto fail;
    if ((st = osdm_poles_create(s->base, s->dm, &s->at, &s->pt, s->pole_vertex, s->npoles, &s->poles, NULL, err)))
        goto fail;
    if (s->rm && ((st = osdm_facemap_create(&s->ref, &s->fm, err)) || (st = build_face_lists(s, err)))) goto fail;
    double t6 = now_s();

    if ((st = finish_figures(s, err))) goto fail;
    if ((st = check_cone_continuity(s, err))) goto fail;
    osdm_spline_info *in = &s->info;
    in->seconds_homology = t1 - t0;
    in->seconds_conformal = t2 - t1;
    in->seconds_atlas = t3 - t2;
    in->seconds_knots = t4 - t3;
    in->seconds_control_net = t5 - t4;
    in->seconds_patches = t6 - t5;
    *out = s;
    return OSDM_OK;
fail:
    osdm_spline_destroy(s);
    return st;
}

int osdm_spline_degree(const osdm_spline *s) { return s->degree; }
int osdm_spline_num_faces(const osdm_spline *s) { return s->m->nf; }
int osdm_spline_num_base_vertices(const osdm_spline *s) { return s->m->nv; }
int osdm_spline_num_control_points(const osdm_spline *s) { return s->cn.ncp; }
int osdm_spline_num_patches(const osdm_spline *s) { return s->info.patches; }

/* ---- the face layer (spline_face.h): domain faces first, then input faces */

static int dom_evaluable(const osdm_spline *s, int d)
{
    return s->pt.patch_of_face[d] >= 0 || osdm_poles_has(&s->poles, d);
}

static int dom_vertices(const osdm_spline *s, int d, const int **cvs)
{
    if (osdm_poles_has(&s->poles, d)) {
        if (cvs) *cvs = s->poles.cv + s->poles.cv_off[d];
        return s->poles.ncv[d];
    }
    const int p = s->pt.patch_of_face[d];
    if (p < 0) {
        if (cvs) *cvs = NULL;
        return 0;
    }
    if (cvs) *cvs = s->pt.cv + s->pt.patch[p].cv_off;
    return s->pt.patch[p].ncv;
}

static int dom_is_fill(const osdm_spline *s, int d)
{
    return osdm_poles_has(&s->poles, d) || s->pt.patch[s->pt.patch_of_face[d]].fillp >= 0;
}

static osdm_status dom_basis(const osdm_spline *s, int d, double u, double v, int nderiv, double *w,
                             osdm_patch_ws *ws, osdm_error *err)
{
    if (osdm_poles_has(&s->poles, d)) return osdm_poles_eval_basis(&s->poles, &s->pt, d, u, v, nderiv, w, ws, err);
    return osdm_patch_eval_basis(&s->pt, s->pt.patch_of_face[d], u, v, nderiv, 0, w, NULL, ws, err);
}

static int dom_in_disk(const osdm_spline *s, int d, double u, double v)
{
    if (osdm_poles_has(&s->poles, d)) return osdm_poles_in_disk(&s->poles, d, u, v);
    const int p = s->pt.patch_of_face[d];
    if (p < 0 || s->pt.patch[p].fillp < 0) return 0;
    const osdm_patch *P = &s->pt.patch[p];
    const osdm_fill_patch *FP = &s->pt.fillpatch[P->fillp];
    const double l0 = 1 - u - v;
    const double x[2] = {l0 * P->q[0] + u * P->q[2] + v * P->q[4], l0 * P->q[1] + u * P->q[3] + v * P->q[5]};
    return hypot(x[0] - FP->g.z[0], x[1] - FP->g.z[1]) < FP->g.r2;
}

static osdm_status build_face_lists(osdm_spline *s, osdm_error *err)
{
    const osdm_facemap *fm = &s->fm;
    const int nf = s->m->nf, nk = fm->off[nf];
    size_t total = 0;
    for (int k = 0; k < nk; ++k) total += (size_t)dom_vertices(s, fm->child[k], NULL);
    s->fcv_off = malloc(sizeof(int) * (size_t)(nf + 1));
    s->fcv_n = calloc((size_t)nf + 1, sizeof(int));
    s->fcv = malloc(sizeof(int) * (total + 1));
    s->fpos_off = malloc(sizeof(int) * (size_t)(nk + 1));
    s->fpos = malloc(sizeof(int) * (total + 1));
    if (!s->fcv_off || !s->fcv_n || !s->fcv || !s->fpos_off || !s->fpos)
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    int off = 0, poff = 0;
    for (int f = 0; f < nf; ++f) {
        s->fcv_off[f] = off;
        for (int k = fm->off[f]; k < fm->off[f + 1]; ++k) {
            const int *cv;
            const int n = dom_vertices(s, fm->child[k], &cv);
            s->fpos_off[k] = poff;
            for (int i = 0; i < n; ++i) {
                int j = s->fcv_off[f];
                while (j < off && s->fcv[j] != cv[i]) ++j;
                if (j == off) s->fcv[off++] = cv[i];
                s->fpos[poff++] = j - s->fcv_off[f];
            }
        }
        s->fcv_n[f] = off - s->fcv_off[f];
        if (s->fcv_n[f] > s->fmax_cv) s->fmax_cv = s->fcv_n[f];
    }
    s->fcv_off[nf] = off;
    s->fpos_off[nk] = poff;
    return OSDM_OK;
}

int osdm_spline_face_direct(const osdm_spline *s, int f)
{
    return osdm_facemap_direct(&s->fm, f) && !osdm_poles_has(&s->poles, f) && s->pt.patch_of_face[f] >= 0;
}

int osdm_spline_face_evaluable(const osdm_spline *s, int face)
{
    if (face < 0 || face >= s->m->nf) return 0;
    if (osdm_facemap_direct(&s->fm, face)) return dom_evaluable(s, face);
    for (int k = s->fm.off[face]; k < s->fm.off[face + 1]; ++k)
        if (!dom_evaluable(s, s->fm.child[k])) return 0;
    return 1;
}

osdm_status osdm_spline_face_basis(const osdm_spline *s, int f, double u, double v, int nderiv, double *w,
                                   osdm_patch_ws *ws, osdm_error *err)
{
    if (osdm_facemap_direct(&s->fm, f)) return dom_basis(s, f, u, v, nderiv, w, ws, err);
    double u2, v2, J[4];
    const int k = osdm_facemap_locate(&s->fm, f, u, v, &u2, &v2, J), d = s->fm.child[k];
    const int n = dom_vertices(s, d, NULL), ncv = s->fcv_n[f];
    double *cw = malloc(sizeof(double) * 6 * (size_t)(n + 1));
    if (!cw) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    osdm_status st = dom_basis(s, d, u2, v2, nderiv, cw, ws, err);
    if (!st) {
        osdm_facemap_apply_jacobian(J, nderiv, cw, (size_t)n, n);
        memset(w, 0, sizeof(double) * 6 * (size_t)ncv);
        const int *pos = s->fpos + s->fpos_off[k];
        for (int r = 0; r < 6; ++r)
            for (int i = 0; i < n; ++i) w[r * ncv + pos[i]] = cw[r * n + i];
    }
    free(cw);
    return st;
}

int osdm_spline_face_in_disk(const osdm_spline *s, int f, double u, double v)
{
    if (osdm_facemap_direct(&s->fm, f)) return dom_in_disk(s, f, u, v);
    double u2, v2, J[4];
    const int k = osdm_facemap_locate(&s->fm, f, u, v, &u2, &v2, J);
    return dom_in_disk(s, s->fm.child[k], u2, v2);
}

void osdm_spline_control_stencils(const osdm_spline *s, const int **offsets, const int **indices,
                                  const double **weights)
{
    if (offsets) *offsets = s->cn.stencil_offset;
    if (indices) *indices = s->cn.stencil_index;
    if (weights) *weights = s->cn.stencil_weight;
}

osdm_status osdm_spline_control_values(const osdm_spline *s, const double *base, int ncomp, double *control,
                                       osdm_error *err)
{
    if (!s || !base || !control || ncomp < 1)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "control values: NULL argument or ncomp < 1");
    const osdm_controlnet *cn = &s->cn;
    for (int i = 0; i < cn->ncp; ++i) {
        double *o = control + (size_t)i * ncomp;
        for (int c = 0; c < ncomp; ++c) o[c] = 0;
        for (int k = cn->stencil_offset[i]; k < cn->stencil_offset[i + 1]; ++k) {
            const double w = cn->stencil_weight[k];
            const double *b = base + (size_t)cn->stencil_index[k] * ncomp;
            for (int c = 0; c < ncomp; ++c) o[c] += w * b[c];
        }
    }
    return OSDM_OK;
}

int osdm_spline_patch_type(const osdm_spline *s, int face)
{
    if (!osdm_spline_face_evaluable(s, face)) return -1;
    if (osdm_facemap_direct(&s->fm, face)) return dom_is_fill(s, face) ? OSDM_PATCH_FILL : OSDM_PATCH_SPLINE;
    for (int k = s->fm.off[face]; k < s->fm.off[face + 1]; ++k)
        if (dom_is_fill(s, s->fm.child[k])) return OSDM_PATCH_FILL;
    return OSDM_PATCH_SPLINE;
}

int osdm_spline_patch_vertices(const osdm_spline *s, int face, const int **cvs)
{
    if (!osdm_spline_face_evaluable(s, face)) {
        if (cvs) *cvs = NULL;
        return 0;
    }
    if (osdm_facemap_direct(&s->fm, face)) return dom_vertices(s, face, cvs);
    if (cvs) *cvs = s->fcv + s->fcv_off[face];
    return s->fcv_n[face];
}

int osdm_spline_max_patch_size(const osdm_spline *s)
{
    int m = s->pt.max_cv > s->poles.max_cv ? s->pt.max_cv : s->poles.max_cv;
    return m > s->fmax_cv ? m : s->fmax_cv;
}

int osdm_spline_fast_path(const osdm_spline *s, int face, double u, double v)
{
    if (!osdm_spline_face_evaluable(s, face) || !osdm_spline_face_direct(s, face)) return 0;
    int p = s->pt.patch_of_face[face];
    return s->pt.patch[p].bez_off >= 0 && osdm_patch_in_core(&s->pt, p, u, v);
}

osdm_status osdm_spline_workspace_create(const osdm_spline *s, osdm_spline_workspace **out, osdm_error *err)
{
    if (!s || !out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "workspace: NULL argument");
    osdm_spline_workspace *ws = calloc(1, sizeof *ws);
    if (!ws) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    ws->s = s;
    ws->w = malloc(sizeof(double) * 6 * (size_t)(osdm_spline_max_patch_size(s) + 1));
    osdm_status st = ws->w ? osdm_patch_ws_create(&s->pt, &ws->pw, err) : osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    if (st) {
        osdm_spline_workspace_destroy(ws);
        return st;
    }
    *out = ws;
    return OSDM_OK;
}

void osdm_spline_workspace_destroy(osdm_spline_workspace *ws)
{
    if (!ws) return;
    osdm_patch_ws_destroy(ws->pw);
    free(ws->w);
    free(ws);
}

osdm_status osdm_spline_evaluate_basis(const osdm_spline *s, int face, double u, double v, double *wP, double *wDu,
                                       double *wDv, double *wDuu, double *wDuv, double *wDvv,
                                       osdm_spline_workspace *ws, osdm_error *err)
{
    if (!s) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "evaluate basis: no spline");
    if (face < 0 || face >= s->m->nf)
        return osdm_fail(err, OSDM_ERR_INDEX_RANGE, "evaluate basis: face %d outside [0, %d)", face, s->m->nf);
    if (!isfinite(u) || !isfinite(v))
        return osdm_fail(err, OSDM_ERR_NONFINITE, "evaluate basis: (u, v) of face %d is not finite", face);
    if (ws && ws->s != s) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "evaluate basis: workspace of another spline");
    if (!osdm_spline_face_evaluable(s, face)) {
        const int d = osdm_facemap_direct(&s->fm, face) ? face : s->fm.child[s->fm.off[face]];
        return osdm_fail(err, OSDM_ERR_NOT_EVALUABLE, "face %d is not evaluable: %s", face,
                         osdm_patch_reason_text(s->pt.reason[d]));
    }
    int nderiv = (wDuu || wDuv || wDvv) ? 2 : ((wDu || wDv) ? 1 : 0);
    const int ncv = osdm_spline_patch_vertices(s, face, NULL);
    double *dst[6] = {wP, wDu, wDv, wDuu, wDuv, wDvv};
    if (ws) {
        osdm_status st = osdm_spline_face_basis(s, face, u, v, nderiv, ws->w, ws->pw, err);
        if (!st)
            for (int d = 0; d < 6; ++d)
                if (dst[d]) memcpy(dst[d], ws->w + (size_t)d * ncv, sizeof(double) * (size_t)ncv);
        return st;
    }
    /* no workspace given: one from the spline's pool, weights through a buffer of our own */
    double *w = malloc(sizeof(double) * 6 * (size_t)(osdm_spline_max_patch_size(s) + 1));
    if (!w) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    int slot;
    osdm_patch_ws *pw = osdm_spline_acquire_ws(s, &slot, err);
    osdm_status st = pw ? osdm_spline_face_basis(s, face, u, v, nderiv, w, pw, err) : OSDM_ERR_OUT_OF_MEMORY;
    if (pw) osdm_spline_release_ws(s, slot, pw);
    if (!st)
        for (int d = 0; d < 6; ++d)
            if (dst[d]) memcpy(dst[d], w + (size_t)d * ncv, sizeof(double) * (size_t)ncv);
    free(w);
    return st;
}

int osdm_spline_num_singular_points(const osdm_spline *s) { return s->nsing; }

osdm_spline_singular_point osdm_spline_singular_point_at(const osdm_spline *s, int i)
{
    osdm_spline_singular_point none = {-1, 0, -1, 0};
    return i >= 0 && i < s->nsing ? s->sing[i] : none;
}

void osdm_spline_get_info(const osdm_spline *s, osdm_spline_info *info)
{
    if (s && info) *info = s->info;
}

osdm_patch_ws *osdm_spline_acquire_ws(const osdm_spline *cs, int *slot, osdm_error *err)
{
    osdm_spline *s = (osdm_spline *)cs; /* the pool is the one mutable part, guarded by the flags */
    for (int i = 0; i < SPLINE_POOL; ++i) {
        if (atomic_flag_test_and_set(&s->busy[i])) continue;
        if (!s->pool[i] && osdm_patch_ws_create(&s->pt, &s->pool[i], err)) {
            atomic_flag_clear(&s->busy[i]);
            return NULL;
        }
        *slot = i;
        return s->pool[i];
    }
    osdm_patch_ws *ws = NULL;
    *slot = -1;
    return osdm_patch_ws_create(&s->pt, &ws, err) ? NULL : ws;
}

void osdm_spline_release_ws(const osdm_spline *cs, int slot, osdm_patch_ws *ws)
{
    osdm_spline *s = (osdm_spline *)cs;
    if (slot >= 0) atomic_flag_clear(&s->busy[slot]);
    else osdm_patch_ws_destroy(ws);
}

/* internal view (patch.h) */
const osdm_mesh *osdm_spline_mesh(const osdm_spline *s) { return s->dm; }
const osdm_atlas *osdm_spline_atlas(const osdm_spline *s) { return &s->at; }
const osdm_knots *osdm_spline_knots(const osdm_spline *s) { return &s->kn; }
const osdm_holomorphic *osdm_spline_holomorphic(const osdm_spline *s) { return &s->h; }
const osdm_controlnet *osdm_spline_controlnet(const osdm_spline *s) { return &s->cn; }
const osdm_patch_table *osdm_spline_patch_table(const osdm_spline *s) { return &s->pt; }
const osdm_poles *osdm_spline_poles(const osdm_spline *s) { return &s->poles; }
osdm_patch_ws *osdm_spline_workspace_patch(osdm_spline_workspace *ws) { return ws->pw; }

/* A spline from saved parts (spline_parts.h): the patch-table stage of osdm_spline_create,
 * then its singular points and figures as there. */
osdm_status osdm_spline_assemble(osdm_spline_parts *p, int threads, osdm_spline **out, osdm_error *err)
{
    if (!out || !p) {
        osdm_spline_parts_free(p);
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "spline: NULL argument");
    }
    *out = NULL;
    osdm_spline *s = calloc(1, sizeof *s);
    if (!s) {
        osdm_spline_parts_free(p);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    for (int i = 0; i < SPLINE_POOL; ++i) atomic_flag_clear(&s->busy[i]);
    s->m = s->base = s->dm = p->mesh;
    s->owned_mesh = p->owns_mesh ? p->mesh : NULL;
    osdm_spline_domain dom = p->dom;
    if (dom.input) {
        s->m = s->base = dom.input;
        s->owned_input = dom.owns_input ? dom.input : NULL;
    }
    s->degree = p->degree;
    s->knot_fraction = p->knot_fraction;
    s->control_kind = p->control_kind;
    s->chart_faces = p->chart_faces;
    s->atlas_kind = p->atlas_kind;
    s->h = p->h;
    s->at = p->at;
    s->kn = p->kn;
    s->cn = p->cn;
    osdm_patch_saved table = p->table;
    const int has_table = p->has_table;
    memset(p, 0, sizeof *p);
    /* the domain's extras: refinement, cut copies, phantom figures, poles, cones */
    s->copy_of = dom.copy_of;
    s->ncopies = dom.nv_cut - dom.nv_base;
    s->pole_vertex = dom.pole_vertex;
    s->npoles = dom.npoles;
    s->cones = dom.cones;
    s->ncones = dom.ncones;
    s->ph.nphantom_faces = dom.nphantom_faces;
    s->ph.weak_vertices = dom.weak_vertices;
    s->info.cone_metric_residual = dom.cone_residual;
    s->info.cone_angle_error = dom.cone_angle_error;
    s->info.cone_metric_iterations = dom.cone_iterations;
    osdm_status st = OSDM_OK;
    if (!dom.parent) { /* (the parser gives all three or none) */
        free(dom.bary);
        free(dom.vedge);
    } else {
        s->ref.nv_in = s->m->nv;
        s->ref.nf_in = s->m->nf;
        s->ref.nv = dom.nv_base;
        s->ref.nf = dom.nf_base;
        s->ref.parent = dom.parent;
        s->ref.bary = dom.bary;
        s->ref.vedge = dom.vedge;
        /* the refined mesh: the domain mesh's first faces, cut copies back to their vertices */
        int *tri = malloc(sizeof(int) * 3 * (size_t)dom.nf_base);
        if (!tri) {
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            goto fail;
        }
        for (int i = 0; i < 3 * dom.nf_base; ++i) {
            const int v = s->dm->tri[i];
            tri[i] = v < dom.nv_base ? v : s->copy_of[v - dom.nv_base];
        }
        osdm_mesh_desc d = {dom.nv_base, s->dm->pos, dom.nf_base, NULL, tri};
        st = osdm_mesh_create(&d, &s->rm, err);
        if (!st && (s->rm->nreoriented || memcmp(s->rm->tri, tri, sizeof(int) * 3 * (size_t)dom.nf_base)))
            st = osdm_fail(err, OSDM_ERR_PARSE, "saved spline corrupted: its refined mesh");
        free(tri);
        if (st) goto fail;
        s->base = s->rm;
    }
    double t0 = now_s();
    osdm_patch_options po = {s->chart_faces, threads, 0, NULL, 0};
    int *wide = NULL;
    st = wide_cone_list(s, &wide, &po.nwide_cones, err);
    po.wide_cones = wide;
    if (!st)
        st = has_table ? osdm_patch_table_create_saved(s->dm, &s->at, &s->kn, &s->cn, &po, &table, &s->pt, err)
                       : osdm_patch_table_create(s->dm, &s->at, &s->kn, &s->cn, &po, &s->pt, err);
    free(wide);
    osdm_patch_saved_free(&table);
    if (st) goto fail;
    if ((st = osdm_poles_create(s->base, s->dm, &s->at, &s->pt, s->pole_vertex, s->npoles, &s->poles, NULL, err)))
        goto fail;
    if (s->rm && ((st = osdm_facemap_create(&s->ref, &s->fm, err)) || (st = build_face_lists(s, err)))) goto fail;
    double t1 = now_s();
    if ((st = finish_figures(s, err))) goto fail;
    osdm_spline_info *in = &s->info;
    in->seconds_patches = t1 - t0;
    *out = s;
    return OSDM_OK;
fail:
    osdm_spline_destroy(s);
    return st;
}

const osdm_mesh *osdm_spline_input_mesh(const osdm_spline *s) { return s->m; }

void osdm_spline_get_domain(const osdm_spline *s, osdm_spline_domain *d)
{
    memset(d, 0, sizeof *d);
    d->input = s->dm != s->m ? (osdm_mesh *)s->m : NULL;
    d->nv_base = s->base->nv;
    d->nf_base = s->base->nf;
    d->nv_cut = s->cut ? s->cut->nv : (s->copy_of ? s->base->nv + s->ncopies : s->base->nv);
    if (s->base != s->m) {
        d->parent = s->ref.parent;
        d->bary = s->ref.bary;
        d->vedge = s->ref.vedge;
    }
    d->copy_of = s->copy_of;
    d->nphantom_faces = s->ph.nphantom_faces;
    d->weak_vertices = s->ph.weak_vertices;
    d->npoles = s->npoles;
    d->pole_vertex = s->pole_vertex;
    d->ncones = s->ncones;
    d->cones = s->cones;
    d->cone_residual = s->info.cone_metric_residual;
    d->cone_angle_error = s->info.cone_angle_error;
    d->cone_iterations = s->info.cone_metric_iterations;
}

osdm_spline_options osdm_spline_used_options(const osdm_spline *s)
{
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    o.degree = s->degree;
    o.atlas = (osdm_atlas_kind)s->atlas_kind;
    o.knot_fraction = s->knot_fraction;
    o.chart_faces = s->chart_faces;
    o.control_points = (osdm_control_kind)s->control_kind;
    return o;
}
