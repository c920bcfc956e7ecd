/* test_meshes.h: generated triangle meshes of known topology, and the shared meshes, for the tests. */
#ifndef OSDM_TEST_MESHES_H
#define OSDM_TEST_MESHES_H

#include "mesh.h"

typedef struct test_mesh {
    int nv, nf;
    double *pos; /* 3 * nv */
    int *tri;    /* 3 * nf */
} test_mesh;

test_mesh tm_tetrahedron(void);
test_mesh tm_octahedron(void);
/* Torus of revolution: nu segments around the axis (radius R), nv around the tube (radius r). */
test_mesh tm_torus(int nu, int nv, double R, double r);
/* Chain of g tori (g >= 1) joined by tubes: a closed surface of genus g. */
test_mesh tm_torus_chain(int g, int nu, int nv);
/* Flat disk: a centre vertex and `rings` rings of `sectors` vertices. */
test_mesh tm_disk(int rings, int sectors);
/* Flat annulus between radii 1 and 2. */
test_mesh tm_annulus(int rings, int sectors);
/* Flat n x n grid of unit squares on [0,n]^2, each split along a diagonal. */
test_mesh tm_grid(int n);
/* Disjoint union (b's indices shifted, b's positions moved by `shift` in x). */
test_mesh tm_union(const test_mesh *a, const test_mesh *b, double shift);
void tm_free(test_mesh *t);

/* osdm_mesh_create on a test mesh; returns NULL (and fills err) on failure. */
osdm_mesh *tm_build(const test_mesh *t, osdm_error *err);
/* Path of a mesh in ../shared/meshes. */
const char *tm_shared_path(const char *name, char *buf, int size);
/* The mesh of ../shared/meshes/name (.obj, else OFF); NULL (err filled) on failure. */
osdm_mesh *tm_load_shared(const char *name, osdm_error *err);

#endif
