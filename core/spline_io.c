/* spline_io.c: saved splines (osdm_spline_io.h, which documents the format field by
 * field): writing the parts of a spline and its patch table's saved figures, reading
 * and validating them (sizes before allocating, then every index, count, key and
 * number), rebuilding the mesh, and assembling the spline (spline_parts.h: the
 * patch-table stage only, from the saved figures). */
#include "osdm/osdm_spline_io.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dms.h"
#include "error.h"
#include "io_text.h"
#include "mesh.h"
#include "spline_parts.h"

_Static_assert(sizeof(int) == 4, "the saved-spline format stores int as int32");
_Static_assert(sizeof(double) == 8, "the saved-spline format stores double as binary64");

#define IO_BYTE_ORDER 0x01020304u
#define IO_PROBE (-1.5)
#define IO_SECTIONS 8
#define IO_STATS_BYTES 88

static const char io_magic[OSDM_SPLINE_MAGIC_SIZE] = {'O', 'S', 'D', 'M', '-', 'S', 'P', 'L'};

static uint64_t fnv1a64(const unsigned char *p, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

void osdm_patch_saved_free(osdm_patch_saved *t)
{
    if (!t) return;
    free(t->chart_faces);
    free(t->chart_nodes);
    free(t->chart_graph_bytes);
    free(t->chart_cells_bytes);
    if (t->fill && t->nfills > 0) free(t->fill[0].coef); /* one block for all the fills (read_table) */
    free(t->fill);
    memset(t, 0, sizeof *t);
}

void osdm_spline_parts_free(osdm_spline_parts *p)
{
    if (!p) return;
    osdm_patch_saved_free(&p->table);
    osdm_controlnet_free(&p->cn);
    osdm_knots_free(&p->kn);
    osdm_atlas_free(&p->at);
    osdm_holomorphic_free(&p->h);
    if (p->owns_mesh) osdm_mesh_destroy(p->mesh);
    if (p->dom.owns_input) osdm_mesh_destroy(p->dom.input);
    free(p->dom.parent);
    free(p->dom.bary);
    free(p->dom.vedge);
    free(p->dom.copy_of);
    free(p->dom.pole_vertex);
    free(p->dom.cones);
    memset(p, 0, sizeof *p);
}

/* ---- writing ------------------------------------------------------------- */

typedef struct wbuf {
    unsigned char *p;
    size_t n, cap;
    int oom;
} wbuf;

static void put(wbuf *w, const void *x, size_t k)
{
    if (w->oom || k == 0) return;
    if (w->cap - w->n < k) {
        size_t nc = w->cap ? w->cap : 1 << 16;
        while (nc - w->n < k) {
            if (nc > SIZE_MAX / 2) {
                w->oom = 1;
                return;
            }
            nc *= 2;
        }
        unsigned char *np = realloc(w->p, nc);
        if (!np) {
            w->oom = 1;
            return;
        }
        w->p = np;
        w->cap = nc;
    }
    memcpy(w->p + w->n, x, k);
    w->n += k;
}

static void put_i32(wbuf *w, int v) { put(w, &v, 4); }
static void put_u32(wbuf *w, uint32_t v) { put(w, &v, 4); }
static void put_u64(wbuf *w, uint64_t v) { put(w, &v, 8); }
static void put_f64(wbuf *w, double v) { put(w, &v, 8); }

/* Starts a section: returns the offset of its size field. */
static size_t section_begin(wbuf *w, const char tag[4])
{
    put(w, tag, 4);
    put_u32(w, 0);
    size_t at = w->n;
    put_u64(w, 0);
    return at;
}

static void section_end(wbuf *w, size_t at)
{
    if (w->oom) return;
    uint64_t size = (uint64_t)(w->n - at - 8);
    memcpy(w->p + at, &size, 8);
}

osdm_status osdm_spline_save(const osdm_spline *s, void **buf, size_t *size, osdm_error *err)
{
    if (!s || !buf || !size) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "save spline: NULL argument");
    *buf = NULL;
    *size = 0;
    const osdm_mesh *m = osdm_spline_mesh(s);
    const osdm_holomorphic *h = osdm_spline_holomorphic(s);
    const osdm_atlas *a = osdm_spline_atlas(s);
    const osdm_knots *k = osdm_spline_knots(s);
    const osdm_controlnet *cn = osdm_spline_controlnet(s);
    const osdm_spline_options o = osdm_spline_used_options(s);
    const int nv = m->nv, nf = m->nf, n = k->degree;
    wbuf w = {NULL, 0, 0, 0};

    /* header; payload_size and checksum are filled at the end */
    put(&w, io_magic, OSDM_SPLINE_MAGIC_SIZE);
    put_u32(&w, OSDM_SPLINE_FORMAT_VERSION);
    put_u32(&w, IO_BYTE_ORDER);
    unsigned char sizes[4] = {(unsigned char)sizeof(int), (unsigned char)sizeof(double), 0, 0};
    put(&w, sizes, 4);
    put_u32(&w, OSDM_SPLINE_HEADER_SIZE);
    put_f64(&w, IO_PROBE);
    put_u64(&w, 0);
    put_u32(&w, IO_SECTIONS);
    put_u32(&w, 0);
    put_u64(&w, 0);
    put_u64(&w, 0);

    size_t at = section_begin(&w, "OPTS");
    put_i32(&w, o.degree);
    put_i32(&w, (int)o.atlas);
    put_i32(&w, o.chart_faces);
    put_i32(&w, (int)o.control_points);
    put_f64(&w, o.knot_fraction);
    section_end(&w, at);

    at = section_begin(&w, "MESH");
    put_i32(&w, nv);
    put_i32(&w, nf);
    put_i32(&w, m->npoly);
    put_i32(&w, m->nreoriented);
    put_i32(&w, m->pos != NULL);
    put_i32(&w, 0);
    if (m->pos) put(&w, m->pos, sizeof(double) * 3 * (size_t)nv);
    put(&w, m->tri, sizeof(int) * 3 * (size_t)nf);
    put(&w, m->tri_poly, sizeof(int) * (size_t)nf);
    section_end(&w, at);

    at = section_begin(&w, "FORM");
    put_i32(&w, h->ncomp);
    put_i32(&w, h->ncoef);
    put_i32(&w, h->nsing);
    put_i32(&w, 0);
    for (int c = 0; c < h->ncomp; ++c) {
        const osdm_conformal_stats *st = &h->stats[c];
        int iv[8] = {st->component,      st->genus,         st->laplacian,   st->negative_weights,
                     st->delaunay_flips, st->flipped_faces, st->coef_offset, 0};
        double dv[7] = {st->closed_residual,       st->coclosed_residual,    st->star_deviation, st->period_det,
                        st->angle_distortion_mean, st->angle_distortion_max, st->uniformity};
        put(&w, iv, sizeof iv);
        put(&w, dv, sizeof dv);
    }
    put(&w, h->coefficients, sizeof(double) * (size_t)h->ncoef);
    for (int i = 0; i < h->nsing; ++i) {
        put_i32(&w, h->sing[i].vertex);
        put_i32(&w, h->sing[i].order);
        put_i32(&w, h->sing[i].component);
    }
    /* (the form lives on the input mesh: the domain's extra vertices and faces get 0) */
    osdm_spline_domain dom;
    osdm_spline_get_domain(s, &dom);
    const osdm_mesh *in = dom.input ? dom.input : m;
    for (int v = 0; v < nv; ++v) put_i32(&w, h->vertex_order && v < in->nv ? h->vertex_order[v] : 0);
    for (int t = 0; t < nf; ++t) put(&w, h->face_flipped && t < in->nf && h->face_flipped[t] ? "\1" : "", 1);
    section_end(&w, at);

    at = section_begin(&w, "ATLS");
    put_i32(&w, a->translation_only);
    put_i32(&w, 0);
    put(&w, a->corner, sizeof(double) * 6 * (size_t)nf);
    for (int i = 0; i < 3 * nf; ++i) {
        const osdm_rigid2 *r = &a->to_face[i];
        double d[4] = {r->c, r->s, r->tx, r->ty};
        put(&w, d, sizeof d);
    }
    put(&w, a->in_domain, (size_t)nf);
    put(&w, a->flipped, (size_t)nf);
    put(&w, a->vertex_order, sizeof(int) * (size_t)nv);
    put(&w, a->angle_sum, sizeof(double) * (size_t)nv);
    section_end(&w, at);

    at = section_begin(&w, "KNOT");
    put_i32(&w, k->degree);
    put_i32(&w, k->min_face);
    put_i32(&w, k->violations);
    put_i32(&w, k->sweep_levels);
    put_f64(&w, k->min_margin);
    put(&w, k->rho, sizeof(double) * (size_t)nv);
    put(&w, k->offset, sizeof(double) * 2 * (size_t)n * (size_t)nv);
    put(&w, k->rot, sizeof(double) * 6 * (size_t)nf);
    section_end(&w, at);

    at = section_begin(&w, "CNET");
    const int nnz = cn->ncp ? cn->stencil_offset[cn->ncp] : 0;
    put_i32(&w, cn->degree);
    put_i32(&w, cn->ncp);
    put_i32(&w, cn->nvert);
    put_i32(&w, cn->nedge);
    put_i32(&w, cn->nface);
    put_i32(&w, nnz);
    for (int i = 0; i < cn->ncp; ++i) {
        const osdm_cp_key *key = &cn->key[i];
        int kv[5] = {key->kind, key->id, key->beta[0], key->beta[1], key->beta[2]};
        put(&w, kv, sizeof kv);
    }
    put(&w, cn->stencil_offset, sizeof(int) * ((size_t)cn->ncp + 1));
    put(&w, cn->stencil_index, sizeof(int) * (size_t)nnz);
    put(&w, cn->stencil_weight, sizeof(double) * (size_t)nnz);
    put(&w, cn->greville_face, sizeof(int) * (size_t)cn->ncp);
    section_end(&w, at);

    at = section_begin(&w, "PTBL");
    const osdm_patch_table *t = osdm_spline_patch_table(s);
    put_i32(&w, t->ncharts);
    put_i32(&w, t->nfills);
    put_i32(&w, OSDM_FILL_NMONO);
    put_i32(&w, 0);
    for (int c = 0; c < t->ncharts; ++c) {
        put_i32(&w, t->chart[c].nfaces);
        put_i32(&w, t->chart[c].nodes);
        put_u64(&w, (uint64_t)t->chart[c].graph_bytes);
        put_u64(&w, t->cells_chart_saved ? (uint64_t)t->cells_chart_saved[c]
                                         : (uint64_t)osdm_patch_cells_chart_bytes(t, c));
    }
    for (int i = 0; i < t->nfills; ++i) {
        put_i32(&w, t->fill[i].cone);
        put_i32(&w, t->fill[i].ncp);
    }
    for (int i = 0; i < t->nfills; ++i)
        put(&w, t->fill_coef + t->fill[i].coef_off, sizeof(double) * OSDM_FILL_NMONO * (size_t)t->fill[i].ncp);
    section_end(&w, at);

    at = section_begin(&w, "DOMN");
    {
        const int nvi = in->nv, nfi = in->nf, refined = dom.parent != NULL;
        int iv[16] = {dom.input != NULL, nvi, nfi, in->npoly, in->nreoriented, in->pos != NULL, dom.nv_base,
                      dom.nf_base, dom.nv_cut, refined, dom.nphantom_faces, dom.weak_vertices, dom.npoles,
                      dom.ncones, dom.cone_iterations, 0};
        put(&w, iv, sizeof iv);
        put_f64(&w, dom.cone_residual);
        put_f64(&w, dom.cone_angle_error);
        if (dom.input) {
            if (in->pos) put(&w, in->pos, sizeof(double) * 3 * (size_t)nvi);
            put(&w, in->tri, sizeof(int) * 3 * (size_t)nfi);
            put(&w, in->tri_poly, sizeof(int) * (size_t)nfi);
        }
        if (refined) {
            put(&w, dom.parent, sizeof(int) * (size_t)dom.nf_base);
            put(&w, dom.bary, sizeof(double) * 9 * (size_t)dom.nf_base);
            put(&w, dom.vedge, sizeof(int) * 2 * (size_t)(dom.nv_base - nvi));
        }
        if (dom.nv_cut > dom.nv_base) put(&w, dom.copy_of, sizeof(int) * (size_t)(dom.nv_cut - dom.nv_base));
        put(&w, dom.pole_vertex, sizeof(int) * (size_t)dom.npoles);
        for (int i = 0; i < dom.ncones; ++i) {
            put_i32(&w, dom.cones[i].vertex);
            put_i32(&w, dom.cones[i].order);
            put_i32(&w, dom.cones[i].component);
            put_i32(&w, 0);
            put_f64(&w, dom.cones[i].cone_angle);
        }
    }
    section_end(&w, at);

    if (w.oom) {
        free(w.p);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "save spline: out of memory");
    }
    uint64_t payload = (uint64_t)(w.n - OSDM_SPLINE_HEADER_SIZE);
    uint64_t sum = fnv1a64(w.p + OSDM_SPLINE_HEADER_SIZE, w.n - OSDM_SPLINE_HEADER_SIZE);
    memcpy(w.p + 32, &payload, 8);
    memcpy(w.p + 48, &sum, 8);
    *buf = w.p;
    *size = w.n;
    return OSDM_OK;
}

void osdm_spline_buffer_free(void *buf) { free(buf); }

/* Prefixes err's message with "path: ". */
static osdm_status with_path(osdm_status st, const char *path, osdm_error *err)
{
    if (st && err) {
        char msg[2 * OSDM_ERROR_MESSAGE_SIZE];
        snprintf(msg, sizeof msg, "%s: %s", path, err->message);
        size_t n = strlen(msg);
        if (n >= sizeof err->message) n = sizeof err->message - 1;
        memcpy(err->message, msg, n);
        err->message[n] = '\0';
    }
    return st;
}

osdm_status osdm_spline_save_file(const osdm_spline *s, const char *path, osdm_error *err)
{
    if (!path) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "save spline: no file path given");
    void *buf;
    size_t size;
    osdm_status st = osdm_spline_save(s, &buf, &size, err);
    if (st) return st;
    FILE *f = fopen(path, "wb");
    if (!f) {
        free(buf);
        return osdm_fail(err, OSDM_ERR_IO, "%s: cannot open for writing", path);
    }
    size_t put_n = fwrite(buf, 1, size, f);
    int bad = put_n != size || fflush(f) != 0 || ferror(f);
    bad |= fclose(f) != 0;
    free(buf);
    if (bad) return osdm_fail(err, OSDM_ERR_IO, "%s: cannot write", path);
    return OSDM_OK;
}

/* ---- reading ------------------------------------------------------------- */

typedef struct rbuf {
    const unsigned char *p;
    size_t n, at;
} rbuf;

/* Sizes are checked against the section before reading, so a short read is a bug
 * here; it still fails safely. */
static int get(rbuf *r, void *x, size_t k)
{
    if (r->n - r->at < k) return 0;
    if (k) memcpy(x, r->p + r->at, k);
    r->at += k;
    return 1;
}

static int get_i32(rbuf *r, int *v) { return get(r, v, 4); }

#define CORRUPT(...) osdm_fail(err, OSDM_ERR_PARSE, "saved spline corrupted: " __VA_ARGS__)

#define ANY_SIZE UINT64_MAX

/* The next section, which must carry `tag` and a body of exactly `want` bytes (ANY_SIZE:
 * any that fits in the file, for a section whose size depends on counts inside it). */
static osdm_status section(rbuf *r, const char tag[4], uint64_t want, rbuf *body, osdm_error *err)
{
    unsigned char hd[16];
    if (!get(r, hd, 16)) return CORRUPT("section %.4s missing", tag);
    if (memcmp(hd, tag, 4)) return CORRUPT("section %.4s expected, found another", tag);
    uint32_t res;
    uint64_t size;
    memcpy(&res, hd + 4, 4);
    memcpy(&size, hd + 8, 8);
    if (res != 0) return CORRUPT("section %.4s: reserved field not 0", tag);
    if (want != ANY_SIZE && size != want)
        return CORRUPT("section %.4s has %llu bytes, its counts give %llu", tag, (unsigned long long)size,
                       (unsigned long long)want);
    if (size > r->n - r->at) return CORRUPT("section %.4s runs past the end", tag);
    body->p = r->p + r->at;
    body->n = (size_t)size;
    body->at = 0;
    r->at += (size_t)size;
    return OSDM_OK;
}

/* The size field of the next section (without consuming it): for sections whose
 * size depends on counts in their own body. */
static int peek_counts(const rbuf *r, size_t off, void *x, size_t k)
{
    if (r->n - r->at < 16 + off + k) return 0;
    memcpy(x, r->p + r->at + 16 + off, k);
    return 1;
}

static int all_finite(const double *x, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(x[i])) return 0;
    return 1;
}

static int all_bool(const unsigned char *x, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        if (x[i] > 1) return 0;
    return 1;
}

static void *alloc(size_t n, size_t elem) { return malloc(n ? n * elem : 1); }

static osdm_status read_header(const unsigned char *p, size_t size, osdm_error *err)
{
    if (size < OSDM_SPLINE_MAGIC_SIZE) {
        if (size > 0 && memcmp(p, io_magic, size) == 0)
            return osdm_fail(err, OSDM_ERR_PARSE, "saved spline truncated: %zu bytes, the header alone has %d", size,
                             OSDM_SPLINE_HEADER_SIZE);
        return osdm_fail(err, OSDM_ERR_PARSE, "not a saved spline (no OSDM-SPL magic)");
    }
    if (memcmp(p, io_magic, OSDM_SPLINE_MAGIC_SIZE))
        return osdm_fail(err, OSDM_ERR_PARSE, "not a saved spline (no OSDM-SPL magic)");
    if (size < OSDM_SPLINE_HEADER_SIZE)
        return osdm_fail(err, OSDM_ERR_PARSE, "saved spline truncated: %zu bytes, the header alone has %d", size,
                         OSDM_SPLINE_HEADER_SIZE);
    uint32_t version, order, header_size, nsec, flags;
    uint16_t res16;
    uint64_t payload, res64;
    double probe;
    memcpy(&version, p + 8, 4);
    memcpy(&order, p + 12, 4);
    memcpy(&res16, p + 18, 2);
    memcpy(&header_size, p + 20, 4);
    memcpy(&probe, p + 24, 8);
    memcpy(&payload, p + 32, 8);
    memcpy(&nsec, p + 40, 4);
    memcpy(&flags, p + 44, 4);
    memcpy(&res64, p + 56, 8);
    if (order == 0x04030201u) {
        uint32_t v = ((version & 0xffu) << 24) | ((version & 0xff00u) << 8) | ((version >> 8) & 0xff00u) |
                     (version >> 24);
        return osdm_fail(err, OSDM_ERR_VERSION,
                         "saved spline written on a machine of the other byte order (format version %u): "
                         "this build reads version %d in its own byte order",
                         v, OSDM_SPLINE_FORMAT_VERSION);
    }
    if (version != OSDM_SPLINE_FORMAT_VERSION)
        return osdm_fail(err, OSDM_ERR_VERSION, "saved spline of format version %u: this build reads version %d",
                         version, OSDM_SPLINE_FORMAT_VERSION);
    if (order != IO_BYTE_ORDER)
        return osdm_fail(err, OSDM_ERR_PARSE, "saved spline header corrupted: byte-order mark 0x%08x", order);
    if (p[16] != sizeof(int) || p[17] != sizeof(double))
        return osdm_fail(err, OSDM_ERR_VERSION,
                         "saved spline written on a machine of other type sizes (int %u, double %u bytes; "
                         "this build: %zu, %zu)",
                         p[16], p[17], sizeof(int), sizeof(double));
    if (memcmp(&probe, &(double){IO_PROBE}, 8))
        return osdm_fail(err, OSDM_ERR_VERSION,
                         "saved spline written on a machine of another floating-point format (probe -1.5 reads %g)",
                         probe);
    if (res16 || header_size != OSDM_SPLINE_HEADER_SIZE || nsec != IO_SECTIONS || flags || res64)
        return osdm_fail(err, OSDM_ERR_PARSE,
                         "saved spline header corrupted: header size %u, %u sections, flags 0x%x (%u, %d, 0 "
                         "expected) or a reserved field not 0",
                         header_size, nsec, flags, OSDM_SPLINE_HEADER_SIZE, IO_SECTIONS);
    if (payload > size - OSDM_SPLINE_HEADER_SIZE)
        return osdm_fail(err, OSDM_ERR_PARSE, "saved spline truncated: %zu bytes, the header announces %llu", size,
                         (unsigned long long)payload + OSDM_SPLINE_HEADER_SIZE);
    if (payload < size - OSDM_SPLINE_HEADER_SIZE)
        return osdm_fail(err, OSDM_ERR_PARSE, "saved spline has %llu bytes after its end (%llu announced)",
                         (unsigned long long)(size - OSDM_SPLINE_HEADER_SIZE - payload),
                         (unsigned long long)payload + OSDM_SPLINE_HEADER_SIZE);
    uint64_t want, got = fnv1a64(p + OSDM_SPLINE_HEADER_SIZE, size - OSDM_SPLINE_HEADER_SIZE);
    memcpy(&want, p + 48, 8);
    if (got != want)
        return osdm_fail(err, OSDM_ERR_CHECKSUM, "saved spline corrupted: checksum %016llx, the header says %016llx",
                         (unsigned long long)got, (unsigned long long)want);
    return OSDM_OK;
}

static osdm_status read_opts(rbuf *r, osdm_spline_parts *o, osdm_error *err)
{
    rbuf b;
    osdm_status st = section(r, "OPTS", 24, &b, err);
    if (st) return st;
    get_i32(&b, &o->degree);
    get_i32(&b, &o->atlas_kind);
    get_i32(&b, &o->chart_faces);
    get_i32(&b, &o->control_kind);
    get(&b, &o->knot_fraction, 8);
    if (o->degree < 1 || o->degree > OSDM_DMS_MAX_DEGREE) return CORRUPT("degree %d", o->degree);
    if (o->atlas_kind != OSDM_ATLAS_AUTO && o->atlas_kind != OSDM_ATLAS_HOLOMORPHIC && o->atlas_kind != OSDM_ATLAS_CONE)
        return CORRUPT("atlas kind %d", o->atlas_kind);
    if (o->chart_faces < 1) return CORRUPT("chart faces %d", o->chart_faces);
    if (o->control_kind != OSDM_CONTROL_GREVILLE && o->control_kind != OSDM_CONTROL_FIT)
        return CORRUPT("control point kind %d", o->control_kind);
    if (!(o->knot_fraction > 0 && o->knot_fraction < 0.5)) return CORRUPT("knot fraction %g", o->knot_fraction);
    return OSDM_OK;
}

static osdm_status read_mesh(rbuf *r, const osdm_read_limits *limits, osdm_spline_parts *o, osdm_error *err)
{
    int c[6];
    if (!peek_counts(r, 0, c, sizeof c)) return CORRUPT("section MESH missing");
    const int nv = c[0], nf = c[1], npoly = c[2], nre = c[3], has_pos = c[4];
    long long maxv, maxf;
    osdm_io_limits(limits, &maxv, &maxf);
    if (nv < 1 || nf < 1 || nf > INT32_MAX / 3 || npoly < 1 || npoly > nf || nre < 0 || nre > nf ||
        (has_pos != 0 && has_pos != 1) || c[5])
        return CORRUPT("mesh counts %d vertices, %d triangles, %d faces", nv, nf, npoly);
    if (nv > maxv) return osdm_fail(err, OSDM_ERR_LIMIT, "saved spline: %d vertices exceed the limit %lld", nv, maxv);
    if (npoly > maxf) return osdm_fail(err, OSDM_ERR_LIMIT, "saved spline: %d faces exceed the limit %lld", npoly, maxf);
    rbuf b;
    uint64_t want = 24 + (has_pos ? 24 * (uint64_t)nv : 0) + 16 * (uint64_t)nf;
    osdm_status st = section(r, "MESH", want, &b, err);
    if (st) return st;
    b.at = 24;
    double *pos = has_pos ? alloc(3 * (size_t)nv, sizeof(double)) : NULL;
    int *tri = alloc(3 * (size_t)nf, sizeof(int)), *poly = alloc((size_t)nf, sizeof(int));
    if ((has_pos && !pos) || !tri || !poly) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory for a saved mesh of %d triangles", nf);
        goto done;
    }
    if (pos) get(&b, pos, 24 * (size_t)nv);
    get(&b, tri, 12 * (size_t)nf);
    get(&b, poly, 4 * (size_t)nf);
    if (poly[0] != 0 || poly[nf - 1] != npoly - 1) {
        st = CORRUPT("input faces of the triangles");
        goto done;
    }
    for (int t = 1; t < nf; ++t)
        if (poly[t] != poly[t - 1] && poly[t] != poly[t - 1] + 1) {
            st = CORRUPT("input face of triangle %d", t);
            goto done;
        }
    osdm_mesh_desc d = {nv, pos, nf, NULL, tri};
    osdm_mesh *m = NULL;
    if ((st = osdm_mesh_create(&d, &m, err))) {
        char msg[OSDM_ERROR_MESSAGE_SIZE];
        snprintf(msg, sizeof msg, "%s", err ? err->message : "");
        st = CORRUPT("its mesh is invalid: %s", msg);
        goto done;
    }
    o->mesh = m;
    o->owns_mesh = 1;
    if (m->nreoriented || memcmp(m->tri, tri, sizeof(int) * 3 * (size_t)nf)) {
        st = CORRUPT("its triangles are not consistently oriented");
        goto done;
    }
    memcpy(m->tri_poly, poly, sizeof(int) * (size_t)nf);
    m->npoly = npoly;
    m->nreoriented = nre;
done:
    free(pos);
    free(tri);
    free(poly);
    return st;
}

static osdm_status read_form(rbuf *r, osdm_spline_parts *o, osdm_error *err)
{
    const osdm_mesh *m = o->mesh;
    int c[4];
    if (!peek_counts(r, 0, c, sizeof c)) return CORRUPT("section FORM missing");
    const int ncomp = c[0], ncoef = c[1], nsing = c[2];
    if (ncomp < 0 || ncomp > m->ncomp || ncoef < 0 || ncoef > 2 * m->nf + 2 || nsing < 0 || nsing > m->nv || c[3])
        return CORRUPT("form counts %d components, %d coefficients, %d singular points", ncomp, ncoef, nsing);
    rbuf b;
    uint64_t want = 16 + (uint64_t)IO_STATS_BYTES * ncomp + 8 * (uint64_t)ncoef + 12 * (uint64_t)nsing +
                    4 * (uint64_t)m->nv + (uint64_t)m->nf;
    osdm_status st = section(r, "FORM", want, &b, err);
    if (st) return st;
    b.at = 16;
    osdm_holomorphic *h = &o->h;
    h->ncomp = ncomp;
    h->ncoef = ncoef;
    h->nsing = nsing;
    h->stats = calloc((size_t)(ncomp > 0 ? ncomp : 1), sizeof *h->stats);
    h->coefficients = alloc((size_t)ncoef, sizeof(double));
    h->sing = calloc((size_t)(nsing > 0 ? nsing : 1), sizeof *h->sing);
    h->vertex_order = alloc((size_t)m->nv, sizeof(int));
    h->face_flipped = alloc((size_t)m->nf, 1);
    if (!h->stats || !h->coefficients || !h->sing || !h->vertex_order || !h->face_flipped)
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int i = 0; i < ncomp; ++i) {
        int iv[8];
        double dv[7];
        get(&b, iv, sizeof iv);
        get(&b, dv, sizeof dv);
        osdm_conformal_stats *s = &h->stats[i];
        s->component = iv[0];
        s->genus = iv[1];
        s->laplacian = iv[2];
        s->negative_weights = iv[3];
        s->delaunay_flips = iv[4];
        s->flipped_faces = iv[5];
        s->coef_offset = iv[6];
        s->closed_residual = dv[0];
        s->coclosed_residual = dv[1];
        s->star_deviation = dv[2];
        s->period_det = dv[3];
        s->angle_distortion_mean = dv[4];
        s->angle_distortion_max = dv[5];
        s->uniformity = dv[6];
        if (s->component < 0 || s->component >= m->ncomp || s->genus < 0 || s->genus > m->nf || s->coef_offset < 0 ||
            (long long)s->coef_offset + 2LL * s->genus > ncoef || iv[7])
            return CORRUPT("conformal record %d", i);
    }
    get(&b, h->coefficients, 8 * (size_t)ncoef);
    for (int i = 0; i < nsing; ++i) {
        get_i32(&b, &h->sing[i].vertex);
        get_i32(&b, &h->sing[i].order);
        get_i32(&b, &h->sing[i].component);
        if (h->sing[i].vertex < 0 || h->sing[i].vertex >= m->nv || h->sing[i].component < 0 ||
            h->sing[i].component >= m->ncomp)
            return CORRUPT("singular point %d", i);
    }
    get(&b, h->vertex_order, 4 * (size_t)m->nv);
    get(&b, h->face_flipped, (size_t)m->nf);
    if (!all_bool(h->face_flipped, (size_t)m->nf)) return CORRUPT("flipped-face flags of the form");
    return OSDM_OK;
}

static osdm_status read_atlas(rbuf *r, osdm_spline_parts *o, osdm_error *err)
{
    const osdm_mesh *m = o->mesh;
    const int nv = m->nv, nf = m->nf;
    rbuf b;
    osdm_status st = section(r, "ATLS", 8 + 144 * (uint64_t)nf + 2 * (uint64_t)nf + 12 * (uint64_t)nv, &b, err);
    if (st) return st;
    osdm_atlas *a = &o->at;
    int res = 0;
    a->nf = nf;
    a->nv = nv;
    get_i32(&b, &a->translation_only);
    get_i32(&b, &res);
    if ((a->translation_only != 0 && a->translation_only != 1) || res) return CORRUPT("atlas flags");
    a->corner = alloc(6 * (size_t)nf, sizeof(double));
    a->to_face = alloc(3 * (size_t)nf, sizeof *a->to_face);
    a->in_domain = alloc((size_t)nf, 1);
    a->flipped = alloc((size_t)nf, 1);
    a->vertex_order = alloc((size_t)nv, sizeof(int));
    a->angle_sum = alloc((size_t)nv, sizeof(double));
    if (!a->corner || !a->to_face || !a->in_domain || !a->flipped || !a->vertex_order || !a->angle_sum)
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    get(&b, a->corner, 48 * (size_t)nf);
    for (int i = 0; i < 3 * nf; ++i) {
        double d[4];
        get(&b, d, sizeof d);
        a->to_face[i].c = d[0];
        a->to_face[i].s = d[1];
        a->to_face[i].tx = d[2];
        a->to_face[i].ty = d[3];
        if (!all_finite(d, 4)) return CORRUPT("atlas transition %d is not finite", i);
    }
    get(&b, a->in_domain, (size_t)nf);
    get(&b, a->flipped, (size_t)nf);
    get(&b, a->vertex_order, 4 * (size_t)nv);
    get(&b, a->angle_sum, 8 * (size_t)nv);
    if (!all_finite(a->corner, 6 * (size_t)nf)) return CORRUPT("atlas corners are not finite");
    if (!all_bool(a->in_domain, (size_t)nf) || !all_bool(a->flipped, (size_t)nf)) return CORRUPT("atlas face flags");
    /* in_domain is a property of components */
    unsigned char *seen = calloc((size_t)m->ncomp, 2);
    if (!seen) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    int mixed = 0;
    for (int t = 0; t < nf; ++t) seen[2 * m->tri_comp[t] + a->in_domain[t]] = 1;
    for (int c = 0; c < m->ncomp; ++c) mixed |= seen[2 * c] && seen[2 * c + 1];
    free(seen);
    if (mixed) return CORRUPT("the atlas covers part of a component");
    for (int v = 0; v < nv; ++v)
        if (a->vertex_order[v] < -nv || a->vertex_order[v] > nv) return CORRUPT("cone order of vertex %d", v);
    return OSDM_OK;
}

static osdm_status read_knots(rbuf *r, osdm_spline_parts *o, osdm_error *err)
{
    const int nv = o->mesh->nv, nf = o->mesh->nf, n = o->degree;
    rbuf b;
    osdm_status st =
        section(r, "KNOT", 24 + 8 * (uint64_t)nv + 16 * (uint64_t)n * nv + 48 * (uint64_t)nf, &b, err);
    if (st) return st;
    osdm_knots *k = &o->kn;
    k->nv = nv;
    get_i32(&b, &k->degree);
    get_i32(&b, &k->min_face);
    get_i32(&b, &k->violations);
    get_i32(&b, &k->sweep_levels);
    get(&b, &k->min_margin, 8);
    if (k->degree != n || k->min_face < -1 || k->min_face >= nf || k->violations < 0) return CORRUPT("knot figures");
    k->rho = alloc((size_t)nv, sizeof(double));
    k->offset = alloc(2 * (size_t)n * (size_t)nv, sizeof(double));
    k->rot = alloc(6 * (size_t)nf, sizeof(double));
    if (!k->rho || !k->offset || !k->rot) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    get(&b, k->rho, 8 * (size_t)nv);
    get(&b, k->offset, 16 * (size_t)n * (size_t)nv);
    get(&b, k->rot, 48 * (size_t)nf);
    for (int v = 0; v < nv; ++v)
        if (!(k->rho[v] >= 0 && k->rho[v] < INFINITY)) return CORRUPT("knot radius of vertex %d", v);
    if (!all_finite(k->offset, 2 * (size_t)n * (size_t)nv) || !all_finite(k->rot, 6 * (size_t)nf))
        return CORRUPT("knots are not finite");
    return OSDM_OK;
}

/* The control net: the maps to control points recomputed (as osdm_controlnet_create
 * numbers them), the stored counts and keys checked against them. */
static osdm_status read_controlnet(rbuf *r, osdm_spline_parts *o, osdm_error *err)
{
    const osdm_mesh *m = o->mesh;
    const osdm_atlas *a = &o->at;
    const int n = o->degree, per_face = (n - 1) * (n - 2) / 2;
    int c[6];
    if (!peek_counts(r, 0, c, sizeof c)) return CORRUPT("section CNET missing");
    const int ncp = c[1], nnz = c[5];
    osdm_controlnet *cn = &o->cn;
    cn->degree = n;
    cn->vert_cp = alloc((size_t)m->nv, sizeof(int));
    cn->edge_cp = alloc((size_t)m->ne, sizeof(int));
    cn->face_cp = alloc((size_t)m->nf, sizeof(int));
    if (!cn->vert_cp || !cn->edge_cp || !cn->face_cp) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    long long count = 0;
    for (int v = 0; v < m->nv; ++v) {
        int h = m->vert_he[v];
        cn->vert_cp[v] = h >= 0 && a->in_domain[h / 3] ? (int)count++ : -1;
    }
    cn->nvert = (int)count;
    for (int e = 0; e < m->ne; ++e) {
        cn->edge_cp[e] = a->in_domain[m->edge_he[e] / 3] && n >= 2 ? (int)count : -1;
        if (cn->edge_cp[e] >= 0) count += n - 1;
    }
    cn->nedge = (int)(count - cn->nvert);
    for (int t = 0; t < m->nf; ++t) {
        cn->face_cp[t] = a->in_domain[t] && per_face > 0 ? (int)count : -1;
        if (cn->face_cp[t] >= 0) count += per_face;
    }
    cn->nface = (int)(count - cn->nvert - cn->nedge);
    if (c[0] != n || ncp != count || c[2] != cn->nvert || c[3] != cn->nedge || c[4] != cn->nface || nnz < 0)
        return CORRUPT("control net counts (%d control points, %lld expected)", ncp, count);
    cn->ncp = ncp;
    rbuf b;
    osdm_status st = section(r, "CNET", 24 + 28 * (uint64_t)ncp + 4 + 12 * (uint64_t)nnz, &b, err);
    if (st) return st;
    b.at = 24;
    cn->key = alloc((size_t)ncp, sizeof *cn->key);
    cn->stencil_offset = alloc((size_t)ncp + 1, sizeof(int));
    cn->stencil_index = alloc((size_t)nnz, sizeof(int));
    cn->stencil_weight = alloc((size_t)nnz, sizeof(double));
    cn->greville_face = alloc((size_t)ncp, sizeof(int));
    if (!cn->key || !cn->stencil_offset || !cn->stencil_index || !cn->stencil_weight || !cn->greville_face)
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int i = 0; i < ncp; ++i) {
        int kv[5];
        get(&b, kv, sizeof kv);
        cn->key[i].kind = kv[0];
        cn->key[i].id = kv[1];
        memcpy(cn->key[i].beta, kv + 2, sizeof cn->key[i].beta);
    }
    get(&b, cn->stencil_offset, 4 * ((size_t)ncp + 1));
    get(&b, cn->stencil_index, 4 * (size_t)nnz);
    get(&b, cn->stencil_weight, 8 * (size_t)nnz);
    get(&b, cn->greville_face, 4 * (size_t)ncp);
    /* keys: exactly those osdm_controlnet_create gives the numbering above */
    for (int v = 0; v < m->nv; ++v) {
        int i = cn->vert_cp[v];
        if (i < 0) continue;
        const osdm_cp_key *k = &cn->key[i];
        if (k->kind != OSDM_CP_VERTEX || k->id != v || k->beta[0] || k->beta[1] || k->beta[2])
            return CORRUPT("key of control point %d", i);
    }
    for (int e = 0; e < m->ne; ++e)
        for (int mu = 1; cn->edge_cp[e] >= 0 && mu <= n - 1; ++mu) {
            int i = cn->edge_cp[e] + mu - 1;
            const osdm_cp_key *k = &cn->key[i];
            if (k->kind != OSDM_CP_EDGE || k->id != e || k->beta[0] != mu || k->beta[1] || k->beta[2])
                return CORRUPT("key of control point %d", i);
        }
    for (int t = 0; t < m->nf; ++t) {
        if (cn->face_cp[t] < 0) continue;
        int slot = 0;
        for (int j = 0; j < osdm_dms_num_coefs(n); ++j) {
            int beta[3];
            osdm_dms_beta_from_index(n, j, beta);
            if (beta[0] < 1 || beta[1] < 1 || beta[2] < 1) continue;
            int i = cn->face_cp[t] + slot++;
            const osdm_cp_key *k = &cn->key[i];
            if (k->kind != OSDM_CP_FACE || k->id != t || memcmp(k->beta, beta, sizeof beta))
                return CORRUPT("key of control point %d", i);
        }
    }
    if (cn->stencil_offset[0] != 0 || cn->stencil_offset[ncp] != nnz) return CORRUPT("control stencil offsets");
    for (int i = 0; i < ncp; ++i)
        if (cn->stencil_offset[i + 1] < cn->stencil_offset[i]) return CORRUPT("control stencil offsets");
    for (int q = 0; q < nnz; ++q)
        if (cn->stencil_index[q] < 0 || cn->stencil_index[q] >= m->nv) return CORRUPT("control stencil index %d", q);
    if (!all_finite(cn->stencil_weight, (size_t)nnz)) return CORRUPT("control stencil weights are not finite");
    for (int i = 0; i < ncp; ++i)
        if (cn->greville_face[i] < 0 || cn->greville_face[i] >= m->nf) return CORRUPT("Greville face of %d", i);
    return OSDM_OK;
}

/* The patch table's saved figures: per chart its domain's faces and DMS graph size, per fill
 * its cone, control points and coefficients. Checked here for ranges and finiteness; the
 * patch table rebuilt from the other parts checks that they are its own
 * (osdm_patch_table_create_saved). */
static osdm_status read_table(rbuf *r, osdm_spline_parts *o, osdm_error *err)
{
    const osdm_mesh *m = o->mesh;
    const int nm = OSDM_FILL_NMONO;
    int c[4];
    if (!peek_counts(r, 0, c, sizeof c)) return CORRUPT("section PTBL missing");
    const int ncharts = c[0], nfills = c[1];
    if (ncharts < 0 || ncharts > m->nf || nfills < 0 || nfills > m->nv || c[3])
        return CORRUPT("patch table counts %d charts, %d fills", ncharts, nfills);
    if (c[2] != nm)
        return osdm_fail(err, OSDM_ERR_VERSION,
                         "saved spline with fills of %d monomials: this build's have %d (build it again)", c[2], nm);
    rbuf b;
    osdm_status st = section(r, "PTBL", ANY_SIZE, &b, err);
    if (st) return st;
    const uint64_t fixed = 16 + 24 * (uint64_t)ncharts + 8 * (uint64_t)nfills;
    if (b.n < fixed)
        return CORRUPT("section PTBL has %zu bytes, its counts give at least %llu", b.n, (unsigned long long)fixed);
    b.at = 16;
    osdm_patch_saved *t = &o->table;
    t->ncharts = ncharts;
    t->chart_faces = alloc((size_t)ncharts, sizeof(int));
    t->chart_nodes = alloc((size_t)ncharts, sizeof(int));
    t->chart_graph_bytes = alloc((size_t)ncharts, sizeof(unsigned long long));
    t->chart_cells_bytes = alloc((size_t)ncharts, sizeof(unsigned long long));
    t->fill = calloc((size_t)(nfills > 0 ? nfills : 1), sizeof *t->fill);
    if (!t->chart_faces || !t->chart_nodes || !t->chart_graph_bytes || !t->chart_cells_bytes || !t->fill)
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int i = 0; i < ncharts; ++i) {
        uint64_t bytes = 0;
        get_i32(&b, &t->chart_faces[i]);
        get_i32(&b, &t->chart_nodes[i]);
        get(&b, &bytes, 8);
        t->chart_graph_bytes[i] = bytes;
        uint64_t cb = 0;
        get(&b, &cb, 8);
        t->chart_cells_bytes[i] = cb;
        if (cb > (1ull << 40)) return CORRUPT("chart %d: %llu cells bytes", i, (unsigned long long)cb);
        /* a chart's domain holds distinct faces; a graph has at least a node per face and is
         * far below 2^40 bytes */
        if (t->chart_faces[i] < 1 || t->chart_faces[i] > m->nf || t->chart_nodes[i] < t->chart_faces[i] ||
            bytes < (uint64_t)t->chart_nodes[i] || bytes > (1ull << 40))
            return CORRUPT("chart %d: %d faces, %d graph nodes, %llu graph bytes", i, t->chart_faces[i],
                           t->chart_nodes[i], (unsigned long long)bytes);
    }
    uint64_t total = 0;
    for (int i = 0; i < nfills; ++i) {
        get_i32(&b, &t->fill[i].cone);
        get_i32(&b, &t->fill[i].ncp);
        if (t->fill[i].cone < 0 || t->fill[i].cone >= m->nv || t->fill[i].ncp < 1 || t->fill[i].ncp > o->cn.ncp)
            return CORRUPT("fill %d: cone %d, %d control points", i, t->fill[i].cone, t->fill[i].ncp);
        total += (uint64_t)t->fill[i].ncp;
    }
    t->nfills = nfills;
    if (b.n != fixed + 8 * (uint64_t)nm * total)
        return CORRUPT("section PTBL has %zu bytes, its counts give %llu", b.n,
                       (unsigned long long)(fixed + 8 * (uint64_t)nm * total));
    if (nfills > 0) {
        double *coef = alloc((size_t)nm * (size_t)total, sizeof(double));
        if (!coef) {
            t->nfills = 0;
            return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        }
        get(&b, coef, 8 * (size_t)nm * (size_t)total);
        for (int i = 0; i < nfills; ++i) {
            t->fill[i].coef = coef;
            coef += (size_t)nm * t->fill[i].ncp;
        }
        if (!all_finite(t->fill[0].coef, (size_t)nm * (size_t)total)) return CORRUPT("fill coefficients are not finite");
    }
    o->has_table = 1;
    return OSDM_OK;
}

/* A mesh from saved arrays, checked as read_mesh does (consistently oriented, input faces
 * in order); NULL and err filled when they do not make one. */
static osdm_mesh *mesh_from(int nv, const double *pos, int nf, const int *tri, const int *poly, int npoly, int nre,
                            osdm_status *st, osdm_error *err)
{
    if (poly[0] != 0 || poly[nf - 1] != npoly - 1) {
        *st = CORRUPT("input faces of the triangles");
        return NULL;
    }
    for (int t = 1; t < nf; ++t)
        if (poly[t] != poly[t - 1] && poly[t] != poly[t - 1] + 1) {
            *st = CORRUPT("input face of triangle %d", t);
            return NULL;
        }
    osdm_mesh_desc d = {nv, pos, nf, NULL, tri};
    osdm_mesh *m = NULL;
    if ((*st = osdm_mesh_create(&d, &m, err))) {
        char msg[OSDM_ERROR_MESSAGE_SIZE];
        snprintf(msg, sizeof msg, "%s", err ? err->message : "");
        *st = CORRUPT("its mesh is invalid: %s", msg);
        return NULL;
    }
    if (m->nreoriented || memcmp(m->tri, tri, sizeof(int) * 3 * (size_t)nf)) {
        osdm_mesh_destroy(m);
        *st = CORRUPT("its triangles are not consistently oriented");
        return NULL;
    }
    memcpy(m->tri_poly, poly, sizeof(int) * (size_t)nf);
    m->npoly = npoly;
    m->nreoriented = nre;
    return m;
}

static osdm_status read_domain(rbuf *r, osdm_spline_parts *o, osdm_error *err)
{
    const osdm_mesh *m = o->mesh;
    int c[16];
    if (!peek_counts(r, 0, c, sizeof c)) return CORRUPT("section DOMN missing");
    const int has_input = c[0], nvi = c[1], nfi = c[2], npoly = c[3], nre = c[4], has_pos = c[5];
    const int nvb = c[6], nfb = c[7], nvc = c[8], refined = c[9], npoles = c[12], ncones = c[13];
    osdm_spline_domain *d = &o->dom;
    if ((has_input != 0 && has_input != 1) || (has_pos != 0 && has_pos != 1) || (refined != 0 && refined != 1) ||
        nvi < 1 || nvi > m->nv || nfi < 1 || nfi > m->nf || npoly < 1 || npoly > nfi || nre < 0 || nre > nfi ||
        nvb < nvi || nvb > m->nv || nfb < nfi || nfb > m->nf || nvc < nvb || nvc > m->nv ||
        refined != (nvb > nvi || nfb > nfi) || (!has_input && (nvi != m->nv || nfi != m->nf)) || c[10] < 0 ||
        c[10] > m->nf || c[11] < 0 || c[11] > m->nv || npoles < 0 || npoles > nvb || ncones < 0 || ncones > nvb ||
        c[14] < 0 || c[15] || (has_pos && !m->pos))
        return CORRUPT("domain counts");
    const uint64_t want = 80 + (has_input ? (has_pos ? 24 * (uint64_t)nvi : 0) + 16 * (uint64_t)nfi : 0) +
                          (refined ? 76 * (uint64_t)nfb + 8 * (uint64_t)(nvb - nvi) : 0) + 4 * (uint64_t)(nvc - nvb) +
                          4 * (uint64_t)npoles + 24 * (uint64_t)ncones;
    rbuf b;
    osdm_status st = section(r, "DOMN", want, &b, err);
    if (st) return st;
    b.at = 64;
    get(&b, &d->cone_residual, 8);
    get(&b, &d->cone_angle_error, 8);
    d->nv_base = nvb;
    d->nf_base = nfb;
    d->nv_cut = nvc;
    d->nphantom_faces = c[10];
    d->weak_vertices = c[11];
    d->cone_iterations = c[14];
    if (!isfinite(d->cone_residual) || !isfinite(d->cone_angle_error)) return CORRUPT("domain figures");
    if (has_input) {
        double *pos = has_pos ? alloc(3 * (size_t)nvi, sizeof(double)) : NULL;
        int *tri = alloc(3 * (size_t)nfi, sizeof(int)), *poly = alloc((size_t)nfi, sizeof(int));
        if ((has_pos && !pos) || !tri || !poly) st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        if (!st) {
            if (pos) get(&b, pos, 24 * (size_t)nvi);
            get(&b, tri, 12 * (size_t)nfi);
            get(&b, poly, 4 * (size_t)nfi);
            d->input = mesh_from(nvi, pos, nfi, tri, poly, npoly, nre, &st, err);
            d->owns_input = 1;
        }
        free(pos);
        free(tri);
        free(poly);
        if (st) return st;
    }
    if (refined) {
        d->parent = alloc((size_t)nfb, sizeof(int));
        d->bary = alloc(9 * (size_t)nfb, sizeof(double));
        d->vedge = alloc(2 * (size_t)(nvb - nvi) + 1, sizeof(int));
        if (!d->parent || !d->bary || !d->vedge) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        get(&b, d->parent, 4 * (size_t)nfb);
        get(&b, d->bary, 72 * (size_t)nfb);
        get(&b, d->vedge, 8 * (size_t)(nvb - nvi));
        for (int t = 0; t < nfb; ++t)
            if (d->parent[t] < 0 || d->parent[t] >= nfi || (t < nfi && d->parent[t] != t))
                return CORRUPT("parent of refined face %d", t);
        if (!all_finite(d->bary, 9 * (size_t)nfb)) return CORRUPT("refined faces' corners");
        for (int t = 0; t < nfb; ++t)
            for (int k = 0; k < 3; ++k) {
                const double *l = d->bary + 9 * t + 3 * k;
                if (fabs(l[0] + l[1] + l[2] - 1) > 1e-9 || l[0] < -1e-12 || l[1] < -1e-12 || l[2] < -1e-12)
                    return CORRUPT("corner %d of refined face %d", k, t);
            }
        for (int v = nvi; v < nvb; ++v) /* each new vertex halves an edge between earlier ones */
            for (int e = 0; e < 2; ++e)
                if (d->vedge[2 * (v - nvi) + e] < 0 || d->vedge[2 * (v - nvi) + e] >= v)
                    return CORRUPT("edge of refined vertex %d", v);
    }
    if (nvc > nvb) {
        d->copy_of = alloc((size_t)(nvc - nvb), sizeof(int));
        if (!d->copy_of) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        get(&b, d->copy_of, 4 * (size_t)(nvc - nvb));
        for (int i = 0; i < nvc - nvb; ++i)
            if (d->copy_of[i] < 0 || d->copy_of[i] >= nvb) return CORRUPT("copy %d of a cut star", i);
    }
    d->pole_vertex = alloc((size_t)npoles + 1, sizeof(int));
    d->cones = calloc((size_t)ncones + 1, sizeof *d->cones);
    if (!d->pole_vertex || !d->cones) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    get(&b, d->pole_vertex, 4 * (size_t)npoles);
    d->npoles = npoles;
    for (int i = 0; i < npoles; ++i)
        if (d->pole_vertex[i] < 0 || d->pole_vertex[i] >= nvb) return CORRUPT("pole %d", i);
    for (int i = 0; i < ncones; ++i) {
        int res = 0;
        osdm_spline_singular_point *z = &d->cones[i];
        get_i32(&b, &z->vertex);
        get_i32(&b, &z->order);
        get_i32(&b, &z->component);
        get_i32(&b, &res);
        get(&b, &z->cone_angle, 8);
        if (z->vertex < 0 || z->vertex >= nvb || z->order < -2 || z->order > 4 * nvb || z->component < 0 || res ||
            !isfinite(z->cone_angle))
            return CORRUPT("singular point %d", i);
    }
    d->ncones = ncones;
    return OSDM_OK;
}

osdm_status osdm_spline_parse(const void *buf, size_t size, const osdm_read_limits *limits, osdm_spline_parts *out,
                              osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "load spline: no output");
    memset(out, 0, sizeof *out);
    if (!buf && size) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "load spline: NULL buffer");
    const unsigned char *p = buf;
    osdm_status st = read_header(p, size, err);
    if (st) return st;
    rbuf r = {p + OSDM_SPLINE_HEADER_SIZE, size - OSDM_SPLINE_HEADER_SIZE, 0};
    if ((st = read_opts(&r, out, err)) || (st = read_mesh(&r, limits, out, err)) || (st = read_form(&r, out, err)) ||
        (st = read_atlas(&r, out, err)) || (st = read_knots(&r, out, err)) || (st = read_controlnet(&r, out, err)) ||
        (st = read_table(&r, out, err)) || (st = read_domain(&r, out, err))) {
        osdm_spline_parts_free(out);
        return st;
    }
    if (r.at != r.n) {
        osdm_spline_parts_free(out);
        return CORRUPT("%zu bytes after the last section", r.n - r.at);
    }
    return OSDM_OK;
}

osdm_status osdm_spline_parse_file(const char *path, const osdm_read_limits *limits, osdm_spline_parts *out,
                                   osdm_error *err)
{
    if (out) memset(out, 0, sizeof *out);
    char *data;
    size_t size;
    osdm_status st = osdm_io_read_file(path, &data, &size, err);
    if (st) return st;
    st = osdm_spline_parse(data, size, limits, out, err);
    free(data);
    return with_path(st, path, err);
}

osdm_status osdm_spline_load_ex(const void *buf, size_t size, const osdm_spline_load_options *opt,
                                osdm_spline **out, osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "load spline: no output pointer");
    *out = NULL;
    osdm_spline_parts parts;
    osdm_status st = osdm_spline_parse(buf, size, opt ? opt->limits : NULL, &parts, err);
    if (st) return st;
    return osdm_spline_assemble(&parts, opt ? opt->threads : 0, out, err);
}

osdm_status osdm_spline_load(const void *buf, size_t size, osdm_spline **out, osdm_error *err)
{
    return osdm_spline_load_ex(buf, size, NULL, out, err);
}

osdm_status osdm_spline_load_file_ex(const char *path, const osdm_spline_load_options *opt, osdm_spline **out,
                                     osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "load spline: no output pointer");
    *out = NULL;
    osdm_spline_parts parts;
    osdm_status st = osdm_spline_parse_file(path, opt ? opt->limits : NULL, &parts, err);
    if (st) return st;
    return with_path(osdm_spline_assemble(&parts, opt ? opt->threads : 0, out, err), path, err);
}

osdm_status osdm_spline_load_file(const char *path, osdm_spline **out, osdm_error *err)
{
    return osdm_spline_load_file_ex(path, NULL, out, err);
}

int osdm_spline_is_saved(const void *buf, size_t size)
{
    return buf && size >= OSDM_SPLINE_MAGIC_SIZE && memcmp(buf, io_magic, OSDM_SPLINE_MAGIC_SIZE) == 0;
}

int osdm_spline_file_is_saved(const char *path)
{
    if (!path) return 0;
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    unsigned char b[OSDM_SPLINE_MAGIC_SIZE];
    size_t got = fread(b, 1, sizeof b, f);
    fclose(f);
    return osdm_spline_is_saved(b, got);
}

const osdm_mesh *osdm_spline_base_mesh(const osdm_spline *s) { return s ? osdm_spline_input_mesh(s) : NULL; }
