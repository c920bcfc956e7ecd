// osd/cpuEvaluator.cpp: the raw-pointer entry points of CpuEvaluator (osd/cpuEvaluator.h).
#include "osd_manifold/osd/cpuEvaluator.h"

#include "osd_manifold/osd/cpuKernel.h"

namespace OsdManifold {
namespace Osd {

using internal::OutBuffer;

bool CpuEvaluator::EvalStencils(const float *src, BufferDescriptor const &srcDesc, float *dst, BufferDescriptor const &dstDesc,
                          const int *sizes, const int *offsets, const int *indices, const float *weights, int start,
                          int end)
{
    OutBuffer out[6] = {{dst, dstDesc}, {0, {}}, {0, {}}, {0, {}}, {0, {}}, {0, {}}};
    const float *const w[6] = {weights, 0, 0, 0, 0, 0};
    return internal::EvalStencilsKernel(src, srcDesc, out, sizes, offsets, indices, w, start, end, false);
}

bool CpuEvaluator::EvalStencils(const float *src, BufferDescriptor const &srcDesc, float *dst, BufferDescriptor const &dstDesc,
                          float *du, BufferDescriptor const &duDesc, float *dv, BufferDescriptor const &dvDesc,
                          const int *sizes, const int *offsets, const int *indices, const float *weights,
                          const float *duWeights, const float *dvWeights, int start, int end)
{
    OutBuffer out[6] = {{dst, dstDesc}, {du, duDesc}, {dv, dvDesc}, {0, {}}, {0, {}}, {0, {}}};
    const float *const w[6] = {weights, duWeights, dvWeights, 0, 0, 0};
    return internal::EvalStencilsKernel(src, srcDesc, out, sizes, offsets, indices, w, start, end, false);
}

bool CpuEvaluator::EvalStencils(const float *src, BufferDescriptor const &srcDesc, float *dst, BufferDescriptor const &dstDesc,
                          float *du, BufferDescriptor const &duDesc, float *dv, BufferDescriptor const &dvDesc,
                          float *duu, BufferDescriptor const &duuDesc, float *duv, BufferDescriptor const &duvDesc,
                          float *dvv, BufferDescriptor const &dvvDesc, const int *sizes, const int *offsets,
                          const int *indices, const float *weights, const float *duWeights, const float *dvWeights,
                          const float *duuWeights, const float *duvWeights, const float *dvvWeights, int start,
                          int end)
{
    OutBuffer out[6] = {{dst, dstDesc}, {du, duDesc}, {dv, dvDesc}, {duu, duuDesc}, {duv, duvDesc}, {dvv, dvvDesc}};
    const float *const w[6] = {weights, duWeights, dvWeights, duuWeights, duvWeights, dvvWeights};
    return internal::EvalStencilsKernel(src, srcDesc, out, sizes, offsets, indices, w, start, end, false);
}

bool CpuEvaluator::EvalPatches(const float *src, BufferDescriptor const &srcDesc, float *dst, BufferDescriptor const &dstDesc,
                         int numPatchCoords, const PatchCoord *patchCoords, const PatchArray *patchArrays,
                         const int *patchIndexBuffer, const PatchParam *patchParamBuffer)
{
    OutBuffer out[6] = {{dst, dstDesc}, {0, {}}, {0, {}}, {0, {}}, {0, {}}, {0, {}}};
    return internal::EvalPatchesKernel(src, srcDesc, out, numPatchCoords, patchCoords, patchArrays, patchIndexBuffer,
                                       patchParamBuffer, false);
}

bool CpuEvaluator::EvalPatches(const float *src, BufferDescriptor const &srcDesc, float *dst, BufferDescriptor const &dstDesc,
                         float *du, BufferDescriptor const &duDesc, float *dv, BufferDescriptor const &dvDesc,
                         int numPatchCoords, PatchCoord const *patchCoords, PatchArray const *patchArrays,
                         const int *patchIndexBuffer, PatchParam const *patchParamBuffer)
{
    OutBuffer out[6] = {{dst, dstDesc}, {du, duDesc}, {dv, dvDesc}, {0, {}}, {0, {}}, {0, {}}};
    return internal::EvalPatchesKernel(src, srcDesc, out, numPatchCoords, patchCoords, patchArrays, patchIndexBuffer,
                                       patchParamBuffer, false);
}

bool CpuEvaluator::EvalPatches(const float *src, BufferDescriptor const &srcDesc, float *dst, BufferDescriptor const &dstDesc,
                         float *du, BufferDescriptor const &duDesc, float *dv, BufferDescriptor const &dvDesc,
                         float *duu, BufferDescriptor const &duuDesc, float *duv, BufferDescriptor const &duvDesc,
                         float *dvv, BufferDescriptor const &dvvDesc, int numPatchCoords,
                         PatchCoord const *patchCoords, PatchArray const *patchArrays, const int *patchIndexBuffer,
                         PatchParam const *patchParamBuffer)
{
    OutBuffer out[6] = {{dst, dstDesc}, {du, duDesc}, {dv, dvDesc}, {duu, duuDesc}, {duv, duvDesc}, {dvv, dvvDesc}};
    return internal::EvalPatchesKernel(src, srcDesc, out, numPatchCoords, patchCoords, patchArrays, patchIndexBuffer,
                                       patchParamBuffer, false);
}

} // namespace Osd
} // namespace OsdManifold
