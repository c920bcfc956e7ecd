// bfr/refinerSurfaceFactory.h: OsdManifold::Bfr::RefinerSurfaceFactoryBase and
// RefinerSurfaceFactory<CACHE_TYPE>: Bfr surfaces of a Far::TopologyRefiner's
// spline, as in OpenSubdiv. Surfaces share the spline and outlive the factory and
// the refiner; GetMesh() returns the refiner and needs it alive, as in OpenSubdiv.
// GetNumFaces() is the number of ptex faces (base triangles).
#ifndef OSD_MANIFOLD_BFR_REFINER_SURFACE_FACTORY_H
#define OSD_MANIFOLD_BFR_REFINER_SURFACE_FACTORY_H

#include "osd_manifold/bfr/surfaceFactory.h"
#include "osd_manifold/bfr/surfaceFactoryCache.h"
#include "osd_manifold/far/splineData.h"
#include "osd_manifold/far/topologyRefiner.h"

namespace OsdManifold {
namespace Bfr {

class RefinerSurfaceFactoryBase : public SurfaceFactory {
public:
    RefinerSurfaceFactoryBase(Far::TopologyRefiner const &mesh, Options const &options)
        : SurfaceFactory(mesh.GetSplineData(), mesh.GetSchemeType(), mesh.GetSchemeOptions(), options),
          _mesh(mesh) {}
    ~RefinerSurfaceFactoryBase() override = default;

    Far::TopologyRefiner const &GetMesh() const { return _mesh; }
    int GetNumFaces() const { return _spline->GetNumTriangles(); }
    int GetNumFVarChannels() const { return 0; }

private:
    Far::TopologyRefiner const &_mesh;
};

template <class CACHE_TYPE = SurfaceFactoryCache>
class RefinerSurfaceFactory : public RefinerSurfaceFactoryBase {
public:
    RefinerSurfaceFactory(Far::TopologyRefiner const &mesh, Options const &options = Options())
        : RefinerSurfaceFactoryBase(mesh, options), _localCache() {}
    ~RefinerSurfaceFactory() override = default;

private:
    CACHE_TYPE _localCache;
};

} // namespace Bfr
} // namespace OsdManifold
#endif
