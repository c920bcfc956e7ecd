// bench.h: evaluation throughput of surfaces on one identical set of (face, u, v)
// points (random, fixed seed, grouped by face as a tessellator would send them),
// P + Du + Dv, on one thread and on all threads; repetitions alternate between the
// surfaces and the figure is the median of them.
#ifndef OSDM_COMPARE_BENCH_H
#define OSDM_COMPARE_BENCH_H

#include <cstdint>
#include <vector>

#include "surface.h"

namespace osdm_cmp {

struct BenchPoints {
    std::vector<int> face;
    std::vector<double> uv;
    int size() const { return (int)face.size(); }
};

// n points on the faces with mask[f] != 0 (all faces when mask is null).
BenchPoints benchPoints(const MeshTopo &topo, const std::vector<char> *mask, int n, uint64_t seed);

struct BenchFigure {
    double pointsPerSecond = 0; // median
    double secondsMedian = 0;
    std::vector<double> seconds; // every repetition
};

struct BenchResult {
    int points = 0, repeats = 0, threads = 0; // threads: the "all threads" count
    std::vector<BenchFigure> one, all;        // per surface, in the order given
};

// Surfaces may be null (skipped, figures left at 0).
BenchResult benchmark(const std::vector<const Surface *> &surfaces, const BenchPoints &pts, int repeats,
                      int threads);

} // namespace osdm_cmp

#endif
