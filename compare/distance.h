// distance.h: distances between triangle meshes with Embree 3. A TriangleScene is
// an Embree BVH over a mesh whose double-precision copy it keeps: closest-point
// queries run rtcPointQuery with an exact point-triangle distance callback that
// shrinks the query radius, ray casts refine Embree's float hit in double. Samples
// are area-uniform on a tessellation (fixed seed); one-sided statistics give the
// largest, RMS and mean distance of the samples to the other mesh, by closest point
// and by rays cast both ways along the sample normals (up to a distance rayFar;
// samples next to faces a surface leaves out cast none, their rays would pass
// through the hole). Results are in model units:
// callers divide by the control mesh's bounding-box diagonal.
#ifndef OSDM_COMPARE_DISTANCE_H
#define OSDM_COMPARE_DISTANCE_H

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <embree3/rtcore.h>

#include "tessellate.h"

namespace osdm_cmp {

// One Embree device (thread-safe to share); errors are kept, not printed.
class EmbreeDevice {
public:
    EmbreeDevice();
    ~EmbreeDevice();
    EmbreeDevice(const EmbreeDevice &) = delete;
    EmbreeDevice &operator=(const EmbreeDevice &) = delete;
    RTCDevice get() const { return dev_; }
    bool ok() const { return dev_ != nullptr; }
    const std::string &lastError() const { return error_; }

private:
    static void onError(void *user, RTCError code, const char *msg);
    RTCDevice dev_ = nullptr;
    std::string error_;
};

class TriangleScene {
public:
    TriangleScene(const EmbreeDevice &dev, const double *P, int nv, const int *tri, int nt);
    ~TriangleScene();
    TriangleScene(const TriangleScene &) = delete;
    TriangleScene &operator=(const TriangleScene &) = delete;
    bool ok() const { return scene_ != nullptr; }
    int numTriangles() const { return (int)tri_.size() / 3; }
    // Distance from p to the mesh; *triOut (may be null) the closest triangle, q the point.
    double closest(const double p[3], int *triOut = nullptr, double q[3] = nullptr) const;
    // First hit along o + t d (d unit), t in [0, tfar]; +inf when none.
    double ray(const double o[3], const double d[3], double tfar, int *triOut = nullptr) const;
    const std::vector<double> &positions() const { return P_; }
    const std::vector<int> &triangles() const { return tri_; }

private:
    RTCScene scene_ = nullptr;
    std::vector<double> P_;
    std::vector<int> tri_;
};

// Exact distance from p to triangle (a, b, c) and the closest point (Ericson 5.1.5).
double pointTriangleDistance(const double p[3], const double a[3], const double b[3], const double c[3],
                             double q[3] = nullptr);

struct Samples {
    std::vector<double> P, N; // 3 * n: positions and (interpolated vertex) unit normals
    std::vector<int> tri;     // source triangle of each sample
    std::vector<char> ray;    // per sample: cast rays from it (empty: all)
    int size() const { return (int)tri.size(); }
};

// n area-uniform samples on the tessellation's triangles (mask on base faces
// optional); rayFaces (optional) marks the base faces whose samples cast rays.
Samples sampleArea(const Tessellation &t, int n, uint64_t seed, const std::vector<char> *faceMask = nullptr,
                   const std::vector<char> *rayFaces = nullptr);

struct OneSided {
    int n = 0;
    double max = 0, rms = 0, mean = 0, p99 = 0;
    std::vector<double> d;                     // per sample (kept when asked)
    int rayHits = 0, rayMisses = 0;            // misses: nothing within rayFar either way
    double rayMax = 0, rayRms = 0, rayP99 = 0;
    double sumSq = 0, raySumSq = 0;            // for combining
};

// Closest-point (and, when rayFar > 0, ray) distances of the samples to the scene.
OneSided measure(const Samples &s, const TriangleScene &target, double rayFar, int threads, bool keep);

// measure(), then a local search for the largest distance: `extra` further random
// points in the source triangle of each of the `top` farthest samples, so the
// Hausdorff figure depends far less on the sample count. Only max changes.
OneSided measureRefined(const Tessellation &src, const Samples &s, const TriangleScene &target, double rayFar,
                        int threads, bool keep, int top = 64, int extra = 64, uint64_t seed = 99);

struct TwoSided {
    OneSided ab, ba;
    double hausdorff() const { return ab.max > ba.max ? ab.max : ba.max; }
    double rms() const;
    double rayHausdorff() const { return ab.rayMax > ba.rayMax ? ab.rayMax : ba.rayMax; }
    double rayRms() const;
};

} // namespace osdm_cmp

#endif
