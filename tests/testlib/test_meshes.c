/* test_meshes.c: generated triangle meshes of known topology for the tests, and the
 * shared meshes loaded. */
#include "test_meshes.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "osdm/osdm_io.h"

#define TM_PI 3.14159265358979323846

static test_mesh tm_alloc(int nv, int nf)
{
    test_mesh t;
    t.nv = nv;
    t.nf = nf;
    t.pos = calloc((size_t)3 * (size_t)nv, sizeof *t.pos);
    t.tri = calloc((size_t)3 * (size_t)nf, sizeof *t.tri);
    return t;
}

void tm_free(test_mesh *t)
{
    free(t->pos);
    free(t->tri);
    memset(t, 0, sizeof *t);
}

static void set3(double *p, double x, double y, double z) { p[0] = x; p[1] = y; p[2] = z; }
static void tri3(int *t, int a, int b, int c) { t[0] = a; t[1] = b; t[2] = c; }

test_mesh tm_tetrahedron(void)
{
    test_mesh t = tm_alloc(4, 4);
    set3(t.pos + 0, 1, 1, 1);
    set3(t.pos + 3, 1, -1, -1);
    set3(t.pos + 6, -1, 1, -1);
    set3(t.pos + 9, -1, -1, 1);
    tri3(t.tri + 0, 0, 1, 2);
    tri3(t.tri + 3, 0, 3, 1);
    tri3(t.tri + 6, 0, 2, 3);
    tri3(t.tri + 9, 1, 3, 2);
    return t;
}

test_mesh tm_octahedron(void)
{
    test_mesh t = tm_alloc(6, 8);
    set3(t.pos + 0, 1, 0, 0);
    set3(t.pos + 3, -1, 0, 0);
    set3(t.pos + 6, 0, 1, 0);
    set3(t.pos + 9, 0, -1, 0);
    set3(t.pos + 12, 0, 0, 1);
    set3(t.pos + 15, 0, 0, -1);
    int f[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (int i = 0; i < 8; ++i) tri3(t.tri + 3 * i, f[i][0], f[i][1], f[i][2]);
    return t;
}

test_mesh tm_torus(int nu, int nv, double R, double r)
{
    test_mesh t = tm_alloc(nu * nv, 2 * nu * nv);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            double a = 2 * TM_PI * i / nu, b = 2 * TM_PI * j / nv;
            set3(t.pos + 3 * (i * nv + j), (R + r * cos(b)) * cos(a), (R + r * cos(b)) * sin(a), r * sin(b));
        }
    int k = 0;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            int i1 = (i + 1) % nu, j1 = (j + 1) % nv;
            int a = i * nv + j, b = i1 * nv + j, c = i1 * nv + j1, d = i * nv + j1;
            tri3(t.tri + 3 * k++, a, b, c);
            tri3(t.tri + 3 * k++, a, c, d);
        }
    return t;
}

test_mesh tm_torus_chain(int g, int nu, int nv)
{
    /* Tori side by side along x, odd ones mirrored (and their triangles reversed, so
     * the surface stays consistently oriented). Neighbours are joined by a short tube
     * between the quads (0, 0) that face each other, after removing those quads; the
     * far side of torus i (i > 0, even) uses quad (nu/2, 0). */
    const double R = 2, r = 0.7;
    test_mesh one = tm_torus(nu, nv, R, r);
    int per = one.nv;
    test_mesh t = tm_alloc(g * per, g * one.nf + (g - 1) * 8);
    int k = 0;
    for (int i = 0; i < g; ++i) {
        int mirrored = i % 2;
        for (int v = 0; v < per; ++v) {
            double *p = t.pos + 3 * (i * per + v);
            const double *q = one.pos + 3 * v;
            /* Unmirrored tori face +x with quad 0, mirrored ones face -x with it. */
            set3(p, (mirrored ? -q[0] : q[0]) + (i / 2) * 4 * (R + r) * 1.02 + mirrored * 2 * (R + r) * 1.02,
                 q[1], q[2]);
        }
        for (int f = 0; f < one.nf; ++f) {
            int quad = f / 2, qi = quad / nv, qj = quad % nv;
            /* Hole towards the right neighbour: quad 0 if unmirrored, nu/2 if mirrored;
             * towards the left neighbour: the other one. */
            int right_q = mirrored ? nu / 2 : 0, left_q = mirrored ? 0 : nu / 2;
            int hole = (qj == 0) && ((i + 1 < g && qi == right_q) || (i > 0 && qi == left_q));
            if (hole) continue;
            int a = one.tri[3 * f] + i * per, b = one.tri[3 * f + 1] + i * per, c = one.tri[3 * f + 2] + i * per;
            if (mirrored) tri3(t.tri + 3 * k++, a, c, b);
            else tri3(t.tri + 3 * k++, a, b, c);
        }
    }
    for (int i = 0; i + 1 < g; ++i) {
        int qa = i % 2 ? nu / 2 : 0, qb = i % 2 ? nu / 2 : 0; /* both tori use the same quad index */
        int a[4] = {qa * nv, ((qa + 1) % nu) * nv, ((qa + 1) % nu) * nv + 1, qa * nv + 1};
        int b[4] = {qb * nv, ((qb + 1) % nu) * nv, ((qb + 1) % nu) * nv + 1, qb * nv + 1};
        for (int s = 0; s < 4; ++s) {
            int a0 = a[s] + i * per, a1 = a[(s + 1) % 4] + i * per;
            int b0 = b[s] + (i + 1) * per, b1 = b[(s + 1) % 4] + (i + 1) * per;
            if (i % 2) {
                tri3(t.tri + 3 * k++, a0, b1, a1);
                tri3(t.tri + 3 * k++, a0, b0, b1);
            } else {
                tri3(t.tri + 3 * k++, a0, a1, b1);
                tri3(t.tri + 3 * k++, a0, b1, b0);
            }
        }
    }
    t.nf = k;
    tm_free(&one);
    return t;
}

static test_mesh polar(int rings, int sectors, int with_centre)
{
    int nv = rings * sectors + with_centre;
    int nf = (rings - 1) * sectors * 2 + with_centre * sectors;
    test_mesh t = tm_alloc(nv, nf);
    double r0 = with_centre ? 0 : 1, dr = with_centre ? 1.0 / rings : 1.0 / (rings - 1);
    if (with_centre) set3(t.pos, 0, 0, 0);
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < sectors; ++j) {
            double rad = r0 + dr * (i + with_centre), a = 2 * TM_PI * (j + 0.5 * (i % 2)) / sectors;
            set3(t.pos + 3 * (with_centre + i * sectors + j), rad * cos(a), rad * sin(a), 0);
        }
    int k = 0;
    if (with_centre)
        for (int j = 0; j < sectors; ++j) tri3(t.tri + 3 * k++, 0, 1 + j, 1 + (j + 1) % sectors);
    for (int i = 0; i + 1 < rings; ++i)
        for (int j = 0; j < sectors; ++j) {
            int j1 = (j + 1) % sectors, o = with_centre;
            int a = o + i * sectors + j, b = o + (i + 1) * sectors + j, c = o + (i + 1) * sectors + j1,
                d = o + i * sectors + j1;
            tri3(t.tri + 3 * k++, a, b, c);
            tri3(t.tri + 3 * k++, a, c, d);
        }
    return t;
}

test_mesh tm_disk(int rings, int sectors) { return polar(rings, sectors, 1); }
test_mesh tm_annulus(int rings, int sectors) { return polar(rings, sectors, 0); }

test_mesh tm_grid(int n)
{
    test_mesh t = tm_alloc((n + 1) * (n + 1), 2 * n * n);
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) set3(t.pos + 3 * (i * (n + 1) + j), j, i, 0);
    int k = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            int a = i * (n + 1) + j, b = a + 1, c = a + n + 2, d = a + n + 1;
            if ((i + j) % 2) {
                tri3(t.tri + 3 * k++, a, b, c);
                tri3(t.tri + 3 * k++, a, c, d);
            } else {
                tri3(t.tri + 3 * k++, a, b, d);
                tri3(t.tri + 3 * k++, b, c, d);
            }
        }
    return t;
}

test_mesh tm_union(const test_mesh *a, const test_mesh *b, double shift)
{
    test_mesh t = tm_alloc(a->nv + b->nv, a->nf + b->nf);
    memcpy(t.pos, a->pos, sizeof *t.pos * 3 * (size_t)a->nv);
    memcpy(t.tri, a->tri, sizeof *t.tri * 3 * (size_t)a->nf);
    for (int v = 0; v < b->nv; ++v)
        set3(t.pos + 3 * (a->nv + v), b->pos[3 * v] + shift, b->pos[3 * v + 1], b->pos[3 * v + 2]);
    for (int i = 0; i < 3 * b->nf; ++i) t.tri[3 * a->nf + i] = b->tri[i] + a->nv;
    return t;
}

osdm_mesh *tm_build(const test_mesh *t, osdm_error *err)
{
    osdm_mesh_desc d = {t->nv, t->pos, t->nf, NULL, t->tri};
    osdm_mesh *m = NULL;
    if (osdm_mesh_create(&d, &m, err) != OSDM_OK) return NULL;
    return m;
}

const char *tm_shared_path(const char *name, char *buf, int size)
{
    snprintf(buf, (size_t)size, "%s/%s", OSDM_SHARED_MESHES, name);
    return buf;
}

osdm_mesh *tm_load_shared(const char *name, osdm_error *err)
{
    char path[1024];
    tm_shared_path(name, path, sizeof path);
    osdm_mesh_arrays a;
    osdm_status st = strstr(name, ".obj") ? osdm_read_obj(path, NULL, &a, err) : osdm_read_off(path, NULL, &a, err);
    if (st) return NULL;
    osdm_mesh_desc d = {a.num_vertices, a.positions, a.num_faces, a.face_sizes, a.face_vertices};
    osdm_mesh *m = NULL;
    osdm_mesh_create(&d, &m, err);
    osdm_mesh_arrays_free(&a);
    return m;
}
