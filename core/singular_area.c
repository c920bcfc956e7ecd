/* singular_area.c: osdm_spline_singular_area_fraction (osdm_spline.h): the share
 * of the spline surface's area inside the fills' singular disks, by quadrature
 * on the spline of the mesh's own positions. */
#include <math.h>
#include <stdlib.h>

#include "error.h"
#include "patch.h"

static double cross_norm(const double *a, const double *b)
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    return sqrt(x * x + y * y + z * z);
}

osdm_status osdm_spline_singular_area_fraction(const osdm_spline *s, double *fraction, osdm_error *err)
{
    if (!s || !fraction) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "singular area: NULL argument");
    *fraction = 0;
    const osdm_mesh *m = osdm_spline_mesh(s);
    const osdm_patch_table *t = osdm_spline_patch_table(s);
    const double *pos = osdm_mesh_positions(m);
    if (!pos || t->nfillpatches == 0) return OSDM_OK;
    /* whole surface: the 3-point Gauss rule per evaluable face; disks: a polar midpoint rule
     * (NR x NA per fill patch) in each fill patch's chart, out to r2 */
    enum { NR = 16, NA = 8 };
    const int ncp = osdm_spline_num_control_points(s);
    int np = 0;
    for (int f = 0; f < m->nf; ++f) np += 3 * (t->patch_of_face[f] >= 0);
    const int nd = t->nfillpatches * NR * NA;
    double *ctrl = malloc(sizeof(double) * 3 * (size_t)(ncp + 1));
    int *faces = malloc(sizeof(int) * (size_t)(np + nd + 1));
    double *uv = malloc(sizeof(double) * 2 * (size_t)(np + nd + 1));
    double *wt = malloc(sizeof(double) * (size_t)(np + nd + 1));
    double *du = malloc(sizeof(double) * 3 * (size_t)(np + nd + 1));
    double *dv = malloc(sizeof(double) * 3 * (size_t)(np + nd + 1));
    osdm_status st = OSDM_OK;
    if (!ctrl || !faces || !uv || !wt || !du || !dv) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
        goto done;
    }
    if ((st = osdm_spline_control_values(s, pos, 3, ctrl, err))) goto done;
    static const double g[3][2] = {{1.0 / 6, 1.0 / 6}, {2.0 / 3, 1.0 / 6}, {1.0 / 6, 2.0 / 3}};
    int k = 0;
    for (int f = 0; f < m->nf; ++f) {
        if (t->patch_of_face[f] < 0) continue;
        for (int i = 0; i < 3; ++i, ++k) {
            faces[k] = f;
            uv[2 * k] = g[i][0];
            uv[2 * k + 1] = g[i][1];
            wt[k] = 1.0 / 6; /* |S_u x S_v| du dv over the unit triangle (area 1/2), 3 points */
        }
    }
    for (int i = 0; i < t->nfillpatches; ++i) {
        const osdm_fill_patch *FP = &t->fillpatch[i];
        const osdm_patch *P = &t->patch[FP->patch];
        const osdm_cones *C = &t->cones;
        const osdm_cone *cz = &C->cone[t->fill[FP->fill].cone];
        double alpha = 0;
        for (int j = 0; j < cz->nfaces; ++j)
            if (C->face[cz->off + j] == P->face) alpha = C->alpha[cz->off + j];
        const double det = P->e[0] * P->e[3] - P->e[1] * P->e[2], r2 = FP->g.r2;
        for (int a = 0; a < NR; ++a)
            for (int b = 0; b < NA; ++b, ++k) {
                double r = (a + 0.5) * r2 / NR, ph = (b + 0.5) * alpha / NA, c = cos(ph), sn = sin(ph);
                double x = FP->g.z[0] + r * (FP->g.ea[0] * c - FP->g.ea[1] * sn) - P->q[0];
                double y = FP->g.z[1] + r * (FP->g.ea[0] * sn + FP->g.ea[1] * c) - P->q[1];
                faces[k] = P->face;
                uv[2 * k] = (x * P->e[3] - y * P->e[2]) / det;
                uv[2 * k + 1] = (P->e[0] * y - P->e[1] * x) / det;
                /* |S_x x S_y| = |S_u x S_v| / det; area element r dr dphi */
                wt[k] = r * (r2 / NR) * (alpha / NA) / fabs(det);
            }
    }
    osdm_eval_output out = {NULL, du, dv, NULL, NULL, NULL};
    if ((st = osdm_spline_evaluate(s, np + nd, faces, uv, ctrl, 3, &out, 0, err))) goto done;
    double total = 0, disk = 0;
    for (int i = 0; i < np; ++i) total += wt[i] * cross_norm(du + 3 * i, dv + 3 * i);
    for (int i = np; i < np + nd; ++i) disk += wt[i] * cross_norm(du + 3 * i, dv + 3 * i);
    *fraction = total > 0 ? disk / total : 0;
done:
    free(ctrl);
    free(faces);
    free(uv);
    free(wt);
    free(du);
    free(dv);
    return st;
}
