// far/topologyRefinerFactory.h: OsdManifold::Far::TopologyRefinerFactory<MESH>, the
// factory that validates a mesh, builds its manifold spline and returns a
// TopologyRefiner (or null, with the reason sent to Far::Error).
//
// Mesh types: TopologyDescriptor (far/topologyDescriptor.h) and OpenMesh's
// TriMesh / PolyMesh (far/topologyRefinerFactoryOpenMesh.h). Unlike OpenSubdiv,
// other mesh types are not adapted by specialising resize/assign hooks: fill a
// TopologyDescriptor instead.
//
// Options are OpenSubdiv's (scheme type, scheme options, validateFullTopology),
// plus `splineOptions`, the C core's construction options (degree, atlas, knot
// fraction, threads), defaulted to the core's defaults. Validation is always full.
#ifndef OSD_MANIFOLD_FAR_TOPOLOGY_REFINER_FACTORY_H
#define OSD_MANIFOLD_FAR_TOPOLOGY_REFINER_FACTORY_H

#include "osd_manifold/far/topologyRefiner.h"
#include "osd_manifold/far/types.h"
#include "osd_manifold/sdc/options.h"
#include "osd_manifold/sdc/types.h"
#include "osdm/osdm_spline.h"

namespace OsdManifold {
namespace Far {

struct TopologyDescriptor;

class TopologyRefinerFactoryBase {
public:
    struct Options {
        Options(Sdc::SchemeType sdcType = Sdc::SCHEME_CATMARK, Sdc::Options sdcOptions = Sdc::Options())
            : schemeType(sdcType), schemeOptions(sdcOptions), validateFullTopology(false) {
            osdm_spline_options_default(&splineOptions);
        }
        Sdc::SchemeType schemeType;
        Sdc::Options schemeOptions;
        unsigned int validateFullTopology : 1; // accepted; validation is always full
        osdm_spline_options splineOptions;     // osd_manifold: the spline's construction options
    };

protected:
    // Validates, builds the spline and wraps it; null (after Far::Error) on failure.
    static TopologyRefiner *create(TopologyDescriptor const &desc, Options const &options);
    static TopologyRefiner *share(TopologyRefiner const &baseLevel);
};

template <class MESH>
class TopologyRefinerFactory : public TopologyRefinerFactoryBase {
public:
    typedef TopologyRefinerFactoryBase::Options Options;

    static TopologyRefiner *Create(MESH const &mesh, Options options = Options());

    // A new refiner sharing the base level (and spline) of an existing one.
    static TopologyRefiner *Create(TopologyRefiner const &baseLevel) { return share(baseLevel); }
};

} // namespace Far
} // namespace OsdManifold
#endif
