// rng.h: a small deterministic generator (SplitMix64) so sample sets depend only
// on the seed, not on the standard library's distributions.
#ifndef OSDM_COMPARE_RNG_H
#define OSDM_COMPARE_RNG_H

#include <cstdint>

namespace osdm_cmp {

struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
    uint64_t next()
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return (double)(next() >> 11) * (1.0 / 9007199254740992.0); } // [0, 1)
    int below(int n) { return (int)(uniform() * n); }
};

} // namespace osdm_cmp

#endif
