/* osdm_bench.c: `osdm bench MESH --spline-only [--rate R] [--json]` (plain `osdm bench`
 * in builds without the comparison harness, whose `osdm bench` adds OpenSubdiv's Loop
 * side, tools/osdm_compare.c): the spline's evaluation
 * throughput (points per second, P + Du + Dv, one thread and all threads, median of
 * 5 repetitions) on the tessellation point set of rate R (every (face, u, v) lattice
 * point i/R, j/R of every evaluable face, unwelded: what a patch-table evaluator is
 * asked), the share of points the core fast path took, construction time per stage
 * and memory. The OpenSubdiv side comes with the comparison harness. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "osdm_cli.h"

static const char bench_help[] =
    "usage: osdm bench MESH --spline-only [--rate R] [--json] [spline options]\n"
    "  spline evaluation throughput (P + Du + Dv) on the (R+1)(R+2)/2 lattice points of every\n"
    "  evaluable face (default R = 8), one thread and all threads (--threads N), median of 5\n"
    "  repetitions; fast-path share, construction time per stage, memory.\n";

#define REPS 5

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median wall time of REPS evaluations; 0 on success. */
static int time_eval(const osdm_spline *s, int np, const int *faces, const double *uv, const double *ctrl,
                     const osdm_eval_output *eo, int threads, double *median, osdm_error *err)
{
    double t[REPS];
    /* one warm-up run (first-touch of workspaces and outputs) */
    if (osdm_spline_evaluate(s, np, faces, uv, ctrl, 3, eo, threads, err)) return -1;
    for (int r = 0; r < REPS; ++r) {
        double t0 = cli_now();
        if (osdm_spline_evaluate(s, np, faces, uv, ctrl, 3, eo, threads, err)) return -1;
        t[r] = cli_now() - t0;
    }
    qsort(t, REPS, sizeof t[0], cmp_double);
    *median = t[REPS / 2];
    return 0;
}

int cmd_bench_spline(int argc, char **argv)
{
    cli_options o;
    cli_options_init(&o);
    long rate = 8;
    for (int i = 0; i < argc; ++i) {
        int r = cli_parse_common("bench", argc, argv, &i, &o);
        if (r < 0) return EXIT_USAGE;
        if (r > 0) continue;
        if (!strcmp(argv[i], "--spline-only")) continue;
        if (!strcmp(argv[i], "--rate")) {
            if (i + 1 >= argc) return cli_usage_error("bench: --rate needs a value");
            char *end;
            rate = strtol(argv[++i], &end, 10);
            if (*end || rate < 1 || rate > 256) return cli_usage_error("bench: --rate must be an integer in [1, 256]");
        } else if (!strcmp(argv[i], "--json")) {
            o.json = 1;
        } else {
            int r = cli_parse_rest("bench", bench_help, argv[i], &o);
            if (r < 0) return EXIT_USAGE;
            if (r == 2) return 0;
        }
    }
    if (!o.mesh_path) return cli_usage_error("bench: no mesh given");
    const int R = (int)rate;

    osdm_error err = {OSDM_OK, ""};
    osdm_mesh *m = NULL;
    double t_read = 0, t_validate = 0;
    if (cli_load_mesh(o.mesh_path, &m, &t_read, &t_validate, &err)) return cli_fail(&err);
    osdm_spline *s = NULL;
    int rc = 0, *faces = NULL;
    double *uv = NULL, *ctrl = NULL, *P = NULL, *Du = NULL, *Dv = NULL;
    double t0 = cli_now();
    if (cli_build_spline(m, &o, &s, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    const double t_build = cli_now() - t0;
    osdm_spline_info in;
    osdm_spline_get_info(s, &in);
    const int nf = osdm_mesh_num_triangles(m), per = (R + 1) * (R + 2) / 2;
    if (in.patches == 0) {
        err.status = OSDM_ERR_NOT_EVALUABLE;
        snprintf(err.message, sizeof err.message, "%s: no evaluable face", o.mesh_path);
        rc = cli_fail(&err);
        goto done;
    }
    const long long npl = (long long)in.patches * per;
    if (npl > 100000000) {
        err.status = OSDM_ERR_LIMIT;
        snprintf(err.message, sizeof err.message, "%lld points: lower the rate", npl);
        rc = cli_fail(&err);
        goto done;
    }
    const int np = (int)npl;
    faces = malloc(sizeof(int) * (size_t)np);
    uv = malloc(sizeof(double) * 2 * (size_t)np);
    ctrl = malloc(sizeof(double) * 3 * (size_t)osdm_spline_num_control_points(s));
    P = malloc(sizeof(double) * 3 * (size_t)np);
    Du = malloc(sizeof(double) * 3 * (size_t)np);
    Dv = malloc(sizeof(double) * 3 * (size_t)np);
    if (!faces || !uv || !ctrl || !P || !Du || !Dv) {
        err.status = OSDM_ERR_OUT_OF_MEMORY;
        snprintf(err.message, sizeof err.message, "out of memory");
        rc = cli_fail(&err);
        goto done;
    }
    int k = 0, nfast = 0;
    for (int t = 0; t < nf; ++t) {
        if (!osdm_spline_face_evaluable(s, t)) continue;
        for (int j = 0; j <= R; ++j)
            for (int i = 0; i + j <= R; ++i, ++k) {
                faces[k] = t;
                uv[2 * k] = (double)i / R;
                uv[2 * k + 1] = (double)j / R;
                nfast += osdm_spline_fast_path(s, t, uv[2 * k], uv[2 * k + 1]);
            }
    }
    if (osdm_spline_control_values(s, osdm_mesh_positions(m), 3, ctrl, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    osdm_eval_output eo = {P, Du, Dv, NULL, NULL, NULL};
    const int nt = o.threads > 0 ? o.threads : cli_max_threads();
    double t1 = 0, tn = 0;
    if (time_eval(s, np, faces, uv, ctrl, &eo, 1, &t1, &err) || time_eval(s, np, faces, uv, ctrl, &eo, nt, &tn, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    const double pps1 = np / t1, ppsn = np / tn;
    if (o.json) {
        cJSON *j = cJSON_CreateObject();
        cJSON_AddStringToObject(j, "mesh", o.mesh_path);
        cJSON_AddNumberToObject(j, "degree", in.degree);
        cJSON_AddNumberToObject(j, "faces", nf);
        cJSON_AddNumberToObject(j, "patches", in.patches);
        cJSON_AddNumberToObject(j, "control_points", in.control_points);
        cJSON_AddNumberToObject(j, "rate", R);
        cJSON_AddNumberToObject(j, "points", np);
        cJSON_AddNumberToObject(j, "repetitions", REPS);
        cJSON_AddNumberToObject(j, "threads", nt);
        cJSON_AddNumberToObject(j, "eval_points_per_second_spline", pps1);
        cJSON_AddNumberToObject(j, "eval_points_per_second_spline_threads", ppsn);
        cJSON_AddNumberToObject(j, "eval_seconds_spline", t1);
        cJSON_AddNumberToObject(j, "eval_seconds_spline_threads", tn);
        cJSON_AddNumberToObject(j, "fast_path_share", (double)nfast / np);
        cJSON_AddNumberToObject(j, "core_area_fraction", in.core_area_fraction);
        cJSON_AddNumberToObject(j, "construction_seconds_spline", t_build);
        cJSON *tm = cJSON_AddObjectToObject(j, "timings");
        cJSON_AddNumberToObject(tm, "read", t_read);
        cJSON_AddNumberToObject(tm, "validate", t_validate);
        cJSON_AddNumberToObject(tm, "homology", in.seconds_homology);
        cJSON_AddNumberToObject(tm, "conformal", in.seconds_conformal);
        cJSON_AddNumberToObject(tm, "atlas", in.seconds_atlas);
        cJSON_AddNumberToObject(tm, "knots", in.seconds_knots);
        cJSON_AddNumberToObject(tm, "control_net", in.seconds_control_net);
        cJSON_AddNumberToObject(tm, "patches", in.seconds_patches);
        cJSON_AddNumberToObject(j, "memory_bytes_spline", in.memory_bytes);
        cJSON_AddNumberToObject(j, "memory_bytes_per_patch", in.memory_bytes / in.patches);
        cJSON_AddNumberToObject(j, "memory_bytes_dms_graphs", in.memory_bytes_graph);
        cJSON_AddNumberToObject(j, "workspace_bytes_per_thread", in.workspace_bytes);
        cJSON_AddNumberToObject(j, "charts", in.charts);
        char *str = cJSON_Print(j);
        if (str) puts(str);
        free(str);
        cJSON_Delete(j);
    } else {
        printf("mesh: %s  degree %d  faces %d  patches %d  control points %d\n", o.mesh_path, in.degree, nf,
               in.patches, in.control_points);
        printf("points: %d (rate %d, unwelded lattice points), fast path %.1f %%\n", np, R, 100.0 * nfast / np);
        printf("evaluation P+Du+Dv, median of %d: 1 thread %.0f points/s (%.0f ns/point), %d threads %.0f points/s\n",
               REPS, pps1, 1e9 / pps1, nt, ppsn);
        printf("construction %.3f s: homology %.3f conformal %.3f atlas %.3f knots %.3f control net %.3f patches "
               "%.3f (read %.3f, validate %.3f)\n",
               t_build, in.seconds_homology, in.seconds_conformal, in.seconds_atlas, in.seconds_knots,
               in.seconds_control_net, in.seconds_patches, t_read, t_validate);
        printf("memory %.1f MB (%.1f KB per patch; DMS graphs %.1f MB in %d charts), evaluation scratch %.1f MB "
               "per thread\n",
               in.memory_bytes / 1e6, in.memory_bytes / 1e3 / in.patches, in.memory_bytes_graph / 1e6, in.charts,
               in.workspace_bytes / 1e6);
    }
done:
    free(faces);
    free(uv);
    free(ctrl);
    free(P);
    free(Du);
    free(Dv);
    osdm_spline_destroy(s);
    osdm_mesh_destroy(m);
    return rc;
}
