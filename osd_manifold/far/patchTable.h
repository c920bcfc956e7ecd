// far/patchTable.h: OsdManifold::Far::PatchTable, OpenSubdiv's patch container with
// the same accessors, holding one manifold-spline patch per evaluable base triangle.
//
// - Arrays: patches are grouped by type and true control-vertex count: first the
//   MANIFOLD_SPLINE arrays, one per count (ascending), then the MANIFOLD_FILL arrays
//   (faces at singular points, the spline blended with the singular disk's fill,
//   core/fill.h) likewise; within an array, patches are in triangle order. Both
//   types evaluate through EvaluateBasis alike.
// - Patch vertices index the buffer [base vertices | local points]: the local points
//   are the spline's control net (GetNumLocalPoints() of them), made from the base
//   vertices by GetLocalPointStencilTable() (float) or
//   GetLocalPointStencilTable<double>(); both precisions are always present.
// - GetPatchParam: face id = the ptex face (the base triangle), u = v = 0, depth 0,
//   boundary 0, transition 0, regular.
// - EvaluateBasis(handle, u, v, wP, wDu, wDv, wDuu, wDuv, wDvv): the weights of the
//   patch's control vertices at (u, v) of the ptex face (corner 0 at (0,0), corner 1
//   at (1,0), corner 2 at (0,1)), and their first and second derivatives with
//   respect to u and v. (u, v) slightly outside the triangle is clamped onto it.
//   It is const and safe from any number of threads: each call takes a core
//   workspace from a mutex-guarded pool owned by the spline (no allocation once
//   the pool is warm; no thread_local state).
// - Varying data is linear over the triangle's three base vertices
//   (GetVaryingPatchDescriptor() is TRIANGLES). No face-varying channels,
//   sharpness or quad offsets: those accessors return empty tables.
#ifndef OSD_MANIFOLD_FAR_PATCH_TABLE_H
#define OSD_MANIFOLD_FAR_PATCH_TABLE_H

#include "osd_manifold/far/patchDescriptor.h"
#include "osd_manifold/far/patchParam.h"
#include "osd_manifold/far/stencilTable.h"
#include "osd_manifold/far/types.h"
#include "osd_manifold/sdc/options.h"

#include <memory>
#include <vector>

namespace OsdManifold {
namespace Far {

namespace internal {
class SplineData;
}

class PatchTable {
public:
    class PatchHandle {
    public:
        friend class PatchTable;
        friend class PatchMap;
        Index arrayIndex, // array of the patch
            patchIndex,   // absolute index of the patch
            vertIndex;    // offset of its first control vertex in GetPatchControlVerticesTable()
    };

    PatchTable(PatchTable const &src);
    ~PatchTable();

    bool IsFeatureAdaptive() const { return true; }
    int GetNumControlVerticesTotal() const { return (int)_patchVerts.size(); }
    int GetNumPatchesTotal() const { return (int)_paramTable.size(); }
    int GetMaxValence() const { return _maxValence; }
    int GetNumPtexFaces() const { return _numPtexFaces; }

    PatchDescriptor GetPatchDescriptor(PatchHandle const &handle) const { return _arrays[(size_t)handle.arrayIndex].desc; }
    ConstIndexArray GetPatchVertices(PatchHandle const &handle) const {
        return ConstIndexArray(&_patchVerts[(size_t)handle.vertIndex],
                               _arrays[(size_t)handle.arrayIndex].desc.GetNumControlVertices());
    }
    PatchParam GetPatchParam(PatchHandle const &handle) const { return _paramTable[(size_t)handle.patchIndex]; }
    ConstIndexArray GetPatchVertices(int array, int patch) const {
        PatchArray const &a = _arrays[(size_t)array];
        int n = a.desc.GetNumControlVertices();
        return ConstIndexArray(&_patchVerts[(size_t)(a.vertIndex + patch * n)], n);
    }
    PatchParam GetPatchParam(int array, int patch) const {
        return _paramTable[(size_t)(_arrays[(size_t)array].patchIndex + patch)];
    }

    int GetNumPatchArrays() const { return (int)_arrays.size(); }
    int GetNumPatches(int array) const { return _arrays[(size_t)array].numPatches; }
    int GetNumControlVertices(int array) const {
        return _arrays[(size_t)array].numPatches * _arrays[(size_t)array].desc.GetNumControlVertices();
    }
    PatchDescriptor GetPatchArrayDescriptor(int array) const { return _arrays[(size_t)array].desc; }
    ConstIndexArray GetPatchArrayVertices(int array) const {
        PatchArray const &a = _arrays[(size_t)array];
        return ConstIndexArray(_patchVerts.data() + a.vertIndex, a.numPatches * a.desc.GetNumControlVertices());
    }
    ConstPatchParamArray const GetPatchParams(int array) const {
        PatchArray const &a = _arrays[(size_t)array];
        return ConstPatchParamArray(_paramTable.data() + a.patchIndex, a.numPatches);
    }

    // Local points: the spline's control net.
    int GetNumLocalPoints() const { return _localStencils ? _localStencils->GetNumStencils() : 0; }
    StencilTable const *GetLocalPointStencilTable() const { return _localStencils.get(); }
    template <typename REAL>
    StencilTableReal<REAL> const *GetLocalPointStencilTable() const;
    template <typename REAL>
    bool LocalPointStencilPrecisionMatchesType() const { return true; } // both precisions are kept
    template <class T>
    void ComputeLocalPointValues(T const *src, T *dst) const {
        if (_localStencils) _localStencils->UpdateValues(src, dst);
    }

    // Varying: linear, no local points.
    int GetNumLocalPointsVarying() const { return 0; }
    StencilTable const *GetLocalPointVaryingStencilTable() const { return 0; }
    template <typename REAL>
    StencilTableReal<REAL> const *GetLocalPointVaryingStencilTable() const { return 0; }
    template <typename REAL>
    bool LocalPointVaryingStencilPrecisionMatchesType() const { return true; }
    template <class T>
    void ComputeLocalPointValuesVarying(T const *, T *) const {}
    PatchDescriptor GetVaryingPatchDescriptor() const { return PatchDescriptor(PatchDescriptor::TRIANGLES); }
    ConstIndexArray GetPatchVaryingVertices(PatchHandle const &handle) const {
        return ConstIndexArray(&_varyingVerts[(size_t)handle.patchIndex * 3], 3);
    }
    ConstIndexArray GetPatchVaryingVertices(int array, int patch) const {
        return ConstIndexArray(&_varyingVerts[(size_t)(_arrays[(size_t)array].patchIndex + patch) * 3], 3);
    }
    ConstIndexArray GetPatchArrayVaryingVertices(int array) const {
        PatchArray const &a = _arrays[(size_t)array];
        return ConstIndexArray(_varyingVerts.data() + (size_t)a.patchIndex * 3, a.numPatches * 3);
    }
    ConstIndexArray GetVaryingVertices() const { return ConstIndexArray(_varyingVerts.data(), (int)_varyingVerts.size()); }

    // Face-varying: none.
    int GetNumFVarChannels() const { return 0; }
    int GetNumLocalPointsFaceVarying(int = 0) const { return 0; }
    StencilTable const *GetLocalPointFaceVaryingStencilTable(int = 0) const { return 0; }

    typedef std::vector<Index> VertexValenceTable;
    VertexValenceTable const &GetVertexValenceTable() const { return _empty; }
    float GetSingleCreasePatchSharpnessValue(PatchHandle const &) const { return 0.0f; }
    float GetSingleCreasePatchSharpnessValue(int, int) const { return 0.0f; }

    typedef std::vector<Index> PatchVertsTable;
    PatchVertsTable const &GetPatchControlVerticesTable() const { return _patchVerts; }
    PatchParamTable const &GetPatchParamTable() const { return _paramTable; }
    std::vector<Index> const &GetSharpnessIndexTable() const { return _empty; }
    std::vector<float> const &GetSharpnessValues() const { return _emptyFloat; }
    typedef std::vector<unsigned int> QuadOffsetsTable;
    QuadOffsetsTable const &GetQuadOffsetsTable() const { return _emptyQuad; }

    void print() const;

    template <typename REAL>
    void EvaluateBasis(PatchHandle const &handle, REAL u, REAL v, REAL wP[], REAL wDu[] = 0, REAL wDv[] = 0,
                       REAL wDuu[] = 0, REAL wDuv[] = 0, REAL wDvv[] = 0) const {
        evaluateBasis(handle, (double)u, (double)v, wP, wDu, wDv, wDuu, wDuv, wDvv);
    }
    void EvaluateBasis(PatchHandle const &handle, float u, float v, float wP[], float wDu[] = 0, float wDv[] = 0,
                       float wDuu[] = 0, float wDuv[] = 0, float wDvv[] = 0) const {
        evaluateBasis(handle, (double)u, (double)v, wP, wDu, wDv, wDuu, wDuv, wDvv);
    }
    void EvaluateBasis(PatchHandle const &handle, double u, double v, double wP[], double wDu[] = 0,
                       double wDv[] = 0, double wDuu[] = 0, double wDuv[] = 0, double wDvv[] = 0) const {
        evaluateBasis(handle, u, v, wP, wDu, wDv, wDuu, wDuv, wDvv);
    }

    // Linear weights over the three varying vertices.
    template <typename REAL>
    void EvaluateBasisVarying(PatchHandle const &, REAL u, REAL v, REAL wP[], REAL wDu[] = 0, REAL wDv[] = 0,
                              REAL wDuu[] = 0, REAL wDuv[] = 0, REAL wDvv[] = 0) const {
        if (wP) { wP[0] = 1 - u - v; wP[1] = u; wP[2] = v; }
        if (wDu) { wDu[0] = -1; wDu[1] = 1; wDu[2] = 0; }
        if (wDv) { wDv[0] = -1; wDv[1] = 0; wDv[2] = 1; }
        for (REAL *w : {wDuu, wDuv, wDvv})
            if (w) w[0] = w[1] = w[2] = 0;
    }

    // osd_manifold additions.
    std::shared_ptr<internal::SplineData const> const &GetSplineData() const { return _data; }
    // The handle of the patch of ptex face `face`, or null (no patch there).
    PatchHandle const *GetPatchHandleForFace(int face) const {
        return (face >= 0 && face < (int)_faceHandle.size() && _faceHandle[(size_t)face].arrayIndex >= 0)
                   ? &_faceHandle[(size_t)face]
                   : 0;
    }

protected:
    friend class PatchTableFactory;
    PatchTable() : _maxValence(0), _numPtexFaces(0) {}

private:
    struct PatchArray {
        PatchDescriptor desc;
        int numPatches, patchIndex, vertIndex;
    };
    void evaluateBasis(PatchHandle const &handle, double u, double v, float *wP, float *wDu, float *wDv,
                       float *wDuu, float *wDuv, float *wDvv) const;
    void evaluateBasis(PatchHandle const &handle, double u, double v, double *wP, double *wDu, double *wDv,
                       double *wDuu, double *wDuv, double *wDvv) const;

    std::shared_ptr<internal::SplineData const> _data;
    std::vector<PatchArray> _arrays;
    PatchVertsTable _patchVerts;
    PatchParamTable _paramTable;
    std::vector<Index> _varyingVerts;
    std::vector<PatchHandle> _faceHandle; // per ptex face; arrayIndex -1 where none
    std::unique_ptr<StencilTable> _localStencils;
    std::unique_ptr<StencilTableReal<double>> _localStencilsDouble;
    int _maxValence, _numPtexFaces;
    std::vector<Index> _empty;
    std::vector<float> _emptyFloat;
    QuadOffsetsTable _emptyQuad;
};

template <>
inline StencilTableReal<float> const *PatchTable::GetLocalPointStencilTable<float>() const {
    return _localStencils.get();
}
template <>
inline StencilTableReal<double> const *PatchTable::GetLocalPointStencilTable<double>() const {
    return _localStencilsDouble.get();
}

} // namespace Far
} // namespace OsdManifold
#endif
