// bfr/surface.h: OsdManifold::Bfr::Surface<REAL> (float or double), the limit
// surface of one base triangle with OpenSubdiv's Bfr::Surface interface.
//
// Control points are the base vertices the triangle's spline patch depends on
// (GetControlPointIndices gives their mesh indices). Patch points are those control
// points followed by the patch's spline control points, computed from them by the
// control-net stencils: PreparePatchPoints(meshPoints, ...) gathers and computes
// them, then Evaluate(uv, patchPoints, ...) gives the position and first / second
// derivatives at uv = (u, v) of the triangle (corner 0 at (0,0), 1 at (1,0), 2 at
// (0,1)), exactly as the Far and Osd paths do. EvaluateStencil gives the weights
// over the control points. Parameterization: a triangle (GetParameterization()
// works with OpenSubdiv's Bfr::Tessellation). Surfaces are cheap to copy and share
// the spline; evaluation is thread-safe.
#ifndef OSD_MANIFOLD_BFR_SURFACE_H
#define OSD_MANIFOLD_BFR_SURFACE_H

#include "osd_manifold/bfr/parameterization.h"
#include "osd_manifold/bfr/surfaceData.h"

#include <vector>

namespace OsdManifold {
namespace Bfr {

class SurfaceFactory;

template <typename REAL>
class Surface {
public:
    struct PointDescriptor {
        PointDescriptor() : size(0), stride(0) {}
        PointDescriptor(int n) : size(n), stride(n) {}
        PointDescriptor(int n, int m) : size(n), stride(m) {}
        int size, stride;
    };
    typedef int Index;

    Surface() {}
    Surface(Surface const &src) = default;
    Surface &operator=(Surface const &src) = default;
    ~Surface() = default;

    bool IsValid() const { return _data.IsValid(); }
    void Clear() { _data.Reset(); }

    Parameterization GetParameterization() const {
        return IsValid() ? internal::TriangleParameterization() : Parameterization();
    }
    int GetFaceSize() const { return IsValid() ? 3 : 0; }
    bool IsRegular() const { return false; } // a manifold-spline patch, not a regular B-spline patch
    bool IsLinear() const { return false; }

    int GetNumControlPoints() const { return _data.GetNumControlPoints(); }
    int GetControlPointIndices(Index meshPointIndices[]) const {
        int n = GetNumControlPoints();
        for (int i = 0; i < n; ++i) meshPointIndices[i] = _data.GetControlPoints()[i];
        return n;
    }
    template <typename REAL_MESH>
    void GatherControlPoints(REAL_MESH const meshPoints[], PointDescriptor const &meshPointDesc,
                             REAL controlPoints[], PointDescriptor const &controlPointDesc) const {
        int n = GetNumControlPoints();
        for (int i = 0; i < n; ++i) {
            REAL_MESH const *s = meshPoints + (long)_data.GetControlPoints()[i] * meshPointDesc.stride;
            REAL *d = controlPoints + (long)i * controlPointDesc.stride;
            for (int k = 0; k < meshPointDesc.size; ++k) d[k] = (REAL)s[k];
        }
    }
    void BoundControlPoints(REAL const controlPoints[], PointDescriptor const &desc, REAL minExtent[],
                            REAL maxExtent[]) const {
        int n = GetNumControlPoints();
        for (int i = 0; i < n; ++i)
            for (int k = 0; k < desc.size; ++k) {
                REAL x = controlPoints[(long)i * desc.stride + k];
                if (i == 0 || x < minExtent[k]) minExtent[k] = x;
                if (i == 0 || x > maxExtent[k]) maxExtent[k] = x;
            }
    }
    void BoundControlPointsFromMesh(REAL const meshPoints[], PointDescriptor const &desc, REAL minExtent[],
                                    REAL maxExtent[]) const {
        int n = GetNumControlPoints();
        for (int i = 0; i < n; ++i)
            for (int k = 0; k < desc.size; ++k) {
                REAL x = meshPoints[(long)_data.GetControlPoints()[i] * desc.stride + k];
                if (i == 0 || x < minExtent[k]) minExtent[k] = x;
                if (i == 0 || x > maxExtent[k]) maxExtent[k] = x;
            }
    }

    int GetNumPatchPoints() const { return IsValid() ? GetNumControlPoints() + _data.GetNumPatchCVs() : 0; }
    void PreparePatchPoints(REAL const meshPoints[], PointDescriptor const &meshPointDesc, REAL patchPoints[],
                            PointDescriptor const &patchPointDesc) const {
        GatherControlPoints(meshPoints, meshPointDesc, patchPoints, patchPointDesc);
        ComputePatchPoints(patchPoints, patchPointDesc);
    }
    void ComputePatchPoints(REAL patchPoints[], PointDescriptor const &desc) const {
        int nc = GetNumControlPoints(), np = _data.GetNumPatchCVs();
        std::vector<int> const &off = _data.GetStencilOffsets(), &idx = _data.GetStencilIndices();
        std::vector<double> const &w = _data.GetStencilWeights();
        std::vector<double> acc((size_t)desc.size);
        for (int j = 0; j < np; ++j) {
            for (int k = 0; k < desc.size; ++k) acc[(size_t)k] = 0;
            for (int e = off[(size_t)j]; e < off[(size_t)j + 1]; ++e) {
                REAL const *s = patchPoints + (long)idx[(size_t)e] * desc.stride;
                for (int k = 0; k < desc.size; ++k) acc[(size_t)k] += w[(size_t)e] * (double)s[k];
            }
            REAL *d = patchPoints + (long)(nc + j) * desc.stride;
            for (int k = 0; k < desc.size; ++k) d[k] = (REAL)acc[(size_t)k];
        }
    }

    void Evaluate(REAL const uv[2], REAL const patchPoints[], PointDescriptor const &pointDesc, REAL P[]) const {
        REAL *out[6] = {P, 0, 0, 0, 0, 0};
        evaluate(uv, patchPoints, pointDesc, out, 1);
    }
    void Evaluate(REAL const uv[2], REAL const patchPoints[], PointDescriptor const &pointDesc, REAL P[], REAL Du[],
                  REAL Dv[]) const {
        REAL *out[6] = {P, Du, Dv, 0, 0, 0};
        evaluate(uv, patchPoints, pointDesc, out, 3);
    }
    void Evaluate(REAL const uv[2], REAL const patchPoints[], PointDescriptor const &pointDesc, REAL P[], REAL Du[],
                  REAL Dv[], REAL Duu[], REAL Duv[], REAL Dvv[]) const {
        REAL *out[6] = {P, Du, Dv, Duu, Duv, Dvv};
        evaluate(uv, patchPoints, pointDesc, out, 6);
    }

    // Weights over the control points (GetNumControlPoints() each); returns that count.
    int EvaluateStencil(REAL const uv[2], REAL sP[]) const {
        REAL *out[6] = {sP, 0, 0, 0, 0, 0};
        return stencil(uv, out, 1);
    }
    int EvaluateStencil(REAL const uv[2], REAL sP[], REAL sDu[], REAL sDv[]) const {
        REAL *out[6] = {sP, sDu, sDv, 0, 0, 0};
        return stencil(uv, out, 3);
    }
    int EvaluateStencil(REAL const uv[2], REAL sP[], REAL sDu[], REAL sDv[], REAL sDuu[], REAL sDuv[],
                        REAL sDvv[]) const {
        REAL *out[6] = {sP, sDu, sDv, sDuu, sDuv, sDvv};
        return stencil(uv, out, 6);
    }
    void ApplyStencil(REAL const stencil[], REAL const controlPoints[], PointDescriptor const &desc,
                      REAL result[]) const {
        int n = GetNumControlPoints();
        for (int k = 0; k < desc.size; ++k) result[k] = 0;
        for (int i = 0; i < n; ++i)
            for (int k = 0; k < desc.size; ++k) result[k] += stencil[i] * controlPoints[(long)i * desc.stride + k];
    }
    void ApplyStencilFromMesh(REAL const stencil[], REAL const meshPoints[], PointDescriptor const &desc,
                              REAL result[]) const {
        int n = GetNumControlPoints();
        for (int k = 0; k < desc.size; ++k) result[k] = 0;
        for (int i = 0; i < n; ++i)
            for (int k = 0; k < desc.size; ++k)
                result[k] += stencil[i] * meshPoints[(long)_data.GetControlPoints()[i] * desc.stride + k];
    }

private:
    friend class SurfaceFactory;

    void evaluate(REAL const uv[2], REAL const patchPoints[], PointDescriptor const &desc, REAL *out[6],
                  int count) const {
        int nc = GetNumControlPoints(), np = _data.GetNumPatchCVs();
        double const *w = _data.EvaluateBasis((double)uv[0], (double)uv[1], count);
        for (int a = 0; a < count; ++a) {
            if (!out[a]) continue;
            for (int k = 0; k < desc.size; ++k) {
                double s = 0;
                if (w)
                    for (int j = 0; j < np; ++j)
                        s += w[(size_t)a * (size_t)np + (size_t)j] * (double)patchPoints[(long)(nc + j) * desc.stride + k];
                out[a][k] = w ? (REAL)s : (REAL)0;
            }
        }
    }
    int stencil(REAL const uv[2], REAL *out[6], int count) const {
        int nc = GetNumControlPoints(), np = _data.GetNumPatchCVs();
        double const *w = _data.EvaluateBasis((double)uv[0], (double)uv[1], count);
        std::vector<int> const &off = _data.GetStencilOffsets(), &idx = _data.GetStencilIndices();
        std::vector<double> const &sw = _data.GetStencilWeights();
        std::vector<double> acc((size_t)nc);
        for (int a = 0; a < count; ++a) {
            if (!out[a]) continue;
            for (int i = 0; i < nc; ++i) acc[(size_t)i] = 0;
            if (w)
                for (int j = 0; j < np; ++j)
                    for (int e = off[(size_t)j]; e < off[(size_t)j + 1]; ++e)
                        acc[(size_t)idx[(size_t)e]] += w[(size_t)a * (size_t)np + (size_t)j] * sw[(size_t)e];
            for (int i = 0; i < nc; ++i) out[a][i] = (REAL)acc[(size_t)i];
        }
        return nc;
    }

    internal::SurfaceData _data;
};

} // namespace Bfr
} // namespace OsdManifold
#endif
