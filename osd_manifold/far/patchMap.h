// far/patchMap.h: OsdManifold::Far::PatchMap, finding the patch of a ptex face.
// FindPatch(face, u, v) returns the handle of the face's patch, or null when the
// face has no patch (not evaluable, not selected, out of range) or (u, v) lies
// outside the triangle u >= 0, v >= 0, u + v <= 1 by more than kTolerance (a few
// float ulps: 1/3f + 2/3f is 1.00000003, and OpenSubdiv accepts it too).
#ifndef OSD_MANIFOLD_FAR_PATCH_MAP_H
#define OSD_MANIFOLD_FAR_PATCH_MAP_H

#include "osd_manifold/far/patchTable.h"

#include <vector>

namespace OsdManifold {
namespace Far {

class PatchMap {
public:
    typedef PatchTable::PatchHandle Handle;
    static constexpr double kTolerance = 1e-6;

    PatchMap(PatchTable const &patchTable);
    Handle const *FindPatch(int patchFaceId, double u, double v) const;

private:
    std::vector<Handle> _handles; // per ptex face, arrayIndex -1 where none
};

} // namespace Far
} // namespace OsdManifold
#endif
