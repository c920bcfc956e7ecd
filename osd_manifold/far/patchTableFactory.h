// far/patchTableFactory.h: OsdManifold::Far::PatchTableFactory, with OpenSubdiv's
// Options (every field, SetEndCapType, SetPatchPrecision, GetRefineAdaptiveOptions).
// The options are accepted and have no effect on the patches: a manifold spline
// needs no isolation, end caps or sharp-feature patches, and both precisions of
// the local point stencils are always built. includeBaseLevelIndices is always in
// effect (patch vertices index [base | local points]). selectedFaces, when given,
// restricts the table to the triangles of those base faces. Failures go to
// Far::Error and return null.
#ifndef OSD_MANIFOLD_FAR_PATCH_TABLE_FACTORY_H
#define OSD_MANIFOLD_FAR_PATCH_TABLE_FACTORY_H

#include "osd_manifold/far/patchTable.h"
#include "osd_manifold/far/topologyRefiner.h"
#include "osd_manifold/far/types.h"

namespace OsdManifold {
namespace Far {

class PatchTableFactory {
public:
    struct Options {
        enum EndCapType {
            ENDCAP_NONE = 0,
            ENDCAP_BILINEAR_BASIS,
            ENDCAP_BSPLINE_BASIS,
            ENDCAP_GREGORY_BASIS,
            ENDCAP_LEGACY_GREGORY
        };

        Options(unsigned int maxIsolation = 10)
            : generateAllLevels(false), includeBaseLevelIndices(true), includeFVarBaseLevelIndices(false),
              triangulateQuads(false), useSingleCreasePatch(false), useInfSharpPatch(false),
              maxIsolationLevel(maxIsolation & 0xf), endCapType(ENDCAP_GREGORY_BASIS), shareEndCapPatchPoints(true),
              generateVaryingTables(true), generateVaryingLocalPoints(true), generateFVarTables(false),
              patchPrecisionDouble(false), fvarPatchPrecisionDouble(false), generateFVarLegacyLinearPatches(true),
              generateLegacySharpCornerPatches(true), numFVarChannels(-1), fvarChannelIndices(0) {}

        EndCapType GetEndCapType() const { return (EndCapType)endCapType; }
        void SetEndCapType(EndCapType e) { endCapType = (unsigned)e & 0x7; }
        void SetMaxIsolationLevel(unsigned int level) { maxIsolationLevel = level & 0xf; }
        template <typename REAL>
        void SetPatchPrecision();
        template <typename REAL>
        void SetFVarPatchPrecision();

        TopologyRefiner::AdaptiveOptions GetRefineAdaptiveOptions() const {
            TopologyRefiner::AdaptiveOptions adaptiveOptions((int)maxIsolationLevel);
            adaptiveOptions.useInfSharpPatch = useInfSharpPatch;
            adaptiveOptions.useSingleCreasePatch = useSingleCreasePatch;
            adaptiveOptions.considerFVarChannels = generateFVarTables && !generateFVarLegacyLinearPatches;
            return adaptiveOptions;
        }

        unsigned int generateAllLevels : 1, includeBaseLevelIndices : 1, includeFVarBaseLevelIndices : 1,
            triangulateQuads : 1, useSingleCreasePatch : 1, useInfSharpPatch : 1, maxIsolationLevel : 4,
            endCapType : 3, shareEndCapPatchPoints : 1, generateVaryingTables : 1, generateVaryingLocalPoints : 1,
            generateFVarTables : 1, patchPrecisionDouble : 1, fvarPatchPrecisionDouble : 1,
            generateFVarLegacyLinearPatches : 1, generateLegacySharpCornerPatches : 1;
        int numFVarChannels;
        int const *fvarChannelIndices;
    };

    static PatchTable *Create(TopologyRefiner const &refiner, Options options = Options(),
                              ConstIndexArray selectedFaces = ConstIndexArray());
};

template <>
inline void PatchTableFactory::Options::SetPatchPrecision<float>() { patchPrecisionDouble = false; }
template <>
inline void PatchTableFactory::Options::SetFVarPatchPrecision<float>() { fvarPatchPrecisionDouble = false; }
template <>
inline void PatchTableFactory::Options::SetPatchPrecision<double>() { patchPrecisionDouble = true; }
template <>
inline void PatchTableFactory::Options::SetFVarPatchPrecision<double>() { fvarPatchPrecisionDouble = true; }

} // namespace Far
} // namespace OsdManifold
#endif
