// sdc/options.h: OsdManifold::Sdc::Options, OpenSubdiv's subdivision options with the
// same enums, accessors and defaults. The values are stored and reported back; the
// manifold spline does not depend on them (it has no creases or boundary rules).
#ifndef OSD_MANIFOLD_SDC_OPTIONS_H
#define OSD_MANIFOLD_SDC_OPTIONS_H

namespace OsdManifold {
namespace Sdc {

class Options {
public:
    enum VtxBoundaryInterpolation { VTX_BOUNDARY_NONE = 0, VTX_BOUNDARY_EDGE_ONLY, VTX_BOUNDARY_EDGE_AND_CORNER };
    enum FVarLinearInterpolation {
        FVAR_LINEAR_NONE = 0,
        FVAR_LINEAR_CORNERS_ONLY,
        FVAR_LINEAR_CORNERS_PLUS1,
        FVAR_LINEAR_CORNERS_PLUS2,
        FVAR_LINEAR_BOUNDARIES,
        FVAR_LINEAR_ALL
    };
    enum CreasingMethod { CREASE_UNIFORM = 0, CREASE_CHAIKIN };
    enum TriangleSubdivision { TRI_SUB_CATMARK = 0, TRI_SUB_SMOOTH };

    Options()
        : _vtxBoundInterp(VTX_BOUNDARY_NONE), _fvarLinInterp(FVAR_LINEAR_ALL), _creasingMethod(CREASE_UNIFORM),
          _triangleSub(TRI_SUB_CATMARK) {}

    VtxBoundaryInterpolation GetVtxBoundaryInterpolation() const { return (VtxBoundaryInterpolation)_vtxBoundInterp; }
    void SetVtxBoundaryInterpolation(VtxBoundaryInterpolation b) { _vtxBoundInterp = (EnumIntType)b; }
    FVarLinearInterpolation GetFVarLinearInterpolation() const { return (FVarLinearInterpolation)_fvarLinInterp; }
    void SetFVarLinearInterpolation(FVarLinearInterpolation b) { _fvarLinInterp = (EnumIntType)b; }
    CreasingMethod GetCreasingMethod() const { return (CreasingMethod)_creasingMethod; }
    void SetCreasingMethod(CreasingMethod c) { _creasingMethod = (EnumIntType)c; }
    TriangleSubdivision GetTriangleSubdivision() const { return (TriangleSubdivision)_triangleSub; }
    void SetTriangleSubdivision(TriangleSubdivision t) { _triangleSub = (EnumIntType)t; }

private:
    typedef unsigned char EnumIntType;
    EnumIntType _vtxBoundInterp;
    EnumIntType _fvarLinInterp;
    EnumIntType _creasingMethod;
    EnumIntType _triangleSub;
};

} // namespace Sdc
} // namespace OsdManifold
#endif
