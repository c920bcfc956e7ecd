// far/topologyLevel.h: OsdManifold::Far::TopologyLevel, the read-only view of the
// refiner's one level (the base mesh as given: the caller's faces, before any
// triangulation), with OpenSubdiv's accessors. Vertex-face and vertex-edge lists
// are in face / edge order (OpenSubdiv orders them around the vertex). There are no
// sharpness values, holes or child levels: the queries about them answer 0 / false / empty.
#ifndef OSD_MANIFOLD_FAR_TOPOLOGY_LEVEL_H
#define OSD_MANIFOLD_FAR_TOPOLOGY_LEVEL_H

#include "osd_manifold/far/types.h"
#include "osd_manifold/far/splineData.h"

namespace OsdManifold {
namespace Far {

class TopologyRefiner;

class TopologyLevel {
public:
    int GetNumVertices() const { return (int)_t->vertBoundary.size(); }
    int GetNumFaces() const { return (int)_t->faceOffsets.size() - 1; }
    int GetNumEdges() const { return (int)_t->edgeBoundary.size(); }
    int GetNumFaceVertices() const { return (int)_t->faceVerts.size(); }

    ConstIndexArray GetFaceVertices(Index f) const { return csr(_t->faceOffsets, _t->faceVerts, f); }
    ConstIndexArray GetFaceEdges(Index f) const { return csr(_t->faceOffsets, _t->faceEdges, f); }
    ConstIndexArray GetEdgeVertices(Index e) const { return ConstIndexArray(&_t->edgeVerts[(size_t)(2 * e)], 2); }
    ConstIndexArray GetEdgeFaces(Index e) const { return csr(_t->edgeFaceOffsets, _t->edgeFaces, e); }
    ConstIndexArray GetVertexFaces(Index v) const { return csr(_t->vertFaceOffsets, _t->vertFaces, v); }
    ConstIndexArray GetVertexEdges(Index v) const { return csr(_t->vertEdgeOffsets, _t->vertEdges, v); }
    ConstLocalIndexArray GetVertexFaceLocalIndices(Index v) const {
        return csrl(_t->vertFaceOffsets, _t->vertFaceLocal, v);
    }
    ConstLocalIndexArray GetVertexEdgeLocalIndices(Index v) const {
        return csrl(_t->vertEdgeOffsets, _t->vertEdgeLocal, v);
    }
    ConstLocalIndexArray GetEdgeFaceLocalIndices(Index e) const {
        return csrl(_t->edgeFaceOffsets, _t->edgeFaceLocal, e);
    }

    Index FindEdge(Index v0, Index v1) const {
        ConstIndexArray es = GetVertexEdges(v0);
        for (int i = 0; i < es.size(); ++i) {
            int const *ev = &_t->edgeVerts[(size_t)(2 * es[i])];
            if ((ev[0] == v0 && ev[1] == v1) || (ev[0] == v1 && ev[1] == v0)) return es[i];
        }
        return INDEX_INVALID;
    }

    bool IsEdgeNonManifold(Index) const { return false; } // refused at creation
    bool IsVertexNonManifold(Index) const { return false; }
    bool IsEdgeBoundary(Index e) const { return _t->edgeBoundary[(size_t)e] != 0; }
    bool IsVertexBoundary(Index v) const { return _t->vertBoundary[(size_t)v] != 0; }
    bool IsVertexCorner(Index v) const { return GetVertexFaces(v).size() == 1; }
    bool IsVertexValenceRegular(Index v) const { return GetVertexEdges(v).size() == 6 || IsVertexCorner(v); }
    float GetEdgeSharpness(Index) const { return 0.0f; }
    float GetVertexSharpness(Index) const { return 0.0f; }
    bool IsEdgeInfSharp(Index) const { return false; }
    bool IsVertexInfSharp(Index) const { return false; }
    bool IsEdgeSemiSharp(Index) const { return false; }
    bool IsVertexSemiSharp(Index) const { return false; }
    bool IsFaceHole(Index) const { return false; }

    int GetNumFVarChannels() const { return 0; }
    int GetNumFVarValues(int = 0) const { return 0; }

    // No child level: empty / invalid.
    ConstIndexArray GetFaceChildFaces(Index) const { return ConstIndexArray(); }
    ConstIndexArray GetFaceChildEdges(Index) const { return ConstIndexArray(); }
    ConstIndexArray GetEdgeChildEdges(Index) const { return ConstIndexArray(); }
    Index GetFaceChildVertex(Index) const { return INDEX_INVALID; }
    Index GetEdgeChildVertex(Index) const { return INDEX_INVALID; }
    Index GetVertexChildVertex(Index) const { return INDEX_INVALID; }
    Index GetFaceParentFace(Index) const { return INDEX_INVALID; }

    bool ValidateTopology() const { return true; } // validated by the core at creation

    TopologyLevel() : _t(nullptr) {}
    ~TopologyLevel() {}

private:
    friend class TopologyRefiner;
    explicit TopologyLevel(internal::SplineData::Topology const *t) : _t(t) {}

    static ConstIndexArray csr(std::vector<int> const &off, std::vector<int> const &val, int i) {
        int b = off[(size_t)i], n = off[(size_t)i + 1] - b;
        return ConstIndexArray(val.data() + b, n);
    }
    static ConstLocalIndexArray csrl(std::vector<int> const &off, std::vector<unsigned short> const &val, int i) {
        int b = off[(size_t)i], n = off[(size_t)i + 1] - b;
        return ConstLocalIndexArray(val.data() + b, n);
    }

    internal::SplineData::Topology const *_t;
};

} // namespace Far
} // namespace OsdManifold
#endif
