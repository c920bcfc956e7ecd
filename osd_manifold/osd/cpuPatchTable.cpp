// osd/cpuPatchTable.cpp: flattening a Far::PatchTable for the CPU evaluators (osd/cpuPatchTable.h).
#include "osd_manifold/osd/cpuPatchTable.h"

#include "osd_manifold/far/splineData.h"

namespace OsdManifold {
namespace Osd {

CpuPatchTable::CpuPatchTable(const Far::PatchTable *farPatchTable) : _spline(farPatchTable->GetSplineData())
{
    int narrays = farPatchTable->GetNumPatchArrays();
    _patchArrays.reserve((size_t)narrays);
    _varyingPatchArrays.reserve((size_t)narrays);
    int primitiveIdBase = 0;
    for (int j = 0; j < narrays; ++j) {
        int np = farPatchTable->GetNumPatches(j);
        PatchArray a(farPatchTable->GetPatchArrayDescriptor(j), np, (int)_indexBuffer.size(), primitiveIdBase);
        a.spline = _spline.get();
        _patchArrays.push_back(a);
        Far::ConstIndexArray cvs = farPatchTable->GetPatchArrayVertices(j);
        _indexBuffer.insert(_indexBuffer.end(), cvs.begin(), cvs.end());

        PatchArray va(farPatchTable->GetVaryingPatchDescriptor(), np, (int)_varyingIndexBuffer.size(),
                      primitiveIdBase);
        _varyingPatchArrays.push_back(va);
        Far::ConstIndexArray vv = farPatchTable->GetPatchArrayVaryingVertices(j);
        _varyingIndexBuffer.insert(_varyingIndexBuffer.end(), vv.begin(), vv.end());

        Far::ConstPatchParamArray params = farPatchTable->GetPatchParams(j);
        for (int k = 0; k < params.size(); ++k) {
            PatchParam p;
            p.field0 = params[k].field0;
            p.field1 = params[k].field1;
            p.sharpness = 0.0f;
            _patchParamBuffer.push_back(p);
        }
        primitiveIdBase += np;
    }
}

} // namespace Osd
} // namespace OsdManifold
