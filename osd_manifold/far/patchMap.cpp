// far/patchMap.cpp: per-face patch lookup (far/patchMap.h).
#include "osd_manifold/far/patchMap.h"

namespace OsdManifold {
namespace Far {

constexpr double PatchMap::kTolerance;

PatchMap::PatchMap(PatchTable const &patchTable)
{
    int n = patchTable.GetNumPtexFaces();
    Handle none;
    none.arrayIndex = none.patchIndex = none.vertIndex = -1;
    _handles.assign((size_t)n, none);
    for (int f = 0; f < n; ++f) {
        Handle const *h = patchTable.GetPatchHandleForFace(f);
        if (h) _handles[(size_t)f] = *h;
    }
}

PatchMap::Handle const *PatchMap::FindPatch(int patchFaceId, double u, double v) const
{
    if (patchFaceId < 0 || patchFaceId >= (int)_handles.size()) return nullptr;
    Handle const &h = _handles[(size_t)patchFaceId];
    if (h.arrayIndex < 0) return nullptr;
    if (!(u >= -kTolerance && v >= -kTolerance && u + v <= 1.0 + kTolerance)) return nullptr; // NaN too
    return &h;
}

} // namespace Far
} // namespace OsdManifold
