// bench.cpp: alternating, repeated timing of batched P + Du + Dv evaluation.
#include "bench.h"

#include <algorithm>
#include <chrono>

#include "rng.h"

namespace osdm_cmp {

BenchPoints benchPoints(const MeshTopo &topo, const std::vector<char> *mask, int n, uint64_t seed)
{
    BenchPoints b;
    std::vector<int> faces;
    for (int f = 0; f < topo.nf; ++f)
        if (!mask || (*mask)[f]) faces.push_back(f);
    if (faces.empty() || n <= 0) return b;
    Rng r(seed);
    struct Pt {
        int f;
        double u, v;
    };
    std::vector<Pt> p(n);
    for (int i = 0; i < n; ++i) {
        double u = r.uniform(), v = r.uniform();
        if (u + v > 1) {
            u = 1 - u;
            v = 1 - v;
        }
        p[i] = {faces[r.below((int)faces.size())], u, v};
    }
    std::stable_sort(p.begin(), p.end(), [](const Pt &a, const Pt &c) { return a.f < c.f; });
    b.face.resize(n);
    b.uv.resize(2 * (size_t)n);
    for (int i = 0; i < n; ++i) {
        b.face[i] = p[i].f;
        b.uv[2 * i] = p[i].u;
        b.uv[2 * i + 1] = p[i].v;
    }
    return b;
}

namespace {
double median(std::vector<double> v)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}
} // namespace

BenchResult benchmark(const std::vector<const Surface *> &surfaces, const BenchPoints &pts, int repeats, int threads)
{
    BenchResult r;
    const int n = pts.size();
    r.points = n;
    r.repeats = repeats < 1 ? 1 : repeats;
    r.threads = resolveThreads(threads);
    const size_t ns = surfaces.size();
    r.one.resize(ns);
    r.all.resize(ns);
    if (!n) return r;
    std::vector<double> P(3 * (size_t)n), Du(3 * (size_t)n), Dv(3 * (size_t)n);
    EvalOut o;
    o.P = P.data();
    o.Du = Du.data();
    o.Dv = Dv.data();
    for (const Surface *s : surfaces) // warm-up: caches, lazily built tables, page faults
        if (s) s->evaluate(std::min(n, 4096), pts.face.data(), pts.uv.data(), o, 1);
    for (int rep = 0; rep < r.repeats; ++rep)
        for (int mode = 0; mode < 2; ++mode)
            for (size_t k = 0; k < ns; ++k) {
                size_t i = rep % 2 ? ns - 1 - k : k; // alternate the order
                const Surface *s = surfaces[i];
                if (!s) continue;
                int th = mode == 0 ? 1 : r.threads;
                auto t0 = std::chrono::steady_clock::now();
                s->evaluate(n, pts.face.data(), pts.uv.data(), o, th);
                auto t1 = std::chrono::steady_clock::now();
                (mode == 0 ? r.one : r.all)[i].seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
            }
    for (auto *v : {&r.one, &r.all})
        for (BenchFigure &b : *v) {
            b.secondsMedian = median(b.seconds);
            b.pointsPerSecond = b.secondsMedian > 0 ? n / b.secondsMedian : 0;
        }
    return r;
}

} // namespace osdm_cmp
