/* osdm_render.c: `osdm render MESH -o OUT.png`: an Embree ray-traced picture of the
 * spline, the Loop surface or the control mesh (compare/compare.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "osdm_cli.h"
#include "osdm_cmp_cli.h"

#ifdef OSDM_HAVE_COMPARE
#include "compare.h"

static const char render_help[] =
    "usage: osdm render MESH -o OUT.png [--width W] [--height H] [--surface spline|loop|control]\n"
    "                   [--azimuth A] [--elevation E] [--distance F] [--rate R] [--checker N]\n"
    "                   [--markers] [--isolation L] [--degree 2|3] [--atlas A] [--threads N]\n"
    "  framing is automatic (looking along the bounding box's thinnest axis); azimuth and\n"
    "  elevation turn the camera (degrees), distance scales its distance. --checker N draws\n"
    "  the holomorphic chart as about N x N squares; --markers marks the non-C2 points.\n";

static int parse_num(const char *s, double lo, double hi, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (!*s || *end || !isfinite(v) || v < lo || v > hi) return 0;
    *out = v;
    return 1;
}

int cmd_render(int argc, char **argv)
{
    osdm_render_options o;
    osdm_render_options_default(&o);
    const char *path = NULL, *out = NULL;
    for (int i = 0; i < argc; ++i) {
        const char *s = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        double x;
        if (!strcmp(s, "--help") || !strcmp(s, "-h")) {
            fputs(render_help, stdout);
            return 0;
        } else if (!strcmp(s, "--markers")) {
            o.markers = 1;
        } else if (!strcmp(s, "-o")) {
            if (!v) return cli_usage_error("render: -o needs a file");
            out = v;
            ++i;
        } else if (!strcmp(s, "--surface")) {
            if (!v) return cli_usage_error("render: --surface needs spline, loop or control");
            if (!strcmp(v, "spline")) o.surface = OSDM_RENDER_SPLINE;
            else if (!strcmp(v, "loop")) o.surface = OSDM_RENDER_LOOP;
            else if (!strcmp(v, "control")) o.surface = OSDM_RENDER_CONTROL;
            else return cli_usage_error("render: --surface must be spline, loop or control");
            ++i;
        } else if (!strcmp(s, "--atlas")) {
            if (!v) return cli_usage_error("render: --atlas needs a value");
            if (!strcmp(v, "auto")) o.atlas = 0;
            else if (!strcmp(v, "holomorphic")) o.atlas = 1;
            else if (!strcmp(v, "cone")) o.atlas = 2;
            else return cli_usage_error("render: --atlas must be auto, holomorphic or cone");
            ++i;
        } else if (!strcmp(s, "--width") || !strcmp(s, "--height") || !strcmp(s, "--azimuth") ||
                   !strcmp(s, "--elevation") || !strcmp(s, "--distance") || !strcmp(s, "--rate") ||
                   !strcmp(s, "--checker") || !strcmp(s, "--isolation") || !strcmp(s, "--degree") ||
                   !strcmp(s, "--threads")) {
            if (!v) return cli_usage_error("render: %s needs a value", s);
            ++i;
            if (!strcmp(s, "--width") || !strcmp(s, "--height")) {
                if (!parse_num(v, 8, 16384, &x) || x != floor(x))
                    return cli_usage_error("render: %s must be an integer in 8..16384", s);
                if (s[2] == 'w') o.width = (int)x;
                else o.height = (int)x;
            } else if (!strcmp(s, "--azimuth") || !strcmp(s, "--elevation")) {
                if (!parse_num(v, -3600, 3600, &x)) return cli_usage_error("render: %s must be degrees", s);
                if (s[2] == 'a') o.azimuth = x;
                else o.elevation = x;
            } else if (!strcmp(s, "--distance")) {
                if (!parse_num(v, 0.01, 100, &x)) return cli_usage_error("render: --distance must be in 0.01..100");
                o.distance = x;
            } else if (!strcmp(s, "--rate")) {
                if (!parse_num(v, 1, 64, &x) || x != floor(x)) return cli_usage_error("render: --rate must be in 1..64");
                o.rate = (int)x;
            } else if (!strcmp(s, "--checker")) {
                if (!parse_num(v, 0.01, 10000, &x)) return cli_usage_error("render: --checker must be positive");
                o.checker = x;
            } else if (!strcmp(s, "--isolation")) {
                if (!parse_num(v, 1, 10, &x) || x != floor(x)) return cli_usage_error("render: --isolation must be in 1..10");
                o.isolation = (int)x;
            } else if (!strcmp(s, "--degree")) {
                if (!parse_num(v, 2, 3, &x) || x != floor(x)) return cli_usage_error("render: --degree must be 2 or 3");
                o.degree = (int)x;
            } else {
                if (!parse_num(v, 0, 1024, &x) || x != floor(x)) return cli_usage_error("render: --threads must be in 0..1024");
                o.threads = (int)x;
            }
        } else if (s[0] == '-' && s[1]) {
            return cli_usage_error("render: unknown option '%s'", s);
        } else if (!path) {
            path = s;
        } else {
            return cli_usage_error("render: more than one mesh given");
        }
    }
    if (!path) return cli_usage_error("render: no mesh given");
    if (!out) return cli_usage_error("render: no output given (-o OUT.png)");
    osdm_error err = {OSDM_OK, ""};
    osdm_mesh *m = NULL;
    if (cli_load_mesh(path, &m, NULL, NULL, &err)) return cli_fail(&err);
    osdm_status st = osdm_render_mesh(m, &o, out, &err);
    osdm_mesh_destroy(m);
    if (st) return cli_fail(&err);
    return 0;
}

#else /* no comparison harness in this build */

int cmd_render(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    osdm_error e = {OSDM_ERR_UNSUPPORTED, "render is not supported in this build (it needs OpenSubdiv, Embree and libpng)"};
    return cli_fail(&e);
}

#endif
