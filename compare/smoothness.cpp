// smoothness.cpp: normal and curvature jumps across edges, curvature near
// non-C2 points, curvature along a path through a vertex.
#include "smoothness.h"

#include "rng.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace osdm_cmp {

namespace {

struct Geo {
    double n[3], H, K;
    bool ok;
};

// Evaluates n points and returns their normals and curvatures.
std::vector<Geo> evalGeometry(const Surface &s, const std::vector<int> &f, const std::vector<double> &uv, int threads,
                              int *failed)
{
    const int n = (int)f.size();
    std::vector<double> d[5];
    for (auto &x : d) x.assign(3 * (size_t)n, 0.0);
    EvalOut o;
    o.Du = d[0].data();
    o.Dv = d[1].data();
    o.Duu = d[2].data();
    o.Duv = d[3].data();
    o.Dvv = d[4].data();
    int bad = n ? s.evaluate(n, f.data(), uv.data(), o, threads) : 0;
    if (failed) *failed = bad;
    std::vector<Geo> g(n);
    for (int i = 0; i < n; ++i)
        g[i].ok = curvatures(&d[0][3 * i], &d[1][3 * i], &d[2][3 * i], &d[3][3 * i], &d[4][3 * i], g[i].n, &g[i].H,
                             &g[i].K) &&
                  std::isfinite(g[i].H) && std::isfinite(g[i].K);
    return g;
}

void addJump(JumpStats &j, double na, double h, double k)
{
    ++j.points;
    j.normalMax = std::fmax(j.normalMax, na);
    j.normalMean += na;
    j.meanCurvMax = std::fmax(j.meanCurvMax, h);
    j.meanCurvMean += h;
    j.gaussCurvMax = std::fmax(j.gaussCurvMax, k);
    j.gaussCurvMean += k;
}

void finish(JumpStats &j)
{
    if (!j.points) return;
    j.normalMean /= j.points;
    j.meanCurvMean /= j.points;
    j.gaussCurvMean /= j.points;
}

void addCurv(CurvatureStats &c, double h, double k)
{
    ++c.points;
    c.absMean.push_back(std::fabs(h));
    c.absMeanMax = std::fmax(c.absMeanMax, std::fabs(h));
    c.absMeanAvg += std::fabs(h);
    c.absGaussMax = std::fmax(c.absGaussMax, std::fabs(k));
    c.absGaussAvg += std::fabs(k);
}

void finish(CurvatureStats &c)
{
    if (!c.points) return;
    c.absMeanAvg /= c.points;
    c.absGaussAvg /= c.points;
    std::vector<double> v(c.absMean);
    size_t k = (size_t)(0.99 * (double)(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + (long)k, v.end());
    c.absMeanP99 = v[k];
}

} // namespace

Smoothness measureSmoothness(const Surface &s, const MeshTopo &topo, const std::vector<char> &nonC2,
                             const std::vector<char> *mask, int pointsPerEdge, int threads)
{
    Smoothness r;
    for (int v = 0; v < topo.nv; ++v) r.nonC2Points += nonC2[v] != 0;
    auto faceOk = [&](int f) { return f >= 0 && (!mask || (*mask)[f]) && s.faceEvaluable(f); };
    auto faceNear = [&](int f) {
        return nonC2[topo.tri[3 * f]] || nonC2[topo.tri[3 * f + 1]] || nonC2[topo.tri[3 * f + 2]];
    };
    // m evenly spaced points plus three near each end, where Loop's end caps live
    // (at isolation level L they cover the last 2^-L of an edge at an extraordinary vertex)
    const int m = pointsPerEdge < 1 ? 1 : pointsPerEdge;
    std::vector<double> ts = {0.01, 0.03, 0.07, 0.93, 0.97, 0.99};
    for (int k = 1; k <= m; ++k) ts.push_back((double)k / (m + 1));
    std::vector<int> f, edgeOf;
    std::vector<double> uv;
    for (size_t e = 0; e < topo.edges.size(); ++e) {
        const Edge &E = topo.edges[e];
        if (E.face[1] < 0 || !faceOk(E.face[0]) || !faceOk(E.face[1])) continue;
        ++r.edges;
        for (double t : ts) {
            for (int side = 0; side < 2; ++side) {
                double q[2];
                edgePointUV(topo, E.face[side], E.a, E.b, t, q);
                f.push_back(E.face[side]);
                uv.push_back(q[0]);
                uv.push_back(q[1]);
            }
            edgeOf.push_back((int)e);
        }
    }
    int failed = 0;
    std::vector<Geo> g = evalGeometry(s, f, uv, threads, &failed);
    r.failedPoints = failed;
    const double D = topo.diag;
    for (size_t i = 0; i < edgeOf.size(); ++i) {
        const Geo &a = g[2 * i], &b = g[2 * i + 1];
        if (!a.ok || !b.ok) continue;
        double c[3] = {a.n[1] * b.n[2] - a.n[2] * b.n[1], a.n[2] * b.n[0] - a.n[0] * b.n[2],
                       a.n[0] * b.n[1] - a.n[1] * b.n[0]};
        double ang = std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                                a.n[0] * b.n[0] + a.n[1] * b.n[1] + a.n[2] * b.n[2]);
        double dh = std::fabs(a.H - b.H) * D, dk = std::fabs(a.K - b.K) * D * D;
        const Edge &E = topo.edges[edgeOf[i]];
        addJump(r.all, ang, dh, dk);
        addJump(faceNear(E.face[0]) || faceNear(E.face[1]) ? r.nearNonC2 : r.away, ang, dh, dk);
    }
    finish(r.all);
    finish(r.nearNonC2);
    finish(r.away);

    // Curvature at fixed samples around every vertex (in each of its faces).
    static const double radii[5] = {0.02, 0.05, 0.1, 0.25, 0.45};
    f.clear();
    uv.clear();
    std::vector<char> near;
    for (int v = 0; v < topo.nv; ++v) {
        if (!topo.used[v]) continue;
        for (int q = topo.vfOffset[v]; q < topo.vfOffset[v + 1]; ++q) {
            int fc = topo.vfFace[q];
            if (!faceOk(fc)) continue;
            int k = topo.cornerOf(fc, v);
            for (double rr : radii) {
                double w[3];
                w[k] = 1 - rr;
                w[(k + 1) % 3] = w[(k + 2) % 3] = rr / 2;
                double p[2];
                baryToUV(w, p);
                f.push_back(fc);
                uv.push_back(p[0]);
                uv.push_back(p[1]);
                near.push_back(nonC2[v]);
            }
        }
    }
    g = evalGeometry(s, f, uv, threads, nullptr);
    for (size_t i = 0; i < g.size(); ++i) {
        if (!g[i].ok) continue;
        addCurv(near[i] ? r.curvNearNonC2 : r.curvElsewhere, g[i].H * D, g[i].K * D * D);
    }
    finish(r.curvNearNonC2);
    finish(r.curvElsewhere);

    f.clear();
    uv.clear();
    Rng rng(12345);
    for (int fc = 0; fc < topo.nf; ++fc) {
        if (!faceOk(fc)) continue;
        for (int k = 0; k < 4; ++k) {
            double a = rng.uniform(), b = rng.uniform();
            if (a + b > 1) {
                a = 1 - a;
                b = 1 - b;
            }
            f.push_back(fc);
            uv.push_back(a);
            uv.push_back(b);
        }
    }
    g = evalGeometry(s, f, uv, threads, nullptr);
    for (const Geo &x : g)
        if (x.ok) addCurv(r.curvSampled, x.H * D, x.K * D * D);
    finish(r.curvSampled);
    return r;
}

std::vector<int> vertexRing(const MeshTopo &topo, int v)
{
    std::vector<int> ring;
    if (v < 0 || v >= topo.nv || !topo.used[v] || topo.boundary[v]) return ring;
    int f0 = topo.vfFace[topo.vfOffset[v]], f = f0;
    const int val = topo.vfOffset[v + 1] - topo.vfOffset[v];
    for (int step = 0; step < val; ++step) {
        int k = topo.cornerOf(f, v);
        ring.push_back(topo.tri[3 * f + (k + 1) % 3]);
        // next face counter-clockwise: across the edge (v, c_{k+2}) = local edge k+2
        const Edge &E = topo.edges[topo.faceEdge[3 * f + (k + 2) % 3]];
        int g = E.face[0] == f ? E.face[1] : E.face[0];
        if (g < 0) return {};
        f = g;
        if (f == f0) break;
    }
    return ring;
}

CurvaturePath curvaturePath(const Surface &s, const MeshTopo &topo, int v, int samples)
{
    CurvaturePath p;
    std::vector<int> ring = vertexRing(topo, v);
    if (ring.size() < 3) return p;
    p.vertex = v;
    p.a = ring[0];
    p.b = ring[ring.size() / 2];
    auto edgeFace = [&](int x, int y) {
        for (int q = topo.vfOffset[x]; q < topo.vfOffset[x + 1]; ++q) {
            int fc = topo.vfFace[q];
            if (topo.cornerOf(fc, y) >= 0) return fc;
        }
        return -1;
    };
    int fa = edgeFace(p.a, v), fb = edgeFace(v, p.b);
    const int m = samples < 2 ? 2 : samples;
    std::vector<int> f;
    std::vector<double> uv;
    for (int i = 0; i <= 2 * m; ++i) {
        double sv = -1 + (double)i / m;
        double q[2];
        if (sv <= 0) {
            edgePointUV(topo, fa, p.a, v, sv + 1, q);
            f.push_back(fa);
        } else {
            edgePointUV(topo, fb, v, p.b, sv, q);
            f.push_back(fb);
        }
        uv.push_back(q[0]);
        uv.push_back(q[1]);
        p.s.push_back(sv);
    }
    std::vector<Geo> g = evalGeometry(s, f, uv, 1, nullptr);
    const double nan = std::numeric_limits<double>::quiet_NaN(), D = topo.diag;
    for (const Geo &x : g) {
        p.H.push_back(x.ok ? x.H * D : nan);
        p.K.push_back(x.ok ? x.K * D * D : nan);
    }
    return p;
}

} // namespace osdm_cmp
