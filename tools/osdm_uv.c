/* osdm_uv.c: `osdm uv MESH -o OUT.obj [--checker N]`: the mesh with texture
 * coordinates from integrating the chosen holomorphic 1-form over the surface cut
 * along the homology generators (the seams show the cuts, as in the paper's figures). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "forms.h"
#include "osdm_cli.h"
#include "topology.h"

static const char uv_help[] =
    "usage: osdm uv MESH -o OUT.obj [--checker N] [--form-coefficients C,...]\n"
    "  writes MESH with per-corner texture coordinates integrated from the holomorphic\n"
    "  1-form; --checker N scales them so the surface holds about N x N unit squares\n";

int cmd_uv(int argc, char **argv)
{
    const char *path = NULL, *out = NULL;
    double checker = 0;
    cli_options co;
    cli_options_init(&co);
    for (int i = 0; i < argc; ++i) {
        int r = cli_parse_common("uv", argc, argv, &i, &co);
        if (r < 0) return EXIT_USAGE;
        if (r > 0) continue;
        if (!strcmp(argv[i], "-o") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(argv[i], "--checker") && i + 1 < argc) {
            char *end;
            checker = strtod(argv[++i], &end);
            if (*end || !(checker > 0) || !isfinite(checker))
                return cli_usage_error("uv: --checker needs a positive number");
        } else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            fputs(uv_help, stdout);
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1]) return cli_usage_error("uv: unknown option '%s'", argv[i]);
        else if (!path) path = argv[i];
        else return cli_usage_error("uv: more than one mesh given");
    }
    if (!path) return cli_usage_error("uv: no mesh given");
    if (!out) return cli_usage_error("uv: no output given (-o OUT.obj)");

    osdm_error err = {OSDM_OK, ""};
    osdm_mesh *m = NULL;
    if (cli_load_mesh(path, &m, NULL, NULL, &err)) return cli_fail(&err);
    osdm_homology hb;
    osdm_holomorphic h;
    int rc = 0;
    if (osdm_homology_compute(m, &hb, &err)) {
        osdm_mesh_destroy(m);
        return cli_fail(&err);
    }
    osdm_holomorphic_options ho = {OSDM_LAPLACIAN_AUTO, co.num_form_coefficients ? co.form_coefficients : NULL,
                                   co.num_form_coefficients, co.uniform_form};
    if (osdm_holomorphic_compute(m, &hb, &ho, &h, &err)) {
        osdm_homology_free(&hb);
        osdm_mesh_destroy(m);
        return cli_fail(&err);
    }
    const int nf = osdm_mesh_num_triangles(m), nv = osdm_mesh_num_vertices(m);
    double *uv = malloc(sizeof *uv * 6 * (size_t)nf);
    if (!uv) {
        err.status = OSDM_ERR_OUT_OF_MEMORY;
        snprintf(err.message, sizeof err.message, "out of memory");
        rc = cli_fail(&err);
        goto done;
    }
    if (osdm_holomorphic_uv(m, &hb, &h, 1.0, uv, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    if (checker > 0) {
        double area = 0;
        for (int t = 0; t < nf; ++t) {
            const double *a = uv + 6 * t;
            area += 0.5 * fabs((a[2] - a[0]) * (a[5] - a[1]) - (a[4] - a[0]) * (a[3] - a[1]));
        }
        double s = area > 0 ? checker / sqrt(area) : 1;
        for (int i = 0; i < 6 * nf; ++i) uv[i] *= s;
    }
    FILE *f = fopen(out, "w");
    if (!f) {
        err.status = OSDM_ERR_IO;
        snprintf(err.message, sizeof err.message, "%s: cannot write", out);
        rc = cli_fail(&err);
        goto done;
    }
    fprintf(f, "# osdm uv: %s, texture coordinates from the holomorphic 1-form\n", path);
    const double *p = osdm_mesh_positions(m);
    const int *tri = osdm_mesh_triangles(m);
    for (int v = 0; v < nv; ++v) fprintf(f, "v %.17g %.17g %.17g\n", p[3 * v], p[3 * v + 1], p[3 * v + 2]);
    for (int i = 0; i < 3 * nf; ++i) fprintf(f, "vt %.17g %.17g\n", uv[2 * i], uv[2 * i + 1]);
    for (int t = 0; t < nf; ++t)
        fprintf(f, "f %d/%d %d/%d %d/%d\n", tri[3 * t] + 1, 3 * t + 1, tri[3 * t + 1] + 1, 3 * t + 2,
                tri[3 * t + 2] + 1, 3 * t + 3);
    if (fclose(f) != 0) {
        err.status = OSDM_ERR_IO;
        snprintf(err.message, sizeof err.message, "%s: write failed", out);
        rc = cli_fail(&err);
    }
done:
    free(uv);
    osdm_holomorphic_free(&h);
    osdm_homology_free(&hb);
    osdm_mesh_destroy(m);
    return rc;
}
