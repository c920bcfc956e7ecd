/* io_text.c: the helpers the mesh readers share (see io_text.h): bounded
 * tokenizer, locale-independent number parsing, file reading, limits, errors. */
#include "io_text.h"

#include <errno.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- tokenizer ---------------------------------------------------------- */

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
static int is_eol(char c) { return c == '\n' || c == '\r'; }

void osdm_text_init(osdm_text *t, const char *data, size_t size, int continuation)
{
    t->p = data;
    t->end = data ? data + size : data;
    t->line = 1;
    t->continuation = continuation;
    if (data && size >= 3 && (unsigned char)data[0] == 0xEF && (unsigned char)data[1] == 0xBB &&
        (unsigned char)data[2] == 0xBF)
        t->p += 3;
}

size_t osdm_text_remaining(const osdm_text *t) { return (size_t)(t->end - t->p); }

/* p at an end-of-line character: step over it ("\r\n" is one), count the line. */
static void eat_eol(osdm_text *t)
{
    if (t->p < t->end && *t->p == '\r') {
        t->p++;
        if (t->p < t->end && *t->p == '\n') t->p++;
        t->line++;
    } else if (t->p < t->end && *t->p == '\n') {
        t->p++;
        t->line++;
    }
}

/* For p at a '\': the first non-blank after it if that is an end of line or the
 * end of data (a continuation), else NULL. */
static const char *continuation_end(const osdm_text *t, const char *p)
{
    const char *q = p + 1;
    while (q < t->end && is_blank(*q)) q++;
    if (q >= t->end || is_eol(*q)) return q;
    return NULL;
}

/* Skips blanks (and continuations) on the logical line: 1 when a token starts at p. */
static int skip_blanks(osdm_text *t)
{
    for (;;) {
        while (t->p < t->end && is_blank(*t->p)) t->p++;
        if (t->p >= t->end) return 0;
        char c = *t->p;
        if (is_eol(c) || c == '#') return 0;
        if (c == '\\' && t->continuation) {
            const char *q = continuation_end(t, t->p);
            if (q) {
                t->p = q;
                if (q >= t->end) return 0;
                eat_eol(t);
                continue;
            }
        }
        return 1;
    }
}

int osdm_text_token(osdm_text *t, const char **b, const char **e)
{
    if (!skip_blanks(t)) return 0;
    *b = t->p;
    while (t->p < t->end) {
        char c = *t->p;
        if (is_blank(c) || is_eol(c) || c == '#') break;
        if (c == '\\' && t->continuation && t->p > *b && continuation_end(t, t->p)) break;
        t->p++;
    }
    *e = t->p;
    return 1;
}

int osdm_text_next_line(osdm_text *t)
{
    const char *b, *e;
    while (osdm_text_token(t, &b, &e)) {
    }
    if (t->p < t->end && *t->p == '#')
        while (t->p < t->end && !is_eol(*t->p)) t->p++;
    if (t->p >= t->end) return 0;
    eat_eol(t);
    return t->p < t->end;
}

int osdm_text_next_statement(osdm_text *t)
{
    for (;;) {
        if (skip_blanks(t)) return 1;
        if (t->p >= t->end) return 0;
        if (!osdm_text_next_line(t)) return 0;
    }
}

/* ---- numbers ------------------------------------------------------------ */

static int is_digit(char c) { return c >= '0' && c <= '9'; }

static char lower(char c) { return (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c; }

static int equals_nocase(const char *b, const char *e, const char *word)
{
    size_t n = strlen(word);
    if ((size_t)(e - b) != n) return 0;
    for (size_t i = 0; i < n; i++)
        if (lower(b[i]) != word[i]) return 0;
    return 1;
}

int osdm_parse_double_token(const char *b, const char *e, double *out)
{
    enum { MAX_LEN = 400 };
    if (!b || e <= b) return 0;
    const char *p = b;
    int neg = 0;
    if (*p == '+' || *p == '-') {
        neg = *p == '-';
        p++;
    }
    if (p < e && !is_digit(*p) && *p != '.') {
        if (equals_nocase(p, e, "inf") || equals_nocase(p, e, "infinity")) {
            *out = neg ? -HUGE_VAL : HUGE_VAL;
            return 1;
        }
        if (equals_nocase(p, e, "nan")) {
            *out = neg ? -(double)NAN : (double)NAN;
            return 1;
        }
        return 0;
    }
    /* grammar check */
    size_t int_digits = 0, frac_digits = 0;
    const char *dot = NULL;
    while (p < e && is_digit(*p)) { p++; int_digits++; }
    if (p < e && *p == '.') {
        dot = p++;
        while (p < e && is_digit(*p)) { p++; frac_digits++; }
    }
    if (int_digits + frac_digits == 0) return 0;
    if (p < e && (*p == 'e' || *p == 'E')) {
        p++;
        if (p < e && (*p == '+' || *p == '-')) p++;
        size_t exp_digits = 0;
        while (p < e && is_digit(*p)) { p++; exp_digits++; }
        if (exp_digits == 0) return 0;
    }
    if (p != e) return 0;
    size_t len = (size_t)(e - b);
    if (len > MAX_LEN) return 0;

    char buf[MAX_LEN + 8];
    memcpy(buf, b, len);
    buf[len] = '\0';
    if (dot) {
        /* strtod honours LC_NUMERIC: put the locale's decimal point in place of '.'. */
        const struct lconv *lc = localeconv();
        const char *dp = lc && lc->decimal_point && lc->decimal_point[0] ? lc->decimal_point : ".";
        size_t dpl = strlen(dp);
        if (dpl != 1 || dp[0] != '.') {
            if (dpl > 4) return 0;
            size_t at = (size_t)(dot - b);
            memmove(buf + at + dpl, buf + at + 1, len - at); /* includes the NUL */
            memcpy(buf + at, dp, dpl);
        }
    }
    char *endp = NULL;
    errno = 0;
    double v = strtod(buf, &endp);
    if (!endp || *endp != '\0') return 0;
    *out = v; /* ERANGE: +-HUGE_VAL on overflow, 0 or subnormal on underflow */
    return 1;
}

int osdm_parse_int_token(const char *b, const char *e, long long *out)
{
    const long long cap = (long long)1 << 62;
    if (!b || e <= b) return 0;
    const char *p = b;
    int neg = 0;
    if (*p == '+' || *p == '-') {
        neg = *p == '-';
        p++;
    }
    if (p >= e) return 0;
    long long v = 0;
    int overflow = 0;
    for (; p < e; p++) {
        if (!is_digit(*p)) return 0;
        if (!overflow) {
            int d = *p - '0';
            if (v > (cap - d) / 10)
                overflow = 1;
            else
                v = v * 10 + d;
        }
    }
    if (overflow) v = cap;
    *out = neg ? -v : v;
    return overflow ? -1 : 1;
}

const char *osdm_io_quote(const char *b, const char *e, char *buf, size_t n)
{
    if (n == 0) return buf;
    size_t len = b && e > b ? (size_t)(e - b) : 0, o = 0;
    int cut = 0;
    if (len > n - 1) {
        cut = n > 4;
        len = cut ? n - 4 : n - 1;
    }
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)b[i];
        buf[o++] = (c >= 32 && c < 127) ? (char)c : '?';
    }
    if (cut) {
        memcpy(buf + o, "...", 3);
        o += 3;
    }
    buf[o] = '\0';
    return buf;
}

/* ---- limits, files, errors ---------------------------------------------- */

void osdm_io_limits(const osdm_read_limits *limits, long long *max_vertices, long long *max_faces)
{
    long long v = 50000000LL, f = 100000000LL;
    if (limits && limits->max_vertices > 0) v = limits->max_vertices;
    if (limits && limits->max_faces > 0) f = limits->max_faces;
    if (v > INT_MAX / 3) v = INT_MAX / 3;
    if (f > INT_MAX) f = INT_MAX;
    *max_vertices = v;
    *max_faces = f;
}

const char *osdm_io_basename(const char *path)
{
    if (!path) return "";
    const char *base = path;
    for (const char *p = path; *p; p++)
        if (*p == '/' || *p == '\\') base = p + 1;
    return base;
}

osdm_status osdm_io_read_file(const char *path, char **data, size_t *size, osdm_error *err)
{
    *data = NULL;
    *size = 0;
    if (!path) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "no file path given");
    errno = 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        int e = errno;
        return osdm_fail(err, OSDM_ERR_IO, "%s: cannot open: %s", path,
                         e ? strerror(e) : "unknown error");
    }
    char *buf = NULL;
    size_t cap = 0, n = 0;
    for (;;) {
        if (n == cap) {
            size_t want = cap ? cap : 65536;
            if (cap > SIZE_MAX / 4 || !osdm_io_reserve((void **)&buf, &cap, n + want, 1)) {
                free(buf);
                fclose(f);
                return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "%s: out of memory reading the file", path);
            }
        }
        errno = 0;
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0 || n < cap) {
            if (ferror(f)) {
                int e = errno;
                free(buf);
                fclose(f);
                return osdm_fail(err, OSDM_ERR_IO, "%s: cannot read: %s", path,
                                 e ? strerror(e) : "read error");
            }
            if (feof(f)) break;
        }
    }
    fclose(f);
    if (n == 0) {
        free(buf);
        buf = NULL;
    }
    *data = buf;
    *size = n;
    return OSDM_OK;
}

osdm_status osdm_io_fail(osdm_error *err, osdm_status s, const char *name, long line,
                         const char *fmt, ...)
{
    if (!err) return s;
    char msg[OSDM_ERROR_MESSAGE_SIZE];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (line > 0)
        return osdm_fail(err, s, "%s: line %ld: %s", name ? name : "input", line, msg);
    return osdm_fail(err, s, "%s: %s", name ? name : "input", msg);
}

void osdm_io_clear_error(osdm_error *err)
{
    if (err) {
        err->status = OSDM_OK;
        err->message[0] = '\0';
    }
}

int osdm_io_reserve(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap) return 1;
    if (elem == 0) return 0;
    size_t ncap = *cap ? *cap : 16;
    while (ncap < need) {
        if (ncap > SIZE_MAX / 2) {
            ncap = need;
            break;
        }
        ncap *= 2;
    }
    if (ncap > SIZE_MAX / elem) return 0;
    void *q = realloc(*p, ncap * elem);
    if (!q) return 0;
    *p = q;
    *cap = ncap;
    return 1;
}

osdm_status osdm_io_read_and_parse(const char *path, osdm_io_parser parse, const osdm_read_limits *limits,
                                   osdm_mesh_arrays *out, osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "no output arrays given");
    memset(out, 0, sizeof *out);
    char *data;
    size_t size;
    osdm_status s = osdm_io_read_file(path, &data, &size, err);
    if (s != OSDM_OK) return s;
    s = parse(osdm_io_basename(path), data, size, limits, out, err);
    free(data);
    return s;
}
