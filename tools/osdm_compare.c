/* osdm_compare.c: `osdm compare`, `osdm bench` and `osdm demo`: the spline against
 * OpenSubdiv's Loop limit surface on the same control mesh (compare/compare.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "osdm_cli.h"
#include "osdm_cmp_cli.h"

#ifdef OSDM_HAVE_COMPARE
#include "compare.h"

static const char compare_help[] =
    "usage: osdm compare MESH [--json] [--report DIR] [--rate R] [--samples N] [--isolation L]\n"
    "                         [--degree 2|3] [--atlas auto|holomorphic|cone] [--control greville|fit]\n"
    "                         [--threads N] [--seed S]\n"
    "                         [--edge-points N] [--points N] [--repeats N] [--no-bench]\n"
    "                         [--cone-vs-holomorphic]\n"
    "       osdm compare --markdown MESH... [options]   one table row per mesh (README's figures)\n"
    "  the manifold spline against OpenSubdiv's Loop limit surface on the same control mesh:\n"
    "  Hausdorff / RMS distances (Embree, / bounding-box diagonal), normal and curvature jumps\n"
    "  across edges, non-C2 points, construction time and evaluation throughput.\n"
    "  --rate R        tessellation rate per face for distances (default 8)\n"
    "  --samples N     area-uniform samples per direction (default 60000)\n"
    "  --isolation L   Loop adaptive isolation level (default 3)\n"
    "  --points N      throughput point set (default 100000); --repeats N (default 5)\n"
    "  --report DIR    also write DIR/index.html with renders and plots\n"
    "  --cone-vs-holomorphic  (closed, genus >= 1) also build the spline on both atlases, the\n"
    "                  holomorphic 1-form's and the flat cone metric's (one cone of 2 pi (2g-1)),\n"
    "                  and compare them: distances both ways, singular points and cone angles,\n"
    "                  singular area, |H| near the singular points vs its 95th percentile\n"
    "                  (atlas_pair_* keys, a report section; with --markdown, one row per mesh).\n"
    "                  When one cannot be built its figures are null, atlas_pair_error says\n"
    "                  why and the exit status is that failure's (3: numerical).\n";

static const char bench_help[] =
    "usage: osdm bench MESH [--json] [--rate R] [--points N] [--repeats N] [--isolation L]\n"
    "                       [--degree 2|3] [--atlas A] [--threads N]\n"
    "  construction time and P+Du+Dv evaluation throughput of the spline and of OpenSubdiv's\n"
    "  Loop surface on the same (face, u, v) points: eval_speed_ratio = spline / Loop.\n"
    "  --rate R sets the point count to R*R*faces/2 when --points is not given.\n";

static const char demo_help[] =
    "usage: osdm demo [--out DIR] [--mesh MESH] [--threads N] [--quick]\n"
    "  builds the spline on the bundled genus-2 mesh (data/eight.off), compares it with\n"
    "  OpenSubdiv's Loop surface, renders both and writes DIR/index.html (default out/demo).\n"
    "  --quick  every step, on small sizes (2000 samples, rate 2, 2000 throughput points once,\n"
    "           160 x 120 images): for checks such as the valgrind test, not for the figures\n";

static int parse_int(const char *s, long lo, long hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (!*s || *end || v < lo || v > hi) return 0;
    *out = (int)v;
    return 1;
}

static int parse_atlas(const char *s, int *out)
{
    if (!strcmp(s, "auto")) *out = 0;
    else if (!strcmp(s, "holomorphic")) *out = 1;
    else if (!strcmp(s, "cone")) *out = 2;
    else return 0;
    return 1;
}

static const char *base_name(const char *path)
{
    const char *b = strrchr(path, '/');
    return b ? b + 1 : path;
}

typedef struct run_args {
    const char *path;
    int json;
    int points_given, rate_given;
    int markdown;            /* compare --markdown MESH...: one table row per mesh */
    const char *extra[256];  /* further meshes (with --markdown) */
    int nextra;
} run_args;

/* Parses the options shared by compare and bench; returns 0 or an exit code. */
static int parse_args(const char *cmd, const char *help, int argc, char **argv, osdm_compare_options *o,
                      run_args *a, int allow_report)
{
    for (int i = 0; i < argc; ++i) {
        const char *s = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(s, "--help") || !strcmp(s, "-h")) {
            fputs(help, stdout);
            return -1;
        } else if (!strcmp(s, "--json")) {
            a->json = 1;
        } else if (!strcmp(s, "--no-bench")) {
            o->bench = 0;
        } else if (!strcmp(s, "--report") && allow_report) {
            if (!v) return cli_usage_error("%s: --report needs a directory", cmd);
            o->report_dir = v;
            ++i;
        } else if (!strcmp(s, "--rate") || !strcmp(s, "--samples") || !strcmp(s, "--isolation") ||
                   !strcmp(s, "--degree") || !strcmp(s, "--threads") || !strcmp(s, "--edge-points") ||
                   !strcmp(s, "--points") || !strcmp(s, "--repeats") || !strcmp(s, "--seed")) {
            int x;
            if (!v) return cli_usage_error("%s: %s needs a value", cmd, s);
            ++i;
            if (!strcmp(s, "--rate")) {
                if (!parse_int(v, 1, 64, &x)) return cli_usage_error("%s: --rate must be in 1..64", cmd);
                o->rate = x;
                a->rate_given = 1;
            } else if (!strcmp(s, "--samples")) {
                if (!parse_int(v, 1, 20000000, &x)) return cli_usage_error("%s: --samples must be in 1..20000000", cmd);
                o->samples = x;
            } else if (!strcmp(s, "--isolation")) {
                if (!parse_int(v, 1, 10, &x)) return cli_usage_error("%s: --isolation must be in 1..10", cmd);
                o->isolation = x;
            } else if (!strcmp(s, "--degree")) {
                if (!parse_int(v, 2, 3, &x)) return cli_usage_error("%s: --degree must be 2 or 3", cmd);
                o->degree = x;
            } else if (!strcmp(s, "--threads")) {
                if (!parse_int(v, 0, 1024, &x)) return cli_usage_error("%s: --threads must be in 0..1024", cmd);
                o->threads = x;
            } else if (!strcmp(s, "--edge-points")) {
                if (!parse_int(v, 1, 100, &x)) return cli_usage_error("%s: --edge-points must be in 1..100", cmd);
                o->edge_points = x;
            } else if (!strcmp(s, "--points")) {
                if (!parse_int(v, 1, 100000000, &x)) return cli_usage_error("%s: --points must be in 1..100000000", cmd);
                o->bench_points = x;
                a->points_given = 1;
            } else if (!strcmp(s, "--repeats")) {
                if (!parse_int(v, 1, 99, &x)) return cli_usage_error("%s: --repeats must be in 1..99", cmd);
                o->bench_repeats = x;
            } else {
                if (!parse_int(v, 0, 2147483647, &x)) return cli_usage_error("%s: --seed must be a non-negative integer", cmd);
                o->seed = (unsigned long long)x;
            }
        } else if (!strcmp(s, "--atlas")) {
            if (!v || !parse_atlas(v, &o->atlas))
                return cli_usage_error("%s: --atlas must be auto, holomorphic or cone", cmd);
            ++i;
        } else if (!strcmp(s, "--control")) {
            if (!v || (strcmp(v, "greville") && strcmp(v, "fit")))
                return cli_usage_error("%s: --control must be greville or fit", cmd);
            o->control = !strcmp(v, "fit") ? OSDM_CONTROL_FIT : OSDM_CONTROL_GREVILLE;
            ++i;
        } else if (!strcmp(s, "--markdown") && allow_report) {
            a->markdown = 1;
        } else if (!strcmp(s, "--cone-vs-holomorphic") && allow_report) {
            o->atlas_pair = 1;
        } else if (s[0] == '-' && s[1]) {
            return cli_usage_error("%s: unknown option '%s'", cmd, s);
        } else if (!a->path) {
            a->path = s;
        } else if (a->markdown || allow_report) {
            if (a->nextra >= (int)(sizeof a->extra / sizeof *a->extra))
                return cli_usage_error("%s: too many meshes", cmd);
            a->extra[a->nextra++] = s;
        } else {
            return cli_usage_error("%s: more than one mesh given", cmd);
        }
    }
    return 0;
}

/* Runs the comparison and prints it; the exit code. */
static int run_and_print(const char *path, const osdm_compare_options *o, int json, int table)
{
    osdm_error err = {OSDM_OK, ""};
    osdm_mesh *m = NULL;
    if (cli_load_mesh(path, &m, NULL, NULL, &err)) return cli_fail(&err);
    osdm_compare_result *r = NULL;
    osdm_status st = osdm_compare_run(m, o, &r, &err);
    if (st) {
        osdm_mesh_destroy(m);
        return cli_fail(&err);
    }
    if (json) fputs(osdm_compare_result_json(r), stdout);
    if (table) osdm_compare_result_print_table(r, stdout);
    const char *w = osdm_compare_result_warnings(r);
    if (w && *w) fprintf(stderr, "osdm: warning: %s%s", w, w[strlen(w) - 1] == '\n' ? "" : "\n");
    if (o->report_dir && !json) printf("report: %s/index.html\n", o->report_dir);
    int rc = 0;
    osdm_error se;
    if (osdm_compare_result_spline_error(r, &se) != OSDM_OK) rc = cli_fail(&se);
    if (osdm_compare_result_atlas_pair_error(r, &se) != OSDM_OK) {
        int rp = cli_fail(&se);
        if (!rc) rc = rp;
    }
    osdm_compare_result_destroy(r);
    osdm_mesh_destroy(m);
    return rc;
}

static void md_num(const osdm_compare_result *r, const char *key, const char *fmt)
{
    double v = osdm_compare_result_value(r, key);
    if (isfinite(v)) {
        printf(" ");
        printf(fmt, v);
        printf(" |");
    } else {
        printf(" n/a |");
    }
}

/* Two figures in one cell: " a / b |". */
static void md_two(const osdm_compare_result *r, const char *k1, const char *k2, const char *fmt)
{
    double v[2] = {osdm_compare_result_value(r, k1), osdm_compare_result_value(r, k2)};
    if (!isfinite(v[0]) && !isfinite(v[1])) {
        printf(" n/a |");
        return;
    }
    for (int i = 0; i < 2; ++i) {
        printf(i ? " / " : " ");
        if (isfinite(v[i])) printf(fmt, v[i]);
        else printf("n/a");
    }
    printf(" |");
}

/* A row of `compare --markdown --cone-vs-holomorphic`. */
static void md_pair_row(const osdm_compare_result *r)
{
    md_num(r, "genus", "%.0f");
    md_num(r, "atlas_pair_singular_points_holomorphic", "%.0f");
    md_num(r, "atlas_pair_singular_points_cone", "%.0f");
    double a = osdm_compare_result_value(r, "atlas_pair_cone_angle_max_cone");
    if (isfinite(a)) printf(" %.6g pi |", a / 3.14159265358979323846);
    else printf(" n/a |");
    md_num(r, "atlas_pair_hausdorff", "%.2e");
    md_num(r, "atlas_pair_rms", "%.2e");
    md_num(r, "atlas_pair_singular_area_fraction_holomorphic", "%.2e");
    md_num(r, "atlas_pair_singular_area_fraction_cone", "%.2e");
    md_two(r, "atlas_pair_abs_mean_curvature_max_near_singular_holomorphic",
           "atlas_pair_abs_mean_curvature_mean_near_singular_holomorphic", "%.3g");
    md_two(r, "atlas_pair_abs_mean_curvature_max_near_singular_cone",
           "atlas_pair_abs_mean_curvature_mean_near_singular_cone", "%.3g");
    md_num(r, "atlas_pair_abs_mean_curvature_p95_sampled_holomorphic", "%.3g");
    md_num(r, "atlas_pair_abs_mean_curvature_p95_sampled_cone", "%.3g");
    md_num(r, "atlas_pair_construction_seconds_holomorphic", "%.2f");
    md_num(r, "atlas_pair_construction_seconds_cone", "%.2f");
}

/* `osdm compare --markdown MESH...`: the README's figures table, one row per mesh. */
static int run_markdown(const run_args *a, osdm_compare_options *o)
{
    int rc = 0;
    if (o->report_dir) return cli_usage_error("compare: --report takes one mesh, not --markdown");
    if (o->atlas_pair) {
        printf("| mesh | genus | singular points holomorphic | singular points cone | cone angle |"
               " Hausdorff holomorphic-cone | RMS holomorphic-cone | singular area holomorphic |"
               " singular area cone | abs(H) near singular max / mean, holomorphic |"
               " abs(H) near singular max / mean, cone |"
               " p95 abs(H) holomorphic | p95 abs(H) cone | construction holomorphic (s) |"
               " construction cone (s) |\n");
        printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    } else {
        printf("| mesh | genus | extraordinary vertices | singular points | Hausdorff spline-Loop | RMS spline-Loop |"
               " Hausdorff spline-control | Hausdorff Loop-control | normal jump spline | normal jump Loop |"
               " construction spline (s) | construction Loop (s) | eval speed ratio |\n");
        printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    }
    for (int i = -1; i < a->nextra; ++i) {
        const char *path = i < 0 ? a->path : a->extra[i];
        osdm_error err = {OSDM_OK, ""};
        osdm_mesh *m = NULL;
        if (cli_load_mesh(path, &m, NULL, NULL, &err)) {
            rc = cli_fail(&err);
            continue;
        }
        o->mesh_name = base_name(path);
        osdm_compare_result *r = NULL;
        if (osdm_compare_run(m, o, &r, &err)) {
            rc = cli_fail(&err);
            osdm_mesh_destroy(m);
            continue;
        }
        printf("| %s |", base_name(path));
        if (o->atlas_pair) {
            md_pair_row(r);
        } else {
            md_num(r, "genus", "%.0f");
            md_num(r, "extraordinary_vertices", "%.0f");
            md_num(r, "non_c2_points_spline", "%.0f");
            md_num(r, "hausdorff_spline_loop", "%.2e");
            md_num(r, "rms_spline_loop", "%.2e");
            md_num(r, "hausdorff_spline_control", "%.2e");
            md_num(r, "hausdorff_loop_control", "%.2e");
            md_num(r, "normal_jump_max_spline", "%.1e");
            md_num(r, "normal_jump_max_loop", "%.1e");
            md_num(r, "construction_seconds_spline", "%.3f");
            md_num(r, "construction_seconds_loop", "%.3f");
            md_num(r, "eval_speed_ratio", "%.3f");
        }
        printf("\n");
        fflush(stdout);
        osdm_error se; /* the row's failure: the atlas pair's, or the spline's */
        if ((o->atlas_pair ? osdm_compare_result_atlas_pair_error(r, &se) : osdm_compare_result_spline_error(r, &se)) !=
            OSDM_OK) {
            fprintf(stderr, "osdm: %s: %s\n", base_name(path), se.message);
            if (!rc) rc = osdm_status_class(se.status) ? osdm_status_class(se.status) : EXIT_INPUT;
        }
        osdm_compare_result_destroy(r);
        osdm_mesh_destroy(m);
    }
    return rc;
}

int cmd_compare(int argc, char **argv)
{
    osdm_compare_options o;
    osdm_compare_options_default(&o);
    run_args a;
    memset(&a, 0, sizeof a);
    int rc = parse_args("compare", compare_help, argc, argv, &o, &a, 1);
    if (rc) return rc < 0 ? 0 : rc;
    if (!a.path) return cli_usage_error("compare: no mesh given");
    if (a.markdown) return run_markdown(&a, &o);
    if (a.nextra) return cli_usage_error("compare: more than one mesh given (use --markdown for a table)");
    o.mesh_name = base_name(a.path);
    return run_and_print(a.path, &o, a.json, !a.json);
}

int cmd_bench(int argc, char **argv)
{
    osdm_compare_options o;
    osdm_compare_options_default(&o);
    run_args a;
    memset(&a, 0, sizeof a);
    int rc = parse_args("bench", bench_help, argc, argv, &o, &a, 0);
    if (rc) return rc < 0 ? 0 : rc;
    if (!a.path) return cli_usage_error("bench: no mesh given");
    if (!o.bench) return cli_usage_error("bench: --no-bench leaves nothing to do");
    o.distances = 0;
    o.smoothness = 0;
    o.mesh_name = base_name(a.path);
    if (a.rate_given && !a.points_given) {
        /* as many points as a tessellation at that rate: R^2 / 2 per face */
        osdm_error err = {OSDM_OK, ""};
        osdm_mesh *m = NULL;
        if (cli_load_mesh(a.path, &m, NULL, NULL, &err)) return cli_fail(&err);
        double n = 0.5 * o.rate * o.rate * osdm_mesh_num_triangles(m);
        osdm_mesh_destroy(m);
        o.bench_points = n < 1 ? 1 : n > 1e8 ? 100000000 : (int)n;
    }
    if (a.json) return run_and_print(a.path, &o, 1, 0);
    /* text: the timing lines only */
    osdm_error err = {OSDM_OK, ""};
    osdm_mesh *m = NULL;
    if (cli_load_mesh(a.path, &m, NULL, NULL, &err)) return cli_fail(&err);
    osdm_compare_result *r = NULL;
    if (osdm_compare_run(m, &o, &r, &err)) {
        osdm_mesh_destroy(m);
        return cli_fail(&err);
    }
    static const char *keys[] = {"construction_seconds_spline", "construction_seconds_loop",
                                 "eval_points_per_second_spline", "eval_points_per_second_loop", "eval_speed_ratio",
                                 "eval_points_per_second_spline_threads", "eval_points_per_second_loop_threads",
                                 "eval_speed_ratio_threads", "threads", "bench_points"};
    for (size_t i = 0; i < sizeof keys / sizeof *keys; ++i) {
        double v = osdm_compare_result_value(r, keys[i]);
        if (isfinite(v)) printf("%-40s %.6g\n", keys[i], v);
        else printf("%-40s n/a\n", keys[i]);
    }
    osdm_error se;
    int rc2 = 0;
    if (osdm_compare_result_spline_error(r, &se) != OSDM_OK) rc2 = cli_fail(&se);
    osdm_compare_result_destroy(r);
    osdm_mesh_destroy(m);
    return rc2;
}

#ifndef OSDM_DATA_DIR
#define OSDM_DATA_DIR "data"
#endif

int cmd_demo(int argc, char **argv)
{
    const char *out = "out/demo", *mesh = NULL;
    osdm_compare_options o;
    osdm_compare_options_default(&o);
    for (int i = 0; i < argc; ++i) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            fputs(demo_help, stdout);
            return 0;
        } else if (!strcmp(argv[i], "--out") && i + 1 < argc) {
            out = argv[++i];
        } else if (!strcmp(argv[i], "--mesh") && i + 1 < argc) {
            mesh = argv[++i];
        } else if (!strcmp(argv[i], "--quick")) {
            o.samples = 2000;
            o.rate = 2;
            o.bench_points = 2000;
            o.bench_repeats = 1;
            o.render_width = 160;
            o.render_height = 120;
        } else if (!strcmp(argv[i], "--threads") && i + 1 < argc) {
            if (!parse_int(argv[++i], 0, 1024, &o.threads)) return cli_usage_error("demo: --threads must be in 0..1024");
        } else {
            return cli_usage_error("demo: unknown argument '%s'", argv[i]);
        }
    }
    char found[4096];
    if (!mesh) {
        /* $OSDM_DATA_DIR, ./data, then the source tree's data/ */
        const char *dirs[3] = {getenv("OSDM_DATA_DIR"), "data", OSDM_DATA_DIR};
        for (int k = 0; k < 3 && !mesh; ++k) {
            if (!dirs[k] || !*dirs[k]) continue;
            snprintf(found, sizeof found, "%s/eight.off", dirs[k]);
            FILE *f = fopen(found, "rb");
            if (f) {
                fclose(f);
                mesh = found;
            }
        }
        if (!mesh) {
            osdm_error e = {OSDM_ERR_IO, "demo: cannot find the bundled mesh eight.off (set OSDM_DATA_DIR or use --mesh)"};
            return cli_fail(&e);
        }
    }
    o.report_dir = out;
    o.mesh_name = base_name(mesh);
    printf("osdm demo: %s -> %s/index.html\n", mesh, out);
    fflush(stdout);
    return run_and_print(mesh, &o, 0, 1);
}

#else /* no comparison harness in this build */

static int unsupported(const char *cmd)
{
    osdm_error e = {OSDM_ERR_UNSUPPORTED, ""};
    snprintf(e.message, sizeof e.message,
             "%s is not supported in this build (it needs OpenSubdiv, Embree and libpng)", cmd);
    return cli_fail(&e);
}

int cmd_compare(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return unsupported("compare");
}

int cmd_bench(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return unsupported("bench");
}

int cmd_demo(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return unsupported("demo");
}

#endif
