// loopSurface.cpp: OpenSubdiv's Loop limit surface: refiner, adaptive patch table
// with Gregory end caps, stencils to local points, PatchMap + EvaluateBasis, and the
// Bfr::Surface cross-check path.
#include "loopSurface.h"

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/error.h>
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/ptexIndices.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

using namespace OpenSubdiv;

namespace osdm_cmp {

namespace {

double now()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// OpenSubdiv reports through process-wide callbacks: keep the last error of this
// thread instead of printing it.
thread_local std::string g_osdError;
void onOsdError(Far::ErrorType, const char *msg) { g_osdError = msg ? msg : "unknown OpenSubdiv error"; }
void onOsdWarning(const char *) {}

struct V3 {
    double x[3];
    void Clear(void * = nullptr) { x[0] = x[1] = x[2] = 0; }
    void AddWithWeight(const V3 &s, double w)
    {
        x[0] += w * s.x[0];
        x[1] += w * s.x[1];
        x[2] += w * s.x[2];
    }
};

constexpr int kMaxPatchCVs = 64;

} // namespace

struct LoopSurface::Impl {
    int nf = 0, isolation = 0;
    std::vector<int> toOsd;         // mesh vertex -> OpenSubdiv base vertex (-1: unused)
    std::vector<double> base;       // 3 * base vertices
    std::vector<int> faceVerts;     // 3 * nf, OpenSubdiv base indices
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::unique_ptr<Far::PatchTable> table;
    std::unique_ptr<Far::PatchMap> map;
    std::vector<double> verts;      // [base | refined levels | local points], xyz

    // Bfr path, built on first use from its own (unrefined) refiner.
    mutable std::once_flag bfrOnce;
    mutable std::unique_ptr<Far::TopologyRefiner> bfrRefiner;
    mutable std::unique_ptr<Bfr::RefinerSurfaceFactory<>> bfrFactory;

    Far::TopologyRefiner *makeRefiner() const
    {
        typedef Far::TopologyRefinerFactory<Far::TopologyDescriptor> Factory;
        Sdc::Options so;
        so.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
        std::vector<int> sizes(nf, 3);
        Far::TopologyDescriptor desc;
        desc.numVertices = (int)base.size() / 3;
        desc.numFaces = nf;
        desc.numVertsPerFace = sizes.data();
        desc.vertIndicesPerFace = faceVerts.data();
        return Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, so));
    }
};

LoopSurface::~LoopSurface() = default;

std::unique_ptr<LoopSurface> LoopSurface::create(const MeshTopo &topo, int isolation, std::string *err)
{
    Far::SetErrorCallback(onOsdError);
    Far::SetWarningCallback(onOsdWarning);
    g_osdError.clear();
    if (isolation < 1 || isolation > 10) {
        if (err) *err = "isolation level must be in 1..10";
        return nullptr;
    }
    std::unique_ptr<LoopSurface> s(new LoopSurface);
    s->impl_.reset(new Impl);
    Impl &I = *s->impl_;
    I.nf = topo.nf;
    I.isolation = isolation;
    I.toOsd.assign(topo.nv, -1);
    for (int v = 0; v < topo.nv; ++v)
        if (topo.used[v]) {
            I.toOsd[v] = (int)I.base.size() / 3;
            I.base.insert(I.base.end(), topo.P + 3 * v, topo.P + 3 * v + 3);
        }
    I.faceVerts.resize(3 * (size_t)topo.nf);
    for (int i = 0; i < 3 * topo.nf; ++i) I.faceVerts[i] = I.toOsd[topo.tri[i]];

    Stats &st = s->stats_;
    st.isolation = isolation;
    double t0 = now();
    I.refiner.reset(I.makeRefiner());
    if (!I.refiner) {
        if (err) *err = "OpenSubdiv refused the mesh: " + (g_osdError.empty() ? std::string("?") : g_osdError);
        return nullptr;
    }
    Far::PatchTableFactory::Options po(isolation);
    po.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
    po.SetPatchPrecision<double>();
    po.generateVaryingTables = false;
    po.generateVaryingLocalPoints = false;
    I.refiner->RefineAdaptive(po.GetRefineAdaptiveOptions());
    double t1 = now();
    I.table.reset(Far::PatchTableFactory::Create(*I.refiner, po));
    if (!I.table) {
        if (err) *err = "OpenSubdiv could not build the patch table: " + g_osdError;
        return nullptr;
    }
    I.map.reset(new Far::PatchMap(*I.table));
    double t2 = now();

    // One table from the base vertices to every refined vertex and local point.
    Far::StencilTableFactoryReal<double>::Options so;
    so.generateOffsets = true;
    so.generateIntermediateLevels = true;
    so.factorizeIntermediateLevels = true;
    const Far::StencilTableReal<double> *stencils = nullptr;
    if (I.refiner->GetMaxLevel() > 0) stencils = Far::StencilTableFactoryReal<double>::Create(*I.refiner, so);
    const Far::StencilTableReal<double> *local = I.table->GetLocalPointStencilTable<double>();
    if (stencils && local && local->GetNumStencils() > 0) {
        const Far::StencilTableReal<double> *all =
            Far::StencilTableFactoryReal<double>::AppendLocalPointStencilTable(*I.refiner, stencils, local);
        delete stencils;
        stencils = all;
    } else if (!stencils && local && local->GetNumStencils() > 0) {
        stencils = local; // nothing refined: local points come from the base level directly
    }
    const int nb = (int)I.base.size() / 3;
    const int ns = stencils ? stencils->GetNumStencils() : 0;
    I.verts.assign(3 * (size_t)(nb + ns), 0.0);
    std::copy(I.base.begin(), I.base.end(), I.verts.begin());
    if (ns) {
        V3 *v = reinterpret_cast<V3 *>(I.verts.data());
        stencils->UpdateValues(v, v + nb);
    }
    if (stencils != local) delete stencils;
    double t3 = now();

    st.refineSeconds = t1 - t0;
    st.patchTableSeconds = t2 - t1;
    st.stencilSeconds = t3 - t2;
    st.totalSeconds = t3 - t0;
    st.refinedLevels = I.refiner->GetMaxLevel();
    st.refinedVertices = I.refiner->GetNumVerticesTotal() - I.refiner->GetLevel(0).GetNumVertices();
    st.localPoints = I.table->GetNumLocalPoints();
    st.patches = I.table->GetNumPatchesTotal();
    for (int a = 0; a < I.table->GetNumPatchArrays(); ++a) {
        Far::PatchDescriptor d = I.table->GetPatchArrayDescriptor(a);
        int n = I.table->GetNumPatches(a);
        if (d.GetType() == Far::PatchDescriptor::LOOP) st.regularPatches += n;
        else if (d.GetType() == Far::PatchDescriptor::GREGORY_TRIANGLE) st.gregoryPatches += n;
        else st.otherPatches += n;
        st.maxPatchVertices = std::max(st.maxPatchVertices, (int)d.GetNumControlVertices());
    }
    if (st.maxPatchVertices > kMaxPatchCVs) {
        if (err) *err = "unexpected OpenSubdiv patch size";
        return nullptr;
    }

    // Face f must be ptex face f (one ptex face per triangle for Loop).
    Far::PtexIndices ptex(*I.refiner);
    if (ptex.GetNumFaces() != topo.nf) {
        if (err) *err = "OpenSubdiv's ptex faces do not match the triangles";
        return nullptr;
    }
    for (int f = 0; f < topo.nf; ++f)
        if (ptex.GetFaceId(f) != f) {
            if (err) *err = "OpenSubdiv's ptex face ids do not match the triangles";
            return nullptr;
        }
    return s;
}

int LoopSurface::numFaces() const { return impl_->nf; }

bool LoopSurface::faceEvaluable(int face) const { return face >= 0 && face < impl_->nf; }

namespace {
// (u, v) inside the closed unit triangle (FindPatch rejects points outside).
inline void clampUV(double &u, double &v)
{
    u = std::max(0.0, std::min(1.0, u));
    v = std::max(0.0, std::min(1.0, v));
    double s = u + v;
    if (s > 1) {
        u /= s;
        v /= s;
    }
}

void writeNaN(const EvalOut &o, int i)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    double *a[6] = {o.P, o.Du, o.Dv, o.Duu, o.Duv, o.Dvv};
    for (double *p : a)
        if (p) p[3 * i] = p[3 * i + 1] = p[3 * i + 2] = nan;
}
} // namespace

int LoopSurface::evaluate(int n, const int *faces, const double *uv, const EvalOut &out, int threads) const
{
    const Impl &I = *impl_;
    const bool second = out.Duu || out.Duv || out.Dvv;
    const bool first = out.Du || out.Dv || second;
    std::atomic<int> bad{0};
    parallelFor(n, threads, [&](int b, int e) {
        double w[6][kMaxPatchCVs];
        int nbad = 0;
        for (int i = b; i < e; ++i) {
            int f = faces[i];
            double u = uv[2 * i], v = uv[2 * i + 1];
            const Far::PatchTable::PatchHandle *h = nullptr;
            if (f >= 0 && f < I.nf && std::isfinite(u) && std::isfinite(v)) {
                clampUV(u, v);
                h = I.map->FindPatch(f, u, v);
            }
            if (!h) {
                writeNaN(out, i);
                ++nbad;
                continue;
            }
            I.table->EvaluateBasis(*h, u, v, w[0], first ? w[1] : nullptr, first ? w[2] : nullptr,
                                   second ? w[3] : nullptr, second ? w[4] : nullptr, second ? w[5] : nullptr);
            Far::ConstIndexArray cv = I.table->GetPatchVertices(*h);
            double acc[6][3] = {};
            const int nd = second ? 6 : first ? 3 : 1;
            for (int k = 0; k < cv.size(); ++k) {
                const double *x = &I.verts[3 * (size_t)cv[k]];
                for (int d = 0; d < nd; ++d) {
                    acc[d][0] += w[d][k] * x[0];
                    acc[d][1] += w[d][k] * x[1];
                    acc[d][2] += w[d][k] * x[2];
                }
            }
            double *dst[6] = {out.P, out.Du, out.Dv, out.Duu, out.Duv, out.Dvv};
            for (int d = 0; d < 6; ++d)
                if (dst[d]) {
                    dst[d][3 * i] = acc[d][0];
                    dst[d][3 * i + 1] = acc[d][1];
                    dst[d][3 * i + 2] = acc[d][2];
                }
        }
        bad += nbad;
    });
    return bad.load();
}

int LoopSurface::evaluateBfr(int n, const int *faces, const double *uv, const EvalOut &out) const
{
    const Impl &I = *impl_;
    std::call_once(I.bfrOnce, [&I] {
        I.bfrRefiner.reset(I.makeRefiner());
        if (!I.bfrRefiner) return;
        Bfr::SurfaceFactory::Options o;
        o.SetApproxLevelSmooth(I.isolation);
        o.SetApproxLevelSharp(std::max(I.isolation, 6));
        I.bfrFactory.reset(new Bfr::RefinerSurfaceFactory<>(*I.bfrRefiner, o));
    });
    Bfr::Surface<double> surf;
    std::vector<double> pp;
    int current = -1, bad = 0;
    typedef Bfr::Surface<double>::PointDescriptor PD;
    for (int i = 0; i < n; ++i) {
        int f = faces[i];
        if (!I.bfrFactory || f < 0 || f >= I.nf) {
            writeNaN(out, i);
            ++bad;
            continue;
        }
        if (f != current) {
            current = f;
            if (!I.bfrFactory->InitVertexSurface<double>(f, &surf) || !surf.IsValid()) {
                current = -1;
                writeNaN(out, i);
                ++bad;
                continue;
            }
            pp.resize(3 * (size_t)surf.GetNumPatchPoints());
            surf.PreparePatchPoints(I.base.data(), PD(3), pp.data(), PD(3));
        }
        double q[2] = {uv[2 * i], uv[2 * i + 1]};
        clampUV(q[0], q[1]);
        double r[6][3];
        surf.Evaluate(q, pp.data(), PD(3), r[0], r[1], r[2], r[3], r[4], r[5]);
        double *dst[6] = {out.P, out.Du, out.Dv, out.Duu, out.Duv, out.Dvv};
        for (int d = 0; d < 6; ++d)
            if (dst[d]) std::copy(r[d], r[d] + 3, dst[d] + 3 * i);
    }
    return bad;
}

} // namespace osdm_cmp
