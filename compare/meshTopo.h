// meshTopo.h: what the harness needs to know about the control mesh, computed
// once from the validated osdm_mesh's public arrays: undirected edges with their
// two faces, valences, boundary vertices, extraordinary vertices in Loop's sense,
// vertex-face adjacency and the bounding box (whose diagonal normalises distances).
#ifndef OSDM_COMPARE_MESHTOPO_H
#define OSDM_COMPARE_MESHTOPO_H

#include <vector>

#include "osdm/osdm_mesh.h"

namespace osdm_cmp {

struct Edge {
    int a, b;     // a < b
    int face[2];  // face[1] = -1 on the boundary
    int local[2]; // local edge index k in each face: corners (k, k+1 mod 3)
};

struct MeshTopo {
    const osdm_mesh *mesh = nullptr;
    int nv = 0, nf = 0;
    const double *P = nullptr; // 3 * nv
    const int *tri = nullptr;  // 3 * nf
    std::vector<Edge> edges;
    std::vector<int> faceEdge;            // 3 * nf: edge of local edge k
    std::vector<int> valence;             // nv: edges at the vertex (0 for unused vertices)
    std::vector<char> boundary;           // nv
    std::vector<char> used;               // nv
    std::vector<int> vfOffset, vfFace;    // CSR: faces around each vertex
    double bmin[3] = {0, 0, 0}, bmax[3] = {0, 0, 0};
    double diag = 0; // bounding-box diagonal of the used vertices

    explicit MeshTopo(const osdm_mesh *m);
    // Loop's extraordinary vertices: interior valence != 6, boundary valence != 4.
    bool loopExtraordinary(int v) const
    {
        return used[v] && (boundary[v] ? valence[v] != 4 : valence[v] != 6);
    }
    int numLoopExtraordinary() const;
    // Local corner index of vertex v in face f, or -1.
    int cornerOf(int f, int v) const
    {
        for (int k = 0; k < 3; ++k)
            if (tri[3 * f + k] == v) return k;
        return -1;
    }
};

// (u, v) of the point with barycentric weights w[k] on corner k of a face.
inline void baryToUV(const double w[3], double uv[2])
{
    uv[0] = w[1];
    uv[1] = w[2];
}

// (u, v) in face f of the point (1 - t) a + t b on its edge (a, b).
void edgePointUV(const MeshTopo &topo, int f, int a, int b, double t, double uv[2]);

} // namespace osdm_cmp

#endif
