// far/splineData.h (internal): the object every osd_manifold class shares: the
// validated osdm_mesh and the osdm_spline built on it, the base-level topology
// tables behind Far::TopologyLevel, the control-net stencils, the mapping between
// the caller's corner order and the core's oriented triangles, and a pool of core
// workspaces for evaluation from any number of threads.
//
// Refiners, patch tables, Osd patch tables and Bfr surfaces hold it through a
// std::shared_ptr, so any of them may outlive the others (OpenSubdiv programs
// commonly delete the refiner right after building the patch table).
#ifndef OSD_MANIFOLD_FAR_SPLINE_DATA_H
#define OSD_MANIFOLD_FAR_SPLINE_DATA_H

#include "osdm/osdm_mesh.h"
#include "osdm/osdm_spline.h"

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace OsdManifold {
namespace Far {
namespace internal {

class SplineData {
public:
    struct Input {
        int numVertices = 0, numFaces = 0;
        int const *numVertsPerFace = nullptr;
        int const *vertIndicesPerFace = nullptr;
        float const *domainPositions = nullptr; // xyz per vertex
        osdm_spline_options splineOptions;
    };

    // Builds everything; on failure returns null and fills *message (one line).
    static std::shared_ptr<SplineData> Create(Input const &input, std::string *message);
    ~SplineData();
    SplineData(SplineData const &) = delete;
    SplineData &operator=(SplineData const &) = delete;

    osdm_mesh const *GetMesh() const { return _mesh; }
    osdm_spline const *GetSpline() const { return _spline; }

    int GetNumBaseVertices() const { return _nv; }
    int GetNumTriangles() const { return _ntri; }
    int GetNumControlPoints() const { return _ncp; }
    int GetMaxPatchSize() const { return _maxPatch; }
    int GetDegree() const { return _degree; }

    // The patch of triangle t: control points (indices into the control net), its size; 0 if not evaluable.
    int GetPatchSize(int t) const { return _patchSize[(size_t)t]; }
    int const *GetPatchControlPoints(int t) const { return _patchCvs[(size_t)t]; }
    // 1 if triangle t's patch is a fill patch (at a singular point, core/fill.h), else 0.
    int IsFillPatch(int t) const { return _patchFill[(size_t)t]; }

    // Control-point stencils over base vertices (CSR, the core's arrays).
    int const *GetStencilOffsets() const { return _stOffsets; }
    int const *GetStencilIndices() const { return _stIndices; }
    double const *GetStencilWeights() const { return _stWeights; }

    // Base level topology (the caller's faces, before triangulation).
    struct Topology {
        std::vector<int> faceOffsets, faceVerts, faceEdges;   // per input face
        std::vector<int> edgeVerts;                           // 2 per edge
        std::vector<int> edgeFaceOffsets, edgeFaces;          // CSR
        std::vector<unsigned short> edgeFaceLocal;            // edge's index in that face
        std::vector<int> vertFaceOffsets, vertFaces;          // CSR
        std::vector<unsigned short> vertFaceLocal;            // vertex's corner in that face
        std::vector<int> vertEdgeOffsets, vertEdges;          // CSR
        std::vector<unsigned short> vertEdgeLocal;            // 0 or 1: which end of the edge
        std::vector<unsigned char> edgeBoundary, vertBoundary;
        std::vector<int> faceFirstTriangle;                   // ptex face of each input face
        std::vector<int> triangleFace;                        // input face of each triangle
        std::vector<int> triangleCorners;                     // 3 per triangle, the caller's corner order
        int maxValence = 0;
    };
    Topology const &GetTopology() const { return _topo; }

    // Scratch for one evaluation at a time: a core workspace and buffers. Take one
    // per thread (or per call) with Acquire; it returns to the pool on destruction.
    struct Scratch {
        osdm_spline_workspace *ws = nullptr;
        std::vector<double> buf;  // used by EvaluateBasis
        std::vector<double> conv; // free for callers (precision conversion, gathers)
    };
    class Lease {
    public:
        Lease(SplineData const *owner, Scratch *s) : _owner(owner), _s(s) {}
        Lease(Lease &&o) noexcept : _owner(o._owner), _s(o._s) { o._s = nullptr; }
        Lease(Lease const &) = delete;
        Lease &operator=(Lease const &) = delete;
        ~Lease();
        Scratch *get() const { return _s; }

    private:
        SplineData const *_owner;
        Scratch *_s;
    };
    Lease Acquire() const;

    // Basis weights of triangle t's patch at the caller's (u, v) (corner 0 at (0,0),
    // corner 1 at (1,0), corner 2 at (0,1) in the caller's corner order), derivatives
    // with respect to that u, v. (u, v) is first clamped to the closed triangle.
    // Null outputs are skipped. Returns the patch size, 0 for a non-evaluable
    // triangle (outputs untouched), -1 on a core error (outputs NaN).
    int EvaluateBasis(Lease &lease, int t, double u, double v, double *wP, double *wDu, double *wDv,
                      double *wDuu, double *wDuv, double *wDvv) const;

    // Limit stencils at the base vertices over base vertices (positions and the two
    // tangents of one incident evaluable triangle), built on first use.
    struct VertexLimit {
        std::vector<int> offsets, indices; // CSR, nv + 1 offsets
        std::vector<double> w, du, dv;
    };
    VertexLimit const &GetVertexLimit() const;

    // Composes nw sets of basis weights over triangle t's patch control points with
    // the control stencils: stencils over base vertices, idx[i] with out[a][i].
    // `mark` is nv-sized scratch, all -1 on entry and on return. Null w[a] give zeros.
    void ComposeWithStencils(int t, int nw, double const *const *w, std::vector<int> &idx,
                             std::vector<double> *out, std::vector<int> &mark) const;

private:
    SplineData() = default;
    void buildTopology(Input const &input);

    osdm_mesh *_mesh = nullptr;
    osdm_spline *_spline = nullptr;
    int _nv = 0, _ntri = 0, _ncp = 0, _maxPatch = 0, _degree = 0;
    std::vector<int> _patchSize;
    std::vector<int const *> _patchCvs;
    std::vector<unsigned char> _patchFill;
    std::vector<signed char> _perm; // per triangle: -1 identity, else an index into the permutation table
    int const *_stOffsets = nullptr, *_stIndices = nullptr;
    double const *_stWeights = nullptr;
    Topology _topo;

    mutable std::mutex _poolMutex;
    mutable std::vector<Scratch *> _pool;
    mutable std::once_flag _limitOnce;
    mutable VertexLimit _limit;
};

} // namespace internal
} // namespace Far
} // namespace OsdManifold
#endif
