// far/ptexIndices.h: OsdManifold::Far::PtexIndices: ptex faces are the base
// triangles (after fan triangulation, so one per face of a triangle mesh).
// GetFaceId(f) is the first triangle of base face f. Adjacency queries are not provided.
#ifndef OSD_MANIFOLD_FAR_PTEX_INDICES_H
#define OSD_MANIFOLD_FAR_PTEX_INDICES_H

#include "osd_manifold/far/splineData.h"
#include "osd_manifold/far/topologyRefiner.h"

namespace OsdManifold {
namespace Far {

class PtexIndices {
public:
    PtexIndices(TopologyRefiner const &refiner) : _data(refiner.GetSplineData()) {}
    ~PtexIndices() {}
    int GetNumFaces() const { return _data->GetNumTriangles(); }
    int GetFaceId(Index f) const { return _data->GetTopology().faceFirstTriangle[(size_t)f]; }

private:
    std::shared_ptr<internal::SplineData const> _data;
};

} // namespace Far
} // namespace OsdManifold
#endif
