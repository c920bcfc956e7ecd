/* mesh.c: building a validated, consistently oriented half-edge triangle mesh from
 * plain arrays: fan triangulation, validation (each failure its own status),
 * re-orientation, components and boundary loops. */
#include "mesh.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

typedef struct edge_key {
    int a, b; /* a < b */
    int h;
} edge_key;

static int cmp_edge_key(const void *pa, const void *pb)
{
    const edge_key *x = pa, *y = pb;
    if (x->a != y->a) return x->a < y->a ? -1 : 1;
    if (x->b != y->b) return x->b < y->b ? -1 : 1;
    return (x->h > y->h) - (x->h < y->h);
}

typedef struct tri_key {
    int v[3]; /* sorted */
    int t;
} tri_key;

static int cmp_tri_key(const void *pa, const void *pb)
{
    const tri_key *x = pa, *y = pb;
    for (int k = 0; k < 3; ++k)
        if (x->v[k] != y->v[k]) return x->v[k] < y->v[k] ? -1 : 1;
    return (x->t > y->t) - (x->t < y->t);
}

void osdm_mesh_destroy(osdm_mesh *m)
{
    if (!m) return;
    free(m->pos);
    free(m->tri);
    free(m->tri_poly);
    free(m->twin);
    free(m->he_edge);
    free(m->edge_he);
    free(m->vert_he);
    free(m->tri_comp);
    free(m->vert_comp);
    free(m->comp);
    free(m->loop_offset);
    free(m->loop_he);
    free(m->loop_comp);
    free(m);
}

/* Pairs half-edges of the same undirected edge; fills twin, he_edge, edge_he, ne.
 * Fails on an edge of more than two faces. keys is scratch of 3*nf entries. */
static osdm_status pair_edges(osdm_mesh *m, edge_key *keys, osdm_error *err)
{
    const int nh = 3 * m->nf;
    for (int h = 0; h < nh; ++h) {
        int a = m->tri[h], b = m->tri[osdm_he_next(h)];
        keys[h].a = a < b ? a : b;
        keys[h].b = a < b ? b : a;
        keys[h].h = h;
    }
    qsort(keys, (size_t)nh, sizeof *keys, cmp_edge_key);
    int ne = 0;
    for (int i = 0; i < nh;) {
        int j = i + 1;
        while (j < nh && keys[j].a == keys[i].a && keys[j].b == keys[i].b) ++j;
        if (j - i > 2)
            return osdm_fail(err, OSDM_ERR_NONMANIFOLD_EDGE,
                             "non-manifold edge (%d, %d): shared by %d faces (input face %d among them)",
                             keys[i].a, keys[i].b, j - i, m->tri_poly[osdm_he_face(keys[i].h)]);
        int h0 = keys[i].h;
        m->he_edge[h0] = ne;
        m->twin[h0] = -1;
        m->edge_he[ne] = h0;
        if (j - i == 2) {
            int h1 = keys[i + 1].h;
            m->twin[h0] = h1;
            m->twin[h1] = h0;
            m->he_edge[h1] = ne;
        }
        ++ne;
        i = j;
    }
    m->ne = ne;
    return OSDM_OK;
}

/* Input checks on the descriptor: sizes, indices, coordinates; counts triangles. */
static osdm_status check_desc(const osdm_mesh_desc *d, int *ntri_out, osdm_error *err)
{
    if (!d) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "mesh descriptor is NULL");
    if (d->num_vertices < 0 || d->num_faces < 0)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "negative vertex or face count");
    if (d->num_vertices == 0 || d->num_faces == 0)
        return osdm_fail(err, OSDM_ERR_EMPTY_MESH, "empty mesh: %d vertices, %d faces",
                         d->num_vertices, d->num_faces);
    if (!d->face_vertices)
        return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "mesh descriptor has NULL arrays");
    long long ntri = 0, nidx = 0;
    for (int f = 0; f < d->num_faces; ++f) {
        int k = d->face_sizes ? d->face_sizes[f] : 3;
        if (k < 3)
            return osdm_fail(err, OSDM_ERR_FACE_SIZE, "face %d has %d corners (at least 3 needed)", f, k);
        ntri += k - 2;
        nidx += k;
        if (ntri > INT32_MAX / 3 || nidx > INT32_MAX)
            return osdm_fail(err, OSDM_ERR_LIMIT, "too many triangles (more than %d)", INT32_MAX / 3);
    }
    long long at = 0;
    for (int f = 0; f < d->num_faces; ++f) {
        int k = d->face_sizes ? d->face_sizes[f] : 3;
        for (int c = 0; c < k; ++c, ++at) {
            int v = d->face_vertices[at];
            if (v < 0 || v >= d->num_vertices)
                return osdm_fail(err, OSDM_ERR_INDEX_RANGE,
                                 "face %d corner %d: vertex index %d out of range [0, %d)", f, c, v,
                                 d->num_vertices);
        }
    }
    for (int v = 0; d->positions && v < d->num_vertices; ++v)
        for (int k = 0; k < 3; ++k)
            if (!isfinite(d->positions[3 * v + k]))
                return osdm_fail(err, OSDM_ERR_NONFINITE, "vertex %d has a non-finite coordinate", v);
    *ntri_out = (int)ntri;
    return OSDM_OK;
}

static osdm_status check_degenerate(const osdm_mesh *m, osdm_error *err)
{
    for (int t = 0; t < m->nf; ++t) {
        const int *c = m->tri + 3 * t;
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2])
            return osdm_fail(err, OSDM_ERR_DEGENERATE_FACE,
                             "face %d is degenerate: triangle %d repeats a vertex (%d, %d, %d)",
                             m->tri_poly[t], t, c[0], c[1], c[2]);
        if (!m->pos) continue;
        const double *p0 = m->pos + 3 * c[0], *p1 = m->pos + 3 * c[1], *p2 = m->pos + 3 * c[2];
        double e1[3], e2[3], e3[3], n[3];
        for (int k = 0; k < 3; ++k) {
            e1[k] = p1[k] - p0[k];
            e2[k] = p2[k] - p0[k];
            e3[k] = p2[k] - p1[k];
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double l1 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2];
        double l2 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
        double l3 = e3[0] * e3[0] + e3[1] * e3[1] + e3[2] * e3[2];
        double lmax = fmax(l1, fmax(l2, l3));
        double area2 = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        /* |e1 x e2| / longest^2 is about the sine of the smallest angle: 1e-12 is zero area. */
        if (!(area2 > 1e-12 * lmax))
            return osdm_fail(err, OSDM_ERR_DEGENERATE_FACE,
                             "face %d is degenerate: triangle %d (%d, %d, %d) has zero area",
                             m->tri_poly[t], t, c[0], c[1], c[2]);
    }
    return OSDM_OK;
}

static osdm_status check_duplicates(const osdm_mesh *m, osdm_error *err)
{
    tri_key *keys = malloc(sizeof *keys * (size_t)m->nf);
    if (!keys) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int t = 0; t < m->nf; ++t) {
        int a = m->tri[3 * t], b = m->tri[3 * t + 1], c = m->tri[3 * t + 2], s;
        if (a > b) { s = a; a = b; b = s; }
        if (b > c) { s = b; b = c; c = s; }
        if (a > b) { s = a; a = b; b = s; }
        keys[t].v[0] = a;
        keys[t].v[1] = b;
        keys[t].v[2] = c;
        keys[t].t = t;
    }
    qsort(keys, (size_t)m->nf, sizeof *keys, cmp_tri_key);
    osdm_status st = OSDM_OK;
    for (int i = 1; i < m->nf; ++i)
        if (memcmp(keys[i].v, keys[i - 1].v, sizeof keys[i].v) == 0) {
            st = osdm_fail(err, OSDM_ERR_DUPLICATE_FACE,
                           "faces %d and %d are duplicates (vertices %d, %d, %d)",
                           m->tri_poly[keys[i - 1].t], m->tri_poly[keys[i].t], keys[i].v[0],
                           keys[i].v[1], keys[i].v[2]);
            break;
        }
    free(keys);
    return st;
}

/* Components by BFS over twins; orients each consistently, keeping the orientation
 * of the majority of its input triangles. Needs twin from pair_edges. */
static osdm_status orient_components(osdm_mesh *m, int *queue, signed char *flip, osdm_error *err)
{
    for (int t = 0; t < m->nf; ++t) m->tri_comp[t] = -1;
    m->ncomp = 0;
    for (int seed = 0; seed < m->nf; ++seed) {
        if (m->tri_comp[seed] >= 0) continue;
        int c = m->ncomp++, head = 0, tail = 0, nflip = 0, ncomp_tri = 0;
        m->tri_comp[seed] = c;
        flip[seed] = 0;
        queue[tail++] = seed;
        while (head < tail) {
            int t = queue[head++];
            ++ncomp_tri;
            nflip += flip[t];
            for (int k = 0; k < 3; ++k) {
                int h = 3 * t + k, g = m->twin[h];
                if (g < 0) continue;
                int u = osdm_he_face(g);
                /* Same direction on both sides means opposite orientations. */
                int same_dir = osdm_he_origin(m, h) == osdm_he_origin(m, g);
                signed char want = (signed char)(same_dir ? !flip[t] : flip[t]);
                if (m->tri_comp[u] < 0) {
                    m->tri_comp[u] = c;
                    flip[u] = want;
                    queue[tail++] = u;
                } else if (flip[u] != want) {
                    return osdm_fail(err, OSDM_ERR_NONORIENTABLE,
                                     "non-orientable component: no consistent orientation around face %d",
                                     m->tri_poly[u]);
                }
            }
        }
        if (2 * nflip > ncomp_tri)
            for (int i = 0; i < tail; ++i) flip[queue[i]] = (signed char)!flip[queue[i]];
    }
    m->nreoriented = 0;
    for (int t = 0; t < m->nf; ++t)
        if (flip[t]) {
            int s = m->tri[3 * t + 1];
            m->tri[3 * t + 1] = m->tri[3 * t + 2];
            m->tri[3 * t + 2] = s;
            ++m->nreoriented;
        }
    return OSDM_OK;
}

/* Outgoing half-edge per vertex, and the pinched-vertex check: the triangles around
 * each vertex must form a single fan. */
static osdm_status build_vertex_fans(osdm_mesh *m, int *deg, osdm_error *err)
{
    for (int v = 0; v < m->nv; ++v) {
        m->vert_he[v] = -1;
        deg[v] = 0;
    }
    for (int h = 0; h < 3 * m->nf; ++h) {
        int v = m->tri[h];
        ++deg[v];
        if (m->twin[h] < 0) {
            if (m->vert_he[v] >= 0 && m->twin[m->vert_he[v]] < 0)
                return osdm_fail(err, OSDM_ERR_NONMANIFOLD_VERTEX,
                                 "non-manifold vertex %d: pinched (its faces form several fans)", v);
            m->vert_he[v] = h;
        } else if (m->vert_he[v] < 0) {
            m->vert_he[v] = h;
        }
    }
    m->nv_used = 0;
    for (int v = 0; v < m->nv; ++v) {
        int h0 = m->vert_he[v];
        if (h0 < 0) continue;
        ++m->nv_used;
        int count = 0, h = h0;
        do {
            ++count;
            h = osdm_he_rotate_ccw(m, h);
        } while (h >= 0 && h != h0 && count <= deg[v]);
        if (count != deg[v])
            return osdm_fail(err, OSDM_ERR_NONMANIFOLD_VERTEX,
                             "non-manifold vertex %d: pinched (its faces form several fans)", v);
    }
    return OSDM_OK;
}

static osdm_status build_components_and_loops(osdm_mesh *m, osdm_error *err)
{
    m->comp = calloc((size_t)m->ncomp, sizeof *m->comp);
    if (!m->comp) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    for (int v = 0; v < m->nv; ++v) {
        m->vert_comp[v] = m->vert_he[v] >= 0 ? m->tri_comp[osdm_he_face(m->vert_he[v])] : -1;
        if (m->vert_comp[v] >= 0) m->comp[m->vert_comp[v]].vertices++;
    }
    for (int t = 0; t < m->nf; ++t) m->comp[m->tri_comp[t]].faces++;
    int nbhe = 0;
    for (int e = 0; e < m->ne; ++e) {
        m->comp[m->tri_comp[osdm_he_face(m->edge_he[e])]].edges++;
        nbhe += m->twin[m->edge_he[e]] < 0;
    }
    m->loop_he = malloc(sizeof *m->loop_he * (size_t)(nbhe + 1));
    m->loop_offset = malloc(sizeof *m->loop_offset * (size_t)(nbhe + 1));
    m->loop_comp = malloc(sizeof *m->loop_comp * (size_t)(nbhe + 1));
    unsigned char *seen = calloc((size_t)3 * m->nf, 1);
    if (!m->loop_he || !m->loop_offset || !m->loop_comp || !seen) {
        free(seen);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    int at = 0;
    m->nloops = 0;
    m->loop_offset[0] = 0;
    for (int h0 = 0; h0 < 3 * m->nf; ++h0) {
        if (m->twin[h0] >= 0 || seen[h0]) continue;
        int h = h0;
        do {
            seen[h] = 1;
            m->loop_he[at++] = h;
            h = m->vert_he[osdm_he_dest(m, h)]; /* the unique outgoing boundary half-edge */
        } while (h != h0 && at <= nbhe);
        int c = m->tri_comp[osdm_he_face(h0)];
        m->loop_comp[m->nloops] = c;
        m->comp[c].boundary_loops++;
        m->loop_offset[++m->nloops] = at;
    }
    free(seen);
    for (int c = 0; c < m->ncomp; ++c) {
        osdm_component_info *ci = &m->comp[c];
        ci->euler_characteristic = ci->vertices - ci->edges + ci->faces;
        ci->genus = (2 - ci->euler_characteristic - ci->boundary_loops) / 2;
    }
    return OSDM_OK;
}

osdm_status osdm_mesh_create(const osdm_mesh_desc *d, osdm_mesh **out, osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "output pointer is NULL");
    *out = NULL;
    int ntri = 0;
    osdm_status st = check_desc(d, &ntri, err);
    if (st) return st;

    osdm_mesh *m = calloc(1, sizeof *m);
    if (!m) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    m->nv = d->num_vertices;
    m->nf = ntri;
    m->npoly = d->num_faces;
    const size_t nh = (size_t)3 * (size_t)ntri;
    m->pos = d->positions ? malloc(sizeof *m->pos * 3 * (size_t)m->nv) : NULL;
    m->tri = malloc(sizeof *m->tri * nh);
    m->tri_poly = malloc(sizeof *m->tri_poly * (size_t)ntri);
    m->twin = malloc(sizeof *m->twin * nh);
    m->he_edge = malloc(sizeof *m->he_edge * nh);
    m->edge_he = malloc(sizeof *m->edge_he * nh);
    m->vert_he = malloc(sizeof *m->vert_he * (size_t)m->nv);
    m->tri_comp = malloc(sizeof *m->tri_comp * (size_t)ntri);
    m->vert_comp = malloc(sizeof *m->vert_comp * (size_t)m->nv);
    edge_key *keys = malloc(sizeof *keys * nh);
    int *scratch = malloc(sizeof *scratch * ((size_t)ntri > (size_t)m->nv ? (size_t)ntri : (size_t)m->nv));
    signed char *flip = malloc((size_t)ntri);
    if ((d->positions && !m->pos) || !m->tri || !m->tri_poly || !m->twin || !m->he_edge || !m->edge_he || !m->vert_he ||
        !m->tri_comp || !m->vert_comp || !keys || !scratch || !flip) {
        st = osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory for a mesh of %d triangles", ntri);
        goto done;
    }
    if (m->pos) memcpy(m->pos, d->positions, sizeof *m->pos * 3 * (size_t)m->nv);
    {
        int t = 0;
        long long at = 0;
        for (int f = 0; f < d->num_faces; ++f) {
            int k = d->face_sizes ? d->face_sizes[f] : 3;
            const int *fv = d->face_vertices + at;
            for (int j = 1; j + 1 < k; ++j, ++t) {
                m->tri[3 * t] = fv[0];
                m->tri[3 * t + 1] = fv[j];
                m->tri[3 * t + 2] = fv[j + 1];
                m->tri_poly[t] = f;
            }
            at += k;
        }
    }
    if ((st = check_degenerate(m, err))) goto done;
    if ((st = check_duplicates(m, err))) goto done;
    if ((st = pair_edges(m, keys, err))) goto done;
    if ((st = orient_components(m, scratch, flip, err))) goto done;
    if (m->nreoriented && (st = pair_edges(m, keys, err))) goto done;
    if ((st = build_vertex_fans(m, scratch, err))) goto done;
    if ((st = build_components_and_loops(m, err))) goto done;
done:
    free(keys);
    free(scratch);
    free(flip);
    if (st) {
        osdm_mesh_destroy(m);
        return st;
    }
    *out = m;
    return OSDM_OK;
}

int osdm_mesh_num_vertices(const osdm_mesh *m) { return m->nv; }
int osdm_mesh_num_used_vertices(const osdm_mesh *m) { return m->nv_used; }
int osdm_mesh_num_triangles(const osdm_mesh *m) { return m->nf; }
int osdm_mesh_num_edges(const osdm_mesh *m) { return m->ne; }
int osdm_mesh_num_input_faces(const osdm_mesh *m) { return m->npoly; }
int osdm_mesh_num_reoriented_faces(const osdm_mesh *m) { return m->nreoriented; }
const double *osdm_mesh_positions(const osdm_mesh *m) { return m->pos; }
const int *osdm_mesh_triangles(const osdm_mesh *m) { return m->tri; }
const int *osdm_mesh_triangle_faces(const osdm_mesh *m) { return m->tri_poly; }
int osdm_mesh_num_components(const osdm_mesh *m) { return m->ncomp; }
const int *osdm_mesh_triangle_components(const osdm_mesh *m) { return m->tri_comp; }
int osdm_mesh_num_boundary_loops(const osdm_mesh *m) { return m->nloops; }

osdm_component_info osdm_mesh_component(const osdm_mesh *m, int c)
{
    osdm_component_info none = {0, 0, 0, 0, 0, 0};
    return (c >= 0 && c < m->ncomp) ? m->comp[c] : none;
}

osdm_component_info osdm_mesh_totals(const osdm_mesh *m)
{
    osdm_component_info s = {0, 0, 0, 0, 0, 0};
    for (int c = 0; c < m->ncomp; ++c) {
        s.vertices += m->comp[c].vertices;
        s.edges += m->comp[c].edges;
        s.faces += m->comp[c].faces;
        s.boundary_loops += m->comp[c].boundary_loops;
        s.euler_characteristic += m->comp[c].euler_characteristic;
        s.genus += m->comp[c].genus;
    }
    return s;
}
