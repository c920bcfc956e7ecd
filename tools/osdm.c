/* osdm.c: the osdm program's entry point: subcommand dispatch, help, shared helpers. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "osd_manifold/meshFile.h"
#include "osdm_cli.h"

static const char usage_text[] =
    "usage: osdm <command> [options]\n"
    "\n"
    "commands:\n"
    "  info MESH [--json]        topology, holomorphic 1-form, singular points of a mesh\n"
    "  uv MESH -o OUT.obj        texture coordinates from the holomorphic 1-form [--checker N]\n"
    "  help                      this text\n"
    "\n"
    "MESH is an .obj, .off, .ply or .stl file. Exit status: 0 success, 1 usage error,\n"
    "2 invalid input, 3 numerical failure.\n";

double cli_now(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cli_fail(const osdm_error *err)
{
    fprintf(stderr, "osdm: error: %s\n", err->message);
    int c = osdm_status_class(err->status);
    return c == 0 ? EXIT_INPUT : c;
}

int cli_usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("osdm: error: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputs(" (see 'osdm help')\n", stderr);
    va_end(ap);
    return EXIT_USAGE;
}

osdm_status cli_load_mesh(const char *path, osdm_mesh **out, double *read_s, double *build_s,
                          osdm_error *err)
{
    osdm_mesh_arrays a;
    double t0 = cli_now();
    osdm_status st = osdm_read_mesh_file(path, NULL, &a, err);
    double t1 = cli_now();
    if (st) return st;
    osdm_mesh_desc d = {a.num_vertices, a.positions, a.num_faces, a.face_sizes, a.face_vertices};
    st = osdm_mesh_create(&d, out, err);
    osdm_mesh_arrays_free(&a);
    if (st) {
        /* Name the file in the one-line message. */
        char msg[2 * OSDM_ERROR_MESSAGE_SIZE];
        snprintf(msg, sizeof msg, "%s: %s", path, err->message);
        size_t n = strlen(msg);
        if (n >= sizeof err->message) n = sizeof err->message - 1;
        memcpy(err->message, msg, n);
        err->message[n] = '\0';
    }
    if (read_s) *read_s = t1 - t0;
    if (build_s) *build_s = cli_now() - t1;
    return st;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fputs(usage_text, stderr);
        return EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "help") || !strcmp(cmd, "--help") || !strcmp(cmd, "-h")) {
        fputs(usage_text, stdout);
        return 0;
    }
    if (!strcmp(cmd, "info")) return cmd_info(argc - 2, argv + 2);
    if (!strcmp(cmd, "uv")) return cmd_uv(argc - 2, argv + 2);
    return cli_usage_error("unknown command '%s'", cmd);
}
