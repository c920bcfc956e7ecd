// bfr/surfaceFactoryCache.h: OsdManifold::Bfr::SurfaceFactoryCache, the cache type
// parameter of RefinerSurfaceFactory<>. Spline patches are precomputed when the
// refiner is created, so there is nothing to cache: it is empty.
#ifndef OSD_MANIFOLD_BFR_SURFACE_FACTORY_CACHE_H
#define OSD_MANIFOLD_BFR_SURFACE_FACTORY_CACHE_H

namespace OsdManifold {
namespace Bfr {

class SurfaceFactoryCache {
public:
    SurfaceFactoryCache() {}
    virtual ~SurfaceFactoryCache() {}
};

} // namespace Bfr
} // namespace OsdManifold
#endif
