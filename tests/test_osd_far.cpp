// test_osd_far.cpp: the Far layer of osd_manifold against the C core: one-level
// refiner and its topology, patch table arrays / descriptors / params, local point
// stencils, EvaluateBasis (against osdm_spline_evaluate_basis, partition of unity,
// derivatives against differences, threads), PatchMap tolerance, limit stencils,
// PrimvarRefiner, StencilTableFactory, and the caller's corner order on re-oriented faces.
#include "osd_manifold/far/patchMap.h"
#include "osd_manifold/far/patchTableFactory.h"
#include "osd_manifold/far/primvarRefiner.h"
#include "osd_manifold/far/ptexIndices.h"
#include "osd_manifold/far/stencilTableFactory.h"
#include "osd_manifold/far/topologyDescriptor.h"
#include "osd_manifold/far/topologyRefinerFactory.h"
#include "osdm/osdm_io.h"
#include "osdm/osdm_spline.h"
#include "test_osd_util.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <thread>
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
namespace Sdc = OsdManifold::Sdc;
using osdtest::Mesh;

namespace {

struct Fixture {
    Mesh mesh;
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::unique_ptr<Far::PatchTable> table;
    osdm_spline const *spline = nullptr;
};

Fixture *g = nullptr;

int setup(void **)
{
    g = new Fixture;
    g->mesh = osdtest::Torus(12, 8);
    g->refiner.reset(osdtest::CreateRefiner(g->mesh));
    if (!g->refiner) return -1;
    Far::PatchTableFactory::Options po(3);
    po.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
    g->refiner->RefineAdaptive(po.GetRefineAdaptiveOptions());
    g->table.reset(Far::PatchTableFactory::Create(*g->refiner, po));
    if (!g->table) return -1;
    g->spline = g->refiner->GetSplineData()->GetSpline();
    return 0;
}

int teardown(void **)
{
    delete g;
    g = nullptr;
    return 0;
}

// Control-point positions in [base | local] layout, double.
std::vector<double> Buffer(Far::PatchTable const &t, Mesh const &m)
{
    int nb = m.nv, nl = t.GetNumLocalPoints();
    std::vector<osdtest::Prim<3, double>> b((size_t)(nb + nl));
    for (int v = 0; v < nb; ++v)
        for (int k = 0; k < 3; ++k) b[(size_t)v].v[k] = m.pos[(size_t)(3 * v + k)];
    t.GetLocalPointStencilTable<double>()->UpdateValues(b.data(), b.data() + nb);
    std::vector<double> out((size_t)(nb + nl) * 3);
    for (size_t i = 0; i < b.size(); ++i)
        for (int k = 0; k < 3; ++k) out[i * 3 + (size_t)k] = b[i].v[k];
    return out;
}

void test_refiner_one_level(void **)
{
    Far::TopologyRefiner &r = *g->refiner;
    assert_int_equal(r.GetNumLevels(), 1);
    assert_int_equal(r.GetMaxLevel(), 0);
    assert_false(r.IsUniform()); // RefineAdaptive was called
    r.RefineUniform(Far::TopologyRefiner::UniformOptions(2));
    assert_true(r.IsUniform());
    assert_int_equal(r.GetUniformOptions().refinementLevel, 2);
    assert_int_equal(r.GetNumLevels(), 1);
    assert_int_equal(r.GetSchemeType(), Sdc::SCHEME_LOOP);
    assert_int_equal(r.GetNumVerticesTotal(), g->mesh.nv);
    assert_int_equal(r.GetNumFacesTotal(), g->mesh.nf);
    assert_int_equal(r.GetNumEdgesTotal(), g->mesh.nf * 3 / 2);
    assert_int_equal(r.GetMaxValence(), 6);
    Far::TopologyLevel const &L = r.GetLevel(0);
    assert_int_equal(L.GetNumVertices(), g->mesh.nv);
    for (int f = 0; f < L.GetNumFaces(); ++f) {
        Far::ConstIndexArray fv = L.GetFaceVertices(f), fe = L.GetFaceEdges(f);
        assert_int_equal(fv.size(), 3);
        for (int k = 0; k < 3; ++k) {
            assert_int_equal(fv[k], g->mesh.verts[(size_t)(3 * f + k)]);
            assert_int_equal(L.FindEdge(fv[k], fv[(k + 1) % 3]), fe[k]);
            assert_int_equal(L.GetEdgeFaces(fe[k]).size(), 2);
            assert_false(L.IsEdgeBoundary(fe[k]));
        }
    }
    for (int v = 0; v < L.GetNumVertices(); ++v) {
        assert_int_equal(L.GetVertexFaces(v).size(), L.GetVertexEdges(v).size());
        Far::ConstLocalIndexArray li = L.GetVertexFaceLocalIndices(v);
        for (int i = 0; i < li.size(); ++i) assert_int_equal(L.GetFaceVertices(L.GetVertexFaces(v)[i])[li[i]], v);
    }
    // A second refiner sharing the base level.
    std::unique_ptr<Far::TopologyRefiner> r2(Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(r));
    assert_non_null(r2.get());
    assert_ptr_equal(r2->GetSplineData().get(), r.GetSplineData().get());
    Far::PtexIndices ptex(r);
    assert_int_equal(ptex.GetNumFaces(), g->mesh.nf);
    assert_int_equal(ptex.GetFaceId(7), 7);
}

void test_patch_table_layout(void **)
{
    Far::PatchTable const &t = *g->table;
    int nb = g->mesh.nv, ncp = osdm_spline_num_control_points(g->spline);
    assert_int_equal(t.GetNumPtexFaces(), g->mesh.nf);
    assert_int_equal(t.GetNumPatchesTotal(), osdm_spline_num_patches(g->spline));
    assert_int_equal(t.GetNumPatchesTotal(), g->mesh.nf); // torus: every face
    assert_int_equal(t.GetNumLocalPoints(), ncp);
    assert_true(t.IsFeatureAdaptive());
    int total = 0, lastSize = 0, maxSize = 0;
    for (int a = 0; a < t.GetNumPatchArrays(); ++a) {
        Far::PatchDescriptor d = t.GetPatchArrayDescriptor(a);
        assert_int_equal(d.GetType(), Far::PatchDescriptor::MANIFOLD_SPLINE);
        assert_true(d.GetNumControlVertices() > lastSize); // one array per size, ascending
        lastSize = d.GetNumControlVertices();
        maxSize = std::max(maxSize, lastSize);
        assert_int_equal(t.GetNumControlVertices(a), t.GetNumPatches(a) * lastSize);
        for (int p = 0; p < t.GetNumPatches(a); ++p) {
            Far::PatchParam pp = t.GetPatchParam(a, p);
            int face = pp.GetFaceId();
            assert_int_equal(pp.GetU(), 0);
            assert_int_equal(pp.GetV(), 0);
            assert_int_equal(pp.GetDepth(), 0);
            assert_int_equal(pp.GetBoundary(), 0);
            assert_true(pp.IsRegular());
            int const *cvs = nullptr;
            int n = osdm_spline_patch_vertices(g->spline, face, &cvs);
            assert_int_equal(n, lastSize);
            Far::ConstIndexArray pv = t.GetPatchVertices(a, p);
            assert_int_equal(pv.size(), n);
            for (int j = 0; j < n; ++j) {
                assert_int_equal(pv[j], nb + cvs[j]);
                assert_true(pv[j] >= nb && pv[j] < nb + ncp);
            }
            Far::ConstIndexArray vv = t.GetPatchVaryingVertices(a, p);
            for (int k = 0; k < 3; ++k) assert_int_equal(vv[k], g->mesh.verts[(size_t)(3 * face + k)]);
        }
        total += t.GetNumPatches(a);
    }
    assert_int_equal(total, t.GetNumPatchesTotal());
    assert_int_equal(maxSize, osdm_spline_max_patch_size(g->spline));
    assert_true(maxSize > 20); // the true count, beyond OpenSubdiv's 20
    assert_int_equal(t.GetNumControlVerticesTotal(), (int)t.GetPatchControlVerticesTable().size());

    // Local point stencils are the core's, in both precisions.
    int const *off, *idx;
    double const *w;
    osdm_spline_control_stencils(g->spline, &off, &idx, &w);
    Far::StencilTable const *sf = t.GetLocalPointStencilTable();
    Far::StencilTableReal<double> const *sd = t.GetLocalPointStencilTable<double>();
    assert_int_equal(sf->GetNumStencils(), ncp);
    assert_int_equal(sf->GetNumControlVertices(), nb);
    for (int i = 0; i < ncp; ++i) {
        Far::Stencil s = sf->GetStencil(i);
        assert_int_equal(s.GetSize(), off[i + 1] - off[i]);
        for (int k = 0; k < s.GetSize(); ++k) {
            assert_int_equal(s.GetVertexIndices()[k], idx[off[i] + k]);
            assert_true(std::fabs(s.GetWeights()[k] - w[off[i] + k]) <= 1e-7 * (1 + std::fabs(w[off[i] + k])));
            assert_true(sd->GetStencil(i).GetWeights()[k] == w[off[i] + k]);
        }
    }
    // Copying keeps everything.
    Far::PatchTable copy(t);
    assert_int_equal(copy.GetNumLocalPoints(), ncp);
    assert_int_equal(copy.GetNumPatchArrays(), t.GetNumPatchArrays());
}

void test_evaluate_basis_matches_core(void **)
{
    Far::PatchTable const &t = *g->table;
    Far::PatchMap map(t);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> U(0, 1);
    int maxn = osdm_spline_max_patch_size(g->spline);
    std::vector<double> a(6 * (size_t)maxn), b(6 * (size_t)maxn);
    std::vector<float> fa(6 * (size_t)maxn);
    for (int it = 0; it < 200; ++it) {
        int face = (int)(rng() % (unsigned)g->mesh.nf);
        double u = U(rng), v = U(rng);
        if (u + v > 1) { u = 1 - u; v = 1 - v; }
        Far::PatchMap::Handle const *h = map.FindPatch(face, u, v);
        assert_non_null(h);
        assert_int_equal(t.GetPatchParam(*h).GetFaceId(), face);
        int n = t.GetPatchDescriptor(*h).GetNumControlVertices();
        double *A[6], *B[6];
        float *F[6];
        for (int k = 0; k < 6; ++k) {
            A[k] = a.data() + k * n;
            B[k] = b.data() + k * n;
            F[k] = fa.data() + k * n;
        }
        t.EvaluateBasis(*h, u, v, A[0], A[1], A[2], A[3], A[4], A[5]);
        assert_int_equal(osdm_spline_evaluate_basis(g->spline, face, u, v, B[0], B[1], B[2], B[3], B[4], B[5], NULL,
                                                    NULL),
                         OSDM_OK);
        t.EvaluateBasis(*h, (float)u, (float)v, F[0], F[1], F[2], F[3], F[4], F[5]);
        double sum[6] = {0, 0, 0, 0, 0, 0};
        for (int k = 0; k < 6; ++k)
            for (int j = 0; j < n; ++j) {
                assert_true(A[k][j] == B[k][j]);
                sum[k] += A[k][j];
            }
        // Partition of unity; derivatives of a constant vanish.
        assert_true(std::fabs(sum[0] - 1) < 1e-12);
        for (int k = 1; k < 6; ++k) assert_true(std::fabs(sum[k]) < 1e-9);
        // The float overload: same weights at the float (u, v).
        t.EvaluateBasis(*h, (double)(float)u, (double)(float)v, A[0], A[1], A[2], A[3], A[4], A[5]);
        for (int k = 0; k < 6; ++k)
            for (int j = 0; j < n; ++j) assert_true(std::fabs(F[k][j] - A[k][j]) <= 1e-6 * (1 + std::fabs(A[k][j])));
    }
}

void test_derivatives_against_differences(void **)
{
    Far::PatchTable const &t = *g->table;
    Far::PatchMap map(t);
    std::vector<double> X = Buffer(t, g->mesh);
    auto eval = [&](Far::PatchTable::PatchHandle const &h, double u, double v, double out[6][3]) {
        int n = t.GetPatchDescriptor(h).GetNumControlVertices();
        std::vector<double> w(6 * (size_t)n);
        t.EvaluateBasis(h, u, v, &w[0], &w[(size_t)n], &w[2 * (size_t)n], &w[3 * (size_t)n], &w[4 * (size_t)n],
                        &w[5 * (size_t)n]);
        Far::ConstIndexArray cv = t.GetPatchVertices(h);
        for (int d = 0; d < 6; ++d)
            for (int k = 0; k < 3; ++k) {
                out[d][k] = 0;
                for (int j = 0; j < n; ++j) out[d][k] += w[(size_t)(d * n + j)] * X[(size_t)cv[j] * 3 + (size_t)k];
            }
    };
    double worst1 = 0, worst2 = 0;
    const double e = 1e-5;
    for (int face = 0; face < g->mesh.nf; face += 7) {
        double u = 0.31, v = 0.27;
        Far::PatchMap::Handle const *h = map.FindPatch(face, u, v);
        double c[6][3], pu[6][3], mu[6][3], pv[6][3], mv[6][3];
        eval(*h, u, v, c);
        eval(*h, u + e, v, pu);
        eval(*h, u - e, v, mu);
        eval(*h, u, v + e, pv);
        eval(*h, u, v - e, mv);
        for (int k = 0; k < 3; ++k) {
            double scale1 = 1 + std::fabs(c[1][k]) + std::fabs(c[2][k]);
            worst1 = std::fmax(worst1, std::fabs((pu[0][k] - mu[0][k]) / (2 * e) - c[1][k]) / scale1);
            worst1 = std::fmax(worst1, std::fabs((pv[0][k] - mv[0][k]) / (2 * e) - c[2][k]) / scale1);
            double scale2 = 1 + std::fabs(c[3][k]) + std::fabs(c[4][k]) + std::fabs(c[5][k]);
            worst2 = std::fmax(worst2, std::fabs((pu[1][k] - mu[1][k]) / (2 * e) - c[3][k]) / scale2);
            worst2 = std::fmax(worst2, std::fabs((pv[1][k] - mv[1][k]) / (2 * e) - c[4][k]) / scale2);
            worst2 = std::fmax(worst2, std::fabs((pu[2][k] - mu[2][k]) / (2 * e) - c[4][k]) / scale2);
            worst2 = std::fmax(worst2, std::fabs((pv[2][k] - mv[2][k]) / (2 * e) - c[5][k]) / scale2);
        }
    }
    print_message("derivatives vs central differences: first %.2e, second %.2e (relative)\n", worst1, worst2);
    assert_true(worst1 < 1e-6);
    assert_true(worst2 < 1e-5);
}

void test_patch_map_tolerance(void **)
{
    Far::PatchMap map(*g->table);
    float a = 1.0f / 3.0f, b = 2.0f / 3.0f;
    assert_non_null(map.FindPatch(3, a, b)); // a + b is 1.00000003 in float
    assert_non_null(map.FindPatch(3, 1.0f, 0.0f));
    assert_non_null(map.FindPatch(3, -1e-7, 0.5));
    assert_non_null(map.FindPatch(3, 0.5, 0.5 + 4e-7));
    assert_null(map.FindPatch(3, -1e-3, 0.5));
    assert_null(map.FindPatch(3, 0.6, 0.6));
    assert_null(map.FindPatch(3, NAN, 0.1));
    assert_null(map.FindPatch(-1, 0.1, 0.1));
    assert_null(map.FindPatch(g->mesh.nf, 0.1, 0.1));
    // Slightly outside: clamped onto the triangle, finite weights.
    Far::PatchMap::Handle const *h = map.FindPatch(3, a, b);
    int n = g->table->GetPatchDescriptor(*h).GetNumControlVertices();
    std::vector<float> w((size_t)n);
    g->table->EvaluateBasis(*h, a, b, w.data());
    double s = 0;
    for (float x : w) s += x;
    assert_true(std::fabs(s - 1) < 1e-5);
}

void test_evaluate_basis_threads(void **)
{
    Far::PatchTable const &t = *g->table;
    Far::PatchMap map(t);
    int maxn = osdm_spline_max_patch_size(g->spline);
    const int npts = 400;
    std::vector<double> serial((size_t)npts * 3 * (size_t)maxn, 0.0), parallel(serial.size(), 0.0);
    auto run = [&](int begin, int end, std::vector<double> &out) {
        for (int i = begin; i < end; ++i) {
            int face = (i * 37) % g->mesh.nf;
            double u = 0.1 + 0.8 * ((i * 13) % 17) / 17.0 * 0.5, v = 0.05 + 0.4 * ((i * 7) % 11) / 11.0;
            Far::PatchMap::Handle const *h = map.FindPatch(face, u, v);
            double *o = &out[(size_t)i * 3 * (size_t)maxn];
            t.EvaluateBasis(*h, u, v, o, o + maxn, o + 2 * maxn);
        }
    };
    run(0, npts, serial);
    std::vector<std::thread> th;
    for (int k = 0; k < 4; ++k) th.emplace_back(run, k * npts / 4, (k + 1) * npts / 4, std::ref(parallel));
    for (auto &x : th) x.join();
    assert_true(serial == parallel);
}

void test_limit_stencils(void **)
{
    Far::PatchTable const &t = *g->table;
    Far::PatchMap map(t);
    std::vector<double> X = Buffer(t, g->mesh);
    std::vector<float> s = {0.1f, 0.5f, 0.25f, 0.0f, 1.0f / 3}, tt = {0.2f, 0.1f, 0.7f, 0.0f, 1.0f / 3};
    Far::LimitStencilTableFactory::LocationArrayVec locs;
    for (int face : {0, 5, 17}) {
        Far::LimitStencilTableFactory::LocationArray la;
        la.ptexIdx = face;
        la.numLocations = (int)s.size();
        la.s = s.data();
        la.t = tt.data();
        locs.push_back(la);
    }
    Far::LimitStencilTableFactory::Options lo;
    lo.generate2ndDerivatives = true;
    std::unique_ptr<Far::LimitStencilTable const> lt(
        Far::LimitStencilTableFactory::Create(*g->refiner, locs, nullptr, &t, lo));
    assert_non_null(lt.get());
    assert_int_equal(lt->GetNumStencils(), 3 * (int)s.size());
    assert_int_equal(lt->GetNumControlVertices(), g->mesh.nv);
    std::vector<osdtest::Prim<3>> base((size_t)g->mesh.nv);
    for (int v = 0; v < g->mesh.nv; ++v)
        for (int k = 0; k < 3; ++k) base[(size_t)v].v[k] = g->mesh.pos[(size_t)(3 * v + k)];
    int ns = lt->GetNumStencils();
    std::vector<osdtest::Prim<3>> P((size_t)ns), Du((size_t)ns), Dv((size_t)ns), Duu((size_t)ns), Duv((size_t)ns),
        Dvv((size_t)ns);
    lt->UpdateValues(base.data(), P.data());
    lt->UpdateDerivs(base.data(), Du.data(), Dv.data());
    lt->Update2ndDerivs(base.data(), Duu.data(), Duv.data(), Dvv.data());
    double worst = 0;
    int i = 0;
    for (auto const &la : locs)
        for (int j = 0; j < la.numLocations; ++j, ++i) {
            Far::PatchMap::Handle const *h = map.FindPatch(la.ptexIdx, la.s[j], la.t[j]);
            int n = t.GetPatchDescriptor(*h).GetNumControlVertices();
            std::vector<double> w(6 * (size_t)n);
            t.EvaluateBasis(*h, (double)la.s[j], (double)la.t[j], &w[0], &w[(size_t)n], &w[2 * (size_t)n],
                            &w[3 * (size_t)n], &w[4 * (size_t)n], &w[5 * (size_t)n]);
            Far::ConstIndexArray cv = t.GetPatchVertices(*h);
            osdtest::Prim<3> *got[6] = {&P[(size_t)i], &Du[(size_t)i], &Dv[(size_t)i],
                                        &Duu[(size_t)i], &Duv[(size_t)i], &Dvv[(size_t)i]};
            for (int d = 0; d < 6; ++d)
                for (int k = 0; k < 3; ++k) {
                    double ref = 0;
                    for (int q = 0; q < n; ++q) ref += w[(size_t)(d * n + q)] * X[(size_t)cv[q] * 3 + (size_t)k];
                    worst = std::fmax(worst, std::fabs(ref - got[d]->v[k]) / (g->mesh.diag * (d < 3 ? 1 : 10)));
                }
        }
    print_message("limit stencils vs patch basis: %.2e of the diagonal\n", worst);
    assert_true(worst < 1e-5);
    // Locations on a face without a patch, or an invalid face, are skipped.
    Far::LimitStencilTableFactory::LocationArrayVec bad(1);
    bad[0].ptexIdx = g->mesh.nf + 3;
    bad[0].numLocations = 1;
    bad[0].s = s.data();
    bad[0].t = tt.data();
    std::unique_ptr<Far::LimitStencilTable const> none(Far::LimitStencilTableFactory::Create(*g->refiner, bad));
    assert_int_equal(none->GetNumStencils(), 0);
}

void test_primvar_refiner(void **)
{
    osdtest::Messages::install();
    Far::PrimvarRefiner pr(*g->refiner);
    int nv = g->mesh.nv;
    std::vector<osdtest::Prim<3>> base((size_t)nv), lim((size_t)nv), t1((size_t)nv), t2((size_t)nv);
    for (int v = 0; v < nv; ++v)
        for (int k = 0; k < 3; ++k) base[(size_t)v].v[k] = g->mesh.pos[(size_t)(3 * v + k)];
    // The loops over refined levels run zero times; an explicit call is a coding error.
    osdtest::Prim<3> *src = base.data(), *dst = lim.data(), *tan1 = t1.data(), *tan2 = t2.data();
    for (int level = 1; level <= g->refiner->GetMaxLevel(); ++level) pr.Interpolate(level, src, dst);
    assert_int_equal(osdtest::Messages::errors().size(), 0);
    pr.Interpolate(1, src, dst);
    assert_int_equal(osdtest::Messages::errors().size(), 1);
    osdtest::Messages::uninstall();
    pr.Limit(src, dst, tan1, tan2);
    // Against the core: vertex v is corner k of some triangle; evaluate there.
    std::vector<double> ctrl((size_t)osdm_spline_num_control_points(g->spline) * 3), bd((size_t)nv * 3);
    for (size_t i = 0; i < bd.size(); ++i) bd[i] = g->mesh.pos[i];
    assert_int_equal(osdm_spline_control_values(g->spline, bd.data(), 3, ctrl.data(), NULL), OSDM_OK);
    double worst = 0;
    for (int f = 0; f < g->mesh.nf; ++f)
        for (int k = 0; k < 3; ++k) {
            int v = g->mesh.verts[(size_t)(3 * f + k)];
            double uv[2] = {k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0}, P[3];
            osdm_eval_output out = {P, NULL, NULL, NULL, NULL, NULL};
            assert_int_equal(osdm_spline_evaluate(g->spline, 1, &f, uv, ctrl.data(), 3, &out, 1, NULL), OSDM_OK);
            for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(P[c] - lim[(size_t)v].v[c]));
        }
    print_message("PrimvarRefiner::Limit vs the core at the vertices: %.2e of the diagonal\n", worst / g->mesh.diag);
    assert_true(worst < 1e-5 * g->mesh.diag);
    // The tangents span the tangent plane: not parallel.
    for (int v = 0; v < nv; ++v) {
        float *a = t1[(size_t)v].v, *b = t2[(size_t)v].v;
        double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2], cz = a[0] * b[1] - a[1] * b[0];
        assert_true(std::sqrt(cx * cx + cy * cy + cz * cz) > 1e-6);
    }
}

void test_stencil_table_factory(void **)
{
    Far::StencilTableFactory::Options so;
    std::unique_ptr<Far::StencilTable const> empty(Far::StencilTableFactory::Create(*g->refiner, so));
    assert_int_equal(empty->GetNumStencils(), 0); // no refined vertices
    so.generateControlVerts = true;
    std::unique_ptr<Far::StencilTable const> ident(Far::StencilTableFactory::Create(*g->refiner, so));
    assert_int_equal(ident->GetNumStencils(), g->mesh.nv);
    std::unique_ptr<Far::StencilTable const> all(Far::StencilTableFactory::AppendLocalPointStencilTable(
        *g->refiner, ident.get(), g->table->GetLocalPointStencilTable()));
    assert_int_equal(all->GetNumStencils(), g->mesh.nv + g->table->GetNumLocalPoints());
    std::vector<osdtest::Prim<3>> base((size_t)g->mesh.nv), out((size_t)all->GetNumStencils());
    for (int v = 0; v < g->mesh.nv; ++v)
        for (int k = 0; k < 3; ++k) base[(size_t)v].v[k] = g->mesh.pos[(size_t)(3 * v + k)];
    all->UpdateValues(base.data(), out.data());
    std::vector<osdtest::Prim<3>> local((size_t)g->table->GetNumLocalPoints());
    g->table->ComputeLocalPointValues(base.data(), local.data());
    for (int v = 0; v < g->mesh.nv; ++v)
        for (int k = 0; k < 3; ++k) assert_true(out[(size_t)v].v[k] == base[(size_t)v].v[k]);
    for (size_t i = 0; i < local.size(); ++i)
        for (int k = 0; k < 3; ++k) assert_true(std::fabs(out[(size_t)g->mesh.nv + i].v[k] - local[i].v[k]) < 1e-6);
    assert_null(Far::StencilTableFactory::AppendLocalPointStencilTable(*g->refiner, ident.get(), empty.get()));
}

// Faces given in the opposite orientation are re-oriented by the core; the
// parameterisation must still follow the caller's corner order.
void test_caller_corner_order(void **)
{
    Mesh m = osdtest::Torus(12, 8);
    std::vector<int> flipped;
    for (int f = 0; f < m.nf; f += 9) {
        std::swap(m.verts[(size_t)(3 * f + 1)], m.verts[(size_t)(3 * f + 2)]);
        flipped.push_back(f);
    }
    std::unique_ptr<Far::TopologyRefiner> r(osdtest::CreateRefiner(m));
    assert_non_null(r.get());
    std::unique_ptr<Far::PatchTable> t(Far::PatchTableFactory::Create(*r));
    Far::PatchMap map(*t);
    Far::PatchMap refMap(*g->table);
    std::vector<double> X = Buffer(*t, m), Y = Buffer(*g->table, g->mesh);
    double worst = 0;
    for (int f : flipped) {
        // (u, v) on the flipped face is (v, u) on the original one; Du and Dv swap.
        double u = 0.2, v = 0.5;
        double A[6][3], B[6][3];
        auto eval = [](Far::PatchTable const &tab, Far::PatchMap const &pm, std::vector<double> const &buf, int face,
                       double uu, double vv, double out[6][3]) {
            Far::PatchMap::Handle const *h = pm.FindPatch(face, uu, vv);
            int n = tab.GetPatchDescriptor(*h).GetNumControlVertices();
            std::vector<double> w(6 * (size_t)n);
            tab.EvaluateBasis(*h, uu, vv, &w[0], &w[(size_t)n], &w[2 * (size_t)n], &w[3 * (size_t)n],
                              &w[4 * (size_t)n], &w[5 * (size_t)n]);
            Far::ConstIndexArray cv = tab.GetPatchVertices(*h);
            for (int d = 0; d < 6; ++d)
                for (int k = 0; k < 3; ++k) {
                    out[d][k] = 0;
                    for (int j = 0; j < n; ++j) out[d][k] += w[(size_t)(d * n + j)] * buf[(size_t)cv[j] * 3 + (size_t)k];
                }
        };
        eval(*t, map, X, f, u, v, A);
        eval(*g->table, refMap, Y, f, v, u, B);
        int swapTo[6] = {0, 2, 1, 5, 4, 3};
        for (int d = 0; d < 6; ++d)
            for (int k = 0; k < 3; ++k) worst = std::fmax(worst, std::fabs(A[d][k] - B[swapTo[d]][k]));
    }
    print_message("re-oriented faces vs original orientation: %.2e\n", worst);
    assert_true(worst < 1e-9 * (1 + g->mesh.diag));
}

} // namespace

// Genus 2 (eight.off): faces at the singular points are MANIFOLD_FILL patches, in their own
// arrays after the MANIFOLD_SPLINE ones, exactly the faces the core calls fill patches, and
// EvaluateBasis through them equals the core's basis weights.
void test_fill_patch_arrays(void **)
{
    char path[1024];
    tm_shared_path("eight.off", path, sizeof path);
    osdm_mesh_arrays ar;
    osdm_error rerr;
    assert_int_equal(osdm_read_off(path, NULL, &ar, &rerr), OSDM_OK);
    Mesh m;
    m.nv = ar.num_vertices;
    m.nf = ar.num_faces;
    m.pos.assign(ar.positions, ar.positions + 3 * ar.num_vertices);
    m.sizes.assign(ar.face_sizes, ar.face_sizes + ar.num_faces);
    int nidx = 0;
    for (int f = 0; f < ar.num_faces; ++f) nidx += ar.face_sizes[f];
    m.verts.assign(ar.face_vertices, ar.face_vertices + nidx);
    osdm_mesh_arrays_free(&ar);
    std::unique_ptr<Far::TopologyRefiner> r(osdtest::CreateRefiner(m));
    assert_non_null(r.get());
    Far::PatchTableFactory::Options po(3);
    r->RefineAdaptive(po.GetRefineAdaptiveOptions());
    std::unique_ptr<Far::PatchTable> t(Far::PatchTableFactory::Create(*r, po));
    assert_non_null(t.get());
    osdm_spline const *sp = r->GetSplineData()->GetSpline();
    int fills = 0, core_fills = 0, seen_fill = 0;
    for (int f = 0; f < m.nf; ++f) core_fills += osdm_spline_patch_type(sp, f) == OSDM_PATCH_FILL;
    assert_true(core_fills > 0);
    std::vector<double> w((size_t)osdm_spline_max_patch_size(sp) * 6), wc(w.size());
    for (int a = 0; a < t->GetNumPatchArrays(); ++a) {
        Far::PatchDescriptor d = t->GetPatchArrayDescriptor(a);
        const bool fill = d.GetType() == Far::PatchDescriptor::MANIFOLD_FILL;
        assert_true(fill || d.GetType() == Far::PatchDescriptor::MANIFOLD_SPLINE);
        if (!fill) assert_false(seen_fill); // spline arrays first
        seen_fill |= fill;
        const int ncv = d.GetNumControlVertices();
        for (int p = 0; p < t->GetNumPatches(a); ++p) {
            int face = t->GetPatchParam(a, p).GetFaceId();
            assert_int_equal(osdm_spline_patch_type(sp, face), fill ? OSDM_PATCH_FILL : OSDM_PATCH_SPLINE);
            fills += fill;
            if (!fill || p > 2) continue;
            const Far::PatchMap pm(*t);
            Far::PatchTable::PatchHandle const *hp = pm.FindPatch(face, 0.1, 0.2);
            assert_non_null(hp);
            t->EvaluateBasis(*hp, 0.1, 0.2, w.data(), w.data() + ncv, w.data() + 2 * ncv);
            osdm_error err;
            assert_int_equal(osdm_spline_evaluate_basis(sp, face, 0.1, 0.2, wc.data(), wc.data() + ncv,
                                                        wc.data() + 2 * ncv, NULL, NULL, NULL, NULL, &err),
                             OSDM_OK);
            for (int k = 0; k < 3 * ncv; ++k) assert_true(std::fabs(w[(size_t)k] - wc[(size_t)k]) <= 1e-12);
        }
    }
    assert_int_equal(fills, core_fills);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refiner_one_level),
        cmocka_unit_test(test_patch_table_layout),
        cmocka_unit_test(test_evaluate_basis_matches_core),
        cmocka_unit_test(test_derivatives_against_differences),
        cmocka_unit_test(test_patch_map_tolerance),
        cmocka_unit_test(test_evaluate_basis_threads),
        cmocka_unit_test(test_limit_stencils),
        cmocka_unit_test(test_primvar_refiner),
        cmocka_unit_test(test_stencil_table_factory),
        cmocka_unit_test(test_caller_corner_order),
        cmocka_unit_test(test_fill_patch_arrays),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
