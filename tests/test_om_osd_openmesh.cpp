// test_om_osd_openmesh.cpp: TopologyRefinerFactory for OpenMesh meshes
// (far/topologyRefinerFactoryOpenMesh.h): a TriMesh and a PolyMesh built from the same
// torus give the same spline as the TopologyDescriptor path (positions as the domain
// metric), and invalid OpenMesh input is refused through the error callback.
// Built only with OpenMesh (tests/CMakeLists.txt: test_om_*).
// OpenMesh's property containers trip gcc 12's -Wmaybe-uninitialized in their own templates.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "osd_manifold/far/topologyRefinerFactoryOpenMesh.h"
#include "osd_manifold/far/patchMap.h"
#include "osd_manifold/far/patchTableFactory.h"
#include "osd_manifold/far/topologyDescriptor.h"
#include "test_osd_util.h"

#include <cmath>
#include <memory>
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

namespace {

typedef OpenMesh::TriMesh_ArrayKernelT<> TriMesh;
typedef OpenMesh::PolyMesh_ArrayKernelT<> PolyMesh;

template <class M>
void fill(M &om, osdtest::Mesh const &m)
{
    std::vector<typename M::VertexHandle> vh;
    for (int v = 0; v < m.nv; ++v)
        vh.push_back(om.add_vertex(typename M::Point(m.pos[(size_t)(3 * v)], m.pos[(size_t)(3 * v + 1)],
                                                     m.pos[(size_t)(3 * v + 2)])));
    for (int f = 0; f < m.nf; ++f)
        om.add_face(vh[(size_t)m.verts[(size_t)(3 * f)]], vh[(size_t)m.verts[(size_t)(3 * f + 1)]],
                    vh[(size_t)m.verts[(size_t)(3 * f + 2)]]);
}

// Surface point at (face, u, v) from a refiner, via the Far path, double.
void point(Far::TopologyRefiner const &r, std::vector<float> const &pos, int face, double u, double v, double P[3])
{
    std::unique_ptr<Far::PatchTable> t(Far::PatchTableFactory::Create(r));
    int nb = r.GetNumVerticesTotal();
    std::vector<osdtest::Prim<3, double>> b((size_t)(nb + t->GetNumLocalPoints()));
    for (int i = 0; i < nb; ++i)
        for (int k = 0; k < 3; ++k) b[(size_t)i].v[k] = pos[(size_t)(3 * i + k)];
    t->GetLocalPointStencilTable<double>()->UpdateValues(b.data(), b.data() + nb);
    Far::PatchMap map(*t);
    Far::PatchMap::Handle const *h = map.FindPatch(face, u, v);
    assert_non_null(h);
    std::vector<double> w((size_t)t->GetPatchDescriptor(*h).GetNumControlVertices());
    t->EvaluateBasis(*h, u, v, w.data());
    Far::ConstIndexArray cv = t->GetPatchVertices(*h);
    P[0] = P[1] = P[2] = 0;
    for (int j = 0; j < cv.size(); ++j)
        for (int k = 0; k < 3; ++k) P[k] += w[(size_t)j] * b[(size_t)cv[j]].v[k];
}

void test_trimesh_and_polymesh(void **)
{
    osdtest::Mesh m = osdtest::Torus(12, 8);
    std::unique_ptr<Far::TopologyRefiner> ref(osdtest::CreateRefiner(m));
    assert_non_null(ref.get());
    TriMesh tm;
    fill(tm, m);
    PolyMesh pm;
    fill(pm, m);
    // OpenMesh's face-vertex order may start at another corner: compare at each face's centroid.
    std::unique_ptr<Far::TopologyRefiner> rt(Far::TopologyRefinerFactory<TriMesh>::Create(
        tm, Far::TopologyRefinerFactory<TriMesh>::Options(OsdManifold::Sdc::SCHEME_LOOP)));
    std::unique_ptr<Far::TopologyRefiner> rp(Far::TopologyRefinerFactory<PolyMesh>::Create(pm));
    assert_non_null(rt.get());
    assert_non_null(rp.get());
    assert_int_equal(rt->GetNumVerticesTotal(), m.nv);
    assert_int_equal(rt->GetLevel(0).GetNumFaces(), m.nf);
    double worst = 0;
    for (int f = 0; f < m.nf; f += 11) {
        double a[3], b[3], c[3];
        point(*ref, m.pos, f, 1.0 / 3, 1.0 / 3, a);
        point(*rt, m.pos, f, 1.0 / 3, 1.0 / 3, b);
        point(*rp, m.pos, f, 1.0 / 3, 1.0 / 3, c);
        for (int k = 0; k < 3; ++k) worst = std::fmax(worst, std::fmax(std::fabs(a[k] - b[k]), std::fabs(a[k] - c[k])));
    }
    print_message("OpenMesh refiners vs descriptor: %.2e\n", worst);
    assert_true(worst < 1e-9);
}

void test_openmesh_errors(void **)
{
    osdtest::Messages::install();
    TriMesh empty;
    assert_null(Far::TopologyRefinerFactory<TriMesh>::Create(empty));
    assert_int_equal(osdtest::Messages::errors().size(), 1);
    osdtest::Messages::uninstall();
}
} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_trimesh_and_polymesh),
        cmocka_unit_test(test_openmesh_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
