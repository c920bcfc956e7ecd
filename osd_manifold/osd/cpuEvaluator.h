// osd/cpuEvaluator.h: OsdManifold::Osd::CpuEvaluator, single-threaded, with OpenSubdiv's static API:
// EvalStencils (raw pointers or buffers with BindCpuBuffer(); values, first and
// second derivatives) applies stencil tables such as the patch table's local point
// stencils or a LimitStencilTable; EvalPatches evaluates PatchCoords on an
// Osd::CpuPatchTable's arrays (values, Du/Dv, Duu/Duv/Dvv), gathering the control
// points from the source buffer [base | local points] with each patch's basis
// weights; EvalPatchesVarying is linear. Each output is written at
// desc.offset + i * desc.stride, desc.length elements (at most srcDesc.length).
// Returns false on invalid arguments or a point the spline does not cover (its
// outputs are zero).
#ifndef OSD_MANIFOLD_OSD_CPU_EVALUATOR_H
#define OSD_MANIFOLD_OSD_CPU_EVALUATOR_H

#include "osd_manifold/osd/bufferDescriptor.h"
#include "osd_manifold/osd/types.h"

#include <cstddef>

namespace OsdManifold {
namespace Osd {

class CpuEvaluator {
public:
    // ---- stencils ----
    template <typename SRC_BUFFER, typename DST_BUFFER, typename STENCIL_TABLE>
    static bool EvalStencils(SRC_BUFFER *srcBuffer, BufferDescriptor const &srcDesc, DST_BUFFER *dstBuffer,
                             BufferDescriptor const &dstDesc, STENCIL_TABLE const *stencilTable,
                             const CpuEvaluator *instance = NULL, void *deviceContext = NULL) {
        (void)instance;
        (void)deviceContext;
        if (stencilTable->GetNumStencils() == 0) return false;
        return EvalStencils(srcBuffer->BindCpuBuffer(), srcDesc, dstBuffer->BindCpuBuffer(), dstDesc,
                            &stencilTable->GetSizes()[0], &stencilTable->GetOffsets()[0],
                            &stencilTable->GetControlIndices()[0], &stencilTable->GetWeights()[0], 0,
                            stencilTable->GetNumStencils());
    }

    static bool EvalStencils(const float *src, BufferDescriptor const &srcDesc, float *dst,
                             BufferDescriptor const &dstDesc, const int *sizes, const int *offsets,
                             const int *indices, const float *weights, int start, int end);

    template <typename SRC_BUFFER, typename DST_BUFFER, typename STENCIL_TABLE>
    static bool EvalStencils(SRC_BUFFER *srcBuffer, BufferDescriptor const &srcDesc, DST_BUFFER *dstBuffer,
                             BufferDescriptor const &dstDesc, DST_BUFFER *duBuffer, BufferDescriptor const &duDesc,
                             DST_BUFFER *dvBuffer, BufferDescriptor const &dvDesc, STENCIL_TABLE const *stencilTable,
                             const CpuEvaluator *instance = NULL, void *deviceContext = NULL) {
        (void)instance;
        (void)deviceContext;
        if (stencilTable->GetNumStencils() == 0) return false;
        return EvalStencils(srcBuffer->BindCpuBuffer(), srcDesc, dstBuffer->BindCpuBuffer(), dstDesc,
                            duBuffer->BindCpuBuffer(), duDesc, dvBuffer->BindCpuBuffer(), dvDesc,
                            &stencilTable->GetSizes()[0], &stencilTable->GetOffsets()[0],
                            &stencilTable->GetControlIndices()[0], &stencilTable->GetWeights()[0],
                            stencilTable->GetDuWeights().empty() ? NULL : &stencilTable->GetDuWeights()[0],
                            stencilTable->GetDvWeights().empty() ? NULL : &stencilTable->GetDvWeights()[0], 0,
                            stencilTable->GetNumStencils());
    }

    static bool EvalStencils(const float *src, BufferDescriptor const &srcDesc, float *dst,
                             BufferDescriptor const &dstDesc, float *du, BufferDescriptor const &duDesc, float *dv,
                             BufferDescriptor const &dvDesc, const int *sizes, const int *offsets, const int *indices,
                             const float *weights, const float *duWeights, const float *dvWeights, int start,
                             int end);

    template <typename SRC_BUFFER, typename DST_BUFFER, typename STENCIL_TABLE>
    static bool EvalStencils(SRC_BUFFER *srcBuffer, BufferDescriptor const &srcDesc, DST_BUFFER *dstBuffer,
                             BufferDescriptor const &dstDesc, DST_BUFFER *duBuffer, BufferDescriptor const &duDesc,
                             DST_BUFFER *dvBuffer, BufferDescriptor const &dvDesc, DST_BUFFER *duuBuffer,
                             BufferDescriptor const &duuDesc, DST_BUFFER *duvBuffer, BufferDescriptor const &duvDesc,
                             DST_BUFFER *dvvBuffer, BufferDescriptor const &dvvDesc, STENCIL_TABLE const *stencilTable,
                             const CpuEvaluator *instance = NULL, void *deviceContext = NULL) {
        (void)instance;
        (void)deviceContext;
        if (stencilTable->GetNumStencils() == 0) return false;
        return EvalStencils(srcBuffer->BindCpuBuffer(), srcDesc, dstBuffer->BindCpuBuffer(), dstDesc,
                            duBuffer->BindCpuBuffer(), duDesc, dvBuffer->BindCpuBuffer(), dvDesc,
                            duuBuffer->BindCpuBuffer(), duuDesc, duvBuffer->BindCpuBuffer(), duvDesc,
                            dvvBuffer->BindCpuBuffer(), dvvDesc, &stencilTable->GetSizes()[0],
                            &stencilTable->GetOffsets()[0], &stencilTable->GetControlIndices()[0],
                            &stencilTable->GetWeights()[0],
                            stencilTable->GetDuWeights().empty() ? NULL : &stencilTable->GetDuWeights()[0],
                            stencilTable->GetDvWeights().empty() ? NULL : &stencilTable->GetDvWeights()[0],
                            stencilTable->GetDuuWeights().empty() ? NULL : &stencilTable->GetDuuWeights()[0],
                            stencilTable->GetDuvWeights().empty() ? NULL : &stencilTable->GetDuvWeights()[0],
                            stencilTable->GetDvvWeights().empty() ? NULL : &stencilTable->GetDvvWeights()[0], 0,
                            stencilTable->GetNumStencils());
    }

    static bool EvalStencils(const float *src, BufferDescriptor const &srcDesc, float *dst,
                             BufferDescriptor const &dstDesc, float *du, BufferDescriptor const &duDesc, float *dv,
                             BufferDescriptor const &dvDesc, float *duu, BufferDescriptor const &duuDesc, float *duv,
                             BufferDescriptor const &duvDesc, float *dvv, BufferDescriptor const &dvvDesc,
                             const int *sizes, const int *offsets, const int *indices, const float *weights,
                             const float *duWeights, const float *dvWeights, const float *duuWeights,
                             const float *duvWeights, const float *dvvWeights, int start, int end);

    // ---- patches ----
    template <typename SRC_BUFFER, typename DST_BUFFER, typename PATCHCOORD_BUFFER, typename PATCH_TABLE>
    static bool EvalPatches(SRC_BUFFER *srcBuffer, BufferDescriptor const &srcDesc, DST_BUFFER *dstBuffer,
                            BufferDescriptor const &dstDesc, int numPatchCoords, PATCHCOORD_BUFFER *patchCoords,
                            PATCH_TABLE *patchTable, CpuEvaluator const *instance = NULL, void *deviceContext = NULL) {
        (void)instance;
        (void)deviceContext;
        return EvalPatches(srcBuffer->BindCpuBuffer(), srcDesc, dstBuffer->BindCpuBuffer(), dstDesc, numPatchCoords,
                           (const PatchCoord *)patchCoords->BindCpuBuffer(), patchTable->GetPatchArrayBuffer(),
                           patchTable->GetPatchIndexBuffer(), patchTable->GetPatchParamBuffer());
    }

    template <typename SRC_BUFFER, typename DST_BUFFER, typename PATCHCOORD_BUFFER, typename PATCH_TABLE>
    static bool EvalPatches(SRC_BUFFER *srcBuffer, BufferDescriptor const &srcDesc, DST_BUFFER *dstBuffer,
                            BufferDescriptor const &dstDesc, DST_BUFFER *duBuffer, BufferDescriptor const &duDesc,
                            DST_BUFFER *dvBuffer, BufferDescriptor const &dvDesc, int numPatchCoords,
                            PATCHCOORD_BUFFER *patchCoords, PATCH_TABLE *patchTable, CpuEvaluator const *instance = NULL,
                            void *deviceContext = NULL) {
        (void)instance;
        (void)deviceContext;
        return EvalPatches(srcBuffer->BindCpuBuffer(), srcDesc, dstBuffer->BindCpuBuffer(), dstDesc,
                           duBuffer->BindCpuBuffer(), duDesc, dvBuffer->BindCpuBuffer(), dvDesc, numPatchCoords,
                           (const PatchCoord *)patchCoords->BindCpuBuffer(), patchTable->GetPatchArrayBuffer(),
                           patchTable->GetPatchIndexBuffer(), patchTable->GetPatchParamBuffer());
    }

    template <typename SRC_BUFFER, typename DST_BUFFER, typename PATCHCOORD_BUFFER, typename PATCH_TABLE>
    static bool EvalPatches(SRC_BUFFER *srcBuffer, BufferDescriptor const &srcDesc, DST_BUFFER *dstBuffer,
                            BufferDescriptor const &dstDesc, DST_BUFFER *duBuffer, BufferDescriptor const &duDesc,
                            DST_BUFFER *dvBuffer, BufferDescriptor const &dvDesc, DST_BUFFER *duuBuffer,
                            BufferDescriptor const &duuDesc, DST_BUFFER *duvBuffer, BufferDescriptor const &duvDesc,
                            DST_BUFFER *dvvBuffer, BufferDescriptor const &dvvDesc, int numPatchCoords,
                            PATCHCOORD_BUFFER *patchCoords, PATCH_TABLE *patchTable, CpuEvaluator const *instance = NULL,
                            void *deviceContext = NULL) {
        (void)instance;
        (void)deviceContext;
        return EvalPatches(srcBuffer->BindCpuBuffer(), srcDesc, dstBuffer->BindCpuBuffer(), dstDesc,
                           duBuffer->BindCpuBuffer(), duDesc, dvBuffer->BindCpuBuffer(), dvDesc,
                           duuBuffer->BindCpuBuffer(), duuDesc, duvBuffer->BindCpuBuffer(), duvDesc,
                           dvvBuffer->BindCpuBuffer(), dvvDesc, numPatchCoords,
                           (const PatchCoord *)patchCoords->BindCpuBuffer(), patchTable->GetPatchArrayBuffer(),
                           patchTable->GetPatchIndexBuffer(), patchTable->GetPatchParamBuffer());
    }

    static bool EvalPatches(const float *src, BufferDescriptor const &srcDesc, float *dst,
                            BufferDescriptor const &dstDesc, int numPatchCoords, const PatchCoord *patchCoords,
                            const PatchArray *patchArrays, const int *patchIndexBuffer,
                            const PatchParam *patchParamBuffer);

    static bool EvalPatches(const float *src, BufferDescriptor const &srcDesc, float *dst,
                            BufferDescriptor const &dstDesc, float *du, BufferDescriptor const &duDesc, float *dv,
                            BufferDescriptor const &dvDesc, int numPatchCoords, PatchCoord const *patchCoords,
                            PatchArray const *patchArrays, const int *patchIndexBuffer,
                            PatchParam const *patchParamBuffer);

    static bool EvalPatches(const float *src, BufferDescriptor const &srcDesc, float *dst,
                            BufferDescriptor const &dstDesc, float *du, BufferDescriptor const &duDesc, float *dv,
                            BufferDescriptor const &dvDesc, float *duu, BufferDescriptor const &duuDesc, float *duv,
                            BufferDescriptor const &duvDesc, float *dvv, BufferDescriptor const &dvvDesc,
                            int numPatchCoords, PatchCoord const *patchCoords, PatchArray const *patchArrays,
                            const int *patchIndexBuffer, PatchParam const *patchParamBuffer);

    // ---- varying: linear over each triangle's base vertices ----
    template <typename SRC_BUFFER, typename DST_BUFFER, typename PATCHCOORD_BUFFER, typename PATCH_TABLE>
    static bool EvalPatchesVarying(SRC_BUFFER *srcBuffer, BufferDescriptor const &srcDesc, DST_BUFFER *dstBuffer,
                                   BufferDescriptor const &dstDesc, int numPatchCoords, PATCHCOORD_BUFFER *patchCoords,
                                   PATCH_TABLE *patchTable, CpuEvaluator const *instance = NULL,
                                   void *deviceContext = NULL) {
        (void)instance;
        (void)deviceContext;
        return EvalPatches(srcBuffer->BindCpuBuffer(), srcDesc, dstBuffer->BindCpuBuffer(), dstDesc, numPatchCoords,
                           (const PatchCoord *)patchCoords->BindCpuBuffer(), patchTable->GetVaryingPatchArrayBuffer(),
                           patchTable->GetVaryingPatchIndexBuffer(), patchTable->GetPatchParamBuffer());
    }

    template <typename SRC_BUFFER, typename DST_BUFFER, typename PATCHCOORD_BUFFER, typename PATCH_TABLE>
    static bool EvalPatchesVarying(SRC_BUFFER *srcBuffer, BufferDescriptor const &srcDesc, DST_BUFFER *dstBuffer,
                                   BufferDescriptor const &dstDesc, DST_BUFFER *duBuffer,
                                   BufferDescriptor const &duDesc, DST_BUFFER *dvBuffer, BufferDescriptor const &dvDesc,
                                   int numPatchCoords, PATCHCOORD_BUFFER *patchCoords, PATCH_TABLE *patchTable,
                                   CpuEvaluator const *instance = NULL, void *deviceContext = NULL) {
        (void)instance;
        (void)deviceContext;
        return EvalPatches(srcBuffer->BindCpuBuffer(), srcDesc, dstBuffer->BindCpuBuffer(), dstDesc,
                           duBuffer->BindCpuBuffer(), duDesc, dvBuffer->BindCpuBuffer(), dvDesc, numPatchCoords,
                           (const PatchCoord *)patchCoords->BindCpuBuffer(), patchTable->GetVaryingPatchArrayBuffer(),
                           patchTable->GetVaryingPatchIndexBuffer(), patchTable->GetPatchParamBuffer());
    }

    static void Synchronize(void *deviceContext = NULL) { (void)deviceContext; }
};

} // namespace Osd
} // namespace OsdManifold
#endif
