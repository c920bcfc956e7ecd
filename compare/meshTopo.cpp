// meshTopo.cpp: edges, valences, boundary flags, vertex-face adjacency, bounding box.
#include "meshTopo.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace osdm_cmp {

MeshTopo::MeshTopo(const osdm_mesh *m) : mesh(m)
{
    nv = osdm_mesh_num_vertices(m);
    nf = osdm_mesh_num_triangles(m);
    P = osdm_mesh_positions(m);
    tri = osdm_mesh_triangles(m);
    faceEdge.assign(3 * (size_t)nf, -1);
    valence.assign(nv, 0);
    boundary.assign(nv, 0);
    used.assign(nv, 0);

    struct HalfKey {
        uint64_t key;
        int face, local;
    };
    std::vector<HalfKey> hk(3 * (size_t)nf);
    for (int f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            int a = tri[3 * f + k], b = tri[3 * f + (k + 1) % 3];
            uint64_t lo = (uint64_t)std::min(a, b), hi = (uint64_t)std::max(a, b);
            hk[3 * f + k] = {lo << 32 | hi, f, k};
            used[a] = 1;
        }
    std::sort(hk.begin(), hk.end(), [](const HalfKey &x, const HalfKey &y) {
        return x.key != y.key ? x.key < y.key : x.face < y.face;
    });
    for (size_t i = 0; i < hk.size();) {
        size_t j = i + 1;
        while (j < hk.size() && hk[j].key == hk[i].key) ++j;
        Edge e;
        e.a = (int)(hk[i].key >> 32);
        e.b = (int)(hk[i].key & 0xffffffffu);
        e.face[0] = hk[i].face;
        e.local[0] = hk[i].local;
        e.face[1] = j > i + 1 ? hk[i + 1].face : -1;
        e.local[1] = j > i + 1 ? hk[i + 1].local : -1;
        int id = (int)edges.size();
        faceEdge[3 * (size_t)e.face[0] + e.local[0]] = id;
        if (e.face[1] >= 0) faceEdge[3 * (size_t)e.face[1] + e.local[1]] = id;
        ++valence[e.a];
        ++valence[e.b];
        if (e.face[1] < 0) boundary[e.a] = boundary[e.b] = 1;
        edges.push_back(e);
        i = j;
    }

    vfOffset.assign(nv + 1, 0);
    for (int i = 0; i < 3 * nf; ++i) ++vfOffset[tri[i] + 1];
    for (int v = 0; v < nv; ++v) vfOffset[v + 1] += vfOffset[v];
    vfFace.resize(3 * (size_t)nf);
    std::vector<int> fill(vfOffset.begin(), vfOffset.end() - 1);
    for (int f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) vfFace[fill[tri[3 * f + k]]++] = f;

    bool first = true;
    for (int v = 0; v < nv; ++v) {
        if (!used[v]) continue;
        for (int c = 0; c < 3; ++c) {
            double x = P[3 * v + c];
            if (first || x < bmin[c]) bmin[c] = x;
            if (first || x > bmax[c]) bmax[c] = x;
        }
        first = false;
    }
    diag = std::sqrt((bmax[0] - bmin[0]) * (bmax[0] - bmin[0]) + (bmax[1] - bmin[1]) * (bmax[1] - bmin[1]) +
                     (bmax[2] - bmin[2]) * (bmax[2] - bmin[2]));
}

int MeshTopo::numLoopExtraordinary() const
{
    int n = 0;
    for (int v = 0; v < nv; ++v) n += loopExtraordinary(v);
    return n;
}

void edgePointUV(const MeshTopo &topo, int f, int a, int b, double t, double uv[2])
{
    double w[3] = {0, 0, 0};
    int ka = topo.cornerOf(f, a), kb = topo.cornerOf(f, b);
    if (ka >= 0) w[ka] += 1 - t;
    if (kb >= 0) w[kb] += t;
    baryToUV(w, uv);
}

} // namespace osdm_cmp
