/* osdm_build.c: `osdm build MESH -o SPLINE.osdm` (a saved spline, osdm_spline_io.h), and
 * what lets the other commands take a saved spline wherever they take a MESH:
 * cli_load_mesh hands them the saved file's mesh (cli_load_saved) and keeps the rest
 * of the file's parts, which cli_build_spline then turns into the spline
 * (cli_saved_spline: only the patch-table stage runs) instead of building it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "osdm/osdm_spline_io.h"
#include "osdm_cli.h"
#include "spline_parts.h"

static const char build_help[] =
    "usage: osdm build MESH -o SPLINE.osdm [spline options]\n"
    "  builds the spline of MESH and saves everything evaluation needs (mesh, options, atlas,\n"
    "  knots, control net, the figures info prints) in a versioned, checksummed binary file;\n"
    "  eval, tessellate and info take SPLINE.osdm instead of a mesh (recognised by its first\n"
    "  bytes): loading runs only the last construction stage, the patch table. The format is\n"
    "  documented in osdm/osdm_spline_io.h.\n";

/* One command runs per process: the parts of the saved spline cli_load_mesh read, until
 * cli_build_spline assembles them (freed at exit otherwise). The mesh belongs to the caller. */
static osdm_spline_parts saved;
static int saved_held;
static const char *saved_path;

static void saved_free(void)
{
    osdm_spline_parts_free(&saved);
    saved_held = 0;
}

osdm_status cli_load_saved(const char *path, const osdm_read_limits *limits, osdm_mesh **out, double *read_s,
                           osdm_error *err)
{
    double t0 = cli_now();
    if (saved_held) saved_free();
    osdm_status st = osdm_spline_parse_file(path, limits, &saved, err);
    if (st) return st;
    static int registered;
    if (!registered) registered = !atexit(saved_free);
    /* the caller destroys the mesh it is given, after the spline: the input mesh (the domain's
     * when the spline has no domain extras) */
    if (saved.dom.input) saved.dom.owns_input = 0;
    else saved.owns_mesh = 0;
    saved_held = 1;
    saved_path = path;
    *out = saved.dom.input ? saved.dom.input : saved.mesh;
    if (read_s) *read_s = cli_now() - t0;
    return OSDM_OK;
}

int cli_saved_mesh(const osdm_mesh *m)
{
    return saved_held && m && m == (saved.dom.input ? saved.dom.input : saved.mesh);
}

/* Options that shape the spline must agree with the saved ones (or be left out). */
static osdm_status check_options(const cli_options *o, osdm_error *err)
{
    const char *what = NULL;
    char given[64] = "";
    if (o->degree_set && o->degree != saved.degree) {
        what = "--degree";
        snprintf(given, sizeof given, "%d", o->degree);
    } else if (o->knot_fraction > 0 && o->knot_fraction != saved.knot_fraction) {
        what = "--knot-fraction";
        snprintf(given, sizeof given, "%g", o->knot_fraction);
    } else if (o->atlas && strcmp(o->atlas, "auto") &&
               (!strcmp(o->atlas, "cone") ? OSDM_ATLAS_CONE : OSDM_ATLAS_HOLOMORPHIC) != saved.atlas_kind) {
        what = "--atlas";
        snprintf(given, sizeof given, "%s", o->atlas);
    } else if (o->control && (!strcmp(o->control, "fit") ? OSDM_CONTROL_FIT : OSDM_CONTROL_GREVILLE) != saved.control_kind) {
        what = "--control";
        snprintf(given, sizeof given, "%s", o->control);
    } else if (o->num_form_coefficients > 0) {
        int same = o->num_form_coefficients == saved.h.ncoef;
        for (int i = 0; same && i < saved.h.ncoef; ++i) same = o->form_coefficients[i] == saved.h.coefficients[i];
        if (!same) {
            what = "--form-coefficients";
            snprintf(given, sizeof given, "(%d numbers)", o->num_form_coefficients);
        }
    }
    if (!what) return OSDM_OK;
    err->status = OSDM_ERR_INVALID_ARGUMENT;
    snprintf(err->message, sizeof err->message,
             "%.120s is a saved spline (degree %d, knot fraction %g): %s %s does not apply; build it again with "
             "osdm build",
             saved_path, saved.degree, saved.knot_fraction, what, given);
    return OSDM_ERR_INVALID_ARGUMENT;
}

osdm_status cli_saved_spline(const osdm_mesh *m, const cli_options *o, osdm_spline **out, osdm_error *err)
{
    *out = NULL;
    if (!cli_saved_mesh(m)) {
        err->status = OSDM_ERR_INVALID_ARGUMENT;
        snprintf(err->message, sizeof err->message, "internal: no saved spline for this mesh");
        return OSDM_ERR_INVALID_ARGUMENT;
    }
    osdm_status st = check_options(o, err);
    if (st) return st;
    saved_held = 0;
    return osdm_spline_assemble(&saved, o->threads, out, err);
}

int cmd_build(int argc, char **argv)
{
    cli_options o;
    cli_options_init(&o);
    for (int i = 0; i < argc; ++i) {
        int r = cli_parse_common("build", argc, argv, &i, &o);
        if (r < 0) return EXIT_USAGE;
        if (r > 0) continue;
        if (!strcmp(argv[i], "-o")) {
            if (i + 1 >= argc) return cli_usage_error("build: -o needs a file");
            o.output = argv[++i];
        } else {
            r = cli_parse_rest("build", build_help, argv[i], &o);
            if (r < 0) return EXIT_USAGE;
            if (r == 2) return 0;
        }
    }
    if (!o.mesh_path) return cli_usage_error("build: no mesh given");
    if (!o.output) return cli_usage_error("build: no output given (-o SPLINE.osdm)");

    osdm_error err = {OSDM_OK, ""};
    osdm_mesh *m = NULL;
    double t0 = cli_now();
    if (cli_load_mesh(o.mesh_path, &m, NULL, NULL, &err)) return cli_fail(&err);
    osdm_spline *s = NULL;
    int rc = 0;
    if (cli_build_spline(m, &o, &s, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    double t1 = cli_now();
    void *buf = NULL;
    size_t size = 0;
    if (osdm_spline_save(s, &buf, &size, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    FILE *f = fopen(o.output, "wb");
    int bad = !f || fwrite(buf, 1, size, f) != size;
    if (f) bad |= fclose(f) != 0;
    osdm_spline_buffer_free(buf);
    if (bad) {
        err.status = OSDM_ERR_IO;
        snprintf(err.message, sizeof err.message, "%s: cannot write", o.output);
        rc = cli_fail(&err);
        goto done;
    }
    printf("%s: %zu bytes: degree %d, %d control points, %d patches of %d faces; built in %.3f s\n", o.output, size,
           osdm_spline_degree(s), osdm_spline_num_control_points(s), osdm_spline_num_patches(s),
           osdm_spline_num_faces(s), t1 - t0);
done:
    osdm_spline_destroy(s);
    osdm_mesh_destroy(m);
    return rc;
}
