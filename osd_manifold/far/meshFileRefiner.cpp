// far/meshFileRefiner.cpp: refiners straight from mesh files (far/meshFileRefiner.h).
#include "osd_manifold/far/meshFileRefiner.h"

#include "osd_manifold/far/error.h"
#include "osd_manifold/far/topologyDescriptor.h"
#include "osd_manifold/meshFile.h"

namespace OsdManifold {
namespace Far {

TopologyRefiner *CreateTopologyRefinerFromFile(char const *path, TopologyRefinerFactoryBase::Options const &options,
                                               std::vector<float> *positions)
{
    osdm_mesh_arrays a;
    osdm_error err;
    if (!path || osdm_read_mesh_file(path, nullptr, &a, &err) != OSDM_OK) {
        Error(FAR_RUNTIME_ERROR, "osd_manifold: %s", path ? err.message : "no mesh file name");
        return nullptr;
    }
    TopologyRefiner *r = nullptr;
    try {
        std::vector<float> pos((size_t)a.num_vertices * 3);
        for (size_t i = 0; i < pos.size(); ++i) pos[i] = (float)a.positions[i];
        TopologyDescriptor d;
        d.numVertices = a.num_vertices;
        d.numFaces = a.num_faces;
        d.numVertsPerFace = a.face_sizes;
        d.vertIndicesPerFace = a.face_vertices;
        d.domainPositions = pos.data();
        r = TopologyRefinerFactory<TopologyDescriptor>::Create(d, options);
        if (r && positions) positions->swap(pos);
    } catch (...) {
        Error(FAR_RUNTIME_ERROR, "osd_manifold: %s: out of memory", path);
    }
    osdm_mesh_arrays_free(&a);
    return r;
}

} // namespace Far
} // namespace OsdManifold
