// osd/cpuPatchTable.h: OsdManifold::Osd::CpuPatchTable, the patch arrays, index
// buffer and patch params of a Far::PatchTable in the layout the CPU evaluators
// read (OpenSubdiv's), plus the linear varying arrays. It shares the spline with
// the Far table, so the Far table may be deleted after Create.
#ifndef OSD_MANIFOLD_OSD_CPU_PATCH_TABLE_H
#define OSD_MANIFOLD_OSD_CPU_PATCH_TABLE_H

#include "osd_manifold/far/patchTable.h"
#include "osd_manifold/osd/types.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace OsdManifold {
namespace Osd {

class CpuPatchTable {
public:
    static CpuPatchTable *Create(const Far::PatchTable *patchTable, void *deviceContext = NULL) {
        (void)deviceContext;
        return patchTable ? new CpuPatchTable(patchTable) : NULL;
    }
    explicit CpuPatchTable(const Far::PatchTable *patchTable);
    ~CpuPatchTable() {}

    const PatchArray *GetPatchArrayBuffer() const { return _patchArrays.empty() ? NULL : &_patchArrays[0]; }
    const int *GetPatchIndexBuffer() const { return _indexBuffer.empty() ? NULL : &_indexBuffer[0]; }
    const PatchParam *GetPatchParamBuffer() const { return _patchParamBuffer.empty() ? NULL : &_patchParamBuffer[0]; }
    size_t GetNumPatchArrays() const { return _patchArrays.size(); }
    size_t GetPatchIndexSize() const { return _indexBuffer.size(); }
    size_t GetPatchParamSize() const { return _patchParamBuffer.size(); }

    const PatchArray *GetVaryingPatchArrayBuffer() const {
        return _varyingPatchArrays.empty() ? NULL : &_varyingPatchArrays[0];
    }
    const int *GetVaryingPatchIndexBuffer() const {
        return _varyingIndexBuffer.empty() ? NULL : &_varyingIndexBuffer[0];
    }
    size_t GetVaryingPatchIndexSize() const { return _varyingIndexBuffer.size(); }

    int GetNumFVarChannels() const { return 0; }

protected:
    PatchArrayVector _patchArrays;
    std::vector<int> _indexBuffer;
    PatchParamVector _patchParamBuffer;
    PatchArrayVector _varyingPatchArrays;
    std::vector<int> _varyingIndexBuffer;
    std::shared_ptr<Far::internal::SplineData const> _spline;
};

} // namespace Osd
} // namespace OsdManifold
#endif
