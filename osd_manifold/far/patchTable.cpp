// far/patchTable.cpp: copying, printing and basis evaluation of the patch table (far/patchTable.h).
#include "osd_manifold/far/patchTable.h"

#include "osd_manifold/far/splineData.h"

#include <cstdio>
#include <limits>

namespace OsdManifold {
namespace Far {

PatchTable::PatchTable(PatchTable const &src)
    : _data(src._data), _arrays(src._arrays), _patchVerts(src._patchVerts), _paramTable(src._paramTable),
      _varyingVerts(src._varyingVerts), _faceHandle(src._faceHandle),
      _localStencils(src._localStencils ? new StencilTable(*src._localStencils) : nullptr),
      _localStencilsDouble(src._localStencilsDouble ? new StencilTableReal<double>(*src._localStencilsDouble)
                                                    : nullptr),
      _maxValence(src._maxValence), _numPtexFaces(src._numPtexFaces)
{
}

PatchTable::~PatchTable() {}

void PatchTable::print() const
{
    std::printf("patchTable (osd_manifold): %d arrays, %d patches, %d local points\n", GetNumPatchArrays(),
                GetNumPatchesTotal(), GetNumLocalPoints());
    for (int i = 0; i < GetNumPatchArrays(); ++i) {
        std::printf("  array %d: %d patches\n", i, GetNumPatches(i));
        GetPatchArrayDescriptor(i).print();
    }
}

void PatchTable::evaluateBasis(PatchHandle const &handle, double u, double v, double *wP, double *wDu, double *wDv,
                               double *wDuu, double *wDuv, double *wDvv) const
{
    int face = _paramTable[(size_t)handle.patchIndex].GetFaceId();
    internal::SplineData::Lease lease = _data->Acquire();
    _data->EvaluateBasis(lease, face, u, v, wP, wDu, wDv, wDuu, wDuv, wDvv);
}

void PatchTable::evaluateBasis(PatchHandle const &handle, double u, double v, float *wP, float *wDu, float *wDv,
                               float *wDuu, float *wDuv, float *wDvv) const
{
    int face = _paramTable[(size_t)handle.patchIndex].GetFaceId();
    int n = _arrays[(size_t)handle.arrayIndex].desc.GetNumControlVertices();
    internal::SplineData::Lease lease = _data->Acquire();
    std::vector<double> &c = lease.get()->conv;
    if (c.size() < (size_t)6 * (size_t)n) c.resize((size_t)6 * (size_t)n);
    float *outs[6] = {wP, wDu, wDv, wDuu, wDuv, wDvv};
    double *d[6];
    for (int k = 0; k < 6; ++k) d[k] = outs[k] ? c.data() + (size_t)k * (size_t)n : nullptr;
    int m = _data->EvaluateBasis(lease, face, u, v, d[0], d[1], d[2], d[3], d[4], d[5]);
    for (int k = 0; k < 6; ++k)
        if (outs[k])
            for (int i = 0; i < n; ++i)
                outs[k][i] = m > 0 ? (float)d[k][i] : std::numeric_limits<float>::quiet_NaN();
}

} // namespace Far
} // namespace OsdManifold
