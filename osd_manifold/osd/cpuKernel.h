// osd/cpuKernel.h (internal): the loops behind CpuEvaluator and OmpEvaluator:
// stencil application and patch evaluation over interleaved float buffers, serial
// or with OpenMP threads (when the library was built with OpenMP). Results do not
// depend on the thread count. Sums are accumulated in double.
#ifndef OSD_MANIFOLD_OSD_CPU_KERNEL_H
#define OSD_MANIFOLD_OSD_CPU_KERNEL_H

#include "osd_manifold/osd/bufferDescriptor.h"
#include "osd_manifold/osd/types.h"

namespace OsdManifold {
namespace Osd {
namespace internal {

struct OutBuffer {
    float *ptr;
    BufferDescriptor desc;
};

// out[0..5]: P, Du, Dv, Duu, Duv, Dvv (null ptr = not wanted); w[0..5] likewise.
bool EvalStencilsKernel(const float *src, BufferDescriptor const &srcDesc, OutBuffer const out[6], const int *sizes,
                        const int *offsets, const int *indices, const float *const w[6], int start, int end,
                        bool threaded);

bool EvalPatchesKernel(const float *src, BufferDescriptor const &srcDesc, OutBuffer const out[6],
                       int numPatchCoords, const PatchCoord *patchCoords, const PatchArray *patchArrays,
                       const int *patchIndexBuffer, const PatchParam *patchParamBuffer, bool threaded);

// OmpEvaluator::SetNumThreads: 0 or less = OpenMP's default.
void SetKernelThreads(int n);

} // namespace internal
} // namespace Osd
} // namespace OsdManifold
#endif
