// osd/cpuKernel.cpp: stencil and patch kernels for the CPU / OpenMP evaluators (osd/cpuKernel.h).
#include "osd_manifold/osd/cpuKernel.h"

#include "osd_manifold/far/splineData.h"

#include <atomic>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace OsdManifold {
namespace Osd {
namespace internal {

namespace {

std::atomic<int> kernelThreads{0};

int threadCount(bool threaded, long work)
{
#ifdef _OPENMP
    if (!threaded || work < 64) return 1;
    int n = kernelThreads.load();
    return n > 0 ? n : omp_get_max_threads();
#else
    (void)threaded;
    (void)work;
    return 1;
#endif
}

bool validOut(OutBuffer const &o) { return !o.ptr || (o.desc.length > 0 && o.desc.stride > 0); }

} // namespace

void SetKernelThreads(int n) { kernelThreads.store(n); }

bool EvalStencilsKernel(const float *src, BufferDescriptor const &srcDesc, OutBuffer const out[6], const int *sizes,
                        const int *offsets, const int *indices, const float *const w[6], int start, int end,
                        bool threaded)
{
    if (end <= start) return true;
    if (!src || !sizes || !offsets || !indices || srcDesc.length <= 0 || srcDesc.stride <= 0) return false;
    for (int a = 0; a < 6; ++a)
        if (!validOut(out[a]) || (out[a].ptr && !w[a])) return false;
    bool ok = true;
    int nth = threadCount(threaded, (long)(end - start));
#ifdef _OPENMP
#pragma omp parallel num_threads(nth) if (nth > 1)
#endif
    {
        (void)nth;
        std::vector<double> acc((size_t)srcDesc.length);
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
        for (int i = start; i < end; ++i) {
            int o = offsets[i], n = sizes[i];
            for (int a = 0; a < 6; ++a) {
                if (!out[a].ptr) continue;
                int len = out[a].desc.length < srcDesc.length ? out[a].desc.length : srcDesc.length;
                for (int k = 0; k < len; ++k) acc[(size_t)k] = 0;
                for (int j = 0; j < n; ++j) {
                    const float *s = src + srcDesc.offset + (long)indices[o + j] * srcDesc.stride;
                    double wt = w[a][o + j];
                    for (int k = 0; k < len; ++k) acc[(size_t)k] += wt * s[k];
                }
                float *d = out[a].ptr + out[a].desc.offset + (long)i * out[a].desc.stride;
                for (int k = 0; k < len; ++k) d[k] = (float)acc[(size_t)k];
            }
        }
    }
    return ok;
}

bool EvalPatchesKernel(const float *src, BufferDescriptor const &srcDesc, OutBuffer const out[6],
                       int numPatchCoords, const PatchCoord *patchCoords, const PatchArray *patchArrays,
                       const int *patchIndexBuffer, const PatchParam *patchParamBuffer, bool threaded)
{
    if (numPatchCoords <= 0) return true;
    if (!src || !patchCoords || !patchArrays || !patchIndexBuffer || !patchParamBuffer || srcDesc.length <= 0 ||
        srcDesc.stride <= 0)
        return false;
    for (int a = 0; a < 6; ++a)
        if (!validOut(out[a])) return false;
    // Any array evaluates through its own spline; find one for the leases.
    Far::internal::SplineData const *spline = nullptr;
    for (int i = 0; i < numPatchCoords && !spline; ++i) spline = patchArrays[patchCoords[i].handle.arrayIndex].spline;
    std::atomic<bool> ok{true};
    int nth = threadCount(threaded, (long)numPatchCoords);
#ifdef _OPENMP
#pragma omp parallel num_threads(nth) if (nth > 1)
#endif
    {
        (void)nth;
        Far::internal::SplineData::Lease lease =
            spline ? spline->Acquire() : Far::internal::SplineData::Lease(nullptr, nullptr);
        std::vector<double> wbuf, acc((size_t)srcDesc.length);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 64)
#endif
        for (int i = 0; i < numPatchCoords; ++i) {
            PatchCoord const &coord = patchCoords[i];
            PatchArray const &array = patchArrays[coord.handle.arrayIndex];
            int ncv = array.GetStride();
            const int *cvs = patchIndexBuffer + array.GetIndexBase() +
                             (long)ncv * (coord.handle.patchIndex - array.GetPrimitiveIdBase());
            if (wbuf.size() < (size_t)6 * (size_t)ncv) wbuf.resize((size_t)6 * (size_t)ncv);
            double *w[6];
            for (int a = 0; a < 6; ++a) w[a] = out[a].ptr ? wbuf.data() + (size_t)a * (size_t)ncv : nullptr;
            double u = coord.s, v = coord.t;
            bool good = true;
            if (array.GetPatchType() == Far::PatchDescriptor::TRIANGLES && ncv == 3) {
                double lw[6][3] = {{1 - u - v, u, v}, {-1, 1, 0}, {-1, 0, 1}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
                for (int a = 0; a < 6; ++a)
                    if (w[a])
                        for (int k = 0; k < 3; ++k) w[a][k] = lw[a][k];
            } else if (array.spline && (array.GetPatchType() == Far::PatchDescriptor::MANIFOLD_SPLINE ||
                                        array.GetPatchType() == Far::PatchDescriptor::MANIFOLD_FILL)) {
                if (array.spline != spline) { // a table mixing splines: rare, take a lease for it
                    Far::internal::SplineData::Lease other = array.spline->Acquire();
                    good = array.spline->EvaluateBasis(other, patchParamBuffer[coord.handle.patchIndex].GetFaceId(),
                                                       u, v, w[0], w[1], w[2], w[3], w[4], w[5]) == ncv;
                } else {
                    good = spline->EvaluateBasis(lease, patchParamBuffer[coord.handle.patchIndex].GetFaceId(), u, v,
                                                 w[0], w[1], w[2], w[3], w[4], w[5]) == ncv;
                }
            } else {
                good = false;
            }
            if (!good) ok.store(false);
            for (int a = 0; a < 6; ++a) {
                if (!out[a].ptr) continue;
                int len = out[a].desc.length < srcDesc.length ? out[a].desc.length : srcDesc.length;
                float *d = out[a].ptr + out[a].desc.offset + (long)i * out[a].desc.stride;
                if (!good) {
                    for (int k = 0; k < len; ++k) d[k] = 0.0f;
                    continue;
                }
                for (int k = 0; k < len; ++k) acc[(size_t)k] = 0;
                for (int j = 0; j < ncv; ++j) {
                    const float *s = src + srcDesc.offset + (long)cvs[j] * srcDesc.stride;
                    double wt = w[a][j];
                    for (int k = 0; k < len; ++k) acc[(size_t)k] += wt * s[k];
                }
                for (int k = 0; k < len; ++k) d[k] = (float)acc[(size_t)k];
            }
        }
    }
    return ok.load();
}

} // namespace internal
} // namespace Osd
} // namespace OsdManifold
