// far/topologyRefinerFactoryOpenMesh.h: TopologyRefinerFactory specialisations for
// OpenMesh meshes (OpenMesh::TriMesh_ArrayKernelT<Traits> and
// PolyMesh_ArrayKernelT<Traits>, e.g. OpenMesh::TriMesh / PolyMesh). Header-only;
// include it only in code that uses OpenMesh.
//
// Vertices are the mesh's vertex handles in index order (a deleted vertex keeps its
// index and takes no part); faces are the non-deleted faces in index order, each
// with its vertices in OpenMesh's face-vertex circulation order (counter-clockwise,
// starting at the face's halfedge's target: corner 0 of a triangle). The point
// positions are the domain metric (TopologyDescriptor::domainPositions).
#ifndef OSD_MANIFOLD_FAR_TOPOLOGY_REFINER_FACTORY_OPENMESH_H
#define OSD_MANIFOLD_FAR_TOPOLOGY_REFINER_FACTORY_OPENMESH_H

#include "osd_manifold/far/error.h"
#include "osd_manifold/far/topologyDescriptor.h"
#include "osd_manifold/far/topologyRefinerFactory.h"

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <vector>

namespace OsdManifold {
namespace Far {
namespace internal {

template <class MESH>
TopologyRefiner *CreateFromOpenMesh(MESH const &mesh, TopologyRefinerFactoryBase::Options const &options,
                                    TopologyRefiner *(*create)(TopologyDescriptor const &,
                                                               TopologyRefinerFactoryBase::Options)) {
    try {
        std::vector<float> pos((size_t)mesh.n_vertices() * 3);
        for (auto vh : mesh.all_vertices()) {
            auto const &p = mesh.point(vh);
            for (int k = 0; k < 3; ++k) pos[(size_t)vh.idx() * 3 + (size_t)k] = (float)p[k];
        }
        std::vector<int> sizes, verts;
        sizes.reserve(mesh.n_faces());
        for (auto fh : mesh.faces()) { // skips deleted faces
            int n = 0;
            for (auto vh : mesh.fv_range(fh)) {
                verts.push_back(vh.idx());
                ++n;
            }
            sizes.push_back(n);
        }
        TopologyDescriptor desc;
        desc.numVertices = (int)mesh.n_vertices();
        desc.numFaces = (int)sizes.size();
        desc.numVertsPerFace = sizes.data();
        desc.vertIndicesPerFace = verts.data();
        desc.domainPositions = pos.data();
        return create(desc, options);
    } catch (...) {
        Error(FAR_RUNTIME_ERROR, "Failure in TopologyRefinerFactory<OpenMesh>::Create() -- osd_manifold: out of memory");
        return 0;
    }
}

} // namespace internal

template <class Traits>
class TopologyRefinerFactory<OpenMesh::TriMesh_ArrayKernelT<Traits>> : public TopologyRefinerFactoryBase {
public:
    typedef TopologyRefinerFactoryBase::Options Options;
    typedef OpenMesh::TriMesh_ArrayKernelT<Traits> MeshType;
    static TopologyRefiner *Create(MeshType const &mesh, Options options = Options()) {
        return internal::CreateFromOpenMesh(mesh, options, &TopologyRefinerFactory<TopologyDescriptor>::Create);
    }
    static TopologyRefiner *Create(TopologyRefiner const &baseLevel) { return share(baseLevel); }
};

template <class Traits>
class TopologyRefinerFactory<OpenMesh::PolyMesh_ArrayKernelT<Traits>> : public TopologyRefinerFactoryBase {
public:
    typedef TopologyRefinerFactoryBase::Options Options;
    typedef OpenMesh::PolyMesh_ArrayKernelT<Traits> MeshType;
    static TopologyRefiner *Create(MeshType const &mesh, Options options = Options()) {
        return internal::CreateFromOpenMesh(mesh, options, &TopologyRefinerFactory<TopologyDescriptor>::Create);
    }
    static TopologyRefiner *Create(TopologyRefiner const &baseLevel) { return share(baseLevel); }
};

} // namespace Far
} // namespace OsdManifold
#endif
