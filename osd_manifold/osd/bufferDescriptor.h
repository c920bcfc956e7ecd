// osd/bufferDescriptor.h: OsdManifold::Osd::BufferDescriptor, OpenSubdiv's
// (offset, length, stride) view of interleaved primvar buffers, unchanged.
#ifndef OSD_MANIFOLD_OSD_BUFFER_DESCRIPTOR_H
#define OSD_MANIFOLD_OSD_BUFFER_DESCRIPTOR_H

namespace OsdManifold {
namespace Osd {

struct BufferDescriptor {
    BufferDescriptor() : offset(0), length(0), stride(0) {}
    BufferDescriptor(int o, int l, int s) : offset(o), length(l), stride(s) {}

    int GetLocalOffset() const { return stride > 0 ? offset % stride : 0; }
    bool IsValid() const { return (length > 0) && (length <= stride - GetLocalOffset()); }
    void Reset() { offset = length = stride = 0; }
    bool operator==(BufferDescriptor const &other) const {
        return offset == other.offset && length == other.length && stride == other.stride;
    }
    bool operator!=(BufferDescriptor const &other) const { return !(*this == other); }

    int offset; // offset to the first element
    int length; // elements per vertex
    int stride; // elements between two vertices
};

} // namespace Osd
} // namespace OsdManifold
#endif
