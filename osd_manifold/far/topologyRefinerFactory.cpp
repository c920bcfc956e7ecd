// far/topologyRefinerFactory.cpp: TopologyRefinerFactory<TopologyDescriptor> and the
// shared creation path (far/topologyRefinerFactory.h, far/topologyDescriptor.h).
#include "osd_manifold/far/topologyRefinerFactory.h"

#include "osd_manifold/far/error.h"
#include "osd_manifold/far/splineData.h"
#include "osd_manifold/far/topologyDescriptor.h"

#include <new>
#include <string>

namespace OsdManifold {
namespace Far {

TopologyRefiner *TopologyRefinerFactoryBase::create(TopologyDescriptor const &desc, Options const &options)
{
    try {
        if (desc.numCreases > 0 || desc.numCorners > 0)
            Warning("osd_manifold: TopologyRefinerFactory::Create: creases and corners are ignored (the manifold "
                    "spline has no sharpness)");
        if (desc.numHoles > 0)
            Warning("osd_manifold: TopologyRefinerFactory::Create: holes are ignored (every face is part of the "
                    "spline's domain)");
        if (desc.numFVarChannels > 0)
            Warning("osd_manifold: TopologyRefinerFactory::Create: face-varying channels are ignored");
        internal::SplineData::Input in;
        in.numVertices = desc.numVertices;
        in.numFaces = desc.numFaces;
        in.numVertsPerFace = desc.numVertsPerFace;
        in.vertIndicesPerFace = desc.vertIndicesPerFace;
        in.domainPositions = desc.domainPositions;
        in.splineOptions = options.splineOptions;
        std::string message;
        std::shared_ptr<internal::SplineData> data = internal::SplineData::Create(in, &message);
        if (!data) {
            Error(FAR_RUNTIME_ERROR, "Failure in TopologyRefinerFactory<>::Create() -- osd_manifold: %s",
                  message.c_str());
            return nullptr;
        }
        return new TopologyRefiner(options.schemeType, options.schemeOptions, std::move(data));
    } catch (std::bad_alloc const &) {
        Error(FAR_RUNTIME_ERROR, "Failure in TopologyRefinerFactory<>::Create() -- osd_manifold: out of memory");
    } catch (...) {
        Error(FAR_RUNTIME_ERROR, "Failure in TopologyRefinerFactory<>::Create() -- osd_manifold: internal error");
    }
    return nullptr;
}

TopologyRefiner *TopologyRefinerFactoryBase::share(TopologyRefiner const &baseLevel)
{
    try {
        return new TopologyRefiner(baseLevel.GetSchemeType(), baseLevel.GetSchemeOptions(),
                                   baseLevel.GetSplineData());
    } catch (...) {
        Error(FAR_RUNTIME_ERROR, "Failure in TopologyRefinerFactory<>::Create() -- osd_manifold: out of memory");
    }
    return nullptr;
}

template <>
TopologyRefiner *TopologyRefinerFactory<TopologyDescriptor>::Create(TopologyDescriptor const &desc, Options options)
{
    return create(desc, options);
}

} // namespace Far
} // namespace OsdManifold
