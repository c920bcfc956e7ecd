// test_om_topology_crosscheck.cpp: the topology osdm computes for every shared mesh,
// cross-checked against OpenMesh's own reader and half-edge traversal.
// OpenMesh's property containers trip gcc 12's -Wmaybe-uninitialized in their own templates.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <cstring>
#include <string>
#include <vector>

#include "osdm/osdm_io.h"
#include "osdm/osdm_mesh.h"

// cmocka last: its fail() macro clashes with std::basic_ios::fail.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

typedef OpenMesh::TriMesh_ArrayKernelT<> TriMesh;

struct Counts {
    int v = 0, e = 0, f = 0, loops = 0, comps = 0, genus = 0;
};

static Counts openmesh_counts(const std::string &path)
{
    TriMesh mesh;
    OpenMesh::IO::Options opt;
    if (!OpenMesh::IO::read_mesh(mesh, path, opt)) fail_msg("OpenMesh cannot read %s", path.c_str());
    Counts c;
    for (auto v : mesh.vertices())
        if (!mesh.is_isolated(v)) ++c.v;
    c.e = (int)mesh.n_edges();
    c.f = (int)mesh.n_faces();
    std::vector<char> seen(mesh.n_halfedges(), 0);
    for (auto h : mesh.halfedges()) {
        if (!mesh.is_boundary(h) || seen[h.idx()]) continue;
        ++c.loops;
        auto g = h;
        do {
            seen[g.idx()] = 1;
            g = mesh.next_halfedge_handle(g);
        } while (g != h);
    }
    std::vector<int> comp(mesh.n_faces(), -1);
    for (auto f0 : mesh.faces()) {
        if (comp[f0.idx()] >= 0) continue;
        std::vector<TriMesh::FaceHandle> stack{f0};
        comp[f0.idx()] = c.comps;
        while (!stack.empty()) {
            auto f = stack.back();
            stack.pop_back();
            for (auto g : mesh.ff_range(f))
                if (comp[g.idx()] < 0) {
                    comp[g.idx()] = c.comps;
                    stack.push_back(g);
                }
        }
        ++c.comps;
    }
    c.genus = (2 * c.comps - (c.v - c.e + c.f) - c.loops) / 2;
    return c;
}

static void test_crosscheck(void **)
{
    const char *names[] = {"spot.obj",   "bunny.off",      "torus.off",  "knot.obj",
                           "rocker_arm.off", "eight.off",  "3holes.off", "fertility.off",
                           "eight.hole.off", "face.off",   "decimated-knight.off"};
    for (const char *name : names) {
        std::string path = std::string(OSDM_SHARED_MESHES) + "/" + name;
        Counts om = openmesh_counts(path);
        osdm_mesh_arrays a;
        osdm_error err{};
        bool obj = std::strstr(name, ".obj") != nullptr;
        osdm_status st = obj ? osdm_read_obj(path.c_str(), nullptr, &a, &err)
                             : osdm_read_off(path.c_str(), nullptr, &a, &err);
        if (st) fail_msg("%s: %s", name, err.message);
        osdm_mesh_desc d{a.num_vertices, a.positions, a.num_faces, a.face_sizes, a.face_vertices};
        osdm_mesh *m = nullptr;
        if (osdm_mesh_create(&d, &m, &err)) fail_msg("%s: %s", name, err.message);
        osdm_component_info t = osdm_mesh_totals(m);
        print_message("%-22s osdm V%d E%d F%d b%d c%d g%d | OpenMesh V%d E%d F%d b%d c%d g%d\n", name,
                      t.vertices, t.edges, t.faces, t.boundary_loops, osdm_mesh_num_components(m), t.genus,
                      om.v, om.e, om.f, om.loops, om.comps, om.genus);
        assert_int_equal(t.vertices, om.v);
        assert_int_equal(t.edges, om.e);
        assert_int_equal(t.faces, om.f);
        assert_int_equal(t.boundary_loops, om.loops);
        assert_int_equal(osdm_mesh_num_components(m), om.comps);
        assert_int_equal(t.genus, om.genus);
        osdm_mesh_destroy(m);
        osdm_mesh_arrays_free(&a);
    }
}

int main()
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_crosscheck)};
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
