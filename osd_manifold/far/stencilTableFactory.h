// far/stencilTableFactory.h: OsdManifold::Far::StencilTableFactory(Real) and
// LimitStencilTableFactory(Real), with OpenSubdiv's Options and signatures.
//
// StencilTableFactory::Create(refiner): the refiner has no refined levels, so the
// table holds no stencils, or one identity stencil per base vertex with
// generateControlVerts. AppendLocalPointStencilTable appends the local point
// stencils (which already refer to base vertices) to such a table; it returns
// null when the local table is null or empty, as OpenSubdiv does.
//
// LimitStencilTableFactory::Create(refiner, locations, cvStencils, patchTable,
// options): one stencil per location (ptex face = base triangle, (s, t) in its
// (u, v)), over the base vertices: the patch basis composed with the local point
// stencils, so a frame is one sparse product of the table with the base
// positions. First derivatives by default, second on request
// (generate2ndDerivatives). Locations on faces without a patch are skipped, as in
// OpenSubdiv. cvStencils is not needed (no refined vertices) and is ignored;
// patchTable, when given, must come from the same refiner. INTERPOLATE_VARYING
// gives linear stencils over the triangle's corners; INTERPOLATE_FACE_VARYING
// is not supported (Far::Error, null).
#ifndef OSD_MANIFOLD_FAR_STENCIL_TABLE_FACTORY_H
#define OSD_MANIFOLD_FAR_STENCIL_TABLE_FACTORY_H

#include "osd_manifold/far/patchTable.h"
#include "osd_manifold/far/stencilTable.h"
#include "osd_manifold/far/topologyRefiner.h"

#include <vector>

namespace OsdManifold {
namespace Far {

template <typename REAL>
class StencilTableFactoryReal {
public:
    enum Mode { INTERPOLATE_VERTEX = 0, INTERPOLATE_VARYING, INTERPOLATE_FACE_VARYING };

    struct Options {
        Options()
            : interpolationMode(INTERPOLATE_VERTEX), generateOffsets(false), generateControlVerts(false),
              generateIntermediateLevels(true), factorizeIntermediateLevels(true), maxLevel(10), fvarChannel(0) {}
        unsigned int interpolationMode : 2, generateOffsets : 1, generateControlVerts : 1,
            generateIntermediateLevels : 1, factorizeIntermediateLevels : 1, maxLevel : 4;
        unsigned int fvarChannel;
    };

    static StencilTableReal<REAL> const *Create(TopologyRefiner const &refiner, Options options = Options());
    static StencilTableReal<REAL> const *Create(int numTables, StencilTableReal<REAL> const **tables);
    static StencilTableReal<REAL> const *AppendLocalPointStencilTable(TopologyRefiner const &refiner,
                                                                      StencilTableReal<REAL> const *baseStencilTable,
                                                                      StencilTableReal<REAL> const *localPointStencilTable,
                                                                      bool factorize = true);
    static StencilTableReal<REAL> const *AppendLocalPointStencilTableVarying(
        TopologyRefiner const &refiner, StencilTableReal<REAL> const *baseStencilTable,
        StencilTableReal<REAL> const *localPointStencilTable, bool factorize = true) {
        return AppendLocalPointStencilTable(refiner, baseStencilTable, localPointStencilTable, factorize);
    }
};

template <typename REAL>
class LimitStencilTableFactoryReal {
public:
    enum Mode { INTERPOLATE_VERTEX = 0, INTERPOLATE_VARYING, INTERPOLATE_FACE_VARYING };

    struct Options {
        Options()
            : interpolationMode(INTERPOLATE_VERTEX), generate1stDerivatives(true), generate2ndDerivatives(false),
              fvarChannel(0) {}
        unsigned int interpolationMode : 2, generate1stDerivatives : 1, generate2ndDerivatives : 1;
        unsigned int fvarChannel;
    };

    struct LocationArray {
        LocationArray() : ptexIdx(-1), numLocations(0), s(0), t(0) {}
        int ptexIdx, numLocations;
        REAL const *s, *t;
    };
    typedef std::vector<LocationArray> LocationArrayVec;

    static LimitStencilTableReal<REAL> const *Create(TopologyRefiner const &refiner,
                                                     LocationArrayVec const &locationArrays,
                                                     StencilTableReal<REAL> const *cvStencils = 0,
                                                     PatchTable const *patchTable = 0, Options options = Options());
};

class StencilTableFactory : public StencilTableFactoryReal<float> {
    typedef StencilTableFactoryReal<float> BaseFactory;
    typedef StencilTableReal<float> BaseTable;

public:
    static StencilTable const *Create(TopologyRefiner const &refiner, Options options = Options()) {
        return static_cast<StencilTable const *>(BaseFactory::Create(refiner, options));
    }
    static StencilTable const *Create(int numTables, StencilTable const **tables) {
        return static_cast<StencilTable const *>(
            BaseFactory::Create(numTables, reinterpret_cast<BaseTable const **>(tables)));
    }
    static StencilTable const *AppendLocalPointStencilTable(TopologyRefiner const &refiner,
                                                            StencilTable const *baseStencilTable,
                                                            StencilTable const *localPointStencilTable,
                                                            bool factorize = true) {
        return static_cast<StencilTable const *>(BaseFactory::AppendLocalPointStencilTable(
            refiner, baseStencilTable, localPointStencilTable, factorize));
    }
    static StencilTable const *AppendLocalPointStencilTableVarying(TopologyRefiner const &refiner,
                                                                   StencilTable const *baseStencilTable,
                                                                   StencilTable const *localPointStencilTable,
                                                                   bool factorize = true) {
        return AppendLocalPointStencilTable(refiner, baseStencilTable, localPointStencilTable, factorize);
    }
};

class LimitStencilTableFactory : public LimitStencilTableFactoryReal<float> {
    typedef LimitStencilTableFactoryReal<float> BaseFactory;

public:
    static LimitStencilTable const *Create(TopologyRefiner const &refiner, LocationArrayVec const &locationArrays,
                                           StencilTable const *cvStencils = 0, PatchTable const *patchTable = 0,
                                           Options options = Options()) {
        return static_cast<LimitStencilTable const *>(
            BaseFactory::Create(refiner, locationArrays, cvStencils, patchTable, options));
    }
};

} // namespace Far
} // namespace OsdManifold
#endif
