/* io_obj.c: Wavefront OBJ to osdm_mesh_arrays (osdm_read_obj, osdm_parse_obj), and
 * osdm_mesh_arrays_free.
 *
 * Reads "v x y z [w ...]" and "f" with corners v, v/vt, v//vn, v/vt/vn (vt and vn
 * checked for syntax, their values ignored), negative indices relative to the
 * vertices read so far, polygons of any size, '#' comments, CRLF / CR line ends
 * and '\' line continuation. Every other statement (vt, vn, vp, o, g, s, usemtl,
 * mtllib, l, p, curves...) is skipped; a statement keyword that is not made of
 * letters, digits and '_' is a parse error (so binary garbage is refused).
 * Positive indices may refer to vertices defined later in the file.
 *
 * Status per case: malformed number or corner, missing coordinates ->
 * OSDM_ERR_PARSE; index 0, a relative index before the first vertex, an index
 * beyond the file's vertices -> OSDM_ERR_INDEX_RANGE; a face of fewer than 3
 * corners -> OSDM_ERR_FACE_SIZE; more vertices / faces than the limits (or more
 * than INT_MAX corners) -> OSDM_ERR_LIMIT; no face at all (including an empty
 * file) -> OSDM_ERR_EMPTY_MESH. Messages read "NAME: line L: face F: ..." with
 * 1-based lines and 0-based face numbers (the index in osdm_mesh_arrays).
 */
#include "io_text.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

typedef struct fwd_ref {
    long long face;
    long line;
    long long max_index; /* 0-based */
} fwd_ref;

typedef struct obj_builder {
    double *pos;
    size_t pos_cap;
    long long nv;
    int *fsize;
    size_t fsize_cap;
    long long nf;
    int *fv;
    size_t fv_cap;
    long long nc;
    fwd_ref *fwd;
    size_t fwd_cap, nfwd;
} obj_builder;

static void builder_free(obj_builder *b)
{
    free(b->pos);
    free(b->fsize);
    free(b->fv);
    free(b->fwd);
    memset(b, 0, sizeof *b);
}

static int is_word(const char *b, const char *e, const char *w)
{
    size_t n = strlen(w);
    return (size_t)(e - b) == n && memcmp(b, w, n) == 0;
}

static int is_identifier(const char *b, const char *e)
{
    for (const char *p = b; p < e; p++) {
        char c = *p;
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'))
            return 0;
    }
    return e > b;
}

/* An optional vt / vn part of a corner: empty or an integer. */
static int valid_aux_index(const char *b, const char *e)
{
    long long v;
    return b == e || osdm_parse_int_token(b, e, &v) != 0;
}

static osdm_status parse_vertex(osdm_text *t, obj_builder *ob, long long max_v, const char *name,
                                osdm_error *err)
{
    long line = t->line;
    double xyz[3] = {0, 0, 0};
    int n = 0;
    const char *b, *e;
    char q[48];
    while (osdm_text_token(t, &b, &e)) {
        double v;
        if (!osdm_parse_double_token(b, e, &v))
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, t->line, "malformed coordinate '%s'",
                                osdm_io_quote(b, e, q, sizeof q));
        if (n < 3) xyz[n] = v;
        n++;
    }
    if (n < 3)
        return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "expected 3 coordinates, found %d", n);
    if (ob->nv >= max_v)
        return osdm_io_fail(err, OSDM_ERR_LIMIT, name, line, "more than %lld vertices (the read limit)",
                            max_v);
    if (!osdm_io_reserve((void **)&ob->pos, &ob->pos_cap, 3 * (size_t)(ob->nv + 1), sizeof(double)))
        return osdm_io_fail(err, OSDM_ERR_OUT_OF_MEMORY, name, line, "out of memory");
    memcpy(ob->pos + 3 * ob->nv, xyz, sizeof xyz);
    ob->nv++;
    return OSDM_OK;
}

static osdm_status parse_face(osdm_text *t, obj_builder *ob, long long max_v, long long max_f,
                              const char *name, osdm_error *err)
{
    long line = t->line;
    long long face = ob->nf;
    long long first_corner = ob->nc, max_fwd = -1;
    const char *b, *e;
    char q[48];
    if (face >= max_f)
        return osdm_io_fail(err, OSDM_ERR_LIMIT, name, line, "more than %lld faces (the read limit)", max_f);
    while (osdm_text_token(t, &b, &e)) {
        /* split v[/vt[/vn]] */
        const char *s1 = memchr(b, '/', (size_t)(e - b));
        const char *ve = s1 ? s1 : e;
        if (s1) {
            const char *s2 = memchr(s1 + 1, '/', (size_t)(e - s1 - 1));
            const char *vte = s2 ? s2 : e;
            int ok = valid_aux_index(s1 + 1, vte);
            if (s2) ok = ok && memchr(s2 + 1, '/', (size_t)(e - s2 - 1)) == NULL && valid_aux_index(s2 + 1, e);
            if (!ok)
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, t->line, "face %lld: malformed corner '%s'",
                                    face, osdm_io_quote(b, e, q, sizeof q));
        }
        long long idx;
        int r = osdm_parse_int_token(b, ve, &idx);
        if (r == 0)
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, t->line, "face %lld: malformed corner '%s'", face,
                                osdm_io_quote(b, e, q, sizeof q));
        if (r < 0)
            return osdm_io_fail(err, OSDM_ERR_INDEX_RANGE, name, t->line,
                                "face %lld: vertex index '%s' out of range", face,
                                osdm_io_quote(b, ve, q, sizeof q));
        long long v;
        if (idx == 0)
            return osdm_io_fail(err, OSDM_ERR_INDEX_RANGE, name, t->line,
                                "face %lld: vertex index 0 is invalid (OBJ indices start at 1)", face);
        if (idx < 0) {
            v = ob->nv + idx;
            if (v < 0)
                return osdm_io_fail(err, OSDM_ERR_INDEX_RANGE, name, t->line,
                                    "face %lld: relative vertex index %lld reaches before the first vertex "
                                    "(%lld defined so far)",
                                    face, idx, ob->nv);
        } else {
            v = idx - 1;
            if (v >= max_v)
                return osdm_io_fail(err, OSDM_ERR_INDEX_RANGE, name, t->line,
                                    "face %lld: vertex index %lld out of range (beyond the read limit of %lld "
                                    "vertices)",
                                    face, idx, max_v);
            if (v >= ob->nv && v > max_fwd) max_fwd = v;
        }
        if (ob->nc >= INT_MAX)
            return osdm_io_fail(err, OSDM_ERR_LIMIT, name, t->line, "more than %d face corners", INT_MAX);
        if (!osdm_io_reserve((void **)&ob->fv, &ob->fv_cap, (size_t)ob->nc + 1, sizeof(int)))
            return osdm_io_fail(err, OSDM_ERR_OUT_OF_MEMORY, name, line, "out of memory");
        ob->fv[ob->nc++] = (int)v;
    }
    long long k = ob->nc - first_corner;
    if (k < 3)
        return osdm_io_fail(err, OSDM_ERR_FACE_SIZE, name, line, "face %lld has %lld corner%s (at least 3 needed)",
                            face, k, k == 1 ? "" : "s");
    if (!osdm_io_reserve((void **)&ob->fsize, &ob->fsize_cap, (size_t)ob->nf + 1, sizeof(int)))
        return osdm_io_fail(err, OSDM_ERR_OUT_OF_MEMORY, name, line, "out of memory");
    ob->fsize[ob->nf++] = (int)k;
    if (max_fwd >= 0) {
        if (!osdm_io_reserve((void **)&ob->fwd, &ob->fwd_cap, ob->nfwd + 1, sizeof(fwd_ref)))
            return osdm_io_fail(err, OSDM_ERR_OUT_OF_MEMORY, name, line, "out of memory");
        ob->fwd[ob->nfwd].face = face;
        ob->fwd[ob->nfwd].line = line;
        ob->fwd[ob->nfwd].max_index = max_fwd;
        ob->nfwd++;
    }
    return OSDM_OK;
}

static osdm_status parse_obj(const char *name, const char *data, size_t size, const osdm_read_limits *limits,
                             osdm_mesh_arrays *out, osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "%s: no output arrays given", name);
    memset(out, 0, sizeof *out);
    if (!data && size > 0) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "%s: NULL data", name);
    long long max_v, max_f;
    osdm_io_limits(limits, &max_v, &max_f);

    obj_builder ob;
    memset(&ob, 0, sizeof ob);
    osdm_text t;
    osdm_text_init(&t, data, size, 1);
    int statements = 0;
    char q[48];
    while (osdm_text_next_statement(&t)) {
        const char *b, *e;
        if (!osdm_text_token(&t, &b, &e)) break; /* cannot happen: next_statement found one */
        statements++;
        osdm_status s = OSDM_OK;
        if (is_word(b, e, "v"))
            s = parse_vertex(&t, &ob, max_v, name, err);
        else if (is_word(b, e, "f") || is_word(b, e, "fo"))
            s = parse_face(&t, &ob, max_v, max_f, name, err);
        else if (!is_identifier(b, e))
            s = osdm_io_fail(err, OSDM_ERR_PARSE, name, t.line, "unexpected '%s' (not an OBJ statement)",
                             osdm_io_quote(b, e, q, sizeof q));
        if (s != OSDM_OK) {
            builder_free(&ob);
            return s;
        }
        if (!osdm_text_next_line(&t)) break;
    }
    for (size_t i = 0; i < ob.nfwd; i++) {
        if (ob.fwd[i].max_index >= ob.nv) {
            osdm_status s = osdm_io_fail(err, OSDM_ERR_INDEX_RANGE, name, ob.fwd[i].line,
                                         "face %lld: vertex index %lld out of range (the file has %lld vertices)",
                                         ob.fwd[i].face, ob.fwd[i].max_index + 1, ob.nv);
            builder_free(&ob);
            return s;
        }
    }
    if (ob.nf == 0) {
        osdm_status s = statements == 0
                            ? osdm_io_fail(err, OSDM_ERR_EMPTY_MESH, name, 0, "empty file: no vertices and no faces")
                            : osdm_io_fail(err, OSDM_ERR_EMPTY_MESH, name, 0, "no faces (%lld vertices)", ob.nv);
        builder_free(&ob);
        return s;
    }
    /* shrink to size */
    double *pos = realloc(ob.pos, 3 * (size_t)ob.nv * sizeof(double));
    if (pos) ob.pos = pos;
    int *fsize = realloc(ob.fsize, (size_t)ob.nf * sizeof(int));
    if (fsize) ob.fsize = fsize;
    int *fv = realloc(ob.fv, (size_t)ob.nc * sizeof(int));
    if (fv) ob.fv = fv;
    free(ob.fwd);
    out->num_vertices = (int)ob.nv;
    out->positions = ob.pos;
    out->num_faces = (int)ob.nf;
    out->face_sizes = ob.fsize;
    out->face_vertices = ob.fv;
    osdm_io_clear_error(err);
    return OSDM_OK;
}

osdm_status osdm_parse_obj(const char *data, size_t size, const osdm_read_limits *limits,
                           osdm_mesh_arrays *out, osdm_error *err)
{
    return parse_obj("OBJ", data, size, limits, out, err);
}

osdm_status osdm_read_obj(const char *path, const osdm_read_limits *limits, osdm_mesh_arrays *out,
                          osdm_error *err)
{
    return osdm_io_read_and_parse(path, parse_obj, limits, out, err);
}

void osdm_mesh_arrays_free(osdm_mesh_arrays *arrays)
{
    if (!arrays) return;
    free(arrays->positions);
    free(arrays->face_sizes);
    free(arrays->face_vertices);
    memset(arrays, 0, sizeof *arrays);
}
