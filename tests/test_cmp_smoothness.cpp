// test_cmp_smoothness.cpp: the smoothness and cost measures of compare/: the
// curvature formulas on a sphere; the control mesh's normal jump is the dihedral
// angle (tetrahedron: pi - acos(1/3)); on a regular torus Loop's limit is C2 (no
// jumps, no non-C2 point) while on a mesh with extraordinary vertices the jumps
// next to them are large and the others tiny; the ordered vertex ring; the
// benchmark point set is deterministic and the figures positive.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench.h"
#include "loopSurface.h"
#include "smoothness.h"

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

void test_curvature_formulas(void **)
{
    // sphere of radius 2: x = 2 (cos u cos v, sin u cos v, sin v) at (u, v) = (0.3, 0.4)
    const double R = 2, u = 0.3, v = 0.4;
    double cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
    double Du[3] = {-R * su * cv, R * cu * cv, 0}, Dv[3] = {-R * cu * sv, -R * su * sv, R * cv};
    double Duu[3] = {-R * cu * cv, -R * su * cv, 0}, Duv[3] = {R * su * sv, -R * cu * sv, 0};
    double Dvv[3] = {-R * cu * cv, -R * su * cv, -R * sv};
    double n[3], H, K;
    assert_true(curvatures(Du, Dv, Duu, Duv, Dvv, n, &H, &K));
    // n = Du x Dv points outwards here, the surface bends away from it: H = -1/R
    assert_true(std::fabs(std::fabs(H) - 1 / R) < 1e-14);
    assert_true(std::fabs(K - 1 / (R * R)) < 1e-14);
    double z[3] = {0, 0, 0};
    assert_false(curvatures(Du, z, Duu, Duv, Dvv, n, &H, &K));
    assert_true(std::isnan(H));
}

void test_dihedral(void **)
{
    test_mesh t = tm_tetrahedron();
    osdm_error e;
    osdm_mesh *m = tm_build(&t, &e);
    assert_non_null(m);
    MeshTopo topo(m);
    ControlSurface cs(topo);
    std::vector<char> none(topo.nv, 0);
    Smoothness s = measureSmoothness(cs, topo, none, nullptr, 3, 1);
    assert_int_equal(s.edges, 6);
    double ref = M_PI - std::acos(1.0 / 3.0);
    assert_true(std::fabs(s.all.normalMax - ref) < 1e-12);
    assert_true(std::fabs(s.all.normalMean - ref) < 1e-12);
    assert_true(s.all.meanCurvMax == 0);
    osdm_mesh_destroy(m);
    tm_free(&t);
}

void test_loop_smoothness(void **)
{
    // regular torus: C2 everywhere
    test_mesh t = tm_torus(24, 12, 1.0, 0.4);
    osdm_error e;
    osdm_mesh *m = tm_build(&t, &e);
    MeshTopo topo(m);
    std::string err;
    auto loop = LoopSurface::create(topo, 3, &err);
    assert_non_null(loop.get());
    std::vector<char> ev(topo.nv);
    for (int v = 0; v < topo.nv; ++v) ev[v] = topo.loopExtraordinary(v);
    Smoothness s = measureSmoothness(*loop, topo, ev, nullptr, 4, 0);
    print_message("  regular torus: normal jump %.2e, |dH| D %.2e, |dK| D^2 %.2e\n", s.all.normalMax,
                  s.all.meanCurvMax, s.all.gaussCurvMax);
    assert_int_equal(s.nonC2Points, 0);
    assert_int_equal(s.nearNonC2.points, 0);
    assert_true(s.all.points == s.edges * 10);
    assert_true(s.all.normalMax < 1e-12);
    assert_true(s.all.meanCurvMax < 1e-9 && s.all.gaussCurvMax < 1e-8);
    std::vector<int> ring = vertexRing(topo, 0);
    assert_int_equal((int)ring.size(), 6);
    for (size_t i = 0; i < ring.size(); ++i) { // (0, ring[i], ring[i+1]) is a face, in that cyclic order
        int a = ring[i], b = ring[(i + 1) % ring.size()], found = 0;
        for (int q = topo.vfOffset[0]; q < topo.vfOffset[1]; ++q) {
            int f = topo.vfFace[q], k = topo.cornerOf(f, 0);
            found += topo.tri[3 * f + (k + 1) % 3] == a && topo.tri[3 * f + (k + 2) % 3] == b;
        }
        assert_int_equal(found, 1);
    }
    CurvaturePath path = curvaturePath(*loop, topo, 0, 10);
    assert_int_equal((int)path.H.size(), 21);
    for (double h : path.H) assert_true(std::isfinite(h) && std::fabs(h) > 0.1);
    osdm_mesh_destroy(m);
    tm_free(&t);

    // two tori joined by a tube: extraordinary vertices where they meet
    test_mesh c = tm_torus_chain(2, 12, 6);
    m = tm_build(&c, &e);
    MeshTopo tc(m);
    loop = LoopSurface::create(tc, 3, &err);
    assert_non_null(loop.get());
    ev.assign(tc.nv, 0);
    for (int v = 0; v < tc.nv; ++v) ev[v] = tc.loopExtraordinary(v);
    s = measureSmoothness(*loop, tc, ev, nullptr, 4, 0);
    print_message("  torus chain (%d extraordinary): near |dH| D %.2e, away %.2e; normal jump near %.2e\n",
                  s.nonC2Points, s.nearNonC2.meanCurvMax, s.away.meanCurvMax, s.nearNonC2.normalMax);
    assert_true(s.nonC2Points > 0);
    assert_true(s.nearNonC2.meanCurvMax > 1e-3); // Gregory end caps are not C2
    assert_true(s.away.meanCurvMax < 1e-9);
    assert_true(s.curvNearNonC2.points > 0 && s.curvElsewhere.points > 0 && s.curvSampled.points == 4 * tc.nf);
    osdm_mesh_destroy(m);
    tm_free(&c);
}

void test_bench(void **)
{
    test_mesh t = tm_torus(12, 6, 1.0, 0.4);
    osdm_error e;
    osdm_mesh *m = tm_build(&t, &e);
    MeshTopo topo(m);
    BenchPoints a = benchPoints(topo, nullptr, 3000, 5), b = benchPoints(topo, nullptr, 3000, 5);
    assert_int_equal(a.size(), 3000);
    assert_true(a.face == b.face && a.uv == b.uv);
    for (int i = 1; i < a.size(); ++i) assert_true(a.face[i - 1] <= a.face[i]); // grouped by face
    for (int i = 0; i < a.size(); ++i) assert_true(a.uv[2 * i] >= 0 && a.uv[2 * i + 1] >= 0 && a.uv[2 * i] + a.uv[2 * i + 1] <= 1);
    std::string err;
    auto loop = LoopSurface::create(topo, 2, &err);
    ControlSurface cs(topo);
    BenchResult r = benchmark({loop.get(), &cs, nullptr}, a, 3, 2);
    assert_int_equal((int)r.one.size(), 3);
    assert_int_equal((int)r.one[0].seconds.size(), 3);
    assert_true(r.one[0].pointsPerSecond > 0 && r.all[0].pointsPerSecond > 0 && r.one[1].pointsPerSecond > 0);
    assert_true(r.one[2].pointsPerSecond == 0); // a null surface is skipped
    assert_int_equal(r.threads, 2);
    osdm_mesh_destroy(m);
    tm_free(&t);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_curvature_formulas),
        cmocka_unit_test(test_dihedral),
        cmocka_unit_test(test_loop_smoothness),
        cmocka_unit_test(test_bench),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
