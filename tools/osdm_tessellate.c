/* osdm_tessellate.c: `osdm tessellate MESH --rate R -o OUT.obj|OUT.ply`: a uniform
 * tessellation of the spline, R segments along every edge of every face. Each
 * point on a shared vertex or edge is evaluated once (through one face) and
 * shared by both sides, so a closed input gives a closed output: every edge in
 * exactly two triangles, the input's Euler characteristic. Normals from Du x Dv. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh.h"
#include "osdm_cli.h"

static const char tessellate_help[] =
    "usage: osdm tessellate MESH --rate R -o OUT.obj|OUT.ply [spline options]\n"
    "  uniform tessellation of the spline with R segments per edge (R^2 triangles per face),\n"
    "  points on shared edges and vertices welded; OBJ with vn normals or ASCII PLY with normals.\n"
    "  Every face must be evaluable (faces next to singular points are not filled yet).\n";

#define MAX_RATE 1024

/* Index of lattice point (i, j) of face t (u = i / R, v = j / R) in the welded point list. */
static int lattice_index(const osdm_mesh *m, const int *vout, const int *eout, const int *fout, int R, int t,
                         int i, int j)
{
    if (i == 0 && j == 0) return vout[m->tri[3 * t]];
    if (i == R) return vout[m->tri[3 * t + 1]];
    if (j == R) return vout[m->tri[3 * t + 2]];
    int h = -1, k = 0; /* point k of R along half-edge h from its origin */
    if (j == 0) {
        h = 3 * t;
        k = i;
    } else if (i + j == R) {
        h = 3 * t + 1;
        k = j;
    } else if (i == 0) {
        h = 3 * t + 2;
        k = R - j;
    }
    if (h >= 0) {
        int e = m->he_edge[h];
        return m->edge_he[e] == h ? eout[e] + k - 1 : eout[e] + (R - k) - 1;
    }
    /* interior: rows j = 1 .. R-2, i = 1 .. R-1-j */
    int before = 0;
    for (int jj = 1; jj < j; ++jj) before += R - 1 - jj;
    return fout[t] + before + (i - 1);
}

int cmd_tessellate(int argc, char **argv)
{
    cli_options o;
    cli_options_init(&o);
    long rate = 0;
    for (int i = 0; i < argc; ++i) {
        int r = cli_parse_common("tessellate", argc, argv, &i, &o);
        if (r < 0) return EXIT_USAGE;
        if (r > 0) continue;
        if (!strcmp(argv[i], "--rate")) {
            if (i + 1 >= argc) return cli_usage_error("tessellate: --rate needs a value");
            char *end;
            rate = strtol(argv[++i], &end, 10);
            if (*end || rate < 1 || rate > MAX_RATE)
                return cli_usage_error("tessellate: --rate must be an integer in [1, %d]", MAX_RATE);
        } else if (!strcmp(argv[i], "-o")) {
            if (i + 1 >= argc) return cli_usage_error("tessellate: -o needs a file");
            o.output = argv[++i];
        } else {
            int r = cli_parse_rest("tessellate", tessellate_help, argv[i], &o);
            if (r < 0) return EXIT_USAGE;
            if (r == 2) return 0;
        }
    }
    if (!o.mesh_path) return cli_usage_error("tessellate: no mesh given");
    if (!rate) return cli_usage_error("tessellate: no rate given (--rate R)");
    if (!o.output) return cli_usage_error("tessellate: no output given (-o OUT.obj or OUT.ply)");
    size_t ol = strlen(o.output);
    int ply = ol > 4 && !strcmp(o.output + ol - 4, ".ply");
    int obj = ol > 4 && !strcmp(o.output + ol - 4, ".obj");
    if (!ply && !obj) return cli_usage_error("tessellate: output must end in .obj or .ply");
    const int R = (int)rate;

    osdm_error err = {OSDM_OK, ""};
    osdm_mesh *m = NULL;
    if (cli_load_mesh(o.mesh_path, &m, NULL, NULL, &err)) return cli_fail(&err);
    osdm_spline *s = NULL;
    int rc = 0;
    int *vout = NULL, *eout = NULL, *fout = NULL, *pf = NULL;
    double *puv = NULL, *ctrl = NULL, *P = NULL, *Du = NULL, *Dv = NULL;
    FILE *f = NULL;
    if (cli_build_spline(m, &o, &s, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    const int nf = m->nf;
    for (int t = 0; t < nf; ++t)
        if (!osdm_spline_face_evaluable(s, t)) { /* the library's one line names the face and why */
            double w[1];
            osdm_spline_evaluate_basis(s, t, 1.0 / 3, 1.0 / 3, w, NULL, NULL, NULL, NULL, NULL, NULL, &err);
            fprintf(stderr, "osdm: error: %s; tessellation needs every face\n", err.message);
            rc = EXIT_NUMERICAL;
            goto done;
        }
    /* welded point numbering: vertices, edge points, face interiors */
    vout = malloc(sizeof(int) * (size_t)(m->nv > 0 ? m->nv : 1));
    eout = malloc(sizeof(int) * (size_t)(m->ne > 0 ? m->ne : 1));
    fout = malloc(sizeof(int) * (size_t)(nf > 0 ? nf : 1));
    if (!vout || !eout || !fout) goto oom;
    long long np = 0;
    for (int v = 0; v < m->nv; ++v) vout[v] = m->vert_he[v] >= 0 ? (int)np++ : -1;
    for (int e = 0; e < m->ne; ++e) {
        eout[e] = (int)np;
        np += R - 1;
    }
    for (int t = 0; t < nf; ++t) {
        fout[t] = (int)np;
        np += (long long)(R - 1) * (R - 2) / 2;
    }
    if (np > 200000000 || (long long)nf * R * R > 400000000) {
        err.status = OSDM_ERR_LIMIT;
        snprintf(err.message, sizeof err.message, "tessellation of %lld points is too large", np);
        rc = cli_fail(&err);
        goto done;
    }
    pf = malloc(sizeof(int) * (size_t)np);
    puv = malloc(sizeof(double) * 2 * (size_t)np);
    if (!pf || !puv) goto oom;
    /* each welded point is evaluated through one face: a vertex through face(vert_he), an edge
     * point through face(edge_he), an interior point through its face */
    for (int v = 0; v < m->nv; ++v) {
        int h = m->vert_he[v];
        if (h < 0) continue;
        int c = h % 3, q = vout[v];
        pf[q] = h / 3;
        puv[2 * q] = c == 1;
        puv[2 * q + 1] = c == 2;
    }
    for (int e = 0; e < m->ne; ++e) {
        int h = m->edge_he[e], t = h / 3, c = h % 3;
        for (int k = 1; k < R; ++k) {
            int i = c == 0 ? k : (c == 1 ? R - k : 0), j = c == 0 ? 0 : (c == 1 ? k : R - k);
            int q = eout[e] + k - 1;
            pf[q] = t;
            puv[2 * q] = (double)i / R;
            puv[2 * q + 1] = (double)j / R;
        }
    }
    for (int t = 0; t < nf; ++t)
        for (int j = 1; j <= R - 2; ++j)
            for (int i = 1; i + j <= R - 1; ++i) {
                int q = lattice_index(m, vout, eout, fout, R, t, i, j);
                pf[q] = t;
                puv[2 * q] = (double)i / R;
                puv[2 * q + 1] = (double)j / R;
            }
    const int ncp = osdm_spline_num_control_points(s);
    ctrl = malloc(sizeof(double) * 3 * (size_t)ncp);
    P = malloc(sizeof(double) * 3 * (size_t)np);
    Du = malloc(sizeof(double) * 3 * (size_t)np);
    Dv = malloc(sizeof(double) * 3 * (size_t)np);
    if (!ctrl || !P || !Du || !Dv) goto oom;
    if (osdm_spline_control_values(s, osdm_mesh_positions(m), 3, ctrl, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    osdm_eval_output eo = {P, Du, Dv, NULL, NULL, NULL};
    if (osdm_spline_evaluate(s, (int)np, pf, puv, ctrl, 3, &eo, o.threads, &err)) {
        rc = cli_fail(&err);
        goto done;
    }
    f = fopen(o.output, "w");
    if (!f) {
        err.status = OSDM_ERR_IO;
        snprintf(err.message, sizeof err.message, "%s: cannot write", o.output);
        rc = cli_fail(&err);
        goto done;
    }
    const long long ntri = (long long)nf * R * R;
    if (ply)
        fprintf(f,
                "ply\nformat ascii 1.0\ncomment osdm tessellate %s --rate %d --degree %d\nelement vertex %lld\n"
                "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
                "property float nz\nelement face %lld\nproperty list uchar int vertex_indices\nend_header\n",
                o.mesh_path, R, o.degree, np, ntri);
    else
        fprintf(f, "# osdm tessellate %s --rate %d --degree %d: %lld vertices, %lld triangles\n", o.mesh_path, R,
                o.degree, np, ntri);
    for (long long q = 0; q < np; ++q) {
        const double *p = P + 3 * q, *a = Du + 3 * q, *b = Dv + 3 * q;
        double nrm[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
        double l = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        if (l > 0)
            for (int k = 0; k < 3; ++k) nrm[k] /= l;
        if (ply) {
            fprintf(f, "%.9g %.9g %.9g %.7g %.7g %.7g\n", p[0], p[1], p[2], nrm[0], nrm[1], nrm[2]);
        } else {
            fprintf(f, "v %.9g %.9g %.9g\n", p[0], p[1], p[2]);
            fprintf(f, "vn %.7g %.7g %.7g\n", nrm[0], nrm[1], nrm[2]);
        }
    }
    for (int t = 0; t < nf; ++t)
        for (int j = 0; j < R; ++j)
            for (int i = 0; i + j < R; ++i) {
                int a = lattice_index(m, vout, eout, fout, R, t, i, j);
                int b = lattice_index(m, vout, eout, fout, R, t, i + 1, j);
                int c = lattice_index(m, vout, eout, fout, R, t, i, j + 1);
                if (ply) fprintf(f, "3 %d %d %d\n", a, b, c);
                else fprintf(f, "f %d//%d %d//%d %d//%d\n", a + 1, a + 1, b + 1, b + 1, c + 1, c + 1);
                if (i + j < R - 1) {
                    int d = lattice_index(m, vout, eout, fout, R, t, i + 1, j + 1);
                    if (ply) fprintf(f, "3 %d %d %d\n", b, d, c);
                    else fprintf(f, "f %d//%d %d//%d %d//%d\n", b + 1, b + 1, d + 1, d + 1, c + 1, c + 1);
                }
            }
    if (ferror(f) | fclose(f)) {
        f = NULL;
        err.status = OSDM_ERR_IO;
        snprintf(err.message, sizeof err.message, "%s: write error", o.output);
        rc = cli_fail(&err);
        goto done;
    }
    f = NULL;
    goto done;
oom:
    err.status = OSDM_ERR_OUT_OF_MEMORY;
    snprintf(err.message, sizeof err.message, "out of memory");
    rc = cli_fail(&err);
done:
    if (f) fclose(f);
    free(vout);
    free(eout);
    free(fout);
    free(pf);
    free(puv);
    free(ctrl);
    free(P);
    free(Du);
    free(Dv);
    osdm_spline_destroy(s);
    osdm_mesh_destroy(m);
    return rc;
}
