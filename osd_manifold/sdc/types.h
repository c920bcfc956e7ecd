// sdc/types.h: OsdManifold::Sdc::SchemeType, Split and SchemeTypeTraits, mirroring
// OpenSubdiv's sdc/types.h. osd_manifold accepts every scheme type for source
// compatibility; the surface is always the manifold spline over the (fan-)triangulated mesh.
#ifndef OSD_MANIFOLD_SDC_TYPES_H
#define OSD_MANIFOLD_SDC_TYPES_H

namespace OsdManifold {
namespace Sdc {

enum SchemeType { SCHEME_BILINEAR, SCHEME_CATMARK, SCHEME_LOOP };

enum Split { SPLIT_TO_QUADS, SPLIT_TO_TRIS, SPLIT_HYBRID };

struct SchemeTypeTraits {
    static SchemeType GetType(SchemeType schemeType) { return schemeType; }
    static Split GetTopologicalSplitType(SchemeType schemeType) {
        return schemeType == SCHEME_LOOP ? SPLIT_TO_TRIS : SPLIT_TO_QUADS;
    }
    static int GetRegularFaceSize(SchemeType schemeType) { return schemeType == SCHEME_LOOP ? 3 : 4; }
    static int GetRegularVertexValence(SchemeType schemeType) { return schemeType == SCHEME_LOOP ? 6 : 4; }
    static int GetLocalNeighborhoodSize(SchemeType schemeType) { return schemeType == SCHEME_BILINEAR ? 0 : 1; }
    static char const *GetName(SchemeType schemeType) {
        switch (schemeType) {
        case SCHEME_BILINEAR: return "bilinear";
        case SCHEME_CATMARK: return "catmark";
        case SCHEME_LOOP: return "loop";
        }
        return "unknown";
    }
};

} // namespace Sdc
} // namespace OsdManifold
#endif
