/* spline.c: osdm_spline: construction (homology, holomorphic form, atlas, knots,
 * control net, patch table), accessors, control values, basis weights of one
 * point, singular points and figures (osdm_spline.h). Batched evaluation is in
 * eval.c. */
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "error.h"
#include "patch.h"
#include "spline_parts.h"

#define SPLINE_PI 3.14159265358979323846
#define SPLINE_POOL 64 /* evaluation workspaces kept warm between calls */

struct osdm_spline {
    const osdm_mesh *m;
    osdm_mesh *owned_mesh;  /* a loaded spline's own copy of its mesh (spline_parts.h), else NULL */
    int chart_faces, atlas_kind; /* as built (osdm_spline_used_options) */
    int degree;
    double knot_fraction;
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

void osdm_spline_options_default(osdm_spline_options *opt)
{
    if (!opt) return;
    memset(opt, 0, sizeof *opt);
    opt->degree = 3;
    opt->atlas = OSDM_ATLAS_AUTO;
    opt->knot_fraction = OSDM_KNOTS_DEFAULT_FRACTION;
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
    free(s->sing);
    osdm_mesh_destroy(s->owned_mesh);
    free(s);
}

/* The singular points and the figures of a spline whose stages are all built. */
static osdm_status finish_figures(osdm_spline *s, osdm_error *err)
{
    s->nsing = s->h.nsing;
    s->sing = calloc((size_t)(s->nsing > 0 ? s->nsing : 1), sizeof *s->sing);
    if (!s->sing) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int i = 0; i < s->nsing; ++i) {
        s->sing[i].vertex = s->h.sing[i].vertex;
        s->sing[i].order = s->h.sing[i].order;
        s->sing[i].component = s->h.sing[i].component;
        s->sing[i].cone_angle = 2 * SPLINE_PI * (s->h.sing[i].order + 1);
    }
    osdm_spline_info *in = &s->info;
    in->degree = s->degree;
    in->control_points = s->cn.ncp;
    in->patches = s->pt.npatches;
    in->fill_patches = s->pt.nfillpatches;
    in->max_patch_size = s->pt.max_cv;
    in->knot_min_margin = s->kn.min_margin;
    in->knot_violations = s->kn.violations;
    in->knot_fraction = s->knot_fraction;
    in->core_area_fraction = s->pt.area > 0 ? s->pt.core_area / s->pt.area : 0;
    in->charts = s->pt.ncharts;
    in->memory_bytes = (double)(s->pt.bytes + osdm_controlnet_bytes(&s->cn, s->m));
    in->memory_bytes_graph = (double)s->pt.graph_bytes;
    in->workspace_bytes = (double)s->pt.workspace_bytes;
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
    if (o.atlas == OSDM_ATLAS_CONE)
        return osdm_fail(err, OSDM_ERR_UNSUPPORTED, "spline: the cone-metric atlas is not implemented yet");
    if (o.atlas != OSDM_ATLAS_AUTO && o.atlas != OSDM_ATLAS_HOLOMORPHIC)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "spline: unknown atlas kind %d", (int)o.atlas);
    if (o.chart_faces < 0) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "spline: chart_faces %d < 0", o.chart_faces);

    osdm_spline *s = calloc(1, sizeof *s);
    if (!s) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int i = 0; i < SPLINE_POOL; ++i) atomic_flag_clear(&s->busy[i]);
    s->m = mesh;
    s->degree = o.degree;
    s->knot_fraction = o.knot_fraction;
    s->chart_faces = o.chart_faces > 0 ? o.chart_faces : OSDM_PATCH_DEFAULT_CHART_FACES;
    s->atlas_kind = (int)o.atlas;
    osdm_status st;
    double t0 = now_s();
    if ((st = osdm_homology_compute(mesh, &s->hb, err))) goto fail;
    double t1 = now_s();
    osdm_holomorphic_options ho = {OSDM_LAPLACIAN_AUTO, o.holomorphic_coefficients, o.num_holomorphic_coefficients};
    if ((st = osdm_holomorphic_compute(mesh, &s->hb, &ho, &s->h, err))) goto fail;
    double t2 = now_s();
    if ((st = osdm_atlas_from_holomorphic(mesh, &s->h, &s->at, err))) goto fail;
    {
        int *sv = malloc(sizeof(int) * (size_t)(2 * s->h.nsing + 1));
        if (!sv) {
            st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
            goto fail;
        }
        for (int i = 0; i < s->h.nsing; ++i) {
            sv[i] = s->h.sing[i].vertex;
            sv[s->h.nsing + i] = s->h.sing[i].order;
        }
        st = osdm_atlas_regularize_singular(mesh, &s->at, sv, sv + s->h.nsing, s->h.nsing, NULL, err);
        for (int i = 0; i < s->h.nsing; ++i) s->h.sing[i].vertex = sv[i]; /* where the cone went */
        free(sv);
        if (st) goto fail;
    }
    double t3 = now_s();
    if ((st = osdm_knots_create_threads(mesh, &s->at, o.degree, o.knot_fraction, NULL, o.threads, &s->kn, err)))
        goto fail;
    double t4 = now_s();
    if ((st = osdm_controlnet_create(mesh, &s->at, &s->kn, &s->cn, err))) goto fail;
    double t5 = now_s();
    osdm_patch_options po = {o.chart_faces, o.threads};
    if ((st = osdm_patch_table_create(mesh, &s->at, &s->kn, &s->cn, &po, &s->pt, err))) goto fail;
    double t6 = now_s();

    if ((st = finish_figures(s, err))) goto fail;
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
int osdm_spline_num_patches(const osdm_spline *s) { return s->pt.npatches; }

int osdm_spline_face_evaluable(const osdm_spline *s, int face)
{
    return face >= 0 && face < s->m->nf && s->pt.patch_of_face[face] >= 0;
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
    return s->pt.patch[s->pt.patch_of_face[face]].fillp >= 0 ? OSDM_PATCH_FILL : OSDM_PATCH_SPLINE;
}

int osdm_spline_patch_vertices(const osdm_spline *s, int face, const int **cvs)
{
    if (!osdm_spline_face_evaluable(s, face)) {
        if (cvs) *cvs = NULL;
        return 0;
    }
    const osdm_patch *P = &s->pt.patch[s->pt.patch_of_face[face]];
    if (cvs) *cvs = s->pt.cv + P->cv_off;
    return P->ncv;
}

int osdm_spline_max_patch_size(const osdm_spline *s) { return s->pt.max_cv; }

int osdm_spline_fast_path(const osdm_spline *s, int face, double u, double v)
{
    if (!osdm_spline_face_evaluable(s, face)) return 0;
    int p = s->pt.patch_of_face[face];
    return s->pt.patch[p].bez_off >= 0 && osdm_patch_in_core(&s->pt, p, u, v);
}

osdm_status osdm_spline_workspace_create(const osdm_spline *s, osdm_spline_workspace **out, osdm_error *err)
{
    if (!s || !out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "workspace: NULL argument");
    osdm_spline_workspace *ws = calloc(1, sizeof *ws);
    if (!ws) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    ws->s = s;
    ws->w = malloc(sizeof(double) * 6 * (size_t)(s->pt.max_cv > 0 ? s->pt.max_cv : 1));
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
    int p = s->pt.patch_of_face[face];
    if (p < 0)
        return osdm_fail(err, OSDM_ERR_NOT_EVALUABLE, "face %d is not evaluable: %s", face,
                         osdm_patch_reason_text(s->pt.reason[face]));
    int nderiv = (wDuu || wDuv || wDvv) ? 2 : ((wDu || wDv) ? 1 : 0);
    const int ncv = s->pt.patch[p].ncv;
    double *dst[6] = {wP, wDu, wDv, wDuu, wDuv, wDvv};
    if (ws) {
        osdm_status st = osdm_patch_eval_basis(&s->pt, p, u, v, nderiv, 0, ws->w, NULL, ws->pw, err);
        if (!st)
            for (int d = 0; d < 6; ++d)
                if (dst[d]) memcpy(dst[d], ws->w + (size_t)d * ncv, sizeof(double) * (size_t)ncv);
        return st;
    }
    /* no workspace given: one from the spline's pool, weights through a buffer of our own */
    double *w = malloc(sizeof(double) * 6 * (size_t)ncv);
    if (!w) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    int slot;
    osdm_patch_ws *pw = osdm_spline_acquire_ws(s, &slot, err);
    osdm_status st = pw ? osdm_patch_eval_basis(&s->pt, p, u, v, nderiv, 0, w, NULL, pw, err) : OSDM_ERR_OUT_OF_MEMORY;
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
const osdm_mesh *osdm_spline_mesh(const osdm_spline *s) { return s->m; }
const osdm_atlas *osdm_spline_atlas(const osdm_spline *s) { return &s->at; }
const osdm_knots *osdm_spline_knots(const osdm_spline *s) { return &s->kn; }
const osdm_holomorphic *osdm_spline_holomorphic(const osdm_spline *s) { return &s->h; }
const osdm_controlnet *osdm_spline_controlnet(const osdm_spline *s) { return &s->cn; }
const osdm_patch_table *osdm_spline_patch_table(const osdm_spline *s) { return &s->pt; }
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
    s->m = p->mesh;
    s->owned_mesh = p->owns_mesh ? p->mesh : NULL;
    s->degree = p->degree;
    s->knot_fraction = p->knot_fraction;
    s->chart_faces = p->chart_faces;
    s->atlas_kind = p->atlas_kind;
    s->h = p->h;
    s->at = p->at;
    s->kn = p->kn;
    s->cn = p->cn;
    osdm_patch_saved table = p->table;
    const int has_table = p->has_table;
    memset(p, 0, sizeof *p);
    osdm_status st;
    double t0 = now_s();
    osdm_patch_options po = {s->chart_faces, threads};
    st = has_table ? osdm_patch_table_create_saved(s->m, &s->at, &s->kn, &s->cn, &po, &table, &s->pt, err)
                   : osdm_patch_table_create(s->m, &s->at, &s->kn, &s->cn, &po, &s->pt, err);
    osdm_patch_saved_free(&table);
    if (st) goto fail;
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

osdm_spline_options osdm_spline_used_options(const osdm_spline *s)
{
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    o.degree = s->degree;
    o.atlas = (osdm_atlas_kind)s->atlas_kind;
    o.knot_fraction = s->knot_fraction;
    o.chart_faces = s->chart_faces;
    return o;
}
