// tessellate.cpp: welded uniform tessellation (vertex, edge and face points once each).
#include "tessellate.h"

#include <cmath>

namespace osdm_cmp {

double Tessellation::area() const
{
    double a = 0;
    for (size_t t = 0; t < tri.size() / 3; ++t) {
        const double *p0 = &P[3 * tri[3 * t]], *p1 = &P[3 * tri[3 * t + 1]], *p2 = &P[3 * tri[3 * t + 2]];
        double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
        double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        a += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    }
    return a;
}

Tessellation tessellate(const Surface &s, const MeshTopo &topo, int rate, const std::vector<char> *mask, int threads,
                        bool flatNormals)
{
    Tessellation T;
    const int R = rate < 1 ? 1 : rate;
    const int nf = topo.nf;
    std::vector<char> keep(nf, 0);
    for (int f = 0; f < nf; ++f) {
        keep[f] = (!mask || (*mask)[f]) && s.faceEvaluable(f);
        T.skippedFaces += !keep[f];
    }
    // Ids: vertices, then R-1 per edge, then (R-1)(R-2)/2 per face; -1 = not used.
    std::vector<int> vid(topo.nv, -1);
    std::vector<int> eid(topo.edges.size(), -1); // first id of the edge's interior points
    std::vector<int> fid(nf, -1);
    int nv = 0;
    auto source = [&](int f, double u, double v) {
        T.vertFace.push_back(f);
        T.vertUV.push_back(u);
        T.vertUV.push_back(v);
        return nv++;
    };
    for (int f = 0; f < nf; ++f) {
        if (!keep[f]) continue;
        for (int k = 0; k < 3; ++k) {
            int c = topo.tri[3 * f + k];
            if (vid[c] < 0) vid[c] = source(f, k == 1 ? 1 : 0, k == 2 ? 1 : 0);
        }
        for (int k = 0; k < 3 && R > 1; ++k) {
            int e = topo.faceEdge[3 * f + k];
            if (eid[e] >= 0) continue;
            const Edge &E = topo.edges[e];
            for (int i = 1; i < R; ++i) {
                double uv[2];
                edgePointUV(topo, f, E.a, E.b, (double)i / R, uv);
                int id = source(f, uv[0], uv[1]);
                if (i == 1) eid[e] = id;
            }
        }
        for (int j = 1; j < R; ++j)
            for (int i = 1; i + j < R; ++i) {
                int id = source(f, (double)i / R, (double)j / R);
                if (fid[f] < 0) fid[f] = id;
            }
    }
    // The id of grid point (i, j) (u = i/R, v = j/R) of face f.
    auto gridId = [&](int f, int i, int j) -> int {
        const int *c = topo.tri + 3 * f;
        int k = R - i - j;
        if (i == 0 && j == 0) return vid[c[0]];
        if (i == R) return vid[c[1]];
        if (j == R) return vid[c[2]];
        int le = -1, steps = 0, from = -1; // local edge and steps from its first corner
        if (j == 0) { le = 0; steps = i; from = c[0]; }
        else if (k == 0) { le = 1; steps = j; from = c[1]; }
        else if (i == 0) { le = 2; steps = R - j; from = c[2]; }
        if (le >= 0) {
            const Edge &E = topo.edges[topo.faceEdge[3 * f + le]];
            int t = from == E.a ? steps : R - steps; // steps from E.a
            return eid[topo.faceEdge[3 * f + le]] + t - 1;
        }
        // interior: row-major in j then i, as created above
        int id = fid[f];
        for (int jj = 1; jj < j; ++jj) id += R - jj - 1;
        return id + i - 1;
    };
    for (int f = 0; f < nf; ++f) {
        if (!keep[f]) continue;
        for (int j = 0; j < R; ++j)
            for (int i = 0; i + j < R; ++i) {
                int a[3][2] = {{i, j}, {i + 1, j}, {i, j + 1}};
                for (int up = 0; up < 2; ++up) {
                    if (up) {
                        if (i + j + 2 > R) break;
                        a[0][0] = i + 1; a[0][1] = j;
                        a[1][0] = i + 1; a[1][1] = j + 1;
                        a[2][0] = i; a[2][1] = j + 1;
                    }
                    for (int q = 0; q < 3; ++q) {
                        T.tri.push_back(gridId(f, a[q][0], a[q][1]));
                        T.triUV.push_back((double)a[q][0] / R);
                        T.triUV.push_back((double)a[q][1] / R);
                    }
                    T.triFace.push_back(f);
                }
            }
    }
    T.P.resize(3 * (size_t)nv);
    T.N.resize(3 * (size_t)nv);
    std::vector<double> du(3 * (size_t)nv), dv(3 * (size_t)nv);
    EvalOut o;
    o.P = T.P.data();
    o.Du = du.data();
    o.Dv = dv.data();
    T.failedPoints = s.evaluate(nv, T.vertFace.data(), T.vertUV.data(), o, threads);
    std::vector<double> fn(3 * (size_t)nv, 0.0); // area-weighted triangle normals (fallback)
    for (size_t t = 0; t < T.tri.size() / 3; ++t) {
        const int *c = &T.tri[3 * t];
        const double *p0 = &T.P[3 * c[0]], *p1 = &T.P[3 * c[1]], *p2 = &T.P[3 * c[2]];
        double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
        double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        for (int q = 0; q < 3; ++q)
            for (int d = 0; d < 3; ++d)
                if (std::isfinite(n[d])) fn[3 * c[q] + d] += n[d];
    }
    for (int v = 0; v < nv; ++v) {
        const double *a = &du[3 * v], *b = &dv[3 * v];
        double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
        double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (flatNormals || !(l > 1e-14 * (1 + topo.diag * topo.diag)) || !std::isfinite(l)) {
            n[0] = fn[3 * v];
            n[1] = fn[3 * v + 1];
            n[2] = fn[3 * v + 2];
            l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        }
        for (int d = 0; d < 3; ++d) T.N[3 * v + d] = l > 0 ? n[d] / l : 0;
    }
    return T;
}

} // namespace osdm_cmp
