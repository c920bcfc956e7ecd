/* fuzz_common.h: what the libFuzzer harnesses share: the invariant check that
 * aborts (so libFuzzer records the input), checks of an osdm_error record, of
 * parsed osdm_mesh_arrays and of a validated osdm_mesh's half-edge structure,
 * and byte-exact comparison of two parses (determinism).
 *
 * Header-only (static functions); C, also included from the C++ harness. The
 * harnesses may look at core's internal structures (mesh.h) on purpose.
 */
#ifndef OSDM_FUZZ_COMMON_H
#define OSDM_FUZZ_COMMON_H

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh.h"
#include "osdm/osdm_error.h"
#include "osdm/osdm_io.h"
#include "osdm/osdm_mesh.h"

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2), noreturn))
#endif
static inline void fuzz_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("fuzz invariant violated: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    abort();
}

#define FUZZ_CHECK(cond)                                                 \
    do {                                                                 \
        if (!(cond)) fuzz_fail("%s:%d: %s", __FILE__, __LINE__, #cond); \
    } while (0)
/* The variant with a message (the condition is printed first). */
#define FUZZ_CHECKF(cond, fmt, ...)                                                        \
    do {                                                                                   \
        if (!(cond)) fuzz_fail("%s:%d: %s: " fmt, __FILE__, __LINE__, #cond, __VA_ARGS__); \
    } while (0)

/* OSDM_FUZZ_STRICT=1 in the environment: also the checks that known, reported and
 * not yet fixed bugs violate (see pending/README.md); the fuzz tests run without. */
static inline int fuzz_strict(void)
{
    static int v = -1;
    if (v < 0) v = getenv("OSDM_FUZZ_STRICT") != NULL;
    return v;
}

/* OSDM_FUZZ_VERBOSE=1 in the environment: one line per stage on stderr (what an
 * input reaches), for checking seeds and regressions by hand. */
static inline int fuzz_verbose(void)
{
    static int v = -1;
    if (v < 0) v = getenv("OSDM_FUZZ_VERBOSE") != NULL;
    return v;
}

static inline void fuzz_note(const char *stage, osdm_status st, const osdm_error *err)
{
    if (fuzz_verbose()) fprintf(stderr, "fuzz: %s: %s%s%s\n", stage, osdm_status_name(st), st ? ": " : "", st ? err->message : "");
}

/* An osdm_error after a call that returned st: status recorded, a NUL-terminated
 * one-line message (non-empty on failure), and a status of the given class
 * (osdm_status_class: 2 input, 3 numerical; 0 accepts input or numerical). */
static inline void fuzz_check_error(osdm_status st, const osdm_error *err, int want_class)
{
    FUZZ_CHECKF(err->status == st, "status %d, error record says %d", (int)st, (int)err->status);
    const char *nul = (const char *)memchr(err->message, '\0', OSDM_ERROR_MESSAGE_SIZE);
    FUZZ_CHECK(nul != NULL);
    size_t n = (size_t)(nul - err->message);
    FUZZ_CHECKF(!memchr(err->message, '\n', n) && !memchr(err->message, '\r', n), "message '%s' is not one line",
                err->message);
    if (st == OSDM_OK) return;
    FUZZ_CHECKF(n > 0, "status %s without a message", osdm_status_name(st));
    FUZZ_CHECKF(st != OSDM_ERR_OUT_OF_MEMORY && st != OSDM_ERR_INVALID_ARGUMENT, "unexpected %s: %s",
                osdm_status_name(st), err->message);
    int cls = osdm_status_class(st);
    if (want_class)
        FUZZ_CHECKF(cls == want_class, "%s (class %d, wanted %d): %s", osdm_status_name(st), cls, want_class,
                    err->message);
    else
        FUZZ_CHECKF(cls == 2 || cls == 3, "%s (class %d): %s", osdm_status_name(st), cls, err->message);
}

/* A reader's output: empty on failure, well formed on success. */
static inline void fuzz_check_arrays(osdm_status st, const osdm_mesh_arrays *a)
{
    if (st != OSDM_OK) {
        FUZZ_CHECK(a->num_vertices == 0 && a->num_faces == 0 && !a->positions && !a->face_sizes &&
                   !a->face_vertices);
        return;
    }
    FUZZ_CHECK(a->num_vertices >= 0 && a->num_faces > 0 && a->face_sizes && a->face_vertices);
    FUZZ_CHECK(a->num_vertices == 0 || a->positions);
    long long at = 0;
    for (int f = 0; f < a->num_faces; ++f) {
        FUZZ_CHECKF(a->face_sizes[f] >= 3, "face %d has %d corners", f, a->face_sizes[f]);
        for (int c = 0; c < a->face_sizes[f]; ++c, ++at) {
            int v = a->face_vertices[at];
            FUZZ_CHECKF(v >= 0 && v < a->num_vertices, "face %d corner %d: index %d of %d vertices", f, c, v,
                        a->num_vertices);
        }
    }
    /* Reading every position makes ASan check the whole array exists. */
    volatile double sink = 0;
    for (long long i = 0; i < 3LL * a->num_vertices; ++i) sink += a->positions[i] * 0;
    (void)sink;
}

static inline long long fuzz_arrays_corners(const osdm_mesh_arrays *a)
{
    long long n = 0;
    for (int f = 0; f < a->num_faces; ++f) n += a->face_sizes[f];
    return n;
}

/* Two reads of the same bytes: the same status, message and (bit for bit) arrays. */
static inline void fuzz_check_same(osdm_status s1, const osdm_error *e1, const osdm_mesh_arrays *a1, osdm_status s2,
                            const osdm_error *e2, const osdm_mesh_arrays *a2)
{
    FUZZ_CHECKF(s1 == s2, "status %d then %d", (int)s1, (int)s2);
    FUZZ_CHECKF(strcmp(e1->message, e2->message) == 0, "message '%s' then '%s'", e1->message, e2->message);
    if (s1 != OSDM_OK) return;
    FUZZ_CHECK(a1->num_vertices == a2->num_vertices && a1->num_faces == a2->num_faces);
    FUZZ_CHECK(memcmp(a1->positions, a2->positions, sizeof(double) * 3 * (size_t)a1->num_vertices) == 0);
    FUZZ_CHECK(memcmp(a1->face_sizes, a2->face_sizes, sizeof(int) * (size_t)a1->num_faces) == 0);
    FUZZ_CHECK(memcmp(a1->face_vertices, a2->face_vertices, sizeof(int) * (size_t)fuzz_arrays_corners(a1)) == 0);
}

/* The structure osdm_mesh_create promises (osdm_mesh.h, mesh.h) for the
 * descriptor it was given. */
static inline void fuzz_check_mesh(const osdm_mesh *m, const osdm_mesh_desc *d)
{
    FUZZ_CHECK(m->nv == d->num_vertices && m->npoly == d->num_faces);
    FUZZ_CHECK(osdm_mesh_num_vertices(m) == m->nv && osdm_mesh_num_triangles(m) == m->nf &&
               osdm_mesh_num_edges(m) == m->ne && osdm_mesh_num_input_faces(m) == m->npoly &&
               osdm_mesh_num_components(m) == m->ncomp && osdm_mesh_num_boundary_loops(m) == m->nloops);
    FUZZ_CHECK((d->positions != NULL) == (m->pos != NULL));
    if (m->pos) FUZZ_CHECK(memcmp(m->pos, d->positions, sizeof(double) * 3 * (size_t)m->nv) == 0);
    /* Fan triangulation in order: input face f of k corners gives k - 2 consecutive
     * triangles on (v0, vj, vj+1), j = 1..k-2, possibly re-oriented (two corners swapped). */
    {
        int t = 0;
        long long at = 0;
        for (int f = 0; f < d->num_faces; ++f) {
            int k = d->face_sizes ? d->face_sizes[f] : 3;
            const int *fv = d->face_vertices + at;
            for (int j = 1; j + 1 < k; ++j, ++t) {
                FUZZ_CHECKF(t < m->nf, "more fan triangles than the mesh's %d", m->nf);
                FUZZ_CHECK(m->tri_poly[t] == f);
                const int *c = m->tri + 3 * t;
                int want[3] = {fv[0], fv[j], fv[j + 1]};
                int same = c[0] == want[0] && c[1] == want[1] && c[2] == want[2];
                int flipped = c[0] == want[0] && c[1] == want[2] && c[2] == want[1];
                FUZZ_CHECKF(same || flipped, "triangle %d (%d %d %d) is not a fan triangle of face %d", t, c[0],
                            c[1], c[2], f);
            }
            at += k;
        }
        FUZZ_CHECKF(t == m->nf, "%d fan triangles, the mesh has %d", t, m->nf);
    }
    FUZZ_CHECK(m->nreoriented >= 0 && m->nreoriented <= m->nf);
    /* Half-edges: twins are involutive and opposite (consistent orientation). */
    const int nh = 3 * m->nf;
    int nbhe = 0;
    for (int h = 0; h < nh; ++h) {
        int g = m->twin[h], e = m->he_edge[h];
        FUZZ_CHECK(e >= 0 && e < m->ne);
        FUZZ_CHECK(m->edge_he[e] == h || m->edge_he[e] == g);
        if (g < 0) {
            FUZZ_CHECK(m->edge_he[e] == h);
            ++nbhe;
            continue;
        }
        FUZZ_CHECK(g < nh && g != h && m->twin[g] == h && m->he_edge[g] == e);
        FUZZ_CHECKF(osdm_he_origin(m, g) == osdm_he_dest(m, h) && osdm_he_dest(m, g) == osdm_he_origin(m, h),
                    "half-edges %d and %d are twins but not opposite", h, g);
        FUZZ_CHECK(m->tri_comp[osdm_he_face(h)] == m->tri_comp[osdm_he_face(g)]);
    }
    for (int e = 0; e < m->ne; ++e) FUZZ_CHECK(m->he_edge[m->edge_he[e]] == e);
    /* Vertices: one outgoing half-edge each (the boundary one on the boundary). */
    int used = 0;
    for (int v = 0; v < m->nv; ++v) {
        int h = m->vert_he[v];
        if (h < 0) {
            FUZZ_CHECK(m->vert_comp[v] == -1);
            continue;
        }
        ++used;
        FUZZ_CHECK(h < nh && osdm_he_origin(m, h) == v);
        FUZZ_CHECK(m->vert_comp[v] == m->tri_comp[osdm_he_face(h)]);
    }
    for (int h = 0; h < nh; ++h)
        if (m->twin[h] < 0) FUZZ_CHECKF(m->twin[m->vert_he[m->tri[h]]] < 0, "vertex %d on the boundary", m->tri[h]);
    FUZZ_CHECK(used == m->nv_used && osdm_mesh_num_used_vertices(m) == used);
    /* Boundary loops: closed chains of boundary half-edges covering all of them. */
    FUZZ_CHECK(m->nloops >= 0 && m->loop_offset[0] == 0 && m->loop_offset[m->nloops] == nbhe);
    for (int l = 0; l < m->nloops; ++l) {
        int b = m->loop_offset[l], e = m->loop_offset[l + 1];
        FUZZ_CHECK(e - b >= 3);
        for (int k = b; k < e; ++k) {
            int h = m->loop_he[k], n = m->loop_he[k + 1 < e ? k + 1 : b];
            FUZZ_CHECK(h >= 0 && h < nh && m->twin[h] < 0);
            FUZZ_CHECK(osdm_he_dest(m, h) == osdm_he_origin(m, n));
            FUZZ_CHECK(m->tri_comp[osdm_he_face(h)] == m->loop_comp[l]);
        }
    }
    /* Components: Euler characteristic, genus = (2 - chi - b) / 2, an integer >= 0. */
    FUZZ_CHECK(m->ncomp >= 1);
    osdm_component_info sum = {0, 0, 0, 0, 0, 0};
    int *vc = (int *)calloc((size_t)m->ncomp, sizeof *vc), *fc = (int *)calloc((size_t)m->ncomp, sizeof *fc),
        *bc = (int *)calloc((size_t)m->ncomp, sizeof *bc);
    FUZZ_CHECK(vc && fc && bc);
    for (int t = 0; t < m->nf; ++t) {
        FUZZ_CHECK(m->tri_comp[t] >= 0 && m->tri_comp[t] < m->ncomp);
        fc[m->tri_comp[t]]++;
    }
    for (int v = 0; v < m->nv; ++v)
        if (m->vert_comp[v] >= 0) vc[m->vert_comp[v]]++;
    for (int l = 0; l < m->nloops; ++l) bc[m->loop_comp[l]]++;
    for (int c = 0; c < m->ncomp; ++c) {
        osdm_component_info ci = osdm_mesh_component(m, c);
        FUZZ_CHECK(ci.vertices == vc[c] && ci.faces == fc[c] && ci.boundary_loops == bc[c] && ci.faces > 0);
        FUZZ_CHECK(ci.euler_characteristic == ci.vertices - ci.edges + ci.faces);
        int twice_genus = 2 - ci.euler_characteristic - ci.boundary_loops;
        FUZZ_CHECKF(twice_genus >= 0 && twice_genus % 2 == 0, "component %d: chi %d, %d boundary loops", c,
                    ci.euler_characteristic, ci.boundary_loops);
        FUZZ_CHECK(ci.genus == twice_genus / 2);
        /* 3F = 2E - (boundary edges) per component. */
        sum.vertices += ci.vertices;
        sum.edges += ci.edges;
        sum.faces += ci.faces;
        sum.boundary_loops += ci.boundary_loops;
        sum.euler_characteristic += ci.euler_characteristic;
        sum.genus += ci.genus;
    }
    free(vc);
    free(fc);
    free(bc);
    osdm_component_info tot = osdm_mesh_totals(m);
    FUZZ_CHECK(memcmp(&tot, &sum, sizeof tot) == 0);
    FUZZ_CHECK(sum.vertices == m->nv_used && sum.edges == m->ne && sum.faces == m->nf &&
               sum.boundary_loops == m->nloops);
    FUZZ_CHECK(3 * m->nf == 2 * m->ne - nbhe);
}

/* osdm_mesh_create on parsed arrays, with the checks above. */
static inline void fuzz_mesh_from_arrays(const osdm_mesh_arrays *a)
{
    osdm_mesh_desc d = {a->num_vertices, a->positions, a->num_faces, a->face_sizes, a->face_vertices};
    osdm_mesh *m = NULL;
    osdm_error err;
    memset(&err, 0, sizeof err);
    osdm_status st = osdm_mesh_create(&d, &m, &err);
    fuzz_note("mesh", st, &err);
    fuzz_check_error(st, &err, 2);
    FUZZ_CHECK((st == OSDM_OK) == (m != NULL));
    if (m) fuzz_check_mesh(m, &d);
    osdm_mesh_destroy(m);
}

#endif
