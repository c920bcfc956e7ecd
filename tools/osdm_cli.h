/* osdm_cli.h: what the osdm subcommands share: options, mesh loading, errors, timing. */
#ifndef OSDM_CLI_H
#define OSDM_CLI_H

#include "osdm/osdm_error.h"
#include "osdm/osdm_mesh.h"

enum { EXIT_USAGE = 1, EXIT_INPUT = 2, EXIT_NUMERICAL = 3 };

typedef struct cli_options {
    const char *mesh_path;  /* the positional MESH */
    const char *output;     /* -o */
    int json;               /* --json */
    int degree;             /* --degree, default 3 */
    const char *atlas;      /* --atlas auto|holomorphic|cone */
    int threads;            /* --threads, 0 = all */
} cli_options;

/* Prints "osdm: error: <message>" and returns the exit code of the status class. */
int cli_fail(const osdm_error *err);
/* A usage error: prints the message and a hint, returns EXIT_USAGE. */
int cli_usage_error(const char *fmt, ...);

/* Reads and validates a mesh file; on failure fills err. Records the read and
 * validation times in seconds. */
osdm_status cli_load_mesh(const char *path, osdm_mesh **out, double *read_s, double *build_s,
                          osdm_error *err);

double cli_now(void);

int cmd_info(int argc, char **argv);
int cmd_uv(int argc, char **argv);

#endif
