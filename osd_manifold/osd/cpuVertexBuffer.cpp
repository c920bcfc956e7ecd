// osd/cpuVertexBuffer.cpp: host vertex buffer (osd/cpuVertexBuffer.h).
#include "osd_manifold/osd/cpuVertexBuffer.h"

#include <cstring>
#include <new>

namespace OsdManifold {
namespace Osd {

CpuVertexBuffer::CpuVertexBuffer(int numElements, int numVertices)
    : _numElements(numElements), _numVertices(numVertices),
      _cpuBuffer(new float[(size_t)numElements * (size_t)numVertices]())
{
}

CpuVertexBuffer::~CpuVertexBuffer() { delete[] _cpuBuffer; }

CpuVertexBuffer *CpuVertexBuffer::Create(int numElements, int numVertices, void *)
{
    if (numElements < 0 || numVertices < 0) return nullptr;
    try {
        return new CpuVertexBuffer(numElements, numVertices);
    } catch (std::bad_alloc const &) {
        return nullptr;
    }
}

void CpuVertexBuffer::UpdateData(const float *src, int startVertex, int numVertices, void *)
{
    if (!src || startVertex < 0 || numVertices <= 0 || startVertex + numVertices > _numVertices) return;
    std::memcpy(_cpuBuffer + (size_t)startVertex * (size_t)_numElements, src,
                (size_t)numVertices * (size_t)_numElements * sizeof(float));
}

} // namespace Osd
} // namespace OsdManifold
