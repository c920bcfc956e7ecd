/* osdm_info.c: `osdm info MESH [--json]`: what the library knows about a mesh:
 * topology, the holomorphic 1-form's structure and the spline built on it. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "forms.h"
#include "osdm_cli.h"
#include "patch.h"
#include "topology.h"

static const char info_help[] =
    "usage: osdm info MESH [--json] [--no-timings] [spline options]\n"
    "  topology, and for closed components of genus >= 1 the holomorphic 1-form's\n"
    "  structure (singular points: its zeros; flipped faces; conformal figures) and the\n"
    "  spline's: degree, control points, patches, knot validity, memory\n"
    "  --no-timings  leave out the JSON's \"timings\" object (stage seconds, the only part that\n"
    "                changes from run to run): the rest is the same for every run and --threads\n";

static void add_conformal(cJSON *o, const osdm_mesh *m, const osdm_spline *spl, const osdm_holomorphic *h)
{
    cJSON *sp = cJSON_AddArrayToObject(o, "singular_points");
    int sum = 0, flipped = 0;
    for (int i = 0; i < osdm_spline_num_singular_points(spl); ++i) {
        const osdm_spline_singular_point z = osdm_spline_singular_point_at(spl, i);
        cJSON *p = cJSON_CreateObject();
        cJSON_AddNumberToObject(p, "vertex", z.vertex);
        cJSON_AddNumberToObject(p, "order", z.order);
        cJSON_AddNumberToObject(p, "cone_angle", z.cone_angle);
        cJSON_AddNumberToObject(p, "component", z.component);
        if (osdm_mesh_positions(m))
            cJSON_AddItemToObject(p, "position", cJSON_CreateDoubleArray(osdm_mesh_positions(m) + 3 * z.vertex, 3));
        cJSON_AddItemToArray(sp, p);
        sum += z.order;
    }
    cJSON_AddNumberToObject(o, "singular_order_sum", sum);
    cJSON *conf = cJSON_AddArrayToObject(o, "conformal");
    for (int c = 0; c < h->ncomp; ++c) {
        const osdm_conformal_stats *s = &h->stats[c];
        cJSON *co = cJSON_CreateObject();
        cJSON_AddNumberToObject(co, "component", s->component);
        cJSON_AddNumberToObject(co, "genus", s->genus);
        cJSON_AddStringToObject(co, "laplacian", s->laplacian == OSDM_LAPLACIAN_INTRINSIC_DELAUNAY ? "intrinsic_delaunay" : "cotangent");
        cJSON_AddNumberToObject(co, "negative_cotangent_weights", s->negative_weights);
        cJSON_AddNumberToObject(co, "delaunay_flips", s->delaunay_flips);
        cJSON_AddNumberToObject(co, "closedness_residual", s->closed_residual);
        cJSON_AddNumberToObject(co, "coclosedness_residual", s->coclosed_residual);
        cJSON_AddNumberToObject(co, "hodge_star_deviation", s->star_deviation);
        cJSON_AddNumberToObject(co, "angle_distortion_mean", s->angle_distortion_mean);
        cJSON_AddNumberToObject(co, "angle_distortion_max", s->angle_distortion_max);
        cJSON_AddNumberToObject(co, "uniformity", s->uniformity);
        cJSON_AddNumberToObject(co, "flipped_faces", s->flipped_faces);
        cJSON_AddStringToObject(co, "form", s->zeros_placed ? "zeros_placed" : "uniform");
        cJSON_AddNumberToObject(co, "zero_site_score", s->zero_site_score);
        cJSON_AddItemToObject(co, "coefficients", cJSON_CreateDoubleArray(h->coefficients + s->coef_offset, 2 * s->genus));
        cJSON_AddItemToArray(conf, co);
        flipped += s->flipped_faces;
    }
    cJSON_AddNumberToObject(o, "flipped_faces", flipped);
}

int cmd_info(int argc, char **argv)
{
    cli_options co;
    cli_options_init(&co);
    int no_timings = 0;
    for (int i = 0; i < argc; ++i) {
        int r = cli_parse_common("info", argc, argv, &i, &co);
        if (r < 0) return EXIT_USAGE;
        if (r > 0) continue;
        if (!strcmp(argv[i], "--json")) {
            co.json = 1;
        } else if (!strcmp(argv[i], "--no-timings")) {
            no_timings = 1;
        } else {
            r = cli_parse_rest("info", info_help, argv[i], &co);
            if (r < 0) return EXIT_USAGE;
            if (r == 2) return 0;
        }
    }
    const char *path = co.mesh_path, *atlas = co.atlas;
    const int json = co.json;
    if (!path) return cli_usage_error("info: no mesh given");

    osdm_error err = {OSDM_OK, ""};
    osdm_mesh *m = NULL;
    double t_read = 0, t_build = 0;
    if (cli_load_mesh(path, &m, &t_read, &t_build, &err)) return cli_fail(&err);

    osdm_homology hb;
    double t0 = cli_now();
    if (osdm_homology_compute(m, &hb, &err)) {
        osdm_mesh_destroy(m);
        return cli_fail(&err);
    }
    double t_homology = cli_now() - t0;
    /* the spline (homology, holomorphic form, atlas, knots, control net, patches) */
    osdm_spline *sp = NULL;
    osdm_status st = cli_build_spline(m, &co, &sp, &err);
    if (st != OSDM_OK && (st != OSDM_ERR_TOPOLOGY || strcmp(atlas, "auto"))) {
        osdm_homology_free(&hb);
        osdm_mesh_destroy(m);
        return cli_fail(&err);
    }
    const int have_forms = sp != NULL;
    const osdm_holomorphic *hp = have_forms ? osdm_spline_holomorphic(sp) : NULL;
    osdm_spline_info si;
    memset(&si, 0, sizeof si);
    si.degree = co.degree;
    if (sp) osdm_spline_get_info(sp, &si);
    double singular_area = 0;
    if (sp && osdm_spline_singular_area_fraction(sp, &singular_area, &err)) {
        osdm_spline_destroy(sp);
        osdm_homology_free(&hb);
        osdm_mesh_destroy(m);
        return cli_fail(&err);
    }

    osdm_component_info tot = osdm_mesh_totals(m);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "mesh", path);
    cJSON_AddNumberToObject(o, "vertices", tot.vertices);
    cJSON_AddNumberToObject(o, "edges", tot.edges);
    cJSON_AddNumberToObject(o, "faces", tot.faces);
    cJSON_AddNumberToObject(o, "input_vertices", osdm_mesh_num_vertices(m));
    cJSON_AddNumberToObject(o, "input_faces", osdm_mesh_num_input_faces(m));
    cJSON_AddNumberToObject(o, "reoriented_faces", osdm_mesh_num_reoriented_faces(m));
    cJSON_AddNumberToObject(o, "components", osdm_mesh_num_components(m));
    cJSON_AddNumberToObject(o, "boundary_loops", tot.boundary_loops);
    cJSON_AddNumberToObject(o, "genus", tot.genus);
    cJSON_AddNumberToObject(o, "euler_characteristic", tot.euler_characteristic);
    cJSON *comps = cJSON_AddArrayToObject(o, "component_list");
    for (int c = 0; c < osdm_mesh_num_components(m); ++c) {
        osdm_component_info ci = osdm_mesh_component(m, c);
        cJSON *co = cJSON_CreateObject();
        cJSON_AddNumberToObject(co, "vertices", ci.vertices);
        cJSON_AddNumberToObject(co, "edges", ci.edges);
        cJSON_AddNumberToObject(co, "faces", ci.faces);
        cJSON_AddNumberToObject(co, "boundary_loops", ci.boundary_loops);
        cJSON_AddNumberToObject(co, "genus", ci.genus);
        cJSON_AddNumberToObject(co, "euler_characteristic", ci.euler_characteristic);
        cJSON_AddItemToArray(comps, co);
    }
    cJSON_AddNumberToObject(o, "homology_generators", hb.nloops);
    const char *kind = !have_forms ? "none"
                       : si.holomorphic_components && si.cone_components ? "holomorphic+cone"
                       : si.cone_components ? "cone" : "holomorphic";
    cJSON_AddStringToObject(o, "atlas", kind);
    if (have_forms) {
        add_conformal(o, m, sp, hp);
        cJSON *cm = cJSON_AddObjectToObject(o, "cone_metric");
        cJSON_AddNumberToObject(cm, "components", si.cone_components);
        cJSON_AddNumberToObject(cm, "angle_residual", si.cone_metric_residual);
        cJSON_AddNumberToObject(cm, "newton_steps", si.cone_metric_iterations);
        cJSON_AddNumberToObject(cm, "cone_angle_error", si.cone_angle_error);
        cJSON_AddNumberToObject(o, "uncovered_components", si.uncovered_components);
        cJSON_AddNumberToObject(o, "phantom_faces", si.phantom_faces);
        cJSON_AddNumberToObject(o, "boundary_weak_vertices", si.boundary_weak_vertices);
    }
    cJSON_AddNumberToObject(o, "degree", si.degree);
    cJSON_AddNumberToObject(o, "control_points", si.control_points);
    cJSON_AddNumberToObject(o, "patches", si.patches);
    cJSON_AddNumberToObject(o, "fill_patches", si.fill_patches);
    if (have_forms) cJSON_AddNumberToObject(o, "singular_area_fraction", singular_area);
    if (have_forms) {
        cJSON *kn = cJSON_AddObjectToObject(o, "knots");
        cJSON_AddNumberToObject(kn, "min_margin", si.knot_min_margin);
        cJSON_AddNumberToObject(kn, "violations", si.knot_violations);
        cJSON_AddNumberToObject(kn, "fraction", si.knot_fraction);
        cJSON_AddStringToObject(o, "control_kind", si.control_kind == OSDM_CONTROL_FIT ? "fit" : "greville");
        cJSON_AddNumberToObject(o, "max_patch_size", si.max_patch_size);
        cJSON_AddNumberToObject(o, "core_area_fraction", si.core_area_fraction);
        cJSON_AddNumberToObject(o, "charts", si.charts);
        cJSON_AddNumberToObject(o, "memory_bytes", si.memory_bytes);
        cJSON_AddNumberToObject(o, "memory_bytes_per_patch", si.patches ? si.memory_bytes / si.patches : 0);
        cJSON_AddNumberToObject(o, "workspace_bytes_per_thread", si.workspace_bytes);
        cJSON_AddBoolToObject(o, "compiled_cells", si.compiled_cells);
    }
    cJSON *tm = no_timings ? NULL : cJSON_AddObjectToObject(o, "timings");
    if (tm) {
        cJSON_AddNumberToObject(tm, "read", t_read);
        cJSON_AddNumberToObject(tm, "validate", t_build);
        cJSON_AddNumberToObject(tm, "homology", t_homology);
    }
    if (tm && have_forms) {
        cJSON_AddNumberToObject(tm, "conformal", si.seconds_conformal);
        cJSON_AddNumberToObject(tm, "atlas", si.seconds_atlas);
        cJSON_AddNumberToObject(tm, "knots", si.seconds_knots);
        cJSON_AddNumberToObject(tm, "control_net", si.seconds_control_net);
        cJSON_AddNumberToObject(tm, "patches", si.seconds_patches);
    }

    if (json) {
        char *s = cJSON_Print(o);
        puts(s);
        free(s);
    } else {
        printf("mesh: %s\nvertices: %d  edges: %d  faces: %d\ncomponents: %d  boundary loops: %d  genus: %d  "
               "euler characteristic: %d\n",
               path, tot.vertices, tot.edges, tot.faces, osdm_mesh_num_components(m), tot.boundary_loops,
               tot.genus, tot.euler_characteristic);
        if (osdm_mesh_num_reoriented_faces(m))
            printf("re-oriented faces: %d\n", osdm_mesh_num_reoriented_faces(m));
        if (have_forms) {
            cJSON *sp = cJSON_GetObjectItem(o, "singular_points");
            printf("atlas: %s  singular points: %d (order sum %d)  flipped faces: %d\n", kind,
                   cJSON_GetArraySize(sp), cJSON_GetObjectItem(o, "singular_order_sum")->valueint,
                   cJSON_GetObjectItem(o, "flipped_faces")->valueint);
            for (int i = 0; i < cJSON_GetArraySize(sp); ++i) {
                const cJSON *z = cJSON_GetArrayItem(sp, i);
                printf("  singular point at vertex %d: order %d, cone angle %.10g pi\n",
                       cJSON_GetObjectItem(z, "vertex")->valueint, cJSON_GetObjectItem(z, "order")->valueint,
                       cJSON_GetObjectItem(z, "cone_angle")->valuedouble / 3.14159265358979323846);
            }
            if (si.cone_components)
                printf("flat cone metric: %d component(s), angle residual %.3g after %d Newton steps, cone angles "
                       "within %.3g\n",
                       si.cone_components, si.cone_metric_residual, si.cone_metric_iterations, si.cone_angle_error);
            if (si.phantom_faces || si.boundary_weak_vertices)
                printf("boundary: phantom strip of %d faces, %d boundary vertices not extended\n",
                       si.phantom_faces, si.boundary_weak_vertices);
            printf("spline: degree %d  control points %d (%s)  patches %d of %d faces  fill patches %d "
                   "(singular area %.3f %%)\n"
                   "knots: min margin %.3g  violations %d  fraction %g;  core (fast path) %.1f %% of the area, "
                   "memory %.1f KB per patch\n",
                   si.degree, si.control_points, si.control_kind == OSDM_CONTROL_FIT ? "fitted" : "Greville",
                   si.patches, tot.faces, si.fill_patches, 100 * singular_area,
                   si.knot_min_margin,
                   si.knot_violations, si.knot_fraction, 100 * si.core_area_fraction,
                   si.patches ? si.memory_bytes / 1e3 / si.patches : 0.0);
        } else {
            printf("atlas: none (%s)\n", err.message);
        }
    }
    cJSON_Delete(o);
    osdm_spline_destroy(sp);
    osdm_homology_free(&hb);
    osdm_mesh_destroy(m);
    return 0;
}
