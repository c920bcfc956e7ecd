// test_osd_evaluator.cpp: the Osd layer with a 6-component primvar (position + colour)
// in one interleaved buffer: local points through Osd::CpuEvaluator::EvalStencils and
// Far's ComputeLocalPointValues, EvalPatches (raw-pointer and buffer overloads, first
// and second derivatives) against the Far basis path and the C core's batched
// osdm_spline_evaluate, OmpEvaluator against CpuEvaluator, offsets / strides,
// linear varying evaluation, and limit stencils through EvalStencils.
#include "osd_manifold/far/patchMap.h"
#include "osd_manifold/far/patchTableFactory.h"
#include "osd_manifold/far/stencilTableFactory.h"
#include "osd_manifold/far/topologyDescriptor.h"
#include "osd_manifold/osd/bufferDescriptor.h"
#include "osd_manifold/osd/cpuEvaluator.h"
#include "osd_manifold/osd/cpuPatchTable.h"
#include "osd_manifold/osd/cpuVertexBuffer.h"
#include "osd_manifold/osd/ompEvaluator.h"
#include "osd_manifold/osd/types.h"
#include "osdm/osdm_spline.h"
#include "test_osd_util.h"

#include <cmath>
#include <memory>
#include <random>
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
namespace Osd = OsdManifold::Osd;

namespace {

const int NC = 6; // xyz + rgb

struct Fixture {
    osdtest::Mesh mesh;
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::unique_ptr<Far::PatchTable> table;
    std::unique_ptr<Osd::CpuPatchTable> cpuTable;
    std::unique_ptr<Osd::CpuVertexBuffer> vbuf; // [base | local], 6 floats each
    std::vector<float> base;                    // 6 per base vertex
    std::vector<Osd::PatchCoord> coords;
    std::vector<int> faces;
    std::vector<double> uv;
    int nb = 0, nl = 0;
};
Fixture *g = nullptr;

int setup(void **)
{
    g = new Fixture;
    g->mesh = osdtest::Torus(14, 9);
    g->refiner.reset(osdtest::CreateRefiner(g->mesh));
    if (!g->refiner) return -1;
    g->table.reset(Far::PatchTableFactory::Create(*g->refiner));
    g->cpuTable.reset(Osd::CpuPatchTable::Create(g->table.get()));
    g->nb = g->mesh.nv;
    g->nl = g->table->GetNumLocalPoints();
    g->base.resize((size_t)g->nb * NC);
    for (int v = 0; v < g->nb; ++v) {
        float *p = &g->base[(size_t)v * NC];
        for (int k = 0; k < 3; ++k) p[k] = g->mesh.pos[(size_t)(3 * v + k)];
        p[3] = 0.5f + 0.5f * std::sin(3 * p[0]); // a smooth colour field
        p[4] = 0.5f + 0.5f * std::cos(2 * p[1] + p[2]);
        p[5] = (float)(v % 7) / 7.0f;
    }
    g->vbuf.reset(Osd::CpuVertexBuffer::Create(NC, g->nb + g->nl));
    g->vbuf->UpdateData(g->base.data(), 0, g->nb);
    Far::PatchMap map(*g->table);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> U(0, 1);
    for (int i = 0; i < 500; ++i) {
        int f = (int)(rng() % (unsigned)g->mesh.nf);
        float u = U(rng), v = U(rng);
        if (u + v > 1) { u = 1 - u; v = 1 - v; }
        Far::PatchMap::Handle const *h = map.FindPatch(f, u, v);
        if (!h) return -1;
        g->coords.push_back(Osd::PatchCoord(*h, u, v));
        g->faces.push_back(f);
        g->uv.push_back(u);
        g->uv.push_back(v);
    }
    return 0;
}

int teardown(void **)
{
    delete g;
    return 0;
}

void test_local_points_6(void **)
{
    Osd::BufferDescriptor src(0, NC, NC), dst(g->nb * NC, NC, NC);
    assert_true(Osd::CpuEvaluator::EvalStencils(g->vbuf.get(), src, g->vbuf.get(), dst,
                                                g->table->GetLocalPointStencilTable()));
    // Far's template path on a 6-component struct gives the same local points.
    std::vector<osdtest::Prim<NC>> b((size_t)g->nb), l((size_t)g->nl);
    for (int v = 0; v < g->nb; ++v)
        for (int k = 0; k < NC; ++k) b[(size_t)v].v[k] = g->base[(size_t)(v * NC + k)];
    g->table->ComputeLocalPointValues(b.data(), l.data());
    // And the core's control values (double).
    std::vector<double> bd(g->base.begin(), g->base.end()), cd((size_t)g->nl * NC);
    osdm_spline const *s = g->refiner->GetSplineData()->GetSpline();
    assert_int_equal(osdm_spline_control_values(s, bd.data(), NC, cd.data(), NULL), OSDM_OK);
    float const *buf = g->vbuf->BindCpuBuffer() + (size_t)g->nb * NC;
    double worst = 0, worstCore = 0;
    for (int i = 0; i < g->nl; ++i)
        for (int k = 0; k < NC; ++k) {
            worst = std::fmax(worst, std::fabs(buf[(size_t)(i * NC + k)] - l[(size_t)i].v[k]));
            worstCore = std::fmax(worstCore, std::fabs(buf[(size_t)(i * NC + k)] - cd[(size_t)(i * NC + k)]));
        }
    print_message("local points: Osd vs Far %.2e, vs core %.2e\n", worst, worstCore);
    assert_true(worst < 1e-5);
    assert_true(worstCore < 1e-5);
    // OmpEvaluator gives the same bits.
    std::unique_ptr<Osd::CpuVertexBuffer> v2(Osd::CpuVertexBuffer::Create(NC, g->nb + g->nl));
    v2->UpdateData(g->base.data(), 0, g->nb);
    Osd::OmpEvaluator::SetNumThreads(3);
    assert_true(Osd::OmpEvaluator::EvalStencils(v2.get(), src, v2.get(), dst, g->table->GetLocalPointStencilTable()));
    Osd::OmpEvaluator::SetNumThreads(0);
    for (size_t i = 0; i < (size_t)(g->nb + g->nl) * NC; ++i)
        assert_true(v2->BindCpuBuffer()[i] == g->vbuf->BindCpuBuffer()[i]);
}

void test_eval_patches_6(void **)
{
    int n = (int)g->coords.size();
    Osd::BufferDescriptor src(0, NC, NC);
    // Outputs interleaved in one buffer: P at offset 0, Du at 6, Dv at 12 (stride 18); second derivatives apart.
    Osd::BufferDescriptor dP(0, NC, 3 * NC), dDu(NC, NC, 3 * NC), dDv(2 * NC, NC, 3 * NC), d2(0, NC, NC);
    std::unique_ptr<Osd::CpuVertexBuffer> out(Osd::CpuVertexBuffer::Create(3 * NC, n)), uu(Osd::CpuVertexBuffer::Create(NC, n)),
        uvb(Osd::CpuVertexBuffer::Create(NC, n)), vv(Osd::CpuVertexBuffer::Create(NC, n));
    // The buffer overloads want a patch-coord buffer with BindCpuBuffer().
    struct CoordBuffer {
        std::vector<Osd::PatchCoord> *c;
        Osd::PatchCoord *BindCpuBuffer() { return c->data(); }
    } cb{&g->coords};
    float *O = out->BindCpuBuffer();
    assert_true(Osd::CpuEvaluator::EvalPatches(g->vbuf.get(), src, out.get(), dP, out.get(), dDu, out.get(), dDv,
                                               uu.get(), d2, uvb.get(), d2, vv.get(), d2, n, &cb, g->cpuTable.get()));
    // Raw overloads: P only and P + first derivatives give the same values.
    std::vector<float> P1((size_t)n * NC), P2((size_t)n * NC), Du2((size_t)n * NC), Dv2((size_t)n * NC);
    Osd::BufferDescriptor d(0, NC, NC);
    assert_true(Osd::CpuEvaluator::EvalPatches(g->vbuf->BindCpuBuffer(), src, P1.data(), d, n, g->coords.data(),
                                               g->cpuTable->GetPatchArrayBuffer(), g->cpuTable->GetPatchIndexBuffer(),
                                               g->cpuTable->GetPatchParamBuffer()));
    assert_true(Osd::CpuEvaluator::EvalPatches(g->vbuf->BindCpuBuffer(), src, P2.data(), d, Du2.data(), d, Dv2.data(), d,
                                               n, g->coords.data(), g->cpuTable->GetPatchArrayBuffer(),
                                               g->cpuTable->GetPatchIndexBuffer(), g->cpuTable->GetPatchParamBuffer()));
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < NC; ++k) {
            assert_true(P1[(size_t)(i * NC + k)] == O[(size_t)(i * 3 * NC + k)]);
            assert_true(P2[(size_t)(i * NC + k)] == O[(size_t)(i * 3 * NC + k)]);
            assert_true(Du2[(size_t)(i * NC + k)] == O[(size_t)(i * 3 * NC + NC + k)]);
            assert_true(Dv2[(size_t)(i * NC + k)] == O[(size_t)(i * 3 * NC + 2 * NC + k)]);
        }
    // The core's batched evaluation (double control values from double base data).
    osdm_spline const *s = g->refiner->GetSplineData()->GetSpline();
    std::vector<double> bd(g->base.begin(), g->base.end()), cd((size_t)g->nl * NC);
    assert_int_equal(osdm_spline_control_values(s, bd.data(), NC, cd.data(), NULL), OSDM_OK);
    std::vector<double> R[6];
    for (auto &r : R) r.resize((size_t)n * NC);
    osdm_eval_output eo = {R[0].data(), R[1].data(), R[2].data(), R[3].data(), R[4].data(), R[5].data()};
    assert_int_equal(osdm_spline_evaluate(s, n, g->faces.data(), g->uv.data(), cd.data(), NC, &eo, 0, NULL), OSDM_OK);
    double worst[6] = {0, 0, 0, 0, 0, 0}, scale[6] = {0, 0, 0, 0, 0, 0};
    float const *got2[3] = {uu->BindCpuBuffer(), uvb->BindCpuBuffer(), vv->BindCpuBuffer()};
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < NC; ++k) {
            double g6[6] = {O[(size_t)(i * 3 * NC + k)], O[(size_t)(i * 3 * NC + NC + k)],
                            O[(size_t)(i * 3 * NC + 2 * NC + k)], got2[0][(size_t)(i * NC + k)],
                            got2[1][(size_t)(i * NC + k)], got2[2][(size_t)(i * NC + k)]};
            for (int a = 0; a < 6; ++a) {
                worst[a] = std::fmax(worst[a], std::fabs(g6[a] - R[a][(size_t)(i * NC + k)]));
                scale[a] = std::fmax(scale[a], std::fabs(R[a][(size_t)(i * NC + k)]));
            }
        }
    print_message("EvalPatches (6 components) vs core, max abs error / max magnitude: P %.1e Du %.1e Dv %.1e Duu %.1e "
                  "Duv %.1e Dvv %.1e\n",
                  worst[0] / scale[0], worst[1] / scale[1], worst[2] / scale[2], worst[3] / scale[3],
                  worst[4] / scale[4], worst[5] / scale[5]);
    // float buffers: 2e-6 of the largest value for P and the first derivatives; the second
    // derivatives' sums cancel more (measured 3-4e-6 with the default fitted control points)
    for (int a = 0; a < 6; ++a) assert_true(worst[a] <= (a < 3 ? 2e-6 : 1e-5) * scale[a]);

    // OmpEvaluator: the same values, any thread count.
    std::vector<float> P3((size_t)n * NC), Du3((size_t)n * NC), Dv3((size_t)n * NC);
    Osd::OmpEvaluator::SetNumThreads(4);
    assert_true(Osd::OmpEvaluator::EvalPatches(g->vbuf.get(), src, out.get(), dP, out.get(), dDu, out.get(), dDv, n, &cb,
                                               g->cpuTable.get()));
    Osd::OmpEvaluator::SetNumThreads(0);
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < NC; ++k) {
            assert_true(P2[(size_t)(i * NC + k)] == O[(size_t)(i * 3 * NC + k)]);
            assert_true(Du2[(size_t)(i * NC + k)] == O[(size_t)(i * 3 * NC + NC + k)]);
        }
}

void test_offsets_and_varying(void **)
{
    // Colour only, read from offset 3 of the 6-wide buffer, written with stride 4 at offset 1.
    int n = (int)g->coords.size();
    Osd::BufferDescriptor src(3, 3, NC), dst(1, 3, 4), full(0, NC, NC), fd(0, NC, NC);
    std::vector<float> C((size_t)n * 4, -1.0f), F((size_t)n * NC);
    assert_true(Osd::CpuEvaluator::EvalPatches(g->vbuf->BindCpuBuffer(), src, C.data(), dst, n, g->coords.data(),
                                               g->cpuTable->GetPatchArrayBuffer(), g->cpuTable->GetPatchIndexBuffer(),
                                               g->cpuTable->GetPatchParamBuffer()));
    assert_true(Osd::CpuEvaluator::EvalPatches(g->vbuf->BindCpuBuffer(), full, F.data(), fd, n, g->coords.data(),
                                               g->cpuTable->GetPatchArrayBuffer(), g->cpuTable->GetPatchIndexBuffer(),
                                               g->cpuTable->GetPatchParamBuffer()));
    for (int i = 0; i < n; ++i) {
        assert_true(C[(size_t)(4 * i)] == -1.0f);
        for (int k = 0; k < 3; ++k) assert_true(C[(size_t)(4 * i + 1 + k)] == F[(size_t)(i * NC + 3 + k)]);
    }
    // Varying: linear over the three corners.
    std::vector<float> V((size_t)n * NC);
    struct CoordBuffer {
        std::vector<Osd::PatchCoord> *c;
        Osd::PatchCoord *BindCpuBuffer() { return c->data(); }
    } cb{&g->coords};
    struct Raw {
        float *p;
        float *BindCpuBuffer() { return p; }
    } vin{g->vbuf->BindCpuBuffer()}, vout{V.data()};
    assert_true(Osd::CpuEvaluator::EvalPatchesVarying(&vin, full, &vout, fd, n, &cb, g->cpuTable.get()));
    for (int i = 0; i < n; ++i) {
        int f = g->faces[(size_t)i];
        double u = g->coords[(size_t)i].s, v = g->coords[(size_t)i].t, w[3] = {1 - u - v, u, v};
        for (int k = 0; k < NC; ++k) {
            double ref = 0;
            for (int c = 0; c < 3; ++c) ref += w[c] * g->base[(size_t)(g->mesh.verts[(size_t)(3 * f + c)] * NC + k)];
            assert_true(std::fabs(ref - V[(size_t)(i * NC + k)]) < 1e-5);
        }
    }
    // Invalid input: false, no crash.
    assert_false(Osd::CpuEvaluator::EvalPatches(nullptr, full, F.data(), fd, n, g->coords.data(),
                                                g->cpuTable->GetPatchArrayBuffer(), g->cpuTable->GetPatchIndexBuffer(),
                                                g->cpuTable->GetPatchParamBuffer()));
}

void test_limit_stencils_through_osd(void **)
{
    Far::LimitStencilTableFactory::LocationArrayVec locs;
    std::vector<float> s, t;
    for (size_t i = 0; i < 40; ++i) {
        s.push_back((float)g->uv[2 * i]);
        t.push_back((float)g->uv[2 * i + 1]);
    }
    for (size_t i = 0; i < 40; ++i) {
        Far::LimitStencilTableFactory::LocationArray la;
        la.ptexIdx = g->faces[i];
        la.numLocations = 1;
        la.s = &s[i];
        la.t = &t[i];
        locs.push_back(la);
    }
    std::unique_ptr<Far::LimitStencilTable const> lt(Far::LimitStencilTableFactory::Create(*g->refiner, locs));
    assert_int_equal(lt->GetNumStencils(), 40);
    Osd::BufferDescriptor src(0, NC, NC), d(0, NC, NC);
    std::vector<float> P((size_t)40 * NC), Du((size_t)40 * NC), Dv((size_t)40 * NC);
    struct Raw {
        float *p;
        float *BindCpuBuffer() { return p; }
    } in{g->base.data()}, op{P.data()}, ou{Du.data()}, ov{Dv.data()};
    assert_true(Osd::CpuEvaluator::EvalStencils(&in, src, &op, d, &ou, d, &ov, d, lt.get()));
    // Against EvalPatches on the same coordinates.
    std::vector<float> Q((size_t)40 * NC), Qu((size_t)40 * NC), Qv((size_t)40 * NC);
    assert_true(Osd::CpuEvaluator::EvalPatches(g->vbuf->BindCpuBuffer(), src, Q.data(), d, Qu.data(), d, Qv.data(), d,
                                               40, g->coords.data(), g->cpuTable->GetPatchArrayBuffer(),
                                               g->cpuTable->GetPatchIndexBuffer(), g->cpuTable->GetPatchParamBuffer()));
    double worst = 0;
    for (size_t i = 0; i < P.size(); ++i)
        worst = std::fmax(worst, std::fmax(std::fabs(P[i] - Q[i]), std::fmax(std::fabs(Du[i] - Qu[i]) / 10,
                                                                              std::fabs(Dv[i] - Qv[i]) / 10)));
    print_message("limit stencils vs EvalPatches: %.2e\n", worst);
    assert_true(worst < 1e-5 * g->mesh.diag);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_local_points_6),
        cmocka_unit_test(test_eval_patches_6),
        cmocka_unit_test(test_offsets_and_varying),
        cmocka_unit_test(test_limit_stencils_through_osd),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
