// far/topologyRefiner.h: OsdManifold::Far::TopologyRefiner. It owns (shares) the
// validated mesh and the manifold spline built by TopologyRefinerFactory::Create.
//
// Differences from OpenSubdiv, by design: there is no refinement. RefineUniform and
// RefineAdaptive are accepted, their options recorded and reported back, and
// nothing else happens: GetNumLevels() == 1, GetMaxLevel() == 0, and
// GetNumVerticesTotal() is the number of base vertices, so a program's usual loops
// over refined levels run zero times and its vertex buffer layout
// [base | refined | local points] becomes [base | local points].
#ifndef OSD_MANIFOLD_FAR_TOPOLOGY_REFINER_H
#define OSD_MANIFOLD_FAR_TOPOLOGY_REFINER_H

#include "osd_manifold/far/topologyLevel.h"
#include "osd_manifold/far/types.h"
#include "osd_manifold/sdc/options.h"
#include "osd_manifold/sdc/types.h"

#include <memory>

namespace OsdManifold {
namespace Far {

template <class MESH>
class TopologyRefinerFactory;
class TopologyRefinerFactoryBase;

class TopologyRefiner {
public:
    ~TopologyRefiner();

    Sdc::SchemeType GetSchemeType() const { return _schemeType; }
    Sdc::Options GetSchemeOptions() const { return _schemeOptions; }

    bool IsUniform() const { return _isUniform; }
    int GetNumLevels() const { return 1; }
    int GetMaxLevel() const { return 0; }
    int GetMaxValence() const;
    bool HasHoles() const { return false; }

    int GetNumVerticesTotal() const { return _level.GetNumVertices(); }
    int GetNumEdgesTotal() const { return _level.GetNumEdges(); }
    int GetNumFacesTotal() const { return _level.GetNumFaces(); }
    int GetNumFaceVerticesTotal() const { return _level.GetNumFaceVertices(); }

    // Level 0 only; any other level is a coding error (reported) and gives level 0.
    TopologyLevel const &GetLevel(int level) const;

    struct UniformOptions {
        UniformOptions(int level)
            : refinementLevel((unsigned)level & 0xf), orderVerticesFromFacesFirst(false),
              fullTopologyInLastLevel(false) {}
        void SetRefinementLevel(int level) { refinementLevel = (unsigned)level & 0xf; }
        unsigned int refinementLevel : 4, orderVerticesFromFacesFirst : 1, fullTopologyInLastLevel : 1;
    };
    // Accepted and recorded; the spline needs no refinement.
    void RefineUniform(UniformOptions options);
    UniformOptions GetUniformOptions() const { return _uniformOptions; }

    struct AdaptiveOptions {
        AdaptiveOptions(int level)
            : isolationLevel((unsigned)level & 0xf), secondaryLevel(0xf), useSingleCreasePatch(false),
              useInfSharpPatch(false), considerFVarChannels(false), orderVerticesFromFacesFirst(false) {}
        void SetIsolationLevel(int level) { isolationLevel = (unsigned)level & 0xf; }
        void SetSecondaryLevel(int level) { secondaryLevel = (unsigned)level & 0xf; }
        unsigned int isolationLevel : 4;
        unsigned int secondaryLevel : 4;
        unsigned int useSingleCreasePatch : 1;
        unsigned int useInfSharpPatch : 1;
        unsigned int considerFVarChannels : 1;
        unsigned int orderVerticesFromFacesFirst : 1;
    };
    // Accepted and recorded; the spline needs no refinement.
    void RefineAdaptive(AdaptiveOptions options, ConstIndexArray selectedFaces = ConstIndexArray());
    AdaptiveOptions GetAdaptiveOptions() const { return _adaptiveOptions; }

    void Unrefine() { _isUniform = true; }

    int GetNumFVarChannels() const { return 0; }
    Sdc::Options::FVarLinearInterpolation GetFVarLinearInterpolation(int = 0) const {
        return _schemeOptions.GetFVarLinearInterpolation();
    }
    int GetNumFVarValuesTotal(int = 0) const { return 0; }

    // osd_manifold additions: the shared mesh + spline (the C core's objects stay
    // owned by it; valid as long as this refiner or anything made from it lives).
    std::shared_ptr<internal::SplineData const> const &GetSplineData() const { return _data; }

private:
    template <class MESH>
    friend class TopologyRefinerFactory;
    friend class TopologyRefinerFactoryBase;

    TopologyRefiner(Sdc::SchemeType type, Sdc::Options options, std::shared_ptr<internal::SplineData const> data);
    TopologyRefiner(TopologyRefiner const &) = delete;
    TopologyRefiner &operator=(TopologyRefiner const &) = delete;

    Sdc::SchemeType _schemeType;
    Sdc::Options _schemeOptions;
    bool _isUniform;
    UniformOptions _uniformOptions;
    AdaptiveOptions _adaptiveOptions;
    std::shared_ptr<internal::SplineData const> _data;
    TopologyLevel _level;
};

} // namespace Far
} // namespace OsdManifold
#endif
