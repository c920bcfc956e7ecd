// far/topologyDescriptor.h: OsdManifold::Far::TopologyDescriptor, OpenSubdiv's plain
// mesh description with the same fields, plus one: `domainPositions`.
//
// domainPositions (xyz per base vertex, float, as vertex buffers usually are) gives
// the metric of the spline's parametric domain: the conformal structure, the
// atlas and the knots all come from it. It is read once, by
// TopologyRefinerFactory<TopologyDescriptor>::Create, and not kept. When it is null
// the domain metric is equilateral (every edge of length 1), so a program written
// for OpenSubdiv works unchanged; giving the positions makes the spline follow the
// mesh's own conformal structure, which is usually closer to the Loop surface.
//
// Creases, corners, holes and face-varying channels are accepted and ignored
// (a warning through Far::Warning says so); isLeftHanded changes nothing (the
// surface and the (u, v) of each face follow the given corner order either way).
// Faces may be polygons: they are fan-triangulated ((v0,v1,v2), (v0,v2,v3), ...),
// and patches, ptex faces and Bfr surfaces are per triangle (one per face for
// triangle meshes, as Loop requires). Invalid meshes are refused with a message:
// non-manifold edges or vertices, non-orientable components, degenerate faces,
// indices out of range, NaN coordinates (OpenSubdiv accepts some of these).
#ifndef OSD_MANIFOLD_FAR_TOPOLOGY_DESCRIPTOR_H
#define OSD_MANIFOLD_FAR_TOPOLOGY_DESCRIPTOR_H

#include "osd_manifold/far/topologyRefinerFactory.h"
#include "osd_manifold/far/types.h"

namespace OsdManifold {
namespace Far {

struct TopologyDescriptor {
    int numVertices, numFaces;
    int const *numVertsPerFace;
    Index const *vertIndicesPerFace;

    int numCreases;
    Index const *creaseVertexIndexPairs;
    float const *creaseWeights;

    int numCorners;
    Index const *cornerVertexIndices;
    float const *cornerWeights;

    int numHoles;
    Index const *holeIndices;

    bool isLeftHanded;

    struct FVarChannel {
        int numValues;
        Index const *valueIndices;
        FVarChannel() : numValues(0), valueIndices(0) {}
    };
    int numFVarChannels;
    FVarChannel const *fvarChannels;

    // osd_manifold: xyz per base vertex, the domain metric (required, see above).
    float const *domainPositions;

    TopologyDescriptor()
        : numVertices(0), numFaces(0), numVertsPerFace(0), vertIndicesPerFace(0), numCreases(0),
          creaseVertexIndexPairs(0), creaseWeights(0), numCorners(0), cornerVertexIndices(0), cornerWeights(0),
          numHoles(0), holeIndices(0), isLeftHanded(false), numFVarChannels(0), fvarChannels(0), domainPositions(0) {}
};

template <>
TopologyRefiner *TopologyRefinerFactory<TopologyDescriptor>::Create(TopologyDescriptor const &desc, Options options);

} // namespace Far
} // namespace OsdManifold
#endif
