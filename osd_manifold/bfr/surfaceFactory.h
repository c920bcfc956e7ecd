// bfr/surfaceFactory.h: OsdManifold::Bfr::SurfaceFactory, the base of
// RefinerSurfaceFactory, with OpenSubdiv's Options (all accepted; approximation
// levels and caching have no effect: the spline is exact and precomputed) and
// surface initialisation. Faces are the ptex faces (base triangles; one per face
// of a triangle mesh). A face has a limit surface when the spline covers it.
// Only vertex surfaces exist: varying and face-varying initialisation return false.
#ifndef OSD_MANIFOLD_BFR_SURFACE_FACTORY_H
#define OSD_MANIFOLD_BFR_SURFACE_FACTORY_H

#include "osd_manifold/bfr/parameterization.h"
#include "osd_manifold/bfr/surface.h"
#include "osd_manifold/bfr/surfaceFactoryCache.h"
#include "osd_manifold/sdc/options.h"
#include "osd_manifold/sdc/types.h"

#include <cstdint>
#include <memory>

namespace OsdManifold {
namespace Far {
namespace internal {
class SplineData;
}
} // namespace Far

namespace Bfr {

class SurfaceFactory {
public:
    typedef int Index;
    typedef std::intptr_t FVarID;

    class Options {
    public:
        Options() : _dfltFVarID(-1), _externCache(0), _enableCache(true), _approxLevelSmooth(2), _approxLevelSharp(6) {}
        Options &SetDefaultFVarID(FVarID id) { _dfltFVarID = id; return *this; }
        FVarID GetDefaultFVarID() const { return _dfltFVarID; }
        Options &EnableCaching(bool on) { _enableCache = on; return *this; }
        bool IsCachingEnabled() const { return _enableCache; }
        Options &SetExternalCache(SurfaceFactoryCache *c) { _externCache = c; return *this; }
        SurfaceFactoryCache *GetExternalCache() const { return _externCache; }
        Options &SetApproxLevelSmooth(int level) { _approxLevelSmooth = (unsigned char)level; return *this; }
        int GetApproxLevelSmooth() const { return _approxLevelSmooth; }
        Options &SetApproxLevelSharp(int level) { _approxLevelSharp = (unsigned char)level; return *this; }
        int GetApproxLevelSharp() const { return _approxLevelSharp; }

    private:
        FVarID _dfltFVarID;
        SurfaceFactoryCache *_externCache;
        bool _enableCache;
        unsigned char _approxLevelSmooth;
        unsigned char _approxLevelSharp;
    };

    virtual ~SurfaceFactory();

    Sdc::SchemeType GetSchemeType() const { return _scheme; }
    Sdc::Options GetSchemeOptions() const { return _schemeOptions; }
    Options const &GetOptions() const { return _options; }

    bool FaceHasLimitSurface(Index faceIndex) const;
    Parameterization GetFaceParameterization(Index faceIndex) const;

    template <typename REAL>
    bool InitVertexSurface(Index faceIndex, Surface<REAL> *surface) const {
        return surface && surface->_data.Init(_spline, faceIndex);
    }
    template <typename REAL>
    bool InitVaryingSurface(Index, Surface<REAL> *surface) const {
        if (surface) surface->Clear();
        return false;
    }
    template <typename REAL>
    bool InitFaceVaryingSurface(Index, Surface<REAL> *surface) const {
        if (surface) surface->Clear();
        return false;
    }
    template <typename REAL>
    bool InitFaceVaryingSurface(Index, Surface<REAL> *surface, FVarID) const {
        if (surface) surface->Clear();
        return false;
    }
    template <typename REAL>
    bool InitSurfaces(Index faceIndex, Surface<REAL> *vtxSurface, Surface<REAL> *fvarSurfaces,
                      FVarID const fvarIDs[] = 0, int fvarCount = 0, Surface<REAL> *varSurface = 0) const {
        (void)fvarIDs;
        for (int i = 0; fvarSurfaces && i < fvarCount; ++i) fvarSurfaces[i].Clear();
        if (varSurface) varSurface->Clear();
        return vtxSurface ? InitVertexSurface(faceIndex, vtxSurface) : false;
    }
    template <typename REAL = float>
    Surface<REAL> *CreateVertexSurface(Index faceIndex) const {
        Surface<REAL> *s = new Surface<REAL>();
        if (!InitVertexSurface(faceIndex, s)) {
            delete s;
            return 0;
        }
        return s;
    }

protected:
    SurfaceFactory(std::shared_ptr<Far::internal::SplineData const> spline, Sdc::SchemeType scheme,
                   Sdc::Options schemeOptions, Options const &options);

    std::shared_ptr<Far::internal::SplineData const> _spline;
    Sdc::SchemeType _scheme;
    Sdc::Options _schemeOptions;
    Options _options;
};

} // namespace Bfr
} // namespace OsdManifold
#endif
