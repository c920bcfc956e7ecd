/* osdm.c: the osdm program's entry point: subcommand dispatch, help, shared helpers. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "osd_manifold/meshFile.h"
#include "osdm/osdm_spline_io.h"
#include "osdm_cli.h"
#include "osdm_cmp_cli.h"

static const char usage_text[] =
    "usage: osdm <command> [options]\n"
    "\n"
    "commands:\n"
    "  info MESH [--json]        topology, holomorphic 1-form, singular points, spline figures of a mesh\n"
    "  uv MESH -o OUT.obj        texture coordinates from the holomorphic 1-form [--checker N]\n"
    "  eval MESH --coords FILE|- evaluate the spline at lines 'face u v': P Du Dv Duu Duv Dvv (18 numbers)\n"
    "  tessellate MESH --rate R -o OUT.obj|OUT.ply\n"
    "                            uniform tessellation, R segments per edge, welded, with normals\n"
    "  build MESH -o OUT.osdm    save the spline (everything evaluation needs, checksummed): eval,\n"
    "                            tessellate and info take OUT.osdm for MESH and load it instead of\n"
    "                            building (spline options must then agree with the saved ones)\n"
    OSDM_CMP_USAGE_LINES
    "  bench MESH --spline-only [--rate R] [--json]\n"
    "                            the spline alone: throughput (P+Du+Dv, 1 and all threads), fast-path\n"
    "                            share, construction per stage, memory (plain bench without OpenSubdiv)\n"
    "  help                      this text\n"
    "\n"
    "spline options (info, eval, tessellate, bench):\n"
    "  --degree 2|3              spline degree (default 3)\n"
    "  --atlas auto|holomorphic|cone\n"
    "                            affine atlas: holomorphic 1-form (closed genus >= 1), flat cone metric\n"
    "                            (any genus, boundaries), or auto: holomorphic where it exists (default)\n"
    "  --threads N               threads for construction and evaluation (default: all)\n"
    "  --knot-fraction F         knot cloud radius / distance to the nearest opposite edge (default 0.2)\n"
    "  --form-coefficients C,... the holomorphic form sum_i c_i (h_i + i *h_i) instead of the most\n"
    "                            uniform one (2g numbers per component; see info's conformal.coefficients)\n"
    "  --uniform-form            the most uniform holomorphic form even where it puts a zero on a sharp\n"
    "                            bend of the mesh (default: such zeros are moved by choosing another form)\n"
    "  --refine-singular N       split the star of each zero of the holomorphic form 1-to-4, N times\n"
    "                            (placed in the uniformising coordinate, the zeros kept): smaller\n"
    "                            singular disks (default 1; 0 = the unrefined domain)\n"
    "  --control greville|fit    control points: a moving-least-squares fit through the nearby vertices\n"
    "                            (default: a fair surface; components with a cone, and a pole's\n"
    "                            surroundings, keep greville) or the mesh at their Greville sites\n"
    "                            (hugs the polyhedron, curvature spikes along its edges)\n"
    "  --compact                 no compiled evaluation cells: about half the memory per patch,\n"
    "                            evaluation 2-3x slower (for very large meshes)\n"
    "  --max-faces N             refuse a mesh file with more than N faces (default 100000000),\n"
    "  --max-vertices N          or N vertices (default 50000000), before allocating for them\n"
    "\n"
    "MESH is an .obj, .off, .ply or .stl file, or a saved spline (osdm build; told by its first\n"
    "bytes, not its name). Face ids are triangle ids after fan triangulation;\n"
    "(u, v) follow OpenSubdiv's triangle convention (corner 0 at (0,0), 1 at (1,0), 2 at (0,1)).\n"
    "Exit status: 0 success, 1 usage error, 2 invalid input, 3 numerical failure (or a face the\n"
    "spline does not cover, e.g. with --atlas holomorphic on a genus-0 component).\n";

const char cli_common_help[] =
    "  --degree 2|3  --atlas auto|holomorphic|cone  --threads N  --knot-fraction F\n"
    "  --form-coefficients C,...  --uniform-form  --refine-singular N  --control greville|fit  --compact\n"
    "  --max-faces N  --max-vertices N   (see 'osdm help')\n";

/* The read limits of --max-faces / --max-vertices: one command runs per process, and
 * cli_load_mesh, called by every command after its options are parsed, reads them. */
static osdm_read_limits cli_limits;

void cli_options_init(cli_options *o)
{
    memset(o, 0, sizeof *o);
    o->degree = 3;
    o->atlas = "auto";
    o->refine_singular = -1; /* the library's default */
}

int cli_parse_common(const char *cmd, int argc, char **argv, int *i, cli_options *o)
{
    const char *a = argv[*i];
    int has = *i + 1 < argc;
    char *end;
    if (!strcmp(a, "--degree")) {
        if (!has) return cli_usage_error("%s: --degree needs a value", cmd), -1;
        long d = strtol(argv[++*i], &end, 10);
        if (*end || (d != 2 && d != 3)) return cli_usage_error("%s: --degree must be 2 or 3", cmd), -1;
        o->degree = (int)d;
        o->degree_set = 1;
        return 1;
    }
    if (!strcmp(a, "--threads")) {
        if (!has) return cli_usage_error("%s: --threads needs a value", cmd), -1;
        long t = strtol(argv[++*i], &end, 10);
        if (*end || t < 1 || t > 4096) return cli_usage_error("%s: --threads must be a positive integer", cmd), -1;
        o->threads = (int)t;
        return 1;
    }
    if (!strcmp(a, "--max-faces") || !strcmp(a, "--max-vertices")) {
        int faces = !strcmp(a, "--max-faces");
        if (!has) return cli_usage_error("%s: %s needs a value", cmd, a), -1;
        const char *v = argv[++*i];
        long long n = strtoll(v, &end, 10);
        if (!*v || *end || n < 1) return cli_usage_error("%s: %s must be a positive integer", cmd, a), -1;
        if (faces) cli_limits.max_faces = n;
        else cli_limits.max_vertices = n;
        return 1;
    }
    if (!strcmp(a, "--knot-fraction")) {
        if (!has) return cli_usage_error("%s: --knot-fraction needs a value", cmd), -1;
        double f = strtod(argv[++*i], &end);
        if (*end || !(f > 0 && f < 0.5)) return cli_usage_error("%s: --knot-fraction must be in (0, 0.5)", cmd), -1;
        o->knot_fraction = f;
        return 1;
    }
    if (!strcmp(a, "--form-coefficients")) {
        if (!has) return cli_usage_error("%s: --form-coefficients needs a list c1,c2,...", cmd), -1;
        const char *p = argv[++*i];
        o->num_form_coefficients = 0;
        for (;;) {
            double c = strtod(p, &end);
            if (end == p || !isfinite(c) || o->num_form_coefficients == 64)
                return cli_usage_error("%s: --form-coefficients needs up to 64 numbers separated by commas", cmd), -1;
            o->form_coefficients[o->num_form_coefficients++] = c;
            if (*end == '\0') break;
            if (*end != ',') return cli_usage_error("%s: --form-coefficients: unexpected '%c'", cmd, *end), -1;
            p = end + 1;
        }
        return 1;
    }
    if (!strcmp(a, "--refine-singular")) {
        if (!has) return cli_usage_error("%s: --refine-singular needs a value", cmd), -1;
        long r = strtol(argv[++*i], &end, 10);
        if (*end || r < 0 || r > 4) return cli_usage_error("%s: --refine-singular must be 0 to 4", cmd), -1;
        o->refine_singular = (int)r;
        return 1;
    }
    if (!strcmp(a, "--compact")) {
        o->compact = 1;
        return 1;
    }
    if (!strcmp(a, "--uniform-form")) {
        o->uniform_form = 1;
        return 1;
    }
    if (!strcmp(a, "--control")) {
        if (!has) return cli_usage_error("%s: --control needs a value", cmd), -1;
        const char *v = argv[++*i];
        if (strcmp(v, "greville") && strcmp(v, "fit"))
            return cli_usage_error("%s: unknown control point kind '%s' (greville or fit)", cmd, v), -1;
        o->control = v;
        return 1;
    }
    if (!strcmp(a, "--atlas")) {
        if (!has) return cli_usage_error("%s: --atlas needs a value", cmd), -1;
        const char *v = argv[++*i];
        if (strcmp(v, "auto") && strcmp(v, "holomorphic") && strcmp(v, "cone"))
            return cli_usage_error("%s: unknown atlas '%s' (auto, holomorphic or cone)", cmd, v), -1;
        o->atlas = v;
        return 1;
    }
    return 0;
}

int cli_parse_rest(const char *cmd, const char *help, const char *arg, cli_options *o)
{
    if (!strcmp(arg, "--help") || !strcmp(arg, "-h")) {
        fputs(help, stdout);
        fputs(cli_common_help, stdout);
        return 2;
    }
    if (arg[0] == '-' && arg[1]) return cli_usage_error("%s: unknown option '%s'", cmd, arg), -1;
    if (o->mesh_path) return cli_usage_error("%s: more than one mesh given", cmd), -1;
    o->mesh_path = arg;
    return 1;
}

osdm_status cli_build_spline(const osdm_mesh *m, const cli_options *o, osdm_spline **out, osdm_error *err)
{
    if (cli_saved_mesh(m)) return cli_saved_spline(m, o, out, err); /* the mesh of a saved spline */
    osdm_spline_options so;
    osdm_spline_options_default(&so);
    so.degree = o->degree;
    so.compact = o->compact;
    if (o->control) so.control_points = !strcmp(o->control, "fit") ? OSDM_CONTROL_FIT : OSDM_CONTROL_GREVILLE;
    if (o->refine_singular >= 0) so.singular_refinement = o->refine_singular;
    so.uniform_form = o->uniform_form;
    so.threads = o->threads;
    if (o->knot_fraction > 0) so.knot_fraction = o->knot_fraction;
    if (o->num_form_coefficients > 0) {
        so.holomorphic_coefficients = o->form_coefficients;
        so.num_holomorphic_coefficients = o->num_form_coefficients;
    }
    so.atlas = !strcmp(o->atlas, "holomorphic") ? OSDM_ATLAS_HOLOMORPHIC
                                                : (!strcmp(o->atlas, "cone") ? OSDM_ATLAS_CONE : OSDM_ATLAS_AUTO);
    return osdm_spline_create(m, &so, out, err);
}

int cli_max_threads(void)
{
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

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
    if (osdm_spline_file_is_saved(path)) { /* a saved spline (osdm build), by its magic bytes */
        if (build_s) *build_s = 0;
        return cli_load_saved(path, &cli_limits, out, read_s, err);
    }
    osdm_mesh_arrays a;
    double t0 = cli_now();
    osdm_status st = osdm_read_mesh_file(path, &cli_limits, &a, err);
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
    if (!strcmp(cmd, "eval")) return cmd_eval(argc - 2, argv + 2);
    if (!strcmp(cmd, "tessellate")) return cmd_tessellate(argc - 2, argv + 2);
    if (!strcmp(cmd, "build")) return cmd_build(argc - 2, argv + 2);
    if (!strcmp(cmd, "bench")) {
        int spline_only = 0;
        for (int i = 2; i < argc; ++i) spline_only |= !strcmp(argv[i], "--spline-only");
#ifndef OSDM_HAVE_COMPARE
        spline_only = 1;
#endif
        return spline_only ? cmd_bench_spline(argc - 2, argv + 2) : cmd_bench(argc - 2, argv + 2);
    }
    if (!strcmp(cmd, "compare")) return cmd_compare(argc - 2, argv + 2);
    if (!strcmp(cmd, "render")) return cmd_render(argc - 2, argv + 2);
    if (!strcmp(cmd, "demo")) return cmd_demo(argc - 2, argv + 2);
    return cli_usage_error("unknown command '%s'", cmd);
}
