/* fuzz_arrays.h: the byte format of the array harnesses (fuzz_topology.c,
 * fuzz_spline.c) and its decoder; seedgen.c writes it. All little-endian; bytes
 * past the end of the input read as 0.
 *
 *   u8  flags    bit 0: no positions (topology only, equilateral metric)
 *                bit 1: no face sizes (all triangles)
 *   u8  opt[3]   harness options (fuzz_spline.c: degree, atlas, knots, points)
 *   u16 nv       vertex count, taken modulo (max_vertices + 1): 0 is allowed
 *   u16 nf       face count, modulo (max_faces + 1)
 *   i16 pos[3 nv]        (unless flag 0) coordinate = value / 256, except
 *                        0x7FF8..0x7FFF: NaN, +Inf, -Inf, 1e300, -1e300, 1e-300,
 *                        DBL_MAX, the smallest subnormal
 *   u8  size[nf]         (unless flag 1) corners = value & 7 (0..2 are invalid)
 *   u16 index[sum size]  below 0xFFF0: value modulo nv; 0xFFF0..0xFFFF: -1, nv,
 *                        nv + 1, -2, INT_MIN, INT_MAX, -nv, 2 nv, then value - 0xFFF0
 *                        (unreduced, out of range when nv <= 8)
 *   ...                  the rest: harness specific (fuzz_spline.c: points)
 */
#ifndef OSDM_FUZZ_ARRAYS_H
#define OSDM_FUZZ_ARRAYS_H

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "osdm/osdm_mesh.h"

enum { FUZZ_ARRAYS_HEADER = 8, FUZZ_NO_POSITIONS = 1, FUZZ_ALL_TRIANGLES = 2, FUZZ_COORD_SPECIAL = 0x7FF8,
       FUZZ_INDEX_SPECIAL = 0xFFF0 };
#define FUZZ_COORD_SCALE 256.0

typedef struct fuzz_reader {
    const uint8_t *p;
    size_t n, at;
} fuzz_reader;

static inline unsigned fuzz_u8(fuzz_reader *r) { return r->at < r->n ? r->p[r->at++] : 0u; }
static inline unsigned fuzz_u16(fuzz_reader *r)
{
    unsigned lo = fuzz_u8(r);
    return lo | fuzz_u8(r) << 8;
}

typedef struct fuzz_mesh {
    unsigned flags, opt[3];
    int nv, nf;
    double *pos;
    int *fsize;
    int *fv;
    osdm_mesh_desc desc;
} fuzz_mesh;

static inline double fuzz_coord(unsigned u)
{
    int v = u >= 0x8000 ? (int)u - 0x10000 : (int)u;
    if (v < FUZZ_COORD_SPECIAL) return v / FUZZ_COORD_SCALE;
    static const double special[8] = {NAN, INFINITY, -INFINITY, 1e300, -1e300, 1e-300, DBL_MAX, 4.9406564584124654e-324};
    return special[v - FUZZ_COORD_SPECIAL];
}

static inline int fuzz_index(unsigned u, int nv)
{
    if (u < FUZZ_INDEX_SPECIAL) return nv > 0 ? (int)(u % (unsigned)nv) : (int)u;
    switch (u - FUZZ_INDEX_SPECIAL) {
    case 0: return -1;
    case 1: return nv;
    case 2: return nv + 1;
    case 3: return -2;
    case 4: return INT_MIN;
    case 5: return INT_MAX;
    case 6: return -nv;
    case 7: return 2 * nv;
    default: return (int)(u - FUZZ_INDEX_SPECIAL);
    }
}

/* Decodes a mesh of at most max_v vertices and max_f faces; r is left after it.
 * Returns 0 on allocation failure. */
static inline int fuzz_mesh_decode(fuzz_reader *r, int max_v, int max_f, fuzz_mesh *m)
{
    m->flags = fuzz_u8(r);
    for (int i = 0; i < 3; ++i) m->opt[i] = fuzz_u8(r);
    m->nv = (int)(fuzz_u16(r) % (unsigned)(max_v + 1));
    m->nf = (int)(fuzz_u16(r) % (unsigned)(max_f + 1));
    m->pos = NULL;
    m->fsize = NULL;
    m->fv = NULL;
    if (!(m->flags & FUZZ_NO_POSITIONS)) {
        m->pos = (double *)malloc(sizeof(double) * (3 * (size_t)m->nv + 1));
        if (!m->pos) return 0;
        for (int i = 0; i < 3 * m->nv; ++i) m->pos[i] = fuzz_coord(fuzz_u16(r));
    }
    size_t ncorners = 3 * (size_t)m->nf;
    if (!(m->flags & FUZZ_ALL_TRIANGLES)) {
        m->fsize = (int *)malloc(sizeof(int) * ((size_t)m->nf + 1));
        if (!m->fsize) return 0;
        ncorners = 0;
        for (int f = 0; f < m->nf; ++f) ncorners += (size_t)(m->fsize[f] = (int)(fuzz_u8(r) & 7));
    }
    m->fv = (int *)malloc(sizeof(int) * (ncorners + 1));
    if (!m->fv) return 0;
    for (size_t i = 0; i < ncorners; ++i) m->fv[i] = fuzz_index(fuzz_u16(r), m->nv);
    osdm_mesh_desc d = {m->nv, m->pos, m->nf, m->fsize, m->fv};
    m->desc = d;
    return 1;
}

static inline void fuzz_mesh_free(fuzz_mesh *m)
{
    free(m->pos);
    free(m->fsize);
    free(m->fv);
    m->pos = NULL;
    m->fsize = NULL;
    m->fv = NULL;
}

#endif
