// osd/types.h: OsdManifold::Osd::PatchCoord, PatchArray and PatchParam, as in
// OpenSubdiv's osd/types.h. PatchCoord's (s, t) are the ptex face's (u, v).
// PatchArray carries one member OpenSubdiv's lacks, `spline`: the evaluation
// context its patches need (set by CpuPatchTable; arrays without it are evaluated
// only when linear, i.e. TRIANGLES, as the varying arrays are).
#ifndef OSD_MANIFOLD_OSD_TYPES_H
#define OSD_MANIFOLD_OSD_TYPES_H

#include "osd_manifold/far/patchDescriptor.h"
#include "osd_manifold/far/patchParam.h"
#include "osd_manifold/far/patchTable.h"

#include <algorithm>
#include <vector>

namespace OsdManifold {
namespace Far {
namespace internal {
class SplineData;
}
} // namespace Far

namespace Osd {

struct PatchCoord {
    PatchCoord(Far::PatchTable::PatchHandle handleArg, float sArg, float tArg) : handle(handleArg), s(sArg), t(tArg) {}
    PatchCoord() : s(0), t(0) {
        handle.arrayIndex = 0;
        handle.patchIndex = 0;
        handle.vertIndex = 0;
    }
    Far::PatchTable::PatchHandle handle;
    float s, t;
};

struct PatchArray {
    PatchArray(Far::PatchDescriptor desc_in, int numPatches_in, int indexBase_in, int primitiveIdBase_in)
        : regDesc(desc_in), desc(desc_in), numPatches(numPatches_in), indexBase(indexBase_in),
          stride(desc_in.GetNumControlVertices()), primitiveIdBase(primitiveIdBase_in), spline(0) {}
    PatchArray(Far::PatchDescriptor regDesc_in, Far::PatchDescriptor irregDesc_in, int numPatches_in,
               int indexBase_in, int primitiveIdBase_in)
        : regDesc(regDesc_in), desc(irregDesc_in), numPatches(numPatches_in), indexBase(indexBase_in),
          stride(std::max(regDesc_in.GetNumControlVertices(), irregDesc_in.GetNumControlVertices())),
          primitiveIdBase(primitiveIdBase_in), spline(0) {}

    Far::PatchDescriptor const &GetDescriptor() const { return desc; }
    Far::PatchDescriptor const &GetDescriptorRegular() const { return regDesc; }
    Far::PatchDescriptor const &GetDescriptorIrregular() const { return desc; }
    int GetPatchType() const { return desc.GetType(); }
    int GetPatchTypeRegular() const { return regDesc.GetType(); }
    int GetPatchTypeIrregular() const { return desc.GetType(); }
    int GetNumPatches() const { return numPatches; }
    int GetIndexBase() const { return indexBase; }
    int GetStride() const { return stride; }
    int GetPrimitiveIdBase() const { return primitiveIdBase; }

    Far::PatchDescriptor regDesc;
    Far::PatchDescriptor desc;
    int numPatches;
    int indexBase;       // offset in the index buffer
    int stride;          // control vertices per patch
    int primitiveIdBase; // absolute index of the array's first patch
    Far::internal::SplineData const *spline; // osd_manifold: evaluation context
};

struct PatchParam : public Far::PatchParam {
    float sharpness;
};

typedef std::vector<PatchArray> PatchArrayVector;
typedef std::vector<PatchParam> PatchParamVector;

} // namespace Osd
} // namespace OsdManifold
#endif
