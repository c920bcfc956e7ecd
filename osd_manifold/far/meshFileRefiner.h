// far/meshFileRefiner.h: an osd_manifold convenience with no OpenSubdiv counterpart:
// read a mesh file (meshFile.h: .obj, .off, .ply, .stl) and create its refiner, the
// file's positions being the domain metric. Failures (unreadable or invalid file,
// invalid mesh, spline construction) go to Far::Error and return null.
#ifndef OSD_MANIFOLD_FAR_MESH_FILE_REFINER_H
#define OSD_MANIFOLD_FAR_MESH_FILE_REFINER_H

#include "osd_manifold/far/topologyRefiner.h"
#include "osd_manifold/far/topologyRefinerFactory.h"

#include <vector>

namespace OsdManifold {
namespace Far {

// positions, when given, receives the file's xyz per vertex (float), ready for the
// base part of a vertex buffer.
TopologyRefiner *CreateTopologyRefinerFromFile(
    char const *path,
    TopologyRefinerFactoryBase::Options const &options = TopologyRefinerFactoryBase::Options(Sdc::SCHEME_LOOP),
    std::vector<float> *positions = 0);

} // namespace Far
} // namespace OsdManifold
#endif
