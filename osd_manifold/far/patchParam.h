// far/patchParam.h: OsdManifold::Far::PatchParam, OpenSubdiv's packed per-patch
// parameterisation (face id, u/v origin, depth, boundary and transition masks,
// regular flag), bit for bit. osd_manifold's patches cover a whole base triangle:
// face id = the triangle (ptex face), u = v = 0, depth 0, boundary 0, transition 0,
// regular, so Normalize / Unnormalize are the identity.
#ifndef OSD_MANIFOLD_FAR_PATCH_PARAM_H
#define OSD_MANIFOLD_FAR_PATCH_PARAM_H

#include "osd_manifold/far/types.h"

#include <vector>

namespace OsdManifold {
namespace Far {

struct PatchParam {
    void Set(Index faceid, short u, short v, unsigned short depth, bool nonquad, unsigned short boundary,
             unsigned short transition, bool regular = false);
    void Clear() { field0 = field1 = 0; }

    Index GetFaceId() const { return Index(unpack(field0, 28, 0)); }
    unsigned short GetU() const { return (unsigned short)unpack(field1, 10, 22); }
    unsigned short GetV() const { return (unsigned short)unpack(field1, 10, 12); }
    unsigned short GetTransition() const { return (unsigned short)unpack(field0, 4, 28); }
    unsigned short GetBoundary() const { return (unsigned short)unpack(field1, 5, 7); }
    bool NonQuadRoot() const { return unpack(field1, 1, 4) != 0; }
    unsigned short GetDepth() const { return (unsigned short)unpack(field1, 4, 0); }
    float GetParamFraction() const { return 1.0f / (float)(1 << (GetDepth() - NonQuadRoot())); }

    template <typename REAL>
    void Normalize(REAL &u, REAL &v) const;
    template <typename REAL>
    void NormalizeTriangle(REAL &u, REAL &v) const;
    template <typename REAL>
    void Unnormalize(REAL &u, REAL &v) const;
    template <typename REAL>
    void UnnormalizeTriangle(REAL &u, REAL &v) const;

    bool IsTriangleRotated() const { return (GetU() + GetV()) >= (1 << GetDepth()); }
    bool IsRegular() const { return unpack(field1, 1, 5) != 0; }

    unsigned int field0 : 32;
    unsigned int field1 : 32;

private:
    unsigned int pack(unsigned int value, int width, int offset) const {
        return (unsigned int)((value & ((1u << width) - 1)) << offset);
    }
    unsigned int unpack(unsigned int value, int width, int offset) const {
        return (unsigned int)((value >> offset) & ((1u << width) - 1));
    }
};

typedef std::vector<PatchParam> PatchParamTable;
typedef Vtr::Array<PatchParam> PatchParamArray;
typedef Vtr::ConstArray<PatchParam> ConstPatchParamArray;

inline void PatchParam::Set(Index faceid, short u, short v, unsigned short depth, bool nonquad,
                            unsigned short boundary, unsigned short transition, bool regular) {
    field0 = pack((unsigned)faceid, 28, 0) | pack(transition, 4, 28);
    field1 = pack((unsigned)u, 10, 22) | pack((unsigned)v, 10, 12) | pack(boundary, 5, 7) | pack(regular, 1, 5) |
             pack(nonquad, 1, 4) | pack(depth, 4, 0);
}

template <typename REAL>
inline void PatchParam::Normalize(REAL &u, REAL &v) const {
    REAL fracInv = (REAL)(1.0f / GetParamFraction());
    u = u * fracInv - (REAL)GetU();
    v = v * fracInv - (REAL)GetV();
}

template <typename REAL>
inline void PatchParam::Unnormalize(REAL &u, REAL &v) const {
    REAL frac = (REAL)GetParamFraction();
    u = (u + (REAL)GetU()) * frac;
    v = (v + (REAL)GetV()) * frac;
}

template <typename REAL>
inline void PatchParam::NormalizeTriangle(REAL &u, REAL &v) const {
    if (IsTriangleRotated()) {
        REAL fracInv = (REAL)(1.0f / GetParamFraction());
        int depthFactor = 1 << GetDepth();
        u = (REAL)(depthFactor - GetU()) - (u * fracInv);
        v = (REAL)(depthFactor - GetV()) - (v * fracInv);
    } else {
        Normalize(u, v);
    }
}

template <typename REAL>
inline void PatchParam::UnnormalizeTriangle(REAL &u, REAL &v) const {
    if (IsTriangleRotated()) {
        REAL frac = (REAL)GetParamFraction();
        int depthFactor = 1 << GetDepth();
        u = ((REAL)(depthFactor - GetU()) - u) * frac;
        v = ((REAL)(depthFactor - GetV()) - v) * frac;
    } else {
        Unnormalize(u, v);
    }
}

} // namespace Far
} // namespace OsdManifold
#endif
