/* fuzz_topology.c: libFuzzer harness for validation and topology from arbitrary
 * arrays: the bytes (format in fuzz_arrays.h, at most 1024 vertices and faces) go
 * to osdm_mesh_create; a refusal must carry an input-class status and a one-line
 * message, an accepted mesh must have the half-edge structure and per-component
 * Euler characteristic and genus (an integer >= 0) of fuzz_common.h. Then
 * osdm_homology_compute (core/topology.h) must give 2g + max(b - 1, 0) generators
 * per component, each a closed vertex path in its component, each dual cycle a
 * closed path of faces (through the outside of an open component) whose 1-form is
 * closed and has period +-delta_ij on loop i. Mesh and homology are computed twice
 * and must agree bit for bit. Any violation aborts.
 */
#include "fuzz_arrays.h"
#include "fuzz_common.h"
#include "topology.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int same_ints(const int *a, const int *b, size_t n) { return n == 0 || memcmp(a, b, n * sizeof *a) == 0; }

static void check_homology(const osdm_mesh *m, const osdm_homology *h)
{
    int expected = 0;
    for (int c = 0; c < m->ncomp; ++c) {
        const osdm_component_info *ci = &m->comp[c];
        expected += 2 * ci->genus + (ci->boundary_loops > 1 ? ci->boundary_loops - 1 : 0);
    }
    FUZZ_CHECKF(h->nloops == expected, "%d generators, expected %d", h->nloops, expected);
    const int n = h->nloops;
    if (n == 0) return;
    FUZZ_CHECK(h->loop_offset[0] == 0 && h->dual_offset[0] == 0);
    const int nn = m->nf + m->ncomp; /* dual nodes: faces, then one outside per component */
    double *omega = calloc((size_t)m->ne, sizeof *omega);
    FUZZ_CHECK(omega);
    for (int i = 0; i < n; ++i) {
        const int c = h->loop_comp[i];
        FUZZ_CHECK(c >= 0 && c < m->ncomp);
        /* The loop: edge k joins loop_vert[k] to loop_vert[k + 1], cyclically. */
        const int lb = h->loop_offset[i], le = h->loop_offset[i + 1];
        FUZZ_CHECKF(le - lb >= 2, "loop %d has %d edges", i, le - lb);
        for (int k = lb; k < le; ++k) {
            int e = h->loop_edge[k], a = h->loop_vert[k], b = h->loop_vert[k + 1 < le ? k + 1 : lb];
            FUZZ_CHECK(e >= 0 && e < m->ne && a >= 0 && a < m->nv && b >= 0 && b < m->nv);
            FUZZ_CHECK(h->loop_sign[k] == 1 || h->loop_sign[k] == -1);
            int he = m->edge_he[e], o = osdm_he_origin(m, he), d = osdm_he_dest(m, he);
            if (h->loop_sign[k] < 0) {
                int s = o;
                o = d;
                d = s;
            }
            FUZZ_CHECKF(o == a && d == b, "loop %d is not closed at position %d", i, k - lb);
            FUZZ_CHECK(m->vert_comp[a] == c);
        }
        /* The dual cycle: crossing e with sign +1 goes from face(edge_he[e]) to its
         * other side; it must come back where it started. */
        const int db = h->dual_offset[i], de = h->dual_offset[i + 1];
        FUZZ_CHECKF(de - db >= 1, "dual cycle %d is empty", i);
        int start = -1, at = -1;
        for (int k = db; k < de; ++k) {
            int e = h->dual_edge[k];
            FUZZ_CHECK(e >= 0 && e < m->ne);
            FUZZ_CHECK(h->dual_sign[k] == 1 || h->dual_sign[k] == -1);
            int he = m->edge_he[e], left = osdm_he_face(he);
            int right = m->twin[he] >= 0 ? osdm_he_face(m->twin[he]) : m->nf + m->tri_comp[left];
            int from = h->dual_sign[k] > 0 ? left : right, to = h->dual_sign[k] > 0 ? right : left;
            FUZZ_CHECK(m->tri_comp[left] == c && from >= 0 && from < nn && to >= 0 && to < nn);
            if (k == db) start = from;
            else FUZZ_CHECKF(from == at, "dual cycle %d is broken at position %d", i, k - db);
            at = to;
        }
        FUZZ_CHECKF(at == start, "dual cycle %d is not closed", i);
    }
    /* The 1-form of dual cycle j: closed on every face, period +-delta_ij on loop i. */
    for (int j = 0; j < n; ++j) {
        memset(omega, 0, sizeof *omega * (size_t)m->ne);
        for (int k = h->dual_offset[j]; k < h->dual_offset[j + 1]; ++k) omega[h->dual_edge[k]] += h->dual_sign[k];
        for (int t = 0; t < m->nf; ++t) {
            double s = 0;
            for (int q = 0; q < 3; ++q) {
                int he = 3 * t + q, e = m->he_edge[he];
                s += m->edge_he[e] == he ? omega[e] : -omega[e];
            }
            FUZZ_CHECKF(s == 0, "the 1-form of dual cycle %d is not closed on face %d", j, t);
        }
        for (int i = 0; i < n; ++i) {
            double p = 0;
            for (int k = h->loop_offset[i]; k < h->loop_offset[i + 1]; ++k) p += h->loop_sign[k] * omega[h->loop_edge[k]];
            FUZZ_CHECKF(i == j ? (p == 1 || p == -1) : p == 0, "period of form %d on loop %d is %g", j, i, p);
        }
    }
    free(omega);
}

static void check_same_homology(const osdm_homology *a, const osdm_homology *b)
{
    FUZZ_CHECK(a->nloops == b->nloops);
    const int n = a->nloops;
    if (n == 0) return;
    size_t nl = (size_t)a->loop_offset[n], nd = (size_t)a->dual_offset[n];
    FUZZ_CHECK(same_ints(a->loop_comp, b->loop_comp, (size_t)n) &&
               same_ints(a->loop_offset, b->loop_offset, (size_t)n + 1) &&
               same_ints(a->dual_offset, b->dual_offset, (size_t)n + 1));
    FUZZ_CHECK(same_ints(a->loop_vert, b->loop_vert, nl) && same_ints(a->loop_edge, b->loop_edge, nl) &&
               memcmp(a->loop_sign, b->loop_sign, nl) == 0);
    FUZZ_CHECK(same_ints(a->dual_edge, b->dual_edge, nd) && memcmp(a->dual_sign, b->dual_sign, nd) == 0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_reader r = {data, size, 0};
    fuzz_mesh fm;
    if (!fuzz_mesh_decode(&r, 1024, 1024, &fm)) {
        fuzz_mesh_free(&fm);
        return 0;
    }
    osdm_mesh *m1 = NULL, *m2 = NULL;
    osdm_error e1, e2;
    memset(&e1, 0, sizeof e1);
    memset(&e2, 0, sizeof e2);
    osdm_status s1 = osdm_mesh_create(&fm.desc, &m1, &e1);
    fuzz_note("mesh", s1, &e1);
    fuzz_check_error(s1, &e1, 2);
    FUZZ_CHECK((s1 == OSDM_OK) == (m1 != NULL));
    osdm_status s2 = osdm_mesh_create(&fm.desc, &m2, &e2);
    FUZZ_CHECK(s1 == s2 && strcmp(e1.message, e2.message) == 0);
    if (m1) {
        fuzz_check_mesh(m1, &fm.desc);
        size_t nh = 3 * (size_t)m1->nf;
        FUZZ_CHECK(m1->nf == m2->nf && m1->ne == m2->ne && m1->ncomp == m2->ncomp && m1->nloops == m2->nloops &&
                   m1->nreoriented == m2->nreoriented);
        FUZZ_CHECK(same_ints(m1->tri, m2->tri, nh) && same_ints(m1->twin, m2->twin, nh) &&
                   same_ints(m1->he_edge, m2->he_edge, nh) && same_ints(m1->edge_he, m2->edge_he, (size_t)m1->ne) &&
                   same_ints(m1->vert_he, m2->vert_he, (size_t)m1->nv) &&
                   same_ints(m1->loop_he, m2->loop_he, (size_t)m1->loop_offset[m1->nloops]));

        osdm_homology h1, h2;
        osdm_status t1 = osdm_homology_compute(m1, &h1, &e1);
        FUZZ_CHECKF(t1 == OSDM_OK, "homology failed on a valid mesh: %s", e1.message);
        fuzz_note("homology", t1, &e1);
        check_homology(m1, &h1);
        osdm_status t2 = osdm_homology_compute(m2, &h2, &e2);
        FUZZ_CHECK(t2 == OSDM_OK);
        check_same_homology(&h1, &h2);
        osdm_homology_free(&h1);
        osdm_homology_free(&h2);
    }
    osdm_mesh_destroy(m1);
    osdm_mesh_destroy(m2);
    fuzz_mesh_free(&fm);
    return 0;
}
