// far/patchDescriptor.h: OsdManifold::Far::PatchDescriptor, OpenSubdiv's patch type
// tag with two more types, MANIFOLD_SPLINE and MANIFOLD_FILL (faces at singular points),
// and a per-descriptor control-vertex count.
//
// A manifold-spline patch lists the control points of every face that shares a
// vertex with its triangle, so its size depends on the valences around it (typically
// 40-120 for the cubic spline, against OpenSubdiv's fixed 12 for Loop and 20 for
// Gregory). The patch table groups patches by size, one array per size, each with a
// MANIFOLD_SPLINE descriptor whose GetNumControlVertices() is that true size: size
// weight arrays from the descriptors (or PatchTable::GetNumControlVertices(array)),
// never from a constant.
#ifndef OSD_MANIFOLD_FAR_PATCH_DESCRIPTOR_H
#define OSD_MANIFOLD_FAR_PATCH_DESCRIPTOR_H

#include "osd_manifold/far/types.h"
#include "osd_manifold/sdc/types.h"

#include <cstdio>

namespace OsdManifold {
namespace Far {

class PatchDescriptor {
public:
    enum Type {
        NON_PATCH = 0,
        POINTS,
        LINES,
        QUADS,
        TRIANGLES,
        LOOP,
        REGULAR,
        GREGORY,
        GREGORY_BOUNDARY,
        GREGORY_BASIS,
        GREGORY_TRIANGLE,
        MANIFOLD_SPLINE, // osd_manifold: a DMS spline patch over a triangle; size per descriptor
        MANIFOLD_FILL    // osd_manifold: a face at a singular point: the spline blended with the
                         // singular disk's fill (core/fill.h); size per descriptor
    };

    PatchDescriptor() : _type(NON_PATCH), _numCVs(-1) {}
    PatchDescriptor(int type) : _type((unsigned)type), _numCVs(GetNumControlVertices((Type)type)) {}
    // osd_manifold: a descriptor with its own control-vertex count (MANIFOLD_SPLINE, MANIFOLD_FILL).
    PatchDescriptor(int type, int numControlVertices) : _type((unsigned)type), _numCVs((short)numControlVertices) {}
    PatchDescriptor(PatchDescriptor const &d) : _type(d._type), _numCVs(d._numCVs) {}
    PatchDescriptor &operator=(PatchDescriptor const &d) {
        _type = d._type;
        _numCVs = d._numCVs;
        return *this;
    }

    Type GetType() const { return (Type)_type; }
    static inline bool IsAdaptive(Type type) { return type > TRIANGLES; }
    bool IsAdaptive() const { return IsAdaptive(GetType()); }

    // The fixed size of OpenSubdiv's types; -1 for NON_PATCH, MANIFOLD_SPLINE and MANIFOLD_FILL
    // (whose size is per descriptor: use the member function).
    static inline short GetNumControlVertices(Type t);
    static inline short GetNumFVarControlVertices(Type t) { return GetNumControlVertices(t); }
    short GetNumControlVertices() const { return _numCVs; }
    short GetNumFVarControlVertices() const { return _numCVs; }

    static short GetRegularPatchSize() { return 16; }
    static short GetGregoryPatchSize() { return 4; }
    static short GetGregoryBasisPatchSize() { return 20; }

    bool operator<(PatchDescriptor const other) const {
        return _type < other._type || (_type == other._type && _numCVs < other._numCVs);
    }
    bool operator==(PatchDescriptor const other) const { return _type == other._type && _numCVs == other._numCVs; }

    void print() const {
        static char const *names[] = {"NON_PATCH", "POINTS", "LINES", "QUADS", "TRIANGLES", "LOOP",
                                      "REGULAR", "GREGORY", "GREGORY_BOUNDARY", "GREGORY_BASIS",
                                      "GREGORY_TRIANGLE", "MANIFOLD_SPLINE", "MANIFOLD_FILL"};
        std::printf("    type %s, %d control vertices\n", _type <= MANIFOLD_FILL ? names[_type] : "?", _numCVs);
    }

private:
    unsigned int _type;
    short _numCVs;
};

typedef Vtr::ConstArray<PatchDescriptor> ConstPatchDescriptorArray;

inline short PatchDescriptor::GetNumControlVertices(Type type) {
    switch (type) {
    case REGULAR: return GetRegularPatchSize();
    case LOOP: return 12;
    case QUADS: return 4;
    case GREGORY:
    case GREGORY_BOUNDARY: return GetGregoryPatchSize();
    case GREGORY_BASIS: return GetGregoryBasisPatchSize();
    case GREGORY_TRIANGLE: return 18;
    case TRIANGLES: return 3;
    case LINES: return 2;
    case POINTS: return 1;
    default: return -1;
    }
}

} // namespace Far
} // namespace OsdManifold
#endif
