/* zero_sites.c: the bend score of each vertex as a site for a zero of the form
 * (zero_sites.h). */
#include "zero_sites.h"

#include <math.h>
#include <stdlib.h>

/* Unit normal and area of face t. */
static double face_normal(const osdm_mesh *m, int t, double n[3])
{
    osdm_mesh_tri_cross(m->pos, m->tri[3 * t], m->tri[3 * t + 1], m->tri[3 * t + 2], n);
    const double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (l > 0)
        for (int k = 0; k < 3; ++k) n[k] /= l;
    return 0.5 * l;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

osdm_status osdm_zero_site_scores(const osdm_mesh *m, int comp, double *score, osdm_error *err)
{
    if (!m->pos) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "zero sites need vertex positions");
    double *bend = malloc(sizeof(double) * (size_t)(m->ne + 1)), *sorted = malloc(sizeof(double) * (size_t)(m->ne + 1));
    if (!bend || !sorted) {
        free(bend);
        free(sorted);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    int ns = 0;
    for (int e = 0; e < m->ne; ++e) {
        const int h = m->edge_he[e], g = m->twin[h];
        bend[e] = 0;
        if (g < 0 || m->tri_comp[h / 3] != comp) continue;
        double na[3], nb[3];
        const double aa = face_normal(m, h / 3, na), ab = face_normal(m, g / 3, nb);
        const double len = osdm_mesh_he_length(m, h);
        const double c = na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2];
        const double height = 2 * fmin(aa, ab) / len;
        bend[e] = height > 0 ? acos(fmax(-1.0, fmin(1.0, c))) / height : INFINITY;
        sorted[ns++] = bend[e];
    }
    qsort(sorted, (size_t)ns, sizeof *sorted, cmp_double);
    const double p95 = ns ? sorted[(int)(0.95 * (ns - 1))] : 0;
    free(sorted);
    for (int v = 0; v < m->nv; ++v) {
        if (m->vert_comp[v] != comp) continue;
        double worst = 0;
        const int h0 = m->vert_he[v];
        int h = h0;
        do {
            for (int c = 0; c < 3; ++c) worst = fmax(worst, bend[m->he_edge[3 * (h / 3) + c]]);
            h = osdm_he_rotate_ccw(m, h);
        } while (h >= 0 && h != h0);
        score[v] = p95 > 0 ? worst / p95 : (worst > 0 ? INFINITY : 0);
    }
    free(bend);
    return OSDM_OK;
}
