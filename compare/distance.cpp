// distance.cpp: Embree scenes, exact point-triangle distances, area-uniform samples,
// one- and two-sided distance statistics.
#include "distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "parallel.h"
#include "rng.h"

namespace osdm_cmp {

EmbreeDevice::EmbreeDevice()
{
    dev_ = rtcNewDevice(nullptr);
    if (!dev_) {
        error_ = "Embree: rtcNewDevice failed";
        return;
    }
    rtcSetDeviceErrorFunction(dev_, &EmbreeDevice::onError, this);
}

EmbreeDevice::~EmbreeDevice()
{
    if (dev_) rtcReleaseDevice(dev_);
}

void EmbreeDevice::onError(void *user, RTCError code, const char *msg)
{
    EmbreeDevice *d = static_cast<EmbreeDevice *>(user);
    d->error_ = "Embree error " + std::to_string((int)code) + ": " + (msg ? msg : "");
}

TriangleScene::TriangleScene(const EmbreeDevice &dev, const double *P, int nv, const int *tri, int nt)
    : P_(P, P + 3 * (size_t)nv), tri_(tri, tri + 3 * (size_t)nt)
{
    if (!dev.ok() || nt <= 0) return;
    RTCScene sc = rtcNewScene(dev.get());
    if (!sc) return;
    rtcSetSceneBuildQuality(sc, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry g = rtcNewGeometry(dev.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    float *vb = (float *)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                 3 * sizeof(float), (size_t)nv);
    unsigned *ib = (unsigned *)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                      3 * sizeof(unsigned), (size_t)nt);
    if (!vb || !ib) {
        rtcReleaseGeometry(g);
        rtcReleaseScene(sc);
        return;
    }
    for (size_t i = 0; i < 3 * (size_t)nv; ++i) vb[i] = (float)P[i];
    for (size_t i = 0; i < 3 * (size_t)nt; ++i) ib[i] = (unsigned)tri[i];
    rtcCommitGeometry(g);
    rtcAttachGeometry(sc, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(sc);
    scene_ = sc;
}

TriangleScene::~TriangleScene()
{
    if (scene_) rtcReleaseScene(scene_);
}

double pointTriangleDistance(const double p[3], const double a[3], const double b[3], const double c[3],
                             double q[3])
{
    auto dot = [](const double *x, const double *y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
    double ab[3], ac[3], ap[3], r[3];
    for (int k = 0; k < 3; ++k) {
        ab[k] = b[k] - a[k];
        ac[k] = c[k] - a[k];
        ap[k] = p[k] - a[k];
    }
    double d1 = dot(ab, ap), d2 = dot(ac, ap);
    double v = 0, w = 0;
    if (d1 <= 0 && d2 <= 0) {
        v = w = 0; // vertex a
    } else {
        double bp[3] = {p[0] - b[0], p[1] - b[1], p[2] - b[2]};
        double d3 = dot(ab, bp), d4 = dot(ac, bp);
        double cp[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
        double d5 = dot(ab, cp), d6 = dot(ac, cp);
        double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
        if (d3 >= 0 && d4 <= d3) {
            v = 1; // vertex b
        } else if (d6 >= 0 && d5 <= d6) {
            w = 1; // vertex c
        } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
            v = d1 / (d1 - d3); // edge ab
        } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
            w = d2 / (d2 - d6); // edge ac
        } else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
            w = (d4 - d3) / ((d4 - d3) + (d5 - d6)); // edge bc
            v = 1 - w;
        } else {
            double den = va + vb + vc;
            if (!(std::fabs(den) > 0)) { // degenerate triangle: nearest of its edges' ends
                v = w = 0;
            } else {
                v = vb / den;
                w = vc / den;
            }
        }
    }
    for (int k = 0; k < 3; ++k) r[k] = a[k] + v * ab[k] + w * ac[k];
    if (q) std::copy(r, r + 3, q);
    double dx = p[0] - r[0], dy = p[1] - r[1], dz = p[2] - r[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

namespace {
struct QueryData {
    const TriangleScene *scene;
    const double *p;
    double best;
    int tri;
    double q[3];
};

bool pointQueryCallback(RTCPointQueryFunctionArguments *args)
{
    QueryData *d = static_cast<QueryData *>(args->userPtr);
    const std::vector<double> &P = d->scene->positions();
    const std::vector<int> &T = d->scene->triangles();
    unsigned t = args->primID;
    double q[3];
    double dist = pointTriangleDistance(d->p, &P[3 * (size_t)T[3 * t]], &P[3 * (size_t)T[3 * t + 1]],
                                        &P[3 * (size_t)T[3 * t + 2]], q);
    if (dist < d->best) {
        d->best = dist;
        d->tri = (int)t;
        std::copy(q, q + 3, d->q);
        // Shrink the search sphere, rounding up so float culling never drops the true nearest.
        float r = (float)(dist * (1 + 1e-6)) + 1e-30f;
        if (r < args->query->radius) {
            args->query->radius = r;
            return true;
        }
    }
    return false;
}

// Ray-triangle intersection in double (Moller-Trumbore); +inf when missed.
double rayTriangle(const double o[3], const double d[3], const double *a, const double *b, const double *c)
{
    double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double p[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2], d[0] * e2[1] - d[1] * e2[0]};
    double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    if (std::fabs(det) < 1e-300) return std::numeric_limits<double>::infinity();
    double s[3] = {o[0] - a[0], o[1] - a[1], o[2] - a[2]};
    double u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
    double qv[3] = {s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2], s[0] * e1[1] - s[1] * e1[0]};
    double v = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) / det;
    const double tol = 1e-6; // Embree already decided it is a hit: accept its edges
    if (u < -tol || v < -tol || u + v > 1 + tol) return std::numeric_limits<double>::infinity();
    return (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) / det;
}
} // namespace

double TriangleScene::closest(const double p[3], int *triOut, double q[3]) const
{
    QueryData d{this, p, std::numeric_limits<double>::infinity(), -1, {0, 0, 0}};
    if (scene_) {
        RTCPointQuery query;
        query.x = (float)p[0];
        query.y = (float)p[1];
        query.z = (float)p[2];
        query.time = 0;
        query.radius = std::numeric_limits<float>::infinity();
        RTCPointQueryContext ctx;
        rtcInitPointQueryContext(&ctx);
        rtcPointQuery(scene_, &query, &ctx, pointQueryCallback, &d);
    }
    if (triOut) *triOut = d.tri;
    if (q) std::copy(d.q, d.q + 3, q);
    return d.best;
}

double TriangleScene::ray(const double o[3], const double dir[3], double tfar, int *triOut) const
{
    const double inf = std::numeric_limits<double>::infinity();
    if (triOut) *triOut = -1;
    if (!scene_) return inf;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    rh.ray.org_x = (float)o[0];
    rh.ray.org_y = (float)o[1];
    rh.ray.org_z = (float)o[2];
    rh.ray.dir_x = (float)dir[0];
    rh.ray.dir_y = (float)dir[1];
    rh.ray.dir_z = (float)dir[2];
    rh.ray.tnear = 0;
    rh.ray.tfar = (float)tfar;
    rh.ray.time = 0;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return inf;
    unsigned t = rh.hit.primID;
    if (triOut) *triOut = (int)t;
    double td = rayTriangle(o, dir, &P_[3 * (size_t)tri_[3 * t]], &P_[3 * (size_t)tri_[3 * t + 1]],
                            &P_[3 * (size_t)tri_[3 * t + 2]]);
    if (!std::isfinite(td) || td < 0) td = std::max(0.0, (double)rh.ray.tfar);
    return td;
}

Samples sampleArea(const Tessellation &t, int n, uint64_t seed, const std::vector<char> *faceMask,
                   const std::vector<char> *rayFaces)
{
    Samples s;
    const int nt = t.numTriangles();
    std::vector<double> cdf(nt + 1, 0.0);
    for (int i = 0; i < nt; ++i) {
        double a = 0;
        if (!faceMask || (*faceMask)[t.triFace[i]]) {
            const double *p0 = &t.P[3 * t.tri[3 * i]], *p1 = &t.P[3 * t.tri[3 * i + 1]], *p2 = &t.P[3 * t.tri[3 * i + 2]];
            double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
            double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
            double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
            a = 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
            if (!std::isfinite(a)) a = 0;
        }
        cdf[i + 1] = cdf[i] + a;
    }
    if (n <= 0 || !(cdf[nt] > 0)) return s;
    Rng rng(seed);
    s.P.resize(3 * (size_t)n);
    s.N.resize(3 * (size_t)n);
    s.tri.resize(n);
    for (int i = 0; i < n; ++i) {
        double r = rng.uniform() * cdf[nt];
        int k = (int)(std::upper_bound(cdf.begin(), cdf.end(), r) - cdf.begin()) - 1;
        k = std::max(0, std::min(nt - 1, k));
        while (k > 0 && !(cdf[k + 1] > cdf[k])) --k; // never a zero-area triangle
        double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
        double w[3] = {1 - r1, r1 * (1 - r2), r1 * r2};
        const int *c = &t.tri[3 * k];
        double nn[3] = {0, 0, 0};
        for (int d = 0; d < 3; ++d) {
            s.P[3 * i + d] = w[0] * t.P[3 * c[0] + d] + w[1] * t.P[3 * c[1] + d] + w[2] * t.P[3 * c[2] + d];
            nn[d] = w[0] * t.N[3 * c[0] + d] + w[1] * t.N[3 * c[1] + d] + w[2] * t.N[3 * c[2] + d];
        }
        double l = std::sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
        for (int d = 0; d < 3; ++d) s.N[3 * i + d] = l > 0 ? nn[d] / l : 0;
        s.tri[i] = k;
    }
    if (rayFaces) {
        s.ray.resize(n);
        for (int i = 0; i < n; ++i) s.ray[i] = (*rayFaces)[t.triFace[s.tri[i]]];
    }
    return s;
}

OneSided measure(const Samples &s, const TriangleScene &target, double rayFar, int threads, bool keep)
{
    OneSided r;
    const int n = s.size();
    r.n = n;
    std::vector<double> d(n), rd(n, std::numeric_limits<double>::infinity());
    std::vector<char> cast(n, 0);
    parallelFor(n, threads, [&](int b, int e) {
        for (int i = b; i < e; ++i) {
            const double *p = &s.P[3 * (size_t)i];
            d[i] = target.closest(p);
            if (rayFar > 0 && (s.ray.empty() || s.ray[i])) {
                // Each ray starts a little behind the sample (delta), so that a surface
                // through the sample itself is hit at t = delta rather than lost to
                // float rounding at t = 0; the distance is |t - delta|.
                const double *nn = &s.N[3 * (size_t)i];
                const double delta = 1e-4 * rayFar;
                double best = std::numeric_limits<double>::infinity();
                for (int sgn = -1; sgn <= 1; sgn += 2) {
                    double dir[3] = {sgn * nn[0], sgn * nn[1], sgn * nn[2]};
                    double o[3] = {p[0] - delta * dir[0], p[1] - delta * dir[1], p[2] - delta * dir[2]};
                    double t = target.ray(o, dir, rayFar + delta);
                    if (std::isfinite(t)) best = std::min(best, std::fabs(t - delta));
                }
                rd[i] = best;
                cast[i] = 1;
            }
        }
    });
    double sum = 0, sq = 0, rsq = 0;
    for (int i = 0; i < n; ++i) {
        r.max = std::max(r.max, d[i]);
        sum += d[i];
        sq += d[i] * d[i];
        if (cast[i]) {
            if (std::isfinite(rd[i])) {
                ++r.rayHits;
                r.rayMax = std::max(r.rayMax, rd[i]);
                rsq += rd[i] * rd[i];
            } else {
                ++r.rayMisses;
            }
        }
    }
    r.sumSq = sq;
    r.raySumSq = rsq;
    r.mean = n ? sum / n : 0;
    r.rms = n ? std::sqrt(sq / n) : 0;
    r.rayRms = r.rayHits ? std::sqrt(rsq / r.rayHits) : 0;
    auto p99 = [](std::vector<double> v) {
        if (v.empty()) return 0.0;
        size_t k = (size_t)(0.99 * (double)(v.size() - 1));
        std::nth_element(v.begin(), v.begin() + (long)k, v.end());
        return v[k];
    };
    r.p99 = p99(d);
    std::vector<double> hits;
    for (int i = 0; i < n; ++i)
        if (cast[i] && std::isfinite(rd[i])) hits.push_back(rd[i]);
    r.rayP99 = p99(std::move(hits));
    if (keep) r.d = std::move(d);
    return r;
}

OneSided measureRefined(const Tessellation &src, const Samples &s, const TriangleScene &target, double rayFar,
                        int threads, bool keep, int top, int extra, uint64_t seed)
{
    OneSided r = measure(s, target, rayFar, threads, true);
    const int n = s.size();
    if (n && top > 0 && extra > 0) {
        std::vector<int> order(n);
        for (int i = 0; i < n; ++i) order[i] = i;
        const int k = std::min(top, n);
        std::partial_sort(order.begin(), order.begin() + k, order.end(),
                          [&](int a, int b) { return r.d[a] > r.d[b]; });
        // candidate points: random in each top sample's triangle
        std::vector<double> pts(3 * (size_t)k * extra);
        Rng rng(seed);
        for (int q = 0; q < k; ++q) {
            const int *c = &src.tri[3 * (size_t)s.tri[order[q]]];
            for (int j = 0; j < extra; ++j) {
                double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
                double w[3] = {1 - r1, r1 * (1 - r2), r1 * r2};
                for (int dd = 0; dd < 3; ++dd)
                    pts[3 * ((size_t)q * extra + j) + dd] =
                        w[0] * src.P[3 * c[0] + dd] + w[1] * src.P[3 * c[1] + dd] + w[2] * src.P[3 * c[2] + dd];
            }
        }
        const int m = k * extra;
        std::vector<double> dm(m);
        parallelFor(m, threads, [&](int b, int e) {
            for (int i = b; i < e; ++i) dm[i] = target.closest(&pts[3 * (size_t)i]);
        });
        for (double x : dm) r.max = std::max(r.max, x);
    }
    if (!keep) {
        r.d.clear();
        r.d.shrink_to_fit();
    }
    return r;
}

double TwoSided::rms() const
{
    int n = ab.n + ba.n;
    return n ? std::sqrt((ab.sumSq + ba.sumSq) / n) : 0;
}

double TwoSided::rayRms() const
{
    int n = ab.rayHits + ba.rayHits;
    return n ? std::sqrt((ab.raySumSq + ba.raySumSq) / n) : 0;
}

} // namespace osdm_cmp
