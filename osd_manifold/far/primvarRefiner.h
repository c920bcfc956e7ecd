// far/primvarRefiner.h: OsdManifold::Far::PrimvarRefinerReal<REAL> / PrimvarRefiner,
// with OpenSubdiv's interface. The refiner has no refined levels, so Interpolate,
// InterpolateVarying and InterpolateFaceUniform have no level to fill: a call is a
// coding error (reported through Far::Error) and does nothing; the usual loops
// `for (level = 1; level <= refiner.GetMaxLevel(); ++level)` never make one.
// Limit(src, dst[, tan1, tan2]) gives the spline's values (and the u and v
// derivatives of one incident triangle's patch, as tangents) at the base vertices,
// from base vertex data; a vertex without an evaluable face keeps its own value.
// T and U need OpenSubdiv's Clear() and AddWithWeight(src, weight).
#ifndef OSD_MANIFOLD_FAR_PRIMVAR_REFINER_H
#define OSD_MANIFOLD_FAR_PRIMVAR_REFINER_H

#include "osd_manifold/far/error.h"
#include "osd_manifold/far/splineData.h"
#include "osd_manifold/far/topologyRefiner.h"

namespace OsdManifold {
namespace Far {

template <typename REAL>
class PrimvarRefinerReal {
public:
    PrimvarRefinerReal(TopologyRefiner const &refiner) : _refiner(refiner) {}
    ~PrimvarRefinerReal() {}

    TopologyRefiner const &GetTopologyRefiner() const { return _refiner; }

    template <class T, class U>
    void Interpolate(int level, T const &, U &) const { noLevel("Interpolate", level); }
    template <class T, class U>
    void InterpolateVarying(int level, T const &, U &) const { noLevel("InterpolateVarying", level); }
    template <class T, class U>
    void InterpolateFaceUniform(int level, T const &, U &) const { noLevel("InterpolateFaceUniform", level); }
    template <class T, class U>
    void InterpolateFaceVarying(int level, T const &, U &, int = 0) const { noLevel("InterpolateFaceVarying", level); }

    template <class T, class U>
    void Limit(T const &src, U &dstPos) const {
        internal::SplineData::VertexLimit const &L = _refiner.GetSplineData()->GetVertexLimit();
        int nv = (int)L.offsets.size() - 1;
        for (int v = 0; v < nv; ++v) {
            dstPos[v].Clear();
            for (int k = L.offsets[(size_t)v]; k < L.offsets[(size_t)v + 1]; ++k)
                dstPos[v].AddWithWeight(src[L.indices[(size_t)k]], (REAL)L.w[(size_t)k]);
        }
    }
    template <class T, class U, class U1, class U2>
    void Limit(T const &src, U &dstPos, U1 &dstTan1, U2 &dstTan2) const {
        internal::SplineData::VertexLimit const &L = _refiner.GetSplineData()->GetVertexLimit();
        int nv = (int)L.offsets.size() - 1;
        for (int v = 0; v < nv; ++v) {
            dstPos[v].Clear();
            dstTan1[v].Clear();
            dstTan2[v].Clear();
            for (int k = L.offsets[(size_t)v]; k < L.offsets[(size_t)v + 1]; ++k) {
                dstPos[v].AddWithWeight(src[L.indices[(size_t)k]], (REAL)L.w[(size_t)k]);
                dstTan1[v].AddWithWeight(src[L.indices[(size_t)k]], (REAL)L.du[(size_t)k]);
                dstTan2[v].AddWithWeight(src[L.indices[(size_t)k]], (REAL)L.dv[(size_t)k]);
            }
        }
    }
    template <class T, class U>
    void LimitFaceVarying(T const &, U &, int = 0) const {
        Error(FAR_CODING_ERROR, "PrimvarRefiner::LimitFaceVarying: osd_manifold has no face-varying channels");
    }

private:
    static void noLevel(char const *what, int level) {
        Error(FAR_CODING_ERROR,
              "PrimvarRefiner::%s(level %d): osd_manifold's refiner has no refined levels (GetMaxLevel() == 0)",
              what, level);
    }
    PrimvarRefinerReal &operator=(PrimvarRefinerReal const &) = delete;

    TopologyRefiner const &_refiner;
};

class PrimvarRefiner : public PrimvarRefinerReal<float> {
public:
    PrimvarRefiner(TopologyRefiner const &refiner) : PrimvarRefinerReal<float>(refiner) {}
};

} // namespace Far
} // namespace OsdManifold
#endif
