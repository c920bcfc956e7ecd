// bfr/surfaceData.h (internal): the non-template part of Bfr::Surface<REAL>: one base
// triangle's patch, its control points (the base vertices its spline control points
// depend on), the stencils that make the patch's spline control points from them,
// and basis evaluation.
#ifndef OSD_MANIFOLD_BFR_SURFACE_DATA_H
#define OSD_MANIFOLD_BFR_SURFACE_DATA_H

#include <memory>
#include <vector>

namespace OsdManifold {
namespace Far {
namespace internal {
class SplineData;
}
} // namespace Far

namespace Bfr {
namespace internal {

class SurfaceData {
public:
    SurfaceData() : _face(-1), _npatch(0) {}

    // False (and invalid) when the face has no patch.
    bool Init(std::shared_ptr<Far::internal::SplineData const> const &spline, int face);
    void Reset() { *this = SurfaceData(); }
    bool IsValid() const { return _npatch > 0; }
    int GetFace() const { return _face; }

    int GetNumControlPoints() const { return (int)_cvs.size(); } // base vertices
    int const *GetControlPoints() const { return _cvs.data(); }
    int GetNumPatchCVs() const { return _npatch; }                // spline control points of the patch

    // Patch CV j = sum over k in [offsets[j], offsets[j+1]) of weights[k] * control point indices[k].
    std::vector<int> const &GetStencilOffsets() const { return _stOffsets; }
    std::vector<int> const &GetStencilIndices() const { return _stIndices; }
    std::vector<double> const &GetStencilWeights() const { return _stWeights; }

    // Basis weights over the patch CVs at (u, v): `count` outputs (1: P; 3: + Du, Dv;
    // 6: + Duu, Duv, Dvv), each GetNumPatchCVs() doubles, contiguous, in a per-thread
    // buffer valid until the next call on this thread. Null if not evaluable.
    double const *EvaluateBasis(double u, double v, int count) const;

private:
    std::shared_ptr<Far::internal::SplineData const> _spline;
    int _face, _npatch;
    std::vector<int> _cvs;
    std::vector<int> _stOffsets, _stIndices;
    std::vector<double> _stWeights;
};

} // namespace internal
} // namespace Bfr
} // namespace OsdManifold
#endif
