// parallel.h: the harness's one threading helper (std::thread over contiguous chunks).
#ifndef OSDM_COMPARE_PARALLEL_H
#define OSDM_COMPARE_PARALLEL_H

#include <algorithm>
#include <thread>
#include <vector>

namespace osdm_cmp {

int resolveThreads(int threads);

template <class F> void parallelFor(int n, int threads, F body)
{
    int t = std::min(resolveThreads(threads), std::max(1, n));
    if (t <= 1 || n < 64) {
        body(0, n);
        return;
    }
    std::vector<std::thread> pool;
    pool.reserve(t);
    for (int i = 0; i < t; ++i) {
        int b = (int)((long long)n * i / t), e = (int)((long long)n * (i + 1) / t);
        pool.emplace_back([=, &body] { body(b, e); });
    }
    for (auto &th : pool) th.join();
}

} // namespace osdm_cmp

#endif
