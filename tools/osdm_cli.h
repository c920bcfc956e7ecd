/* osdm_cli.h: what the osdm subcommands share: options, mesh loading, errors, timing. */
#ifndef OSDM_CLI_H
#define OSDM_CLI_H

#include "osdm/osdm_error.h"
#include "osdm/osdm_io.h"
#include "osdm/osdm_mesh.h"
#include "osdm/osdm_spline.h"

enum { EXIT_USAGE = 1, EXIT_INPUT = 2, EXIT_NUMERICAL = 3 };

typedef struct cli_options {
    const char *mesh_path;  /* the positional MESH */
    const char *output;     /* -o */
    int json;               /* --json */
    int degree;             /* --degree, default 3 */
    int degree_set;         /* --degree was given (a saved spline keeps its own degree otherwise) */
    const char *atlas;      /* --atlas auto|holomorphic|cone */
    int threads;            /* --threads, 0 = all */
    double knot_fraction;   /* --knot-fraction, 0 = the library's default */
    int compact;            /* --compact: no compiled evaluation cells (less memory, slower) */
    const char *control;    /* --control greville|fit, NULL if not given */
    int refine_singular;    /* --refine-singular N */
    int uniform_form;       /* --uniform-form: the most uniform holomorphic form, no zero placement */
    double form_coefficients[64]; /* --form-coefficients c1,c2,...: explicit holomorphic form */
    int num_form_coefficients;
} cli_options;

/* Defaults: degree 3, atlas "auto", all threads, default knot fraction. */
void cli_options_init(cli_options *o);
/* The common options (--degree 2|3, --atlas A, --threads N, --knot-fraction F,
 * --form-coefficients C,..., and the read limits --max-faces N, --max-vertices N, which
 * cli_load_mesh applies) at argv[*i]:
 * returns 1 when consumed (*i then points at the option's value), 0 when argv[*i] is not one of
 * them, -1 after printing a usage error. `cmd` names the subcommand in messages. */
int cli_parse_common(const char *cmd, int argc, char **argv, int *i, cli_options *o);
/* What every command accepts after its own options: --help/-h (prints help and the
 * common options; returns 2), one positional MESH (returns 1); anything else is a
 * usage error (printed; returns -1). */
int cli_parse_rest(const char *cmd, const char *help, const char *arg, cli_options *o);
/* Help lines for the common options. */
extern const char cli_common_help[];

/* Builds the spline of a mesh with the common options (the mesh must outlive it). */
osdm_status cli_build_spline(const osdm_mesh *m, const cli_options *o, osdm_spline **out, osdm_error *err);
/* Number of threads "all threads" means here. */
int cli_max_threads(void);

/* Prints "osdm: error: <message>" and returns the exit code of the status class. */
int cli_fail(const osdm_error *err);
/* A usage error: prints the message and a hint, returns EXIT_USAGE. */
int cli_usage_error(const char *fmt, ...);

/* Reads (within the read limits of --max-faces / --max-vertices: OSDM_ERR_LIMIT before
 * allocating beyond them) and validates a mesh file; on failure fills err. Records the
 * read and validation times in seconds. */
osdm_status cli_load_mesh(const char *path, osdm_mesh **out, double *read_s, double *build_s,
                          osdm_error *err);

double cli_now(void);

int cmd_info(int argc, char **argv);
int cmd_uv(int argc, char **argv);
int cmd_eval(int argc, char **argv);
int cmd_tessellate(int argc, char **argv);
int cmd_build(int argc, char **argv);

/* Saved splines (osdm_build.c): cli_load_mesh reads a file that starts with the saved-spline
 * magic with cli_load_saved (its mesh is the caller's; the rest waits for cli_build_spline),
 * and cli_build_spline, given that mesh, returns cli_saved_spline: the saved spline (the
 * patch table built with o->threads), refused when an option that shapes the spline
 * (--degree, --knot-fraction, --atlas, --form-coefficients) disagrees with the saved one. */
osdm_status cli_load_saved(const char *path, const osdm_read_limits *limits, osdm_mesh **out, double *read_s,
                           osdm_error *err);
int cli_saved_mesh(const osdm_mesh *m);
osdm_status cli_saved_spline(const osdm_mesh *m, const cli_options *o, osdm_spline **out, osdm_error *err);
/* `osdm bench --spline-only` (and `osdm bench` in builds without the comparison harness):
 * the spline's figures alone. */
int cmd_bench_spline(int argc, char **argv);

#endif
