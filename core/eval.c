/* eval.c: batched evaluation of the spline on control-point data
 * (osdm_spline_evaluate): local Bezier points and fill polynomials of the faces used, then points
 * split over threads (OpenMP when available), one workspace per thread. Every
 * point is computed by the same code whatever the thread count, so results are
 * bit-identical for any number of threads. Workspaces come from the spline's pool, so that
 * repeated calls do not allocate and first-touch scratch again. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "error.h"
#include "patch.h"
#include "spline_face.h"

osdm_status osdm_spline_evaluate(const osdm_spline *s, int npoints, const int *faces, const double *uv,
                                 const double *control, int ncomp, const osdm_eval_output *out, int threads,
                                 osdm_error *err)
{
    if (!s || !out || npoints < 0 || ncomp < 1 || !control || (npoints > 0 && (!faces || !uv)))
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "evaluate: NULL argument, npoints < 0 or ncomp < 1");
    const osdm_patch_table *t = osdm_spline_patch_table(s);
    const int nf = osdm_spline_num_faces(s), nc = t->ncoef;
    for (int i = 0; i < npoints; ++i) {
        if (faces[i] < 0 || faces[i] >= nf)
            return osdm_fail(err, OSDM_ERR_INDEX_RANGE, "evaluate: point %d: face %d outside [0, %d)", i, faces[i], nf);
        if (!isfinite(uv[2 * i]) || !isfinite(uv[2 * i + 1]))
            return osdm_fail(err, OSDM_ERR_NONFINITE, "evaluate: point %d: (u, v) is not finite", i);
    }
    double *dst[6] = {out->P, out->Du, out->Dv, out->Duu, out->Duv, out->Dvv};
    const int nderiv = (dst[3] || dst[4] || dst[5]) ? 2 : ((dst[1] || dst[2]) ? 1 : 0);
    if (npoints == 0) return OSDM_OK;

    /* Bezier points of the cores of the faces used */
    int *bezoff = malloc(sizeof(int) * (size_t)(t->npatches > 0 ? t->npatches : 1));
    if (!bezoff) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int p = 0; p < t->npatches; ++p) bezoff[p] = -1;
    int nb = 0;
    for (int i = 0; i < npoints; ++i) {
        int p = t->patch_of_face[faces[i]];
        if (p >= 0 && bezoff[p] < 0 && t->patch[p].bez_off >= 0) bezoff[p] = nb++;
    }
    /* and the fill polynomials of the fill patches used */
    int *fcoff = malloc(sizeof(int) * (size_t)(t->npatches > 0 ? t->npatches : 1));
    int nfc = 0;
    if (fcoff) {
        for (int p = 0; p < t->npatches; ++p) fcoff[p] = -1;
        for (int i = 0; i < npoints; ++i) {
            int p = t->patch_of_face[faces[i]];
            if (p >= 0 && fcoff[p] < 0 && t->patch[p].fillp >= 0) fcoff[p] = nfc++;
        }
    }
    double *bez = malloc(sizeof(double) * ((size_t)nb * nc * ncomp + 1));
    int *used = malloc(sizeof(int) * (size_t)(nb + 1));
    double *fcs = malloc(sizeof(double) * ((size_t)nfc * OSDM_FILL_NMONO * ncomp + 1));
    int *fused = malloc(sizeof(int) * (size_t)(nfc + 1));
    if (!bez || !used || !fcoff || !fcs || !fused) {
        free(bezoff);
        free(bez);
        free(used);
        free(fcoff);
        free(fcs);
        free(fused);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    for (int p = 0; p < t->npatches; ++p) {
        if (bezoff[p] >= 0) used[bezoff[p]] = p;
        if (fcoff[p] >= 0) fused[fcoff[p]] = p;
    }

#ifdef _OPENMP
    int nt = threads > 0 ? threads : omp_get_max_threads();
    if (nt > npoints / 32 + 1) nt = npoints / 32 + 1;
#else
    (void)threads;
#endif
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(nt)
#endif
    for (int b = 0; b < nb; ++b)
        osdm_patch_bezier_points(t, used[b], control, ncomp, bez + (size_t)b * nc * ncomp);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(nt)
#endif
    for (int b = 0; b < nfc; ++b)
        osdm_patch_fill_points(t, fused[b], control, ncomp, fcs + (size_t)b * OSDM_FILL_NMONO * ncomp);

    int first_bad = npoints;        /* smallest point index on a non-evaluable face */
    osdm_status fail_st = OSDM_OK;  /* another failure (out of memory) */
    osdm_error fail_err = {OSDM_OK, ""};
#ifdef _OPENMP
#pragma omp parallel num_threads(nt)
#endif
    {
        osdm_error e = {OSDM_OK, ""};
        int slot = -1;
        double *tmp = malloc(sizeof(double) * 6 * (size_t)ncomp);
        double *pw = malloc(sizeof(double) * 6 * (size_t)(osdm_spline_max_patch_size(s) + 1)); /* face layer */
        osdm_patch_ws *ws = tmp && pw ? osdm_spline_acquire_ws(s, &slot, &e) : NULL;
        osdm_status st = !tmp || !pw ? osdm_fail(&e, OSDM_ERR_OUT_OF_MEMORY, "out of memory") : (ws ? OSDM_OK : e.status);
        int my_bad = npoints;
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
        for (int i = 0; i < npoints; ++i) {
            if (st) continue;
            const int p = t->patch_of_face[faces[i]];
            if (!osdm_spline_face_direct(s, faces[i]) && osdm_spline_face_evaluable(s, faces[i])) {
                /* a refined face or a pole's fill: through the face layer's basis weights */
                const int *cv;
                const int f = faces[i], ncv = osdm_spline_patch_vertices(s, f, &cv);
                st = osdm_spline_face_basis(s, f, uv[2 * i], uv[2 * i + 1], nderiv, pw, ws, &e);
                for (int d = 0; d < 6 && !st; ++d)
                    if (dst[d])
                        for (int c = 0; c < ncomp; ++c) {
                            double acc = 0;
                            for (int k = 0; k < ncv; ++k) acc += pw[d * ncv + k] * control[(size_t)cv[k] * ncomp + c];
                            dst[d][(size_t)i * ncomp + c] = acc;
                        }
                continue;
            }
            if (p < 0 || !osdm_spline_face_direct(s, faces[i])) {
                if (i < my_bad) my_bad = i;
                for (int d = 0; d < 6; ++d)
                    if (dst[d])
                        for (int c = 0; c < ncomp; ++c) dst[d][(size_t)i * ncomp + c] = NAN;
                continue;
            }
            const double *bz = bezoff[p] >= 0 ? bez + (size_t)bezoff[p] * nc * ncomp : NULL;
            const double *fc = fcoff[p] >= 0 ? fcs + (size_t)fcoff[p] * OSDM_FILL_NMONO * ncomp : NULL;
            st = osdm_patch_eval_pre(t, p, uv[2 * i], uv[2 * i + 1], nderiv, 0, control, ncomp, bz, fc, tmp, NULL, ws,
                                     &e);
            if (st) continue;
            for (int d = 0; d < 6; ++d)
                if (dst[d])
                    for (int c = 0; c < ncomp; ++c) dst[d][(size_t)i * ncomp + c] = tmp[(size_t)d * ncomp + c];
        }
#ifdef _OPENMP
#pragma omp critical(osdm_eval_merge)
#endif
        {
            if (my_bad < first_bad) first_bad = my_bad;
            if (st && !fail_st) {
                fail_st = st;
                fail_err = e;
            }
        }
        if (ws) osdm_spline_release_ws(s, slot, ws);
        free(tmp);
        free(pw);
    }
    free(bezoff);
    free(bez);
    free(used);
    free(fcoff);
    free(fcs);
    free(fused);
    if (fail_st) {
        if (err) *err = fail_err;
        return fail_st;
    }
    if (first_bad < npoints)
        return osdm_fail(err, OSDM_ERR_NOT_EVALUABLE, "face %d is not evaluable: %s", faces[first_bad],
                         osdm_patch_reason_text(t->reason[faces[first_bad]]));
    return OSDM_OK;
}
