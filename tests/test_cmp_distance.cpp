// test_cmp_distance.cpp: the Embree distance code of compare/ against references:
// closest points agree with a brute-force search over all triangles (a regular
// torus, whose Loop limit is a quartic box spline, against its control mesh and
// the reverse, plus points off the surface); a surface's Hausdorff distance to
// itself is 0; a fine torus against its offset by d gives d by closest points and
// by rays; area-uniform samples fall on a torus's outer half in proportion to its
// area; the exact point-triangle distance on hand-made cases.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "distance.h"
#include "loopSurface.h"
#include "rng.h"
#include "tessellate.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include "test_meshes.h"
#include <cmocka.h>
}

using namespace osdm_cmp;

namespace {

double bruteForce(const std::vector<double> &P, const std::vector<int> &T, const double *p)
{
    double best = INFINITY;
    for (size_t t = 0; t < T.size() / 3; ++t)
        best = std::fmin(best, pointTriangleDistance(p, &P[3 * T[3 * t]], &P[3 * T[3 * t + 1]], &P[3 * T[3 * t + 2]]));
    return best;
}

void test_point_triangle(void **)
{
    const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0};
    double q[3];
    const double p1[3] = {0.2, 0.3, 2}; // above the interior
    assert_true(std::fabs(pointTriangleDistance(p1, a, b, c, q) - 2) < 1e-15);
    assert_true(std::fabs(q[0] - 0.2) < 1e-15 && std::fabs(q[1] - 0.3) < 1e-15 && q[2] == 0);
    const double p2[3] = {-1, -1, 0}; // nearest: vertex a
    assert_true(std::fabs(pointTriangleDistance(p2, a, b, c) - std::sqrt(2.0)) < 1e-15);
    const double p3[3] = {1, 1, 1}; // nearest: edge bc at (0.5, 0.5, 0)
    assert_true(std::fabs(pointTriangleDistance(p3, a, b, c, q) - std::sqrt(0.5 + 1)) < 1e-15);
    assert_true(std::fabs(q[0] - 0.5) < 1e-15 && std::fabs(q[1] - 0.5) < 1e-15);
    const double p4[3] = {0.5, -2, 0}; // edge ab
    assert_true(std::fabs(pointTriangleDistance(p4, a, b, c) - 2) < 1e-15);
    const double p5[3] = {3, 0, 4}; // vertex b
    assert_true(std::fabs(pointTriangleDistance(p5, a, b, c) - std::sqrt(4.0 + 16.0)) < 1e-15);
}

struct TorusFixture {
    test_mesh t;
    osdm_mesh *m = nullptr;
    MeshTopo *topo = nullptr;
    TorusFixture(int nu, int nv, double R, double r)
    {
        t = tm_torus(nu, nv, R, r);
        osdm_error err;
        m = tm_build(&t, &err);
        topo = m ? new MeshTopo(m) : nullptr;
    }
    ~TorusFixture()
    {
        delete topo;
        osdm_mesh_destroy(m);
        tm_free(&t);
    }
};

void test_brute_force_regular_torus(void **)
{
    TorusFixture F(24, 12, 1.0, 0.4);
    assert_non_null(F.topo);
    const MeshTopo &topo = *F.topo;
    assert_int_equal(topo.numLoopExtraordinary(), 0);
    std::string e;
    auto loop = LoopSurface::create(topo, 3, &e);
    assert_non_null(loop.get());
    Tessellation tl = tessellate(*loop, topo, 4, nullptr, 0);
    ControlSurface cs(topo);
    Tessellation tc = tessellate(cs, topo, 1, nullptr, 0, true);
    EmbreeDevice dev;
    assert_true(dev.ok());
    TriangleScene sl(dev, tl.P.data(), tl.numVertices(), tl.tri.data(), tl.numTriangles());
    TriangleScene sc(dev, tc.P.data(), tc.numVertices(), tc.tri.data(), tc.numTriangles());
    assert_true(sl.ok() && sc.ok());

    // Loop samples -> control mesh, control samples -> Loop, and points anywhere in
    // (a box a little larger than) the bounding box -> both.
    Samples a = sampleArea(tl, 1500, 3), b = sampleArea(tc, 1500, 4);
    std::vector<double> off;
    Rng rng(9);
    for (int i = 0; i < 400; ++i)
        for (int k = 0; k < 3; ++k)
            off.push_back(topo.bmin[k] - 0.3 + (topo.bmax[k] - topo.bmin[k] + 0.6) * rng.uniform());
    double worst = 0, largest = 0;
    auto check = [&](const TriangleScene &s, const Tessellation &t, const double *p) {
        double d = s.closest(p), ref = bruteForce(t.P, t.tri, p);
        worst = std::fmax(worst, std::fabs(d - ref));
        largest = std::fmax(largest, ref);
    };
    for (int i = 0; i < a.size(); ++i) check(sc, tc, &a.P[3 * i]);
    for (int i = 0; i < b.size(); ++i) check(sl, tl, &b.P[3 * i]);
    for (size_t i = 0; i < off.size() / 3; ++i) {
        check(sc, tc, &off[3 * i]);
        check(sl, tl, &off[3 * i]);
    }
    print_message("  Embree closest point vs brute force: max |difference| %.2e (largest distance %.3f, diag %.3f)\n",
                  worst, largest, topo.diag);
    assert_true(largest > 0.1);            // the off-surface points really are off the surface
    assert_true(worst <= 1e-6 * topo.diag); // the acceptance bound; in practice exact
    assert_true(worst <= 1e-12);

    // measure() gives the same statistics as a brute-force loop
    OneSided o = measure(a, sc, 0, 2, true);
    double mx = 0, sq = 0;
    for (int i = 0; i < a.size(); ++i) {
        double r = bruteForce(tc.P, tc.tri, &a.P[3 * i]);
        mx = std::fmax(mx, r);
        sq += r * r;
    }
    assert_true(std::fabs(o.max - mx) <= 1e-12);
    assert_true(std::fabs(o.rms - std::sqrt(sq / a.size())) <= 1e-12);
    assert_true(o.max > 1e-3); // Loop's limit is not the control mesh
}

void test_self_distance_zero(void **)
{
    TorusFixture F(24, 12, 1.0, 0.4);
    assert_non_null(F.topo);
    std::string e;
    auto loop = LoopSurface::create(*F.topo, 3, &e);
    assert_non_null(loop.get());
    Tessellation t = tessellate(*loop, *F.topo, 5, nullptr, 0);
    EmbreeDevice dev;
    TriangleScene s(dev, t.P.data(), t.numVertices(), t.tri.data(), t.numTriangles());
    Samples smp = sampleArea(t, 5000, 11);
    assert_int_equal(smp.size(), 5000);
    TwoSided ts;
    ts.ab = measure(smp, s, 0.05 * F.topo->diag, 0, false);
    ts.ba = ts.ab;
    print_message("  self: Hausdorff %.2e, RMS %.2e, ray Hausdorff %.2e (misses %d)\n", ts.hausdorff(), ts.rms(),
                  ts.rayHausdorff(), ts.ab.rayMisses);
    assert_true(ts.hausdorff() <= 1e-12 * F.topo->diag);
    assert_true(ts.rayHausdorff() <= 1e-9 * F.topo->diag); // rays start behind the samples: hits at delta
    assert_int_equal(ts.ab.rayMisses, 0);
}

void test_offset_torus(void **)
{
    // A fine torus and the same grid on the tube of radius r + d: the offset along
    // the exact normals. Both polyhedra are within d * alpha^2 / 8 (alpha the grid
    // angle, here < 0.1 %) of being exactly d apart.
    const double R = 1.0, r = 0.4, d = 0.02;
    const int nu = 160, nv = 64;
    test_mesh a = tm_torus(nu, nv, R, r), b = tm_torus(nu, nv, R, r + d);
    EmbreeDevice dev;
    std::vector<double> PA(a.pos, a.pos + 3 * a.nv), PB(b.pos, b.pos + 3 * b.nv);
    std::vector<int> T(a.tri, a.tri + 3 * a.nf);
    Tessellation ta, tb;
    ta.P = PA;
    tb.P = PB;
    ta.tri = tb.tri = T;
    ta.triFace.assign(a.nf, 0);
    tb.triFace.assign(b.nf, 0);
    // normals: the exact ones of the torus
    for (Tessellation *t : {&ta, &tb}) {
        t->N.resize(t->P.size());
        for (int v = 0; v < a.nv; ++v) {
            const double *p = &t->P[3 * v];
            double rho = std::sqrt(p[0] * p[0] + p[1] * p[1]);
            double c[3] = {p[0] / rho * R, p[1] / rho * R, 0};
            double n[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
            double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            for (int k = 0; k < 3; ++k) t->N[3 * v + k] = n[k] / l;
        }
    }
    TriangleScene sa(dev, PA.data(), a.nv, T.data(), a.nf), sb(dev, PB.data(), b.nv, T.data(), b.nf);
    Samples s1 = sampleArea(ta, 20000, 5), s2 = sampleArea(tb, 20000, 6);
    TwoSided ts;
    ts.ab = measure(s1, sb, 0.2, 0, true);
    ts.ba = measure(s2, sa, 0.2, 0, true);
    double mn = INFINITY;
    for (double x : ts.ab.d) mn = std::fmin(mn, x);
    for (double x : ts.ba.d) mn = std::fmin(mn, x);
    print_message("  offset %.3f: Hausdorff %.6f, RMS %.6f, min %.6f, ray Hausdorff %.6f, ray RMS %.6f\n", d,
                  ts.hausdorff(), ts.rms(), mn, ts.rayHausdorff(), ts.rayRms());
    assert_true(std::fabs(ts.hausdorff() - d) < 0.005 * d);
    assert_true(std::fabs(ts.rms() - d) < 0.005 * d);
    assert_true(mn > 0.99 * d);
    assert_true(std::fabs(ts.rayHausdorff() - d) < 0.01 * d);
    assert_true(std::fabs(ts.rayRms() - d) < 0.005 * d);
    assert_int_equal(ts.ab.rayMisses + ts.ba.rayMisses, 0);
    // the local search for the largest distance keeps it at d (it only raises max)
    OneSided ref = measureRefined(ta, s1, sb, 0, 0, false);
    assert_true(ref.max >= ts.ab.max && std::fabs(ref.max - d) < 0.005 * d);
    assert_true(ref.rms == ts.ab.rms && ref.d.empty());
    // and with a different seed the figures move by far less than d
    Samples s3 = sampleArea(ta, 20000, 77);
    OneSided o3 = measure(s3, sb, 0, 0, false);
    assert_true(std::fabs(o3.rms - ts.ab.rms) < 1e-3 * d);
    tm_free(&a);
    tm_free(&b);
}

void test_area_uniform(void **)
{
    // On a torus of revolution the outer half (cos(phi) > 0) holds
    // (pi R + 2 r) / (2 pi R) of the area.
    const double R = 1.0, r = 0.4;
    test_mesh a = tm_torus(120, 60, R, r);
    Tessellation t;
    t.P.assign(a.pos, a.pos + 3 * a.nv);
    t.tri.assign(a.tri, a.tri + 3 * a.nf);
    t.N.assign(t.P.size(), 0.0);
    t.triFace.assign(a.nf, 0);
    const int n = 40000;
    Samples s = sampleArea(t, n, 21);
    int outer = 0;
    for (int i = 0; i < n; ++i) {
        const double *p = &s.P[3 * i];
        outer += std::sqrt(p[0] * p[0] + p[1] * p[1]) > R;
    }
    double frac = (double)outer / n, ref = (M_PI * R + 2 * r) / (2 * M_PI * R);
    print_message("  outer-half share %.4f (area share %.4f)\n", frac, ref);
    assert_true(std::fabs(frac - ref) < 0.012); // 5 standard deviations
    // deterministic for a seed, different across seeds
    Samples s2 = sampleArea(t, 100, 21), s3 = sampleArea(t, 100, 22);
    for (int i = 0; i < 300; ++i) assert_true(s2.P[i] == s.P[i]);
    assert_true(s3.P[0] != s.P[0]);
    tm_free(&a);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_point_triangle),
        cmocka_unit_test(test_brute_force_regular_torus),
        cmocka_unit_test(test_self_distance_zero),
        cmocka_unit_test(test_offset_torus),
        cmocka_unit_test(test_area_uniform),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
