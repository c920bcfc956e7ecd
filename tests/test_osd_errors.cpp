// test_osd_errors.cpp: failures of the osd_manifold factories: null from Create, a
// message through the settable Far error callback, never a crash or an exception:
// no domainPositions, empty / malformed descriptors, the invalid meshes OpenSubdiv
// accepts (../shared/meshes/bad: non-orientable, non-manifold, pinched), NaN
// positions; warnings for ignored creases / holes; the default callback.
#include "osd_manifold/far/meshFileRefiner.h"
#include "osd_manifold/far/patchTableFactory.h"
#include "osd_manifold/far/topologyDescriptor.h"
#include "osd_manifold/far/topologyRefinerFactory.h"
#include "osd_manifold/meshFile.h"
#include "test_osd_util.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

// cmocka last: its fail() macro clashes with std::basic_ios::fail.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

namespace Far = OsdManifold::Far;
using osdtest::Messages;

namespace {

bool lastErrorContains(const char *what)
{
    if (Messages::errors().empty()) return false;
    return Messages::errors().back().find(what) != std::string::npos;
}

Far::TopologyRefiner *createFromFile(const char *name)
{
    char path[1024];
    tm_shared_path(name, path, (int)sizeof path);
    osdm_mesh_arrays a;
    osdm_error err;
    if (osdm_read_mesh_file(path, NULL, &a, &err) != OSDM_OK) fail_msg("cannot read %s: %s", path, err.message);
    std::vector<float> pos((size_t)a.num_vertices * 3);
    for (size_t i = 0; i < pos.size(); ++i) pos[i] = (float)a.positions[i];
    Far::TopologyDescriptor d;
    d.numVertices = a.num_vertices;
    d.numFaces = a.num_faces;
    d.numVertsPerFace = a.face_sizes;
    d.vertIndicesPerFace = a.face_vertices;
    d.domainPositions = pos.data();
    Far::TopologyRefiner *r = Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(
        d, Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Options(OsdManifold::Sdc::SCHEME_LOOP));
    osdm_mesh_arrays_free(&a);
    return r;
}

int setup(void **)
{
    Messages::install();
    return 0;
}
int teardown(void **)
{
    Messages::uninstall();
    return 0;
}

// No domainPositions: the domain metric is equilateral, and Create succeeds.
void test_no_domain_positions(void **)
{
    osdtest::Mesh m = osdtest::Torus();
    Messages::errors().clear();
    std::unique_ptr<Far::TopologyRefiner> r(osdtest::CreateRefiner(m, false));
    assert_non_null(r.get());
    assert_int_equal(Messages::errors().size(), 0);
    assert_int_equal(r->GetNumVerticesTotal(), (int)m.pos.size() / 3);
}

void test_malformed_descriptors(void **)
{
    Far::TopologyDescriptor d; // empty
    float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    d.domainPositions = pos;
    Messages::errors().clear();
    assert_null(Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(d));
    assert_true(lastErrorContains("empty"));

    int sizes[1] = {3}, bad[3] = {0, 1, 7};
    d.numVertices = 3;
    d.numFaces = 1;
    d.numVertsPerFace = sizes;
    d.vertIndicesPerFace = bad;
    assert_null(Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(d));
    assert_true(lastErrorContains("invalid topology"));
    print_message("%s\n", Messages::errors().back().c_str());

    int two[2] = {3, 2}, idx[5] = {0, 1, 2, 0, 1};
    d.numFaces = 2;
    d.numVertsPerFace = two;
    d.vertIndicesPerFace = idx;
    assert_null(Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(d));
    assert_true(lastErrorContains("invalid topology"));

    d.numVertsPerFace = nullptr;
    assert_null(Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(d));
    assert_true(lastErrorContains("null"));

    osdtest::Mesh m = osdtest::Torus();
    m.pos[7] = NAN;
    assert_null(osdtest::CreateRefiner(m));
    assert_true(lastErrorContains("nonfinite"));
    print_message("%s\n", Messages::errors().back().c_str());
}

void test_bad_meshes_refused(void **)
{
    const char *files[3] = {"bad/moebius.obj", "bad/hourglass_ico.obj", "bad/cow-pinched.obj"};
    const char *status[3] = {"nonorientable", "nonmanifold", "nonmanifold_vertex"};
    for (int i = 0; i < 3; ++i) {
        Messages::errors().clear();
        std::unique_ptr<Far::TopologyRefiner> r(createFromFile(files[i]));
        assert_null(r.get());
        assert_int_equal(Messages::errors().size(), 1);
        assert_true(lastErrorContains(status[i]));
        print_message("%s: %s\n", files[i], Messages::errors().back().c_str());
    }
}

void test_method_failures_reported(void **)
{
    // A sphere: the holomorphic atlas needs genus >= 1; whatever the core supports,
    // Create either succeeds or returns null with a message.
    osdtest::Mesh m = osdtest::FromTestMesh(tm_octahedron());
    Messages::errors().clear();
    std::unique_ptr<Far::TopologyRefiner> r(osdtest::CreateRefiner(m));
    if (!r) {
        assert_int_equal(Messages::errors().size(), 1);
        assert_true(lastErrorContains("manifold spline"));
        print_message("%s\n", Messages::errors().back().c_str());
    } else {
        std::unique_ptr<Far::PatchTable> t(Far::PatchTableFactory::Create(*r));
        assert_non_null(t.get());
    }
}

void test_ignored_features_warn(void **)
{
    osdtest::Mesh m = osdtest::Torus();
    Far::TopologyDescriptor d = m.Descriptor();
    int crease[2] = {0, 1};
    float w = 2.0f;
    int hole = 0;
    d.numCreases = 1;
    d.creaseVertexIndexPairs = crease;
    d.creaseWeights = &w;
    d.numHoles = 1;
    d.holeIndices = &hole;
    Messages::warnings().clear();
    Messages::errors().clear();
    std::unique_ptr<Far::TopologyRefiner> r(Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(d));
    assert_non_null(r.get());
    assert_int_equal(Messages::errors().size(), 0);
    assert_int_equal(Messages::warnings().size(), 2);
    // Level queries out of range are coding errors, answered with level 0.
    assert_int_equal(r->GetLevel(1).GetNumVertices(), m.nv);
    assert_int_equal(Messages::errors().size(), 1);
    std::vector<int> sel = {m.nf + 5};
    assert_null(Far::PatchTableFactory::Create(*r, Far::PatchTableFactory::Options(),
                                               Far::ConstIndexArray(sel.data(), 1)));
    sel[0] = 2;
    std::unique_ptr<Far::PatchTable> one(
        Far::PatchTableFactory::Create(*r, Far::PatchTableFactory::Options(), Far::ConstIndexArray(sel.data(), 1)));
    assert_int_equal(one->GetNumPatchesTotal(), 1);
    assert_int_equal(one->GetPatchParam(0, 0).GetFaceId(), 2);
}

void test_mesh_file_refiner(void **)
{
    char path[1024];
    std::vector<float> pos;
    Messages::errors().clear();
    std::unique_ptr<Far::TopologyRefiner> r(
        Far::CreateTopologyRefinerFromFile(tm_shared_path("rocker_arm.off", path, (int)sizeof path),
                                           Far::TopologyRefinerFactoryBase::Options(OsdManifold::Sdc::SCHEME_LOOP),
                                           &pos));
    assert_non_null(r.get());
    assert_int_equal((int)pos.size(), 3 * r->GetNumVerticesTotal());
    assert_null(Far::CreateTopologyRefinerFromFile("/nonexistent/mesh.off"));
    assert_true(lastErrorContains("cannot open"));
    assert_null(Far::CreateTopologyRefinerFromFile(tm_shared_path("bad/moebius.obj", path, (int)sizeof path)));
    assert_true(lastErrorContains("nonorientable"));
    print_message("%s\n", Messages::errors().back().c_str());
}

void test_default_callback(void **)
{
    Far::SetErrorCallback(nullptr); // back to stderr
    osdtest::Mesh m = osdtest::Torus();
    m.verts[0] = m.nv; // index out of range
    assert_null(osdtest::CreateRefiner(m, true));
    Messages::install();
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_domain_positions),  cmocka_unit_test(test_malformed_descriptors),
        cmocka_unit_test(test_bad_meshes_refused),   cmocka_unit_test(test_method_failures_reported),
        cmocka_unit_test(test_ignored_features_warn), cmocka_unit_test(test_mesh_file_refiner),
        cmocka_unit_test(test_default_callback),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
