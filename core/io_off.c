/* io_off.c: Object File Format (OFF) to osdm_mesh_arrays (osdm_read_off, osdm_parse_off).
 *
 * Layout: an optional header keyword [ST][C][N]OFF (extra per-vertex columns of
 * those variants are ignored; "off" is accepted too), then the counts "V F [E]"
 * (on the header's line or a later one; E is ignored), V vertex lines with at
 * least 3 numbers (the first three are x y z, further numbers are ignored) and
 * F face lines "k i0 .. ik-1" with 0-based indices, followed by at most 4
 * colour numbers (ignored). '#' starts a comment anywhere; blank lines are
 * skipped; CRLF / CR line ends are fine. Anything after the last face is ignored.
 *
 * Status per case: no token at all (empty file) -> OSDM_ERR_EMPTY_MESH; an
 * unknown header, a malformed or negative count, a malformed number, fewer than
 * 3 coordinates, fewer vertices or faces than announced ("truncated") ->
 * OSDM_ERR_PARSE; 4OFF / nOFF / binary OFF -> OSDM_ERR_UNSUPPORTED; counts above
 * the limits, or more than the file could hold (a vertex line takes at least 6
 * bytes, a face line 8) -> OSDM_ERR_LIMIT, decided before anything of that size
 * is allocated; F = 0 -> OSDM_ERR_EMPTY_MESH; k < 3 -> OSDM_ERR_FACE_SIZE; an
 * index outside [0, V) -> OSDM_ERR_INDEX_RANGE. Messages read
 * "NAME: line L: face F: ..." (1-based lines, 0-based face numbers).
 */
#include "io_text.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_FACE_EXTRAS = 4 };

/* Recognises [ST][C][N][4][n]OFF. Returns 1 plain (extra columns only), 2 for the
 * unsupported 4-D / n-D variants, 0 when the token is no OFF keyword. */
static int header_kind(const char *b, const char *e)
{
    size_t n = (size_t)(e - b);
    if (n == 3 && (b[0] == 'o' || b[0] == 'O') && (b[1] == 'f' || b[1] == 'F') && (b[2] == 'f' || b[2] == 'F'))
        return 1;
    const char *p = b;
    int dims = 0;
    if (e - p >= 2 && p[0] == 'S' && p[1] == 'T') p += 2;
    if (p < e && *p == 'C') p++;
    if (p < e && *p == 'N') p++;
    if (p < e && *p == '4') { p++; dims = 1; }
    if (p < e && *p == 'n') { p++; dims = 1; }
    if (e - p == 3 && memcmp(p, "OFF", 3) == 0) return dims ? 2 : 1;
    return 0;
}

/* The next count token: on the current line, else on the next statement line. */
static int next_count_token(osdm_text *t, const char **b, const char **e)
{
    if (osdm_text_token(t, b, e)) return 1;
    osdm_text_next_line(t);
    if (!osdm_text_next_statement(t)) return 0;
    return osdm_text_token(t, b, e);
}

static osdm_status parse_count(const char *name, long line, const char *b, const char *e, const char *what,
                               long long *out, osdm_error *err)
{
    char q[48];
    int r = osdm_parse_int_token(b, e, out);
    if (r == 0)
        return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "malformed %s count '%s'", what,
                            osdm_io_quote(b, e, q, sizeof q));
    if (*out < 0)
        return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "negative %s count '%s'", what,
                            osdm_io_quote(b, e, q, sizeof q));
    if (r < 0)
        return osdm_io_fail(err, OSDM_ERR_LIMIT, name, line, "%s count '%s' is too large", what,
                            osdm_io_quote(b, e, q, sizeof q));
    return OSDM_OK;
}

typedef struct off_arrays {
    double *pos;
    int *fsize;
    int *fv;
    size_t fv_cap;
    long long nc;
} off_arrays;

static void off_free(off_arrays *a)
{
    free(a->pos);
    free(a->fsize);
    free(a->fv);
    memset(a, 0, sizeof *a);
}

static osdm_status parse_off_body(const char *name, osdm_text *t, long long nv, long long nf, off_arrays *a,
                                  osdm_error *err)
{
    char q[48];
    const char *b, *e;
    for (long long i = 0; i < nv; i++) {
        if (!osdm_text_next_statement(t))
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, t->line,
                                "truncated: found %lld of the %lld announced vertices", i, nv);
        long line = t->line;
        int n = 0;
        while (osdm_text_token(t, &b, &e)) {
            double v;
            if (!osdm_parse_double_token(b, e, &v))
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "vertex %lld: malformed number '%s'", i,
                                    osdm_io_quote(b, e, q, sizeof q));
            if (n < 3) a->pos[3 * i + n] = v;
            n++;
        }
        if (n < 3)
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "vertex %lld: expected 3 coordinates, found %d",
                                i, n);
        osdm_text_next_line(t);
    }
    for (long long f = 0; f < nf; f++) {
        if (!osdm_text_next_statement(t))
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, t->line,
                                "truncated: found %lld of the %lld announced faces", f, nf);
        long line = t->line;
        long long k;
        if (!osdm_text_token(t, &b, &e)) /* cannot happen after next_statement */
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "face %lld: missing corner count", f);
        int r = osdm_parse_int_token(b, e, &k);
        if (r == 0 || k < 0)
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "face %lld: malformed corner count '%s'", f,
                                osdm_io_quote(b, e, q, sizeof q));
        if (k < 3)
            return osdm_io_fail(err, OSDM_ERR_FACE_SIZE, name, line,
                                "face %lld has %lld corner%s (at least 3 needed)", f, k, k == 1 ? "" : "s");
        /* k may be absurd (r < 0 too): the indices must be on this line, so the loop
         * below fails at the line's end long before k matters. */
        for (long long j = 0; j < k; j++) {
            if (!osdm_text_token(t, &b, &e))
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line,
                                    "face %lld: expected %lld vertex indices, found %lld", f, k, j);
            long long idx;
            r = osdm_parse_int_token(b, e, &idx);
            if (r == 0)
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "face %lld: malformed vertex index '%s'", f,
                                    osdm_io_quote(b, e, q, sizeof q));
            if (r < 0 || idx < 0 || idx >= nv)
                return osdm_io_fail(err, OSDM_ERR_INDEX_RANGE, name, line,
                                    "face %lld: vertex index %s out of range [0, %lld)", f,
                                    osdm_io_quote(b, e, q, sizeof q), nv);
            if (a->nc >= INT_MAX)
                return osdm_io_fail(err, OSDM_ERR_LIMIT, name, line, "more than %d face corners", INT_MAX);
            if (!osdm_io_reserve((void **)&a->fv, &a->fv_cap, (size_t)a->nc + 1, sizeof(int)))
                return osdm_io_fail(err, OSDM_ERR_OUT_OF_MEMORY, name, line, "out of memory");
            a->fv[a->nc++] = (int)idx;
        }
        int extras = 0;
        while (osdm_text_token(t, &b, &e)) {
            double v;
            if (!osdm_parse_double_token(b, e, &v))
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "face %lld: malformed colour value '%s'", f,
                                    osdm_io_quote(b, e, q, sizeof q));
            if (++extras > MAX_FACE_EXTRAS)
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line,
                                    "face %lld: more than %d values after its %lld indices", f, MAX_FACE_EXTRAS,
                                    k);
        }
        a->fsize[f] = (int)k;
        osdm_text_next_line(t);
    }
    return OSDM_OK;
}

static osdm_status parse_off(const char *name, const char *data, size_t size, const osdm_read_limits *limits,
                             osdm_mesh_arrays *out, osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "%s: no output arrays given", name);
    memset(out, 0, sizeof *out);
    if (!data && size > 0) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "%s: NULL data", name);
    long long max_v, max_f;
    osdm_io_limits(limits, &max_v, &max_f);

    char q[48];
    osdm_text t;
    osdm_text_init(&t, data, size, 0);
    const char *b, *e;
    if (!osdm_text_next_statement(&t) || !osdm_text_token(&t, &b, &e))
        return osdm_io_fail(err, OSDM_ERR_EMPTY_MESH, name, 0, "empty file: no header, vertices or faces");
    long header_line = t.line;
    long long first;
    if (osdm_parse_int_token(b, e, &first) == 0) { /* not a number: a header keyword (else headerless) */
        int kind = header_kind(b, e);
        if (kind == 0)
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, header_line,
                                "expected an OFF header (OFF, COFF, NOFF, CNOFF, STOFF...), found '%s'",
                                osdm_io_quote(b, e, q, sizeof q));
        if (kind == 2)
            return osdm_io_fail(err, OSDM_ERR_UNSUPPORTED, name, header_line,
                                "'%s': 4-D and n-D OFF files are not supported", osdm_io_quote(b, e, q, sizeof q));
        const char *save_p = t.p;
        if (osdm_text_token(&t, &b, &e)) {
            if ((size_t)(e - b) == 6 && memcmp(b, "BINARY", 6) == 0)
                return osdm_io_fail(err, OSDM_ERR_UNSUPPORTED, name, header_line, "binary OFF is not supported");
            t.p = save_p; /* counts on the header line */
        }
        if (!next_count_token(&t, &b, &e))
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, t.line, "truncated: missing vertex and face counts");
    }
    long long nv, nf, ne;
    osdm_status s = parse_count(name, t.line, b, e, "vertex", &nv, err);
    if (s != OSDM_OK) return s;
    if (!next_count_token(&t, &b, &e))
        return osdm_io_fail(err, OSDM_ERR_PARSE, name, t.line, "truncated: missing the face count");
    long counts_line = t.line;
    s = parse_count(name, counts_line, b, e, "face", &nf, err);
    if (s != OSDM_OK) return s;
    if (osdm_text_token(&t, &b, &e)) {
        if (osdm_parse_int_token(b, e, &ne) == 0)
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, counts_line, "malformed edge count '%s'",
                                osdm_io_quote(b, e, q, sizeof q));
        if (osdm_text_token(&t, &b, &e))
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, counts_line, "unexpected '%s' after the counts",
                                osdm_io_quote(b, e, q, sizeof q));
    }
    if (nv > max_v)
        return osdm_io_fail(err, OSDM_ERR_LIMIT, name, counts_line,
                            "header announces %lld vertices, more than the read limit of %lld", nv, max_v);
    if (nf > max_f)
        return osdm_io_fail(err, OSDM_ERR_LIMIT, name, counts_line,
                            "header announces %lld faces, more than the read limit of %lld", nf, max_f);
    if (nf == 0)
        return osdm_io_fail(err, OSDM_ERR_EMPTY_MESH, name, counts_line, "header announces no faces (%lld vertices)",
                            nv);
    /* nv <= INT_MAX / 3 and nf <= INT_MAX here: no overflow in 64 bits. */
    unsigned long long need = 6ULL * (unsigned long long)nv + 8ULL * (unsigned long long)nf;
    unsigned long long left = osdm_text_remaining(&t);
    if (need > left + 1)
        return osdm_io_fail(err, OSDM_ERR_LIMIT, name, counts_line,
                            "header announces %lld vertices and %lld faces: at least %llu bytes needed, the file "
                            "has %llu left (corrupt header or truncated file)",
                            nv, nf, need, left);
    osdm_text_next_line(&t);

    off_arrays a;
    memset(&a, 0, sizeof a);
    a.pos = nv > 0 ? malloc(3 * (size_t)nv * sizeof(double)) : NULL;
    a.fsize = malloc((size_t)nf * sizeof(int));
    if ((nv > 0 && !a.pos) || !a.fsize || !osdm_io_reserve((void **)&a.fv, &a.fv_cap, 3 * (size_t)nf, sizeof(int))) {
        off_free(&a);
        return osdm_io_fail(err, OSDM_ERR_OUT_OF_MEMORY, name, 0, "out of memory for %lld vertices and %lld faces",
                            nv, nf);
    }
    s = parse_off_body(name, &t, nv, nf, &a, err);
    if (s != OSDM_OK) {
        off_free(&a);
        return s;
    }
    int *fv = realloc(a.fv, (size_t)a.nc * sizeof(int));
    if (fv) a.fv = fv;
    out->num_vertices = (int)nv;
    out->positions = a.pos;
    out->num_faces = (int)nf;
    out->face_sizes = a.fsize;
    out->face_vertices = a.fv;
    osdm_io_clear_error(err);
    return OSDM_OK;
}

osdm_status osdm_parse_off(const char *data, size_t size, const osdm_read_limits *limits,
                           osdm_mesh_arrays *out, osdm_error *err)
{
    return parse_off("OFF", data, size, limits, out, err);
}

osdm_status osdm_read_off(const char *path, const osdm_read_limits *limits, osdm_mesh_arrays *out,
                          osdm_error *err)
{
    return osdm_io_read_and_parse(path, parse_off, limits, out, err);
}
