/* io_text.h (internal): what the mesh file readers share — a bounded tokenizer over
 * a (data, size) buffer that is never read past its end and need not be
 * NUL-terminated, locale-independent number parsing, whole-file reading with
 * OSDM_ERR_IO messages, effective read limits, growable arrays and the
 * "name: line N: message" error formatter.
 *
 * Used by io_obj.c, io_off.c and the C++ mesh-file dispatcher
 * (osd_manifold/meshFile.cpp), hence the extern "C" guards.
 */
#ifndef OSDM_INTERNAL_IO_TEXT_H
#define OSDM_INTERNAL_IO_TEXT_H

#include <stddef.h>
#include "osdm/osdm_io.h"
#include "error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- tokenizer ---------------------------------------------------------- */

/* Lines end at "\n", "\r\n" or a lone "\r". Blanks are ' ', '\t', '\v', '\f'.
 * '#' ends a token and starts a comment running to the end of the physical line.
 * With continuation on (OBJ), a '\' followed only by blanks up to the end of
 * the line joins the next line to the current logical line. */
typedef struct osdm_text {
    const char *p;     /* current position */
    const char *end;   /* one past the last byte */
    long line;         /* 1-based line number of p */
    int continuation;
} osdm_text;

/* Skips a UTF-8 byte order mark. data may be NULL when size is 0. */
void osdm_text_init(osdm_text *t, const char *data, size_t size, int continuation);
/* Next token of the current logical line into [*b, *e): 1, or 0 at the end of the
 * logical line (p then rests on its end of line, its comment or the end of data). */
int osdm_text_token(osdm_text *t, const char **b, const char **e);
/* Skips what is left of the current logical line and its line end. 0 once at the end of data. */
int osdm_text_next_line(osdm_text *t);
/* Moves to the first token of the next non-blank, non-comment logical line
 * (the current one if it still has a token): 1, or 0 at the end of data. */
int osdm_text_next_statement(osdm_text *t);
/* Bytes left from the current position. */
size_t osdm_text_remaining(const osdm_text *t);

/* ---- numbers ------------------------------------------------------------ */

/* The whole token [b, e) as a decimal floating-point number:
 * [+-]? (digits [. digits*] | . digits) ([eE] [+-]? digits)?, or [+-]? inf|infinity|nan
 * (any case). Overflow gives +-inf, underflow 0 or a subnormal: the validation
 * after the reader refuses non-finite coordinates with its own status. The
 * characters are checked here and then converted by strtod with the current
 * locale's decimal point substituted, so the result does not depend on
 * LC_NUMERIC. Returns 1, or 0 when malformed (or longer than 400 characters). */
int osdm_parse_double_token(const char *b, const char *e, double *out);

/* The whole token [b, e) as a decimal integer [+-]?digits.
 * Returns 1, 0 when malformed, -1 when |value| exceeds 2^62 (out is then +-2^62). */
int osdm_parse_int_token(const char *b, const char *e, long long *out);

/* Writes at most n-1 printable characters of [b, e) to buf for messages
 * ("..." appended when cut, non-printable bytes as '?'). Returns buf. */
const char *osdm_io_quote(const char *b, const char *e, char *buf, size_t n);

/* ---- limits, files, errors ---------------------------------------------- */

/* limits may be NULL. Vertices are capped to INT_MAX / 3 and faces to INT_MAX. */
void osdm_io_limits(const osdm_read_limits *limits, long long *max_vertices, long long *max_faces);

/* Reads the whole file (malloc'ed into *data, *size bytes; *data is NULL for an
 * empty file). Failure: OSDM_ERR_IO "PATH: cannot open: strerror" / "cannot read"
 * (a directory fails here with EISDIR), or OSDM_ERR_OUT_OF_MEMORY. */
/* A parser over a memory buffer; name is used in messages. */
typedef osdm_status (*osdm_io_parser)(const char *name, const char *data, size_t size,
                                      const osdm_read_limits *limits, osdm_mesh_arrays *out, osdm_error *err);
/* Reads the file at path and runs parse on it (out cleared first). */
osdm_status osdm_io_read_and_parse(const char *path, osdm_io_parser parse, const osdm_read_limits *limits,
                                   osdm_mesh_arrays *out, osdm_error *err);
osdm_status osdm_io_read_file(const char *path, char **data, size_t *size, osdm_error *err);

/* The file name part of path (after the last '/' or '\\'). */
const char *osdm_io_basename(const char *path);

/* Fills err with "NAME: line LINE: message" (no line part when line <= 0); returns s. */
osdm_status osdm_io_fail(osdm_error *err, osdm_status s, const char *name, long line,
                         const char *fmt, ...) OSDM_PRINTF(5, 6);

/* Sets err to OK with an empty message (err may be NULL). */
void osdm_io_clear_error(osdm_error *err);

/* Makes room for need elements of elem bytes in *p (capacity *cap, grown
 * geometrically). Returns 1, or 0 on overflow or allocation failure (*p intact). */
int osdm_io_reserve(void **p, size_t *cap, size_t need, size_t elem);

#ifdef __cplusplus
}
#endif
#endif
