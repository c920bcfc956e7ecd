/* osdm_eval.c: `osdm eval MESH --coords FILE|-`: the spline of the mesh (control
 * points from the base positions) at lines `face u v`; one output line per point
 * with 18 numbers %.17g: P, Du, Dv, Duu, Duv, Dvv (x y z each). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "osdm_cli.h"

static const char eval_help[] =
    "usage: osdm eval MESH --coords FILE|- [spline options]\n"
    "  reads lines 'face u v' (blank lines and lines starting with '#' are skipped; '-' is stdin)\n"
    "  and writes one line per point: P Du Dv Duu Duv Dvv, 18 numbers (%.17g). face is the\n"
    "  triangle index after fan triangulation, (u, v) OpenSubdiv's triangle parameters\n"
    "  (u, v >= 0, u + v <= 1, up to 1e-6).\n";

#define UV_TOL 1e-6

typedef struct coords {
    int n, cap;
    int *face;
    double *uv;
} coords;

static int coords_push(coords *c, int f, double u, double v)
{
    if (c->n == c->cap) {
        int nc = c->cap ? 2 * c->cap : 1024;
        int *nf = realloc(c->face, sizeof(int) * (size_t)nc);
        if (!nf) return -1;
        c->face = nf;
        double *nu = realloc(c->uv, sizeof(double) * 2 * (size_t)nc);
        if (!nu) return -1;
        c->uv = nu;
        c->cap = nc;
    }
    c->face[c->n] = f;
    c->uv[2 * c->n] = u;
    c->uv[2 * c->n + 1] = v;
    c->n++;
    return 0;
}

/* Reads the coordinates; on a bad line fills err (with the line number) and returns its status. */
static osdm_status read_coords(FILE *in, const char *name, int nfaces, coords *c, osdm_error *err)
{
    size_t cap = 256;
    char *line = malloc(cap);
    long lineno = 0;
    osdm_status st = OSDM_OK;
    if (!line) {
        err->status = OSDM_ERR_OUT_OF_MEMORY;
        snprintf(err->message, sizeof err->message, "out of memory");
        return OSDM_ERR_OUT_OF_MEMORY;
    }
    for (;;) {
        /* getline is POSIX; read by hand to stay C11 */
        size_t len = 0;
        int ch;
        while ((ch = fgetc(in)) != EOF && ch != '\n') {
            if (len + 2 > cap) {
                size_t ncap = 2 * cap;
                char *nl = realloc(line, ncap);
                if (!nl) {
                    free(line);
                    err->status = OSDM_ERR_OUT_OF_MEMORY;
                    snprintf(err->message, sizeof err->message, "out of memory");
                    return OSDM_ERR_OUT_OF_MEMORY;
                }
                line = nl;
                cap = ncap;
            }
            line[len++] = (char)ch;
        }
        if (ch == EOF && len == 0) break;
        ++lineno;
        line[len] = '\0';
        const char *p = line;
        while (isspace((unsigned char)*p)) ++p;
        if (*p == '\0' || *p == '#') continue;
        char *end;
        errno = 0;
        long f = strtol(p, &end, 10);
        int ok = end != p && errno == 0;
        double u = 0, v = 0;
        if (ok) {
            p = end;
            u = strtod(p, &end);
            ok = end != p;
        }
        if (ok) {
            p = end;
            v = strtod(p, &end);
            ok = end != p;
        }
        if (ok) {
            p = end;
            while (isspace((unsigned char)*p)) ++p;
            ok = *p == '\0';
        }
        if (!ok) {
            st = OSDM_ERR_PARSE;
            snprintf(err->message, sizeof err->message, "%s:%ld: expected 'face u v'", name, lineno);
            break;
        }
        if (f < 0 || f >= nfaces) {
            st = OSDM_ERR_INDEX_RANGE;
            snprintf(err->message, sizeof err->message, "%s:%ld: face %ld outside [0, %d)", name, lineno, f, nfaces);
            break;
        }
        if (!isfinite(u) || !isfinite(v)) {
            st = OSDM_ERR_NONFINITE;
            snprintf(err->message, sizeof err->message, "%s:%ld: (u, v) is not finite", name, lineno);
            break;
        }
        if (u < -UV_TOL || v < -UV_TOL || u + v > 1 + UV_TOL) {
            st = OSDM_ERR_INDEX_RANGE;
            snprintf(err->message, sizeof err->message, "%s:%ld: (u, v) = (%g, %g) outside the triangle", name,
                     lineno, u, v);
            break;
        }
        if (coords_push(c, (int)f, u, v)) {
            st = OSDM_ERR_OUT_OF_MEMORY;
            snprintf(err->message, sizeof err->message, "out of memory");
            break;
        }
    }
    if (!st && ferror(in)) {
        st = OSDM_ERR_IO;
        snprintf(err->message, sizeof err->message, "%s: read error", name);
    }
    free(line);
    err->status = st;
    return st;
}

int cmd_eval(int argc, char **argv)
{
    cli_options o;
    cli_options_init(&o);
    const char *coords_path = NULL;
    for (int i = 0; i < argc; ++i) {
        int r = cli_parse_common("eval", argc, argv, &i, &o);
        if (r < 0) return EXIT_USAGE;
        if (r > 0) continue;
        if (!strcmp(argv[i], "--coords")) {
            if (i + 1 >= argc) return cli_usage_error("eval: --coords needs a file (or - for stdin)");
            coords_path = argv[++i];
        } else {
            int r = cli_parse_rest("eval", eval_help, argv[i], &o);
            if (r < 0) return EXIT_USAGE;
            if (r == 2) return 0;
        }
    }
    if (!o.mesh_path) return cli_usage_error("eval: no mesh given");
    if (!coords_path) return cli_usage_error("eval: no coordinates given (--coords FILE or --coords -)");

    osdm_error err = {OSDM_OK, ""};
    osdm_mesh *m = NULL;
    if (cli_load_mesh(o.mesh_path, &m, NULL, NULL, &err)) return cli_fail(&err);
    int rc = 0;
    osdm_spline *s = NULL;
    coords c = {0, 0, NULL, NULL};
    double *ctrl = NULL, *out = NULL;
    FILE *in = strcmp(coords_path, "-") ? fopen(coords_path, "r") : stdin;
    if (!in) {
        err.status = OSDM_ERR_IO;
        snprintf(err.message, sizeof err.message, "%s: cannot open", coords_path);
        rc = cli_fail(&err);
        goto done;
    }
    osdm_status st = read_coords(in, strcmp(coords_path, "-") ? coords_path : "stdin", osdm_mesh_num_triangles(m),
                                 &c, &err);
    if (in != stdin) fclose(in);
    if (st) {
        rc = cli_fail(&err);
        goto done;
    }
    if (cli_build_spline(m, &o, &s, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    const int ncp = osdm_spline_num_control_points(s);
    ctrl = malloc(sizeof(double) * 3 * (size_t)(ncp > 0 ? ncp : 1));
    out = malloc(sizeof(double) * 18 * (size_t)(c.n > 0 ? c.n : 1));
    if (!ctrl || !out) {
        err.status = OSDM_ERR_OUT_OF_MEMORY;
        snprintf(err.message, sizeof err.message, "out of memory");
        rc = cli_fail(&err);
        goto done;
    }
    if (osdm_spline_control_values(s, osdm_mesh_positions(m), 3, ctrl, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    const size_t n3 = 3 * (size_t)c.n;
    osdm_eval_output eo = {out, out + n3, out + 2 * n3, out + 3 * n3, out + 4 * n3, out + 5 * n3};
    if (osdm_spline_evaluate(s, c.n, c.face, c.uv, ctrl, 3, &eo, o.threads, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    for (int i = 0; i < c.n; ++i) {
        for (int d = 0; d < 6; ++d)
            for (int k = 0; k < 3; ++k)
                printf(d == 0 && k == 0 ? "%.17g" : " %.17g", out[d * n3 + 3 * (size_t)i + (size_t)k]);
        putchar('\n');
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        err.status = OSDM_ERR_IO;
        snprintf(err.message, sizeof err.message, "cannot write the output");
        rc = cli_fail(&err);
    }
done:
    free(c.face);
    free(c.uv);
    free(ctrl);
    free(out);
    osdm_spline_destroy(s);
    osdm_mesh_destroy(m);
    return rc;
}
