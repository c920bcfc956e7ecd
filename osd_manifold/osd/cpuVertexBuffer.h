// osd/cpuVertexBuffer.h: OsdManifold::Osd::CpuVertexBuffer, OpenSubdiv's interleaved
// float buffer in host memory (BindCpuBuffer for the evaluators).
#ifndef OSD_MANIFOLD_OSD_CPU_VERTEX_BUFFER_H
#define OSD_MANIFOLD_OSD_CPU_VERTEX_BUFFER_H

#include <cstddef>

namespace OsdManifold {
namespace Osd {

class CpuVertexBuffer {
public:
    // Null when numElements or numVertices is negative or memory runs out.
    static CpuVertexBuffer *Create(int numElements, int numVertices, void *deviceContext = NULL);
    ~CpuVertexBuffer();

    // Copies numVertices vertices of GetNumElements() floats into the buffer from startVertex.
    void UpdateData(const float *src, int startVertex, int numVertices, void *deviceContext = NULL);
    int GetNumElements() const { return _numElements; }
    int GetNumVertices() const { return _numVertices; }
    float *BindCpuBuffer() { return _cpuBuffer; }

protected:
    CpuVertexBuffer(int numElements, int numVertices);

private:
    CpuVertexBuffer(CpuVertexBuffer const &) = delete;
    CpuVertexBuffer &operator=(CpuVertexBuffer const &) = delete;
    int _numElements;
    int _numVertices;
    float *_cpuBuffer;
};

} // namespace Osd
} // namespace OsdManifold
#endif
