// test_osd_bfr.cpp: Bfr::RefinerSurfaceFactory + Bfr::Surface<float|double> over the
// spline: surface validity, triangle parameterization, control / patch points,
// Evaluate (P, first, second derivatives) against the Far path, EvaluateStencil,
// and tessellation with OpenSubdiv's own Bfr::Tessellation (when built with it).
#include "osd_manifold/bfr/refinerSurfaceFactory.h"
#include "osd_manifold/bfr/surface.h"
#include "osd_manifold/config.h"
#include "osd_manifold/far/patchMap.h"
#include "osd_manifold/far/patchTableFactory.h"
#include "osd_manifold/far/topologyDescriptor.h"
#if OSDM_HAVE_OPENSUBDIV
#include "osd_manifold/bfr/tessellation.h"
#endif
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
namespace Bfr = OsdManifold::Bfr;

namespace {

struct Fixture {
    osdtest::Mesh mesh;
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::unique_ptr<Far::PatchTable> table;
    std::vector<double> buffer; // [base | local] xyz, double
};
Fixture *g = nullptr;

int setup(void **)
{
    g = new Fixture;
    g->mesh = osdtest::Torus(12, 8);
    g->refiner.reset(osdtest::CreateRefiner(g->mesh));
    if (!g->refiner) return -1;
    g->table.reset(Far::PatchTableFactory::Create(*g->refiner));
    int nb = g->mesh.nv, nl = g->table->GetNumLocalPoints();
    std::vector<osdtest::Prim<3, double>> b((size_t)(nb + nl));
    for (int v = 0; v < nb; ++v)
        for (int k = 0; k < 3; ++k) b[(size_t)v].v[k] = g->mesh.pos[(size_t)(3 * v + k)];
    g->table->GetLocalPointStencilTable<double>()->UpdateValues(b.data(), b.data() + nb);
    for (auto const &p : b)
        for (int k = 0; k < 3; ++k) g->buffer.push_back(p.v[k]);
    return 0;
}
int teardown(void **)
{
    delete g;
    return 0;
}

// The Far path at (face, u, v): P, Du, Dv, Duu, Duv, Dvv.
void farEval(int face, double u, double v, double out[6][3])
{
    Far::PatchMap map(*g->table);
    Far::PatchMap::Handle const *h = map.FindPatch(face, u, v);
    int n = g->table->GetPatchDescriptor(*h).GetNumControlVertices();
    std::vector<double> w(6 * (size_t)n);
    g->table->EvaluateBasis(*h, u, v, &w[0], &w[(size_t)n], &w[2 * (size_t)n], &w[3 * (size_t)n], &w[4 * (size_t)n],
                            &w[5 * (size_t)n]);
    Far::ConstIndexArray cv = g->table->GetPatchVertices(*h);
    for (int d = 0; d < 6; ++d)
        for (int k = 0; k < 3; ++k) {
            out[d][k] = 0;
            for (int j = 0; j < n; ++j) out[d][k] += w[(size_t)(d * n + j)] * g->buffer[(size_t)cv[j] * 3 + (size_t)k];
        }
}

template <typename REAL>
void checkSurfaces(double tol)
{
    Bfr::RefinerSurfaceFactory<> factory(*g->refiner, Bfr::RefinerSurfaceFactory<>::Options().SetApproxLevelSmooth(3));
    assert_int_equal(factory.GetNumFaces(), g->mesh.nf);
    assert_int_equal(factory.GetOptions().GetApproxLevelSmooth(), 3);
    std::vector<REAL> mesh(g->mesh.pos.begin(), g->mesh.pos.end());
    typename Bfr::Surface<REAL>::PointDescriptor desc(3);
    double worst = 0;
    for (int face = 0; face < g->mesh.nf; face += 5) {
        assert_true(factory.FaceHasLimitSurface(face));
        Bfr::Surface<REAL> surface;
        assert_false(surface.IsValid());
        assert_true(factory.InitVertexSurface(face, &surface));
        assert_true(surface.IsValid());
        assert_int_equal(surface.GetParameterization().GetType(), Bfr::Parameterization::TRI);
        assert_int_equal(surface.GetFaceSize(), 3);
        int nc = surface.GetNumControlPoints();
        std::vector<int> cpi((size_t)nc);
        assert_int_equal(surface.GetControlPointIndices(cpi.data()), nc);
        for (int i : cpi) assert_true(i >= 0 && i < g->mesh.nv);
        std::vector<REAL> patch((size_t)surface.GetNumPatchPoints() * 3);
        assert_true(surface.GetNumPatchPoints() > nc);
        surface.PreparePatchPoints(mesh.data(), desc, patch.data(), desc);
        REAL uvs[4][2] = {{(REAL)0.2, (REAL)0.3}, {(REAL)0.05, (REAL)0.9}, {(REAL)0.0, (REAL)0.0}, {(REAL)0.6, (REAL)0.1}};
        for (auto &uv : uvs) {
            REAL P[3], Du[3], Dv[3], Duu[3], Duv[3], Dvv[3];
            surface.Evaluate(uv, patch.data(), desc, P, Du, Dv, Duu, Duv, Dvv);
            double ref[6][3];
            farEval(face, (double)uv[0], (double)uv[1], ref);
            REAL *got[6] = {P, Du, Dv, Duu, Duv, Dvv};
            for (int d = 0; d < 6; ++d)
                for (int k = 0; k < 3; ++k)
                    worst = std::fmax(worst, std::fabs(got[d][k] - ref[d][k]) / (g->mesh.diag * (d == 0 ? 1 : 10)));
            // Stencils over the control points give the same point.
            std::vector<REAL> st((size_t)nc), sdu((size_t)nc), sdv((size_t)nc);
            assert_int_equal(surface.EvaluateStencil(uv, st.data(), sdu.data(), sdv.data()), nc);
            REAL Q[3];
            surface.ApplyStencilFromMesh(st.data(), mesh.data(), desc, Q);
            for (int k = 0; k < 3; ++k) worst = std::fmax(worst, std::fabs(Q[k] - ref[0][k]) / g->mesh.diag);
            REAL P1[3];
            surface.Evaluate(uv, patch.data(), desc, P1);
            for (int k = 0; k < 3; ++k) assert_true(P1[k] == P[k]);
        }
        // Copies evaluate the same.
        Bfr::Surface<REAL> copy = surface;
        REAL uv[2] = {(REAL)0.25, (REAL)0.25}, A[3], B[3];
        surface.Evaluate(uv, patch.data(), desc, A);
        copy.Evaluate(uv, patch.data(), desc, B);
        for (int k = 0; k < 3; ++k) assert_true(A[k] == B[k]);
    }
    print_message("Bfr::Surface<%s> vs Far: %.2e (relative to the diagonal; derivatives / 10)\n",
                  sizeof(REAL) == 4 ? "float" : "double", worst);
    assert_true(worst < tol);
    // Faces out of range: no surface.
    Bfr::Surface<REAL> none;
    assert_false(factory.InitVertexSurface(-1, &none));
    assert_false(factory.InitVertexSurface(g->mesh.nf, &none));
    assert_false(none.IsValid());
    assert_false(factory.InitFaceVaryingSurface(0, &none));
    std::unique_ptr<Bfr::Surface<REAL>> created(factory.template CreateVertexSurface<REAL>(3));
    assert_non_null(created.get());
}

void test_surface_float(void **) { checkSurfaces<float>(2e-6); }
void test_surface_double(void **) { checkSurfaces<double>(1e-12); }

void test_factory_outlives_refiner(void **)
{
    osdtest::Mesh m = osdtest::Torus(10, 7);
    std::unique_ptr<Far::TopologyRefiner> r(osdtest::CreateRefiner(m));
    std::unique_ptr<Bfr::RefinerSurfaceFactory<>> f(new Bfr::RefinerSurfaceFactory<>(*r));
    Bfr::Surface<float> s;
    assert_true(f->InitVertexSurface(4, &s));
    r.reset();
    f.reset(); // the surface keeps the spline alive
    std::vector<float> patch((size_t)s.GetNumPatchPoints() * 3);
    Bfr::Surface<float>::PointDescriptor d(3);
    s.PreparePatchPoints(m.pos.data(), d, patch.data(), d);
    float uv[2] = {0.3f, 0.3f}, P[3];
    s.Evaluate(uv, patch.data(), d, P);
    assert_true(std::isfinite(P[0]) && std::isfinite(P[1]) && std::isfinite(P[2]));
}

#if OSDM_HAVE_OPENSUBDIV
// OpenSubdiv's own Bfr::Tessellation over our surfaces (only where OpenSubdiv is built in).
void test_tessellation(void **)
{
    Bfr::RefinerSurfaceFactory<> factory(*g->refiner);
    Bfr::Surface<float> surface;
    assert_true(factory.InitVertexSurface(0, &surface));
    Bfr::Tessellation tess(surface.GetParameterization(), 4, Bfr::Tessellation::Options().SetFacetSize(3));
    assert_true(tess.IsValid());
    assert_int_equal(tess.GetNumCoords(), 15); // a rate-4 triangle
    assert_int_equal(tess.GetNumFacets(), 16);
    std::vector<float> uv((size_t)tess.GetNumCoords() * 2);
    tess.GetCoords(uv.data());
    std::vector<float> mesh(g->mesh.pos.begin(), g->mesh.pos.end()), patch((size_t)surface.GetNumPatchPoints() * 3);
    Bfr::Surface<float>::PointDescriptor d(3);
    surface.PreparePatchPoints(mesh.data(), d, patch.data(), d);
    double worst = 0;
    for (int i = 0; i < tess.GetNumCoords(); ++i) {
        float P[3];
        surface.Evaluate(&uv[(size_t)(2 * i)], patch.data(), d, P);
        double ref[6][3];
        farEval(0, uv[(size_t)(2 * i)], uv[(size_t)(2 * i + 1)], ref);
        for (int k = 0; k < 3; ++k) worst = std::fmax(worst, std::fabs(P[k] - ref[0][k]));
    }
    assert_true(worst < 1e-5 * g->mesh.diag);
}
#endif

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_surface_float),
        cmocka_unit_test(test_surface_double),
        cmocka_unit_test(test_factory_outlives_refiner),
#if OSDM_HAVE_OPENSUBDIV
        cmocka_unit_test(test_tessellation),
#endif
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
