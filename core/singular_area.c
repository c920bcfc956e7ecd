/* singular_area.c: osdm_spline_singular_area_fraction (osdm_spline.h): the share
 * of the spline surface's area inside the fills' singular disks, by quadrature
 * on the spline of the mesh's own positions. */
#include <math.h>
#include <stdlib.h>

#include "error.h"
#include "patch.h"
#include "spline_face.h"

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
    const double *pos = osdm_mesh_positions(m);
    const int nf = osdm_spline_num_faces(s);
    int nfill = 0; /* faces with a fill */
    for (int f = 0; f < nf; ++f) nfill += osdm_spline_patch_type(s, f) == OSDM_PATCH_FILL;
    if (!pos || nfill == 0) return OSDM_OK;
    /* whole surface: the 3-point Gauss rule per evaluable face; disks: a barycentric midpoint
     * grid (G^2 subtriangles) on every fill face, the points inside a disk (spline_face.h) */
    enum { G = 24 };
    const int ncp = osdm_spline_num_control_points(s);
    int np = 0;
    for (int f = 0; f < nf; ++f) np += 3 * osdm_spline_face_evaluable(s, f);
    const int nd = nfill * G * G;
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
    for (int f = 0; f < nf; ++f) {
        if (!osdm_spline_face_evaluable(s, f)) continue;
        for (int i = 0; i < 3; ++i, ++k) {
            faces[k] = f;
            uv[2 * k] = g[i][0];
            uv[2 * k + 1] = g[i][1];
            wt[k] = 1.0 / 6; /* |S_u x S_v| du dv over the unit triangle (area 1/2), 3 points */
        }
    }
    const int k0 = k;
    for (int f = 0; f < nf; ++f) {
        if (osdm_spline_patch_type(s, f) != OSDM_PATCH_FILL) continue;
        for (int a = 0; a < G; ++a)
            for (int b = 0; a + b < G; ++b)
                for (int up = 0; up < 2 && a + b + up < G; ++up) {
                    /* centroid of the lower (up = 0) or upper subtriangle of cell (a, b) */
                    const double u = (a + (up ? 2.0 : 1.0) / 3) / G, v = (b + (up ? 2.0 : 1.0) / 3) / G;
                    if (!osdm_spline_face_in_disk(s, f, u, v)) continue;
                    faces[k] = f;
                    uv[2 * k] = u;
                    uv[2 * k + 1] = v;
                    wt[k] = 0.5 / (G * G);
                    ++k;
                }
    }
    osdm_eval_output out = {NULL, du, dv, NULL, NULL, NULL};
    if ((st = osdm_spline_evaluate(s, k, faces, uv, ctrl, 3, &out, 0, err))) goto done;
    double total = 0, disk = 0;
    for (int i = 0; i < k0; ++i) total += wt[i] * cross_norm(du + 3 * i, dv + 3 * i);
    for (int i = k0; i < k; ++i) disk += wt[i] * cross_norm(du + 3 * i, dv + 3 * i);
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
