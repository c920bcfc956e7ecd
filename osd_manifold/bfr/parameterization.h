// bfr/parameterization.h: OsdManifold::Bfr::Parameterization. In a build with
// OpenSubdiv it is OpenSubdiv's own Bfr::Parameterization (re-exported, so
// OpenSubdiv's Bfr::Tessellation accepts it); every osd_manifold surface is a
// triangle (TRI, corners (0,0), (1,0), (0,1)). Without OpenSubdiv, a minimal
// class with the same name and the triangle queries stands in.
#ifndef OSD_MANIFOLD_BFR_PARAMETERIZATION_H
#define OSD_MANIFOLD_BFR_PARAMETERIZATION_H

#include "osd_manifold/config.h"

#if OSDM_HAVE_OPENSUBDIV
#include <opensubdiv/bfr/parameterization.h>

namespace OsdManifold {
namespace Bfr {
typedef OpenSubdiv::Bfr::Parameterization Parameterization;
namespace internal {
inline Parameterization TriangleParameterization() {
    return Parameterization(OpenSubdiv::Sdc::SCHEME_LOOP, 3);
}
} // namespace internal
} // namespace Bfr
} // namespace OsdManifold

#else
#include "osd_manifold/sdc/types.h"

namespace OsdManifold {
namespace Bfr {

class Parameterization {
public:
    enum Type { QUAD, TRI, QUAD_SUBFACES };

    Parameterization(Sdc::SchemeType scheme, int faceSize)
        : _type(scheme == Sdc::SCHEME_LOOP ? TRI : (faceSize == 4 ? QUAD : QUAD_SUBFACES)),
          _faceSize(faceSize > 0 ? faceSize : 0) {}
    Parameterization() : _type(TRI), _faceSize(0) {}
    bool IsValid() const { return _faceSize > 0; }
    Type GetType() const { return _type; }
    int GetFaceSize() const { return _faceSize; }
    bool HasSubFaces() const { return _type == QUAD_SUBFACES; }

    // Triangle queries (the only kind osd_manifold makes).
    template <typename REAL>
    void GetVertexCoord(int vertexIndex, REAL uv[2]) const {
        uv[0] = (REAL)(vertexIndex == 1);
        uv[1] = (REAL)(vertexIndex == 2);
    }
    template <typename REAL>
    void GetEdgeCoord(int edgeIndex, REAL t, REAL uv[2]) const {
        switch (edgeIndex) {
        case 0: uv[0] = t; uv[1] = 0; break;
        case 1: uv[0] = 1 - t; uv[1] = t; break;
        default: uv[0] = 0; uv[1] = 1 - t; break;
        }
    }
    template <typename REAL>
    void GetCenterCoord(REAL uv[2]) const {
        uv[0] = uv[1] = (REAL)(1.0 / 3.0);
    }

private:
    Type _type;
    int _faceSize;
};

namespace internal {
inline Parameterization TriangleParameterization() { return Parameterization(Sdc::SCHEME_LOOP, 3); }
} // namespace internal

} // namespace Bfr
} // namespace OsdManifold
#endif
#endif
