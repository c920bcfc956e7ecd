/* patch_cells.c: the per-patch compiled evaluation data (dms_cells.h): built
 * for every patch once the patch table stands (osdm_patch_table_create calls
 * osdm_patch_cells_build last; a saved spline's chart by chart as they compile),
 * freed with the table. The evaluation that
 * uses it lives with the other evaluation functions in patch.c. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dms_cells.h"
#include "error.h"
#include "patch.h"

/* A point of the patch's core in (u, v): its incentre, if the core test accepts it. */
static int core_point(const osdm_patch_table *t, int p, double uv[2])
{
    const osdm_patch *P = &t->patch[p];
    if (P->bez_off < 0) return 0;
    const double *q = P->q;
    double len[3];
    for (int k = 0; k < 3; ++k) { /* the edge opposite corner k */
        const double *a = q + 2 * ((k + 1) % 3), *b = q + 2 * ((k + 2) % 3);
        len[k] = hypot(b[0] - a[0], b[1] - a[1]);
    }
    double s = len[0] + len[1] + len[2];
    if (!(s > 0)) return 0;
    uv[0] = len[1] / s;
    uv[1] = len[2] / s;
    return 1.0 - uv[0] - uv[1] > P->core_lo[0] && uv[0] > P->core_lo[1] && uv[1] > P->core_lo[2];
}

void osdm_patch_cells_free(osdm_patch_table *t)
{
    free(t->cells_chart_saved);
    t->cells_chart_saved = NULL;
    if (!t->cells) return;
    for (int p = 0; p < t->npatches; ++p) osdm_dms_cells_destroy(t->cells[p]);
    free(t->cells);
    t->cells = NULL;
    t->cells_bytes = 0;
}

/* The cells of patch p in chart domain dom (scratch s, bcp: max_ring * ncoef ints). */
static osdm_status patch_cells(const osdm_patch_table *t, int p, const osdm_dms_domain *dom,
                               osdm_dms_cells_scratch *s, int *bcp, osdm_dms_cells **out, osdm_error *err)
{
    const osdm_patch *P = &t->patch[p];
    double uv[2];
    const int has_core = core_point(t, p, uv);
    const osdm_chart *ch = &t->chart[P->chart];
    const int *rl = t->ring + P->ring_off;
    for (int j = 0; j < P->nring; ++j)
        for (int b = 0; b < t->ncoef; ++b) bcp[j * t->ncoef + b] = ch->cp[(size_t)rl[j] * t->ncoef + b];
    return osdm_dms_cells_create(dom, P->nring, rl, P->q, has_core ? uv : NULL, bcp, s, out, err);
}

size_t osdm_patch_cells_chart_bytes(const osdm_patch_table *t, int c)
{
    size_t b = 0;
    for (int p = 0; t->cells && p < t->npatches; ++p)
        if (t->patch[p].chart == c) b += osdm_dms_cells_bytes(t->cells[p]);
    return b;
}

osdm_status osdm_patch_cells_build_chart(const osdm_patch_table *t, int c, const osdm_dms_domain *dom,
                                         osdm_error *err)
{
    if (!t->cells) return OSDM_OK;
    osdm_dms_cells_scratch *s = NULL;
    osdm_status st = osdm_dms_cells_scratch_create(t->max_chart_nodes, &s, err);
    int *bcp = malloc(sizeof(int) * (size_t)(t->max_ring > 0 ? t->max_ring : 1) * t->ncoef);
    if (!st && !bcp) st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "patch cells: out of memory");
    for (int p = 0; p < t->npatches && !st; ++p)
        if (t->patch[p].chart == c) st = patch_cells(t, p, dom, s, bcp, &t->cells[p], err);
    free(bcp);
    osdm_dms_cells_scratch_destroy(s);
    if (!st && t->cells_chart_saved && osdm_patch_cells_chart_bytes(t, c) != t->cells_chart_saved[c])
        st = osdm_fail(err, OSDM_ERR_PARSE,
                       "saved spline corrupted or of a build with other cells: chart %d's cells take %zu bytes, the "
                       "file says %llu",
                       c, osdm_patch_cells_chart_bytes(t, c), t->cells_chart_saved[c]);
    if (st)
        for (int p = 0; p < t->npatches; ++p)
            if (t->patch[p].chart == c) {
                osdm_dms_cells_destroy(t->cells[p]);
                t->cells[p] = NULL;
            }
    return st;
}

osdm_status osdm_patch_cells_build(osdm_patch_table *t, int threads, const unsigned long long *saved_chart_bytes,
                                   osdm_error *err)
{
    t->cells = NULL;
    t->cells_bytes = 0;
    if (t->npatches == 0) return OSDM_OK;
    if (saved_chart_bytes) { /* lazy: built chart by chart as they compile (osdm_patch_cells_build_chart) */
        unsigned long long any = 0;
        for (int c = 0; c < t->ncharts; ++c) any |= saved_chart_bytes[c];
        if (!any) return OSDM_OK; /* saved without cells (osdm_spline_options.compact) */
        t->cells = calloc((size_t)t->npatches, sizeof *t->cells);
        t->cells_chart_saved = malloc(sizeof *t->cells_chart_saved * (size_t)(t->ncharts + 1));
        if (!t->cells || !t->cells_chart_saved) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "patch cells: out of memory");
        size_t b = sizeof *t->cells * (size_t)t->npatches;
        for (int c = 0; c < t->ncharts; ++c) {
            t->cells_chart_saved[c] = saved_chart_bytes[c];
            b += (size_t)saved_chart_bytes[c];
            t->workspace_bytes += ((size_t)t->chart[c].nodes + 1) * 6 * sizeof(double);
        }
        t->cells_bytes = b;
        t->bytes += b;
        return OSDM_OK;
    }
    osdm_dms_cells **cells = calloc((size_t)t->npatches, sizeof *cells);
    if (!cells) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "patch cells: out of memory");
    osdm_status st = OSDM_OK;
    osdm_error first = {OSDM_OK, ""};
#ifdef _OPENMP
    const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel num_threads(nt)
#else
    (void)threads;
#endif
    {
        osdm_error e = {OSDM_OK, ""};
        osdm_dms_cells_scratch *s = NULL;
        osdm_status my = osdm_dms_cells_scratch_create(t->max_chart_nodes, &s, &e);
        int *bcp = malloc(sizeof(int) * (size_t)(t->max_ring > 0 ? t->max_ring : 1) * t->ncoef);
        if (!bcp && !my) my = osdm_fail(&e, OSDM_ERR_OUT_OF_MEMORY, "patch cells: out of memory");
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 16)
#endif
        for (int p = 0; p < t->npatches; ++p) {
            if (my) continue;
            my = patch_cells(t, p, t->chart[t->patch[p].chart].dom, s, bcp, &cells[p], &e);
        }
        free(bcp);
        osdm_dms_cells_scratch_destroy(s);
#ifdef _OPENMP
#pragma omp critical(osdm_patch_cells)
#endif
        if (my && !st) {
            st = my;
            first = e;
        }
    }
    if (st) {
        for (int p = 0; p < t->npatches; ++p) osdm_dms_cells_destroy(cells[p]);
        free(cells);
        if (err) *err = first;
        return st;
    }
    t->cells = cells;
    size_t b = sizeof *cells * (size_t)t->npatches;
    for (int p = 0; p < t->npatches; ++p) b += osdm_dms_cells_bytes(cells[p]);
    t->cells_bytes = b;
    t->bytes += b;
    /* osdm_dms_workspace: the cells' zeroed value array, 6 doubles per node */
    for (int c = 0; c < t->ncharts; ++c)
        t->workspace_bytes += ((size_t)osdm_dms_num_nodes(t->chart[c].dom) + 1) * 6 * sizeof(double);
    return OSDM_OK;
}
