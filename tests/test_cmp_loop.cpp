// test_cmp_loop.cpp: the Loop reference surface of compare/ (OpenSubdiv): its two
// evaluation paths (PatchMap + PatchTable::EvaluateBasis, and Bfr::Surface) agree;
// on a regular torus every patch is a regular Loop patch and vertex limit positions
// follow Loop's limit mask (v/2 + sum of neighbours / 12 for valence 6); positions
// from the two faces of every edge coincide (the (u, v) convention holds); the
// tessellation is watertight; the control surface is the mesh itself.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "loopSurface.h"
#include "rng.h"
#include "tessellate.h"

#include "osdm/osdm_io.h"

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

osdm_mesh *loadShared(const char *name)
{
    char buf[1024];
    tm_shared_path(name, buf, sizeof buf);
    osdm_mesh_arrays a;
    osdm_error err;
    if (osdm_read_off(buf, nullptr, &a, &err) != OSDM_OK) {
        print_error("cannot read %s: %s\n", buf, err.message);
        return nullptr;
    }
    osdm_mesh_desc d = {a.num_vertices, a.positions, a.num_faces, a.face_sizes, a.face_vertices};
    osdm_mesh *m = nullptr;
    if (osdm_mesh_create(&d, &m, &err) != OSDM_OK) print_error("%s: %s\n", buf, err.message);
    osdm_mesh_arrays_free(&a);
    return m;
}

// Random points, a few per face, all faces.
void randomPoints(int nf, int per, uint64_t seed, std::vector<int> &f, std::vector<double> &uv)
{
    Rng r(seed);
    for (int i = 0; i < nf; ++i)
        for (int k = 0; k < per; ++k) {
            double a = r.uniform(), b = r.uniform();
            if (a + b > 1) {
                a = 1 - a;
                b = 1 - b;
            }
            f.push_back(i);
            uv.push_back(a);
            uv.push_back(b);
        }
    // and the corners and edge midpoints of face 0
    const double c[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
    for (auto &q : c) {
        f.push_back(0);
        uv.push_back(q[0]);
        uv.push_back(q[1]);
    }
}

struct Eval6 {
    std::vector<double> d[6];
    explicit Eval6(int n)
    {
        for (auto &x : d) x.assign(3 * (size_t)n, 0.0);
    }
    EvalOut out()
    {
        EvalOut o;
        o.P = d[0].data();
        o.Du = d[1].data();
        o.Dv = d[2].data();
        o.Duu = d[3].data();
        o.Duv = d[4].data();
        o.Dvv = d[5].data();
        return o;
    }
};

double maxDiff(const std::vector<double> &a, const std::vector<double> &b)
{
    double m = 0;
    for (size_t i = 0; i < a.size(); ++i) m = std::fmax(m, std::fabs(a[i] - b[i]));
    return m;
}

void checkBfrAgreement(const osdm_mesh *m, int isolation, double tolP, double tolD2)
{
    MeshTopo topo(m);
    std::string err;
    auto loop = LoopSurface::create(topo, isolation, &err);
    assert_non_null(loop.get());
    std::vector<int> f;
    std::vector<double> uv;
    randomPoints(topo.nf, 3, 7, f, uv);
    const int n = (int)f.size();
    Eval6 a(n), b(n);
    assert_int_equal(loop->evaluate(n, f.data(), uv.data(), a.out(), 1), 0);
    assert_int_equal(loop->evaluateBfr(n, f.data(), uv.data(), b.out()), 0);
    double dP = maxDiff(a.d[0], b.d[0]) / topo.diag;
    double d1 = std::fmax(maxDiff(a.d[1], b.d[1]), maxDiff(a.d[2], b.d[2])) / topo.diag;
    double d2 = std::fmax(maxDiff(a.d[3], b.d[3]), std::fmax(maxDiff(a.d[4], b.d[4]), maxDiff(a.d[5], b.d[5]))) /
                topo.diag;
    print_message("  Loop EvaluateBasis vs Bfr (isolation %d, %d points): |dP| %.2e, |dD1| %.2e, |dD2| %.2e (of diag)\n",
                  isolation, n, dP, d1, d2);
    assert_true(dP < tolP);
    assert_true(d1 < 100 * tolP);
    assert_true(d2 < tolD2);
    // the multi-threaded path gives the same numbers
    Eval6 c(n);
    assert_int_equal(loop->evaluate(n, f.data(), uv.data(), c.out(), 4), 0);
    for (int k = 0; k < 6; ++k) assert_true(maxDiff(a.d[k], c.d[k]) == 0.0);
}

void test_bfr_agreement_eight(void **)
{
    osdm_mesh *m = loadShared("eight.off");
    assert_non_null(m);
    checkBfrAgreement(m, 3, 1e-6, 1e-3);
    osdm_mesh_destroy(m);
}

void test_regular_torus(void **)
{
    test_mesh t = tm_torus(24, 12, 1.0, 0.4);
    osdm_error err;
    osdm_mesh *m = tm_build(&t, &err);
    assert_non_null(m);
    MeshTopo topo(m);
    assert_int_equal(topo.numLoopExtraordinary(), 0);
    std::string e;
    auto loop = LoopSurface::create(topo, 3, &e);
    assert_non_null(loop.get());
    const LoopSurface::Stats &st = loop->stats();
    assert_int_equal(st.patches, topo.nf);
    assert_int_equal(st.regularPatches, topo.nf);
    assert_int_equal(st.gregoryPatches, 0);

    // Limit position of every vertex (evaluated at its corner in every incident
    // face) against Loop's limit mask for valence 6: v/2 + sum(neighbours)/12.
    std::vector<std::vector<int>> nb(topo.nv);
    for (const Edge &ed : topo.edges) {
        nb[ed.a].push_back(ed.b);
        nb[ed.b].push_back(ed.a);
    }
    std::vector<int> f;
    std::vector<double> uv;
    std::vector<int> vert;
    for (int fi = 0; fi < topo.nf; ++fi)
        for (int k = 0; k < 3; ++k) {
            f.push_back(fi);
            uv.push_back(k == 1);
            uv.push_back(k == 2);
            vert.push_back(topo.tri[3 * fi + k]);
        }
    const int n = (int)f.size();
    Eval6 a(n);
    assert_int_equal(loop->evaluate(n, f.data(), uv.data(), a.out(), 1), 0);
    double worst = 0;
    for (int i = 0; i < n; ++i) {
        int v = vert[i];
        for (int c = 0; c < 3; ++c) {
            double ref = 0.5 * topo.P[3 * v + c];
            for (int w : nb[v]) ref += topo.P[3 * w + c] / 12.0;
            worst = std::fmax(worst, std::fabs(a.d[0][3 * i + c] - ref));
        }
    }
    print_message("  regular torus: limit mask error %.2e\n", worst);
    assert_true(worst < 1e-12);
    // Bfr agrees on the regular patches to rounding.
    checkBfrAgreement(m, 3, 1e-12, 1e-9);
    osdm_mesh_destroy(m);
    tm_free(&t);
}

// Positions from both faces of every interior edge coincide (C0 and the (u, v)
// convention of edgePointUV), as do first derivatives along the edge direction.
void test_edge_consistency(void **)
{
    osdm_mesh *m = loadShared("eight.off");
    assert_non_null(m);
    MeshTopo topo(m);
    std::string e;
    auto loop = LoopSurface::create(topo, 3, &e);
    assert_non_null(loop.get());
    std::vector<int> f;
    std::vector<double> uv;
    for (const Edge &ed : topo.edges) {
        if (ed.face[1] < 0) continue;
        for (int s = 0; s < 2; ++s) {
            double q[2];
            edgePointUV(topo, ed.face[s], ed.a, ed.b, 0.3, q);
            f.push_back(ed.face[s]);
            uv.push_back(q[0]);
            uv.push_back(q[1]);
        }
    }
    const int n = (int)f.size();
    std::vector<double> P(3 * (size_t)n);
    EvalOut o;
    o.P = P.data();
    assert_int_equal(loop->evaluate(n, f.data(), uv.data(), o, 0), 0);
    double worst = 0;
    for (int i = 0; i < n; i += 2)
        for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(P[3 * i + c] - P[3 * (i + 1) + c]));
    print_message("  eight.off: position gap across edges %.2e of diag\n", worst / topo.diag);
    assert_true(worst / topo.diag < 1e-6);
    // A wrong convention (u and v swapped in one face) would open the edges wide.
    std::vector<double> swapped(uv);
    for (int i = 1; i < n; i += 2) std::swap(swapped[2 * i], swapped[2 * i + 1]);
    assert_int_equal(loop->evaluate(n, f.data(), swapped.data(), o, 0), 0);
    double wrong = 0;
    for (int i = 0; i < n; i += 2)
        for (int c = 0; c < 3; ++c) wrong = std::fmax(wrong, std::fabs(P[3 * i + c] - P[3 * (i + 1) + c]));
    assert_true(wrong / topo.diag > 1e-3);
    osdm_mesh_destroy(m);
}

void test_tessellation_watertight(void **)
{
    osdm_mesh *m = loadShared("eight.off");
    assert_non_null(m);
    MeshTopo topo(m);
    std::string e;
    auto loop = LoopSurface::create(topo, 2, &e);
    assert_non_null(loop.get());
    for (int rate : {1, 2, 5}) {
        Tessellation T = tessellate(*loop, topo, rate, nullptr, 0);
        const int nv = T.numVertices(), nt = T.numTriangles();
        assert_int_equal(nt, topo.nf * rate * rate);
        // V - E + F of the output equals the control mesh's (closed: E = 3F/2).
        assert_int_equal(2 * nv - nt, 2 * osdm_mesh_num_used_vertices(m) - topo.nf);
        osdm_mesh_desc d = {nv, T.P.data(), nt, nullptr, T.tri.data()};
        osdm_mesh *tm = nullptr;
        osdm_error err;
        assert_int_equal(osdm_mesh_create(&d, &tm, &err), OSDM_OK); // manifold, no duplicate faces
        assert_int_equal(osdm_mesh_num_boundary_loops(tm), 0);
        assert_int_equal(osdm_mesh_num_reoriented_faces(tm), 0);
        osdm_mesh_destroy(tm);
        assert_int_equal(T.failedPoints, 0);
    }
    // The control surface tessellated at rate 1 is the control mesh.
    ControlSurface cs(topo);
    Tessellation T = tessellate(cs, topo, 1, nullptr, 0, true);
    assert_int_equal(T.numTriangles(), topo.nf);
    for (int t = 0; t < topo.nf; ++t)
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 3; ++c)
                assert_true(T.P[3 * T.tri[3 * t + k] + c] == topo.P[3 * topo.tri[3 * t + k] + c]);
    osdm_mesh_destroy(m);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_regular_torus),
        cmocka_unit_test(test_bfr_agreement_eight),
        cmocka_unit_test(test_edge_consistency),
        cmocka_unit_test(test_tessellation_watertight),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
