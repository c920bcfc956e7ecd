// bfr/surfaceData.cpp: per-face surface data for Bfr::Surface (bfr/surfaceData.h).
#include "osd_manifold/bfr/surfaceData.h"

#include "osd_manifold/far/splineData.h"

#include <unordered_map>

namespace OsdManifold {
namespace Bfr {
namespace internal {

bool SurfaceData::Init(std::shared_ptr<Far::internal::SplineData const> const &spline, int face)
{
    Reset();
    if (!spline || face < 0 || face >= spline->GetNumTriangles()) return false;
    int n = spline->GetPatchSize(face);
    if (n <= 0) return false;
    int const *cps = spline->GetPatchControlPoints(face);
    int const *off = spline->GetStencilOffsets(), *idx = spline->GetStencilIndices();
    double const *w = spline->GetStencilWeights();
    std::unordered_map<int, int> local;
    _stOffsets.push_back(0);
    for (int j = 0; j < n; ++j) {
        int cp = cps[j];
        for (int k = off[cp]; k < off[cp + 1]; ++k) {
            auto ins = local.emplace(idx[k], (int)_cvs.size());
            if (ins.second) _cvs.push_back(idx[k]);
            _stIndices.push_back(ins.first->second);
            _stWeights.push_back(w[k]);
        }
        _stOffsets.push_back((int)_stIndices.size());
    }
    _spline = spline;
    _face = face;
    _npatch = n;
    return true;
}

double const *SurfaceData::EvaluateBasis(double u, double v, int count) const
{
    if (!IsValid()) return nullptr;
    thread_local std::vector<double> buf;
    size_t n = (size_t)_npatch;
    if (buf.size() < 6 * n) buf.resize(6 * n);
    double *p[6];
    for (int a = 0; a < 6; ++a) p[a] = a < count ? buf.data() + (size_t)a * n : nullptr;
    Far::internal::SplineData::Lease lease = _spline->Acquire();
    if (_spline->EvaluateBasis(lease, _face, u, v, p[0], p[1], p[2], p[3], p[4], p[5]) != _npatch) return nullptr;
    return buf.data();
}

} // namespace internal
} // namespace Bfr
} // namespace OsdManifold
