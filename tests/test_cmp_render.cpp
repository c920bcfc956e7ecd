// test_cmp_render.cpp: Embree renders of compare/ decode as PNGs of the requested
// size and are not blank (pixel variance above a threshold that an empty scene
// stays below); markers, colours, the legend and the checkerboard change the
// picture; osdm_render_mesh (the `osdm render` entry point) writes decodable
// files for the Loop surface and the control mesh and refuses bad options.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <unistd.h>

#include "charts.h"
#include "compare.h"
#include "image.h"
#include "loopSurface.h"
#include "render.h"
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

std::string tmpPath(const char *name)
{
    return std::string(OSDM_BINARY_DIR) + "/tests/" + name + "_" + std::to_string(getpid()) + ".png";
}

double variance(const Image &img)
{
    double s = 0, s2 = 0;
    const size_t n = img.rgb.size();
    for (uint8_t v : img.rgb) {
        s += v;
        s2 += (double)v * v;
    }
    return s2 / n - (s / n) * (s / n);
}

double difference(const Image &a, const Image &b)
{
    double d = 0;
    for (size_t i = 0; i < a.rgb.size() && i < b.rgb.size(); ++i) d += std::fabs((double)a.rgb[i] - b.rgb[i]);
    return d / a.rgb.size();
}

struct Torus {
    test_mesh t;
    osdm_mesh *m;
    Torus() : t(tm_torus(24, 12, 1.0, 0.4))
    {
        osdm_error e;
        m = tm_build(&t, &e);
    }
    ~Torus()
    {
        osdm_mesh_destroy(m);
        tm_free(&t);
    }
};

void test_render_png(void **)
{
    Torus T;
    assert_non_null(T.m);
    MeshTopo topo(T.m);
    std::string e;
    auto loop = LoopSurface::create(topo, 2, &e);
    assert_non_null(loop.get());
    Tessellation t = tessellate(*loop, topo, 3, nullptr, 0);
    EmbreeDevice dev;
    assert_true(dev.ok());
    Camera cam;
    cam.width = 160;
    cam.height = 120;
    Framing fr = autoFraming(topo.bmin, topo.bmax);
    assert_int_equal(fr.depthAxis, 2); // the torus lies in the xy-plane

    RenderMesh rm;
    rm.P = t.P.data();
    rm.nv = t.numVertices();
    rm.tri = t.tri.data();
    rm.nt = t.numTriangles();
    rm.N = t.N.data();
    Image plain;
    assert_true(renderImage(dev, rm, {}, cam, fr, nullptr, &plain, &e));
    std::string path = tmpPath("render_plain");
    assert_true(writePNG(plain, path, &e));
    Image back;
    assert_true(readPNG(path, &back, &e));
    assert_int_equal(back.width, 160);
    assert_int_equal(back.height, 120);
    assert_true(back.rgb == plain.rgb);
    double v = variance(back);
    print_message("  plain render variance %.1f\n", v);
    assert_true(v > 200);
    // the corners are background (white), the centre of the hole too, the tube is not
    assert_int_equal(back.rgb[0], 255);
    int grey = 0;
    for (int x = 0; x < 160; ++x) grey += back.rgb[3 * (60 * 160 + x)] < 240;
    assert_true(grey > 30);

    // an empty scene is blank: the variance test can fail
    RenderMesh empty;
    Image blank;
    assert_true(renderImage(dev, empty, {}, cam, fr, nullptr, &blank, &e));
    assert_true(variance(blank) < 1);

    // markers, per-vertex colours with a legend, and a checkerboard all change it
    std::vector<Marker> mk = {{{1.4, 0, 0.0}, 0.15, {0.9f, 0.1f, 0.1f}}};
    Image marked;
    assert_true(renderImage(dev, rm, mk, cam, fr, nullptr, &marked, &e));
    assert_true(difference(marked, plain) > 0.05);
    std::vector<float> col(3 * (size_t)t.numVertices());
    for (int i = 0; i < t.numVertices(); ++i) colormap(0.5 + 0.5 * t.P[3 * i] / 1.4, &col[3 * i]);
    rm.color = col.data();
    Legend lg;
    lg.vmax = 1e-3;
    lg.title = "TEST";
    Image colored;
    assert_true(renderImage(dev, rm, {}, cam, fr, &lg, &colored, &e));
    assert_int_equal(colored.width, 160);
    assert_true(difference(colored, plain) > 5);
    rm.color = nullptr;
    std::vector<double> base;
    osdm_error oe;
    assert_int_equal(holomorphicCornerUV(T.m, 8, &base, &oe), OSDM_OK);
    std::vector<double> cuv = tessellationCornerUV(t, base);
    rm.cornerUV = cuv.data();
    Image checker;
    assert_true(renderImage(dev, rm, {}, cam, fr, nullptr, &checker, &e));
    assert_true(variance(checker) > variance(plain));
    unlink(path.c_str());
}

void test_render_entry_point(void **)
{
    Torus T;
    assert_non_null(T.m);
    for (int surface : {(int)OSDM_RENDER_LOOP, (int)OSDM_RENDER_CONTROL}) {
        osdm_render_options o;
        osdm_render_options_default(&o);
        o.surface = surface;
        o.width = 96;
        o.height = 64;
        o.rate = 2;
        o.azimuth = 40;
        o.elevation = 35;
        o.progress = 0;
        std::string path = tmpPath(surface == OSDM_RENDER_LOOP ? "render_loop" : "render_control");
        osdm_error err;
        assert_int_equal(osdm_render_mesh(T.m, &o, path.c_str(), &err), OSDM_OK);
        Image img;
        std::string e;
        assert_true(readPNG(path, &img, &e));
        assert_int_equal(img.width, 96);
        assert_int_equal(img.height, 64);
        assert_true(variance(img) > 200);
        unlink(path.c_str());
    }
    osdm_render_options o;
    osdm_render_options_default(&o);
    o.width = 2;
    osdm_error err;
    assert_int_equal(osdm_render_mesh(T.m, &o, "/nonexistent/x.png", &err), OSDM_ERR_INVALID_ARGUMENT);
    osdm_render_options_default(&o);
    o.surface = OSDM_RENDER_CONTROL;
    o.width = 32;
    o.height = 32;
    o.progress = 0;
    assert_int_equal(osdm_render_mesh(T.m, &o, "/nonexistent-dir/x.png", &err), OSDM_ERR_IO);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_render_png),
        cmocka_unit_test(test_render_entry_point),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
