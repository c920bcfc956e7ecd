// tessellate.h: uniform tessellation of any Surface at rate R per face (R^2
// triangles per base triangle), watertight: every base vertex and every point on
// a shared edge is evaluated once and welded, so a closed input gives a closed
// triangle mesh. Each output vertex keeps the (face, u, v) it was evaluated at;
// each output triangle its base face and its corners' (u, v) in that face.
#ifndef OSDM_COMPARE_TESSELLATE_H
#define OSDM_COMPARE_TESSELLATE_H

#include <vector>

#include "surface.h"

namespace osdm_cmp {

struct Tessellation {
    std::vector<double> P, N;       // 3 * nv positions and unit normals
    std::vector<int> tri;           // 3 * nt, oriented like the base faces
    std::vector<int> triFace;       // nt: base face
    std::vector<double> triUV;      // 6 * nt: (u, v) of each corner in triFace's frame
    std::vector<int> vertFace;      // nv: face the vertex was evaluated in
    std::vector<double> vertUV;     // 2 * nv
    int failedPoints = 0;           // points the surface could not evaluate (skipped faces excluded)
    int skippedFaces = 0;           // faces left out (mask or not evaluable)
    int numVertices() const { return (int)P.size() / 3; }
    int numTriangles() const { return (int)tri.size() / 3; }
    double area() const;
};

// Faces with mask[f] == 0 (or that the surface cannot evaluate) are left out.
// flatNormals: per-vertex normals from the triangles instead of Du x Dv.
Tessellation tessellate(const Surface &s, const MeshTopo &topo, int rate, const std::vector<char> *mask,
                        int threads, bool flatNormals = false);

} // namespace osdm_cmp

#endif
