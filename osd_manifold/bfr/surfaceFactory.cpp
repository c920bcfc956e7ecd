// bfr/surfaceFactory.cpp: SurfaceFactory's non-template members (bfr/surfaceFactory.h).
#include "osd_manifold/bfr/surfaceFactory.h"

#include "osd_manifold/far/splineData.h"

namespace OsdManifold {
namespace Bfr {

SurfaceFactory::SurfaceFactory(std::shared_ptr<Far::internal::SplineData const> spline, Sdc::SchemeType scheme,
                               Sdc::Options schemeOptions, Options const &options)
    : _spline(std::move(spline)), _scheme(scheme), _schemeOptions(schemeOptions), _options(options)
{
}

SurfaceFactory::~SurfaceFactory() {}

bool SurfaceFactory::FaceHasLimitSurface(Index faceIndex) const
{
    return _spline && faceIndex >= 0 && faceIndex < _spline->GetNumTriangles() && _spline->GetPatchSize(faceIndex) > 0;
}

Parameterization SurfaceFactory::GetFaceParameterization(Index faceIndex) const
{
    return (faceIndex >= 0 && _spline && faceIndex < _spline->GetNumTriangles())
               ? internal::TriangleParameterization()
               : Parameterization();
}

} // namespace Bfr
} // namespace OsdManifold
