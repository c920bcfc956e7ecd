// test_cmp_report.cpp: osdm_compare_run end to end on a small genus-2 mesh with a
// report: DIR/index.html references only files the run wrote into DIR (every
// src= / href= value is a bare file name that exists there, nothing external, no
// url()), its images decode as PNGs of the requested size, the JSON carries every
// key of DESIGN.md section 6, and the Loop figures are sane (extraordinary vertex
// count, distances to the control mesh small but positive). The run also compares
// the holomorphic and the cone atlas (atlas_pair = 1): its section and renders are on
// the page, its keys in the JSON. Also the attribute parser itself, and option
// validation.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "compare.h"
#include "image.h"
#include "meshTopo.h"
#include "report.h"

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

void test_reference_parser(void **)
{
    std::vector<std::string> r = htmlReferences(
        "<img src=\"a.png\"><a HREF='b.html'>x</a><use xlink:href=\"#c\"/><img data-src=\"no.png\">"
        "<img src = d.png alt=x><p>src is a word</p>");
    assert_int_equal((int)r.size(), 4);
    assert_string_equal(r[0].c_str(), "a.png");
    assert_string_equal(r[1].c_str(), "b.html");
    assert_string_equal(r[2].c_str(), "#c");
    assert_string_equal(r[3].c_str(), "d.png");
}

void test_report(void **)
{
    test_mesh t = tm_torus_chain(2, 12, 6);
    osdm_error err;
    osdm_mesh *m = tm_build(&t, &err);
    assert_non_null(m);
    std::string dir = std::string(OSDM_BINARY_DIR) + "/tests/cmp_report_" + std::to_string(getpid());
    std::filesystem::remove_all(dir);

    osdm_compare_options o;
    osdm_compare_options_default(&o);
    o.rate = 3;
    o.samples = 4000;
    o.bench_points = 4000;
    o.bench_repeats = 1;
    o.edge_points = 2;
    o.isolation = 2;
    o.render_width = 120;
    o.render_height = 90;
    o.report_dir = dir.c_str();
    o.mesh_name = "chain";
    o.progress = 0;
    o.atlas_pair = 1;
    osdm_compare_result *r = nullptr;
    osdm_status st = osdm_compare_run(m, &o, &r, &err);
    if (st) print_error("compare: %s\n", err.message);
    assert_int_equal(st, OSDM_OK);
    assert_non_null(r);
    osdm_error se;
    if (osdm_compare_result_spline_error(r, &se) != OSDM_OK) print_message("  (spline unavailable: %s)\n", se.message);

    // JSON: every DESIGN section 6 key
    std::string json = osdm_compare_result_json(r);
    static const char *keys[] = {"hausdorff_spline_loop", "rms_spline_loop", "hausdorff_spline_control",
                                 "hausdorff_loop_control", "normal_jump_max_spline", "normal_jump_max_loop",
                                 "non_c2_points_spline", "non_c2_points_loop", "construction_seconds_spline",
                                 "construction_seconds_loop", "eval_points_per_second_spline",
                                 "eval_points_per_second_loop", "eval_speed_ratio"};
    for (const char *k : keys) assert_true(json.find(std::string("\"") + k + "\": ") != std::string::npos);
    assert_true(json[0] == '{' && json.find("nan") == std::string::npos && json.find("inf") == std::string::npos);
    MeshTopo topo(m);
    assert_true(topo.numLoopExtraordinary() > 0);
    assert_true(osdm_compare_result_value(r, "non_c2_points_loop") == topo.numLoopExtraordinary());
    double hl = osdm_compare_result_value(r, "hausdorff_loop_control");
    assert_true(hl > 1e-4 && hl < 0.1);
    assert_true(osdm_compare_result_value(r, "construction_seconds_loop") > 0);
    assert_true(osdm_compare_result_value(r, "eval_points_per_second_loop") > 1e4);
    assert_true(osdm_compare_result_value(r, "normal_jump_max_loop") < 1e-6); // Loop is G1 across base edges
    assert_true(std::isnan(osdm_compare_result_value(r, "no_such_key")));
    // the atlas pair: both splines on this genus-2 mesh, a distance between them
    assert_true(json.find("\"atlas_pair_status\": ") != std::string::npos);
    osdm_error pe;
    const bool pair = osdm_compare_result_atlas_pair_error(r, &pe) == OSDM_OK;
    if (!pair) print_message("  (atlas pair unavailable: %s)\n", pe.message);
    if (osdm_compare_spline_available()) {
        assert_true(pair);
        assert_true(osdm_compare_result_value(r, "atlas_pair_singular_points_cone") == 1);
        double nz = osdm_compare_result_value(r, "atlas_pair_singular_points_holomorphic");
        assert_true(nz == 1 || nz == 2); // zeros of total order 2: one double or two simple ones
        double hp = osdm_compare_result_value(r, "atlas_pair_hausdorff");
        assert_true(hp > 0 && hp < 0.1);
    }

    // the page references only files of its own directory, all of which exist
    std::ifstream f(dir + "/index.html");
    assert_true(f.good());
    std::stringstream ss;
    ss << f.rdbuf();
    std::string html = ss.str();
    assert_true(html.find("<table>") != std::string::npos && html.find("<svg") != std::string::npos);
    assert_true(html.find("url(") == std::string::npos && html.find("<script") == std::string::npos &&
                html.find("<link") == std::string::npos && html.find("@import") == std::string::npos);
    std::vector<std::string> refs = htmlReferences(html);
    int images = 0;
    for (const std::string &ref : refs) {
        print_message("  reference: %s\n", ref.c_str());
        assert_true(!ref.empty());
        assert_true(ref.find(':') == std::string::npos); // no scheme (http:, file:, data:)
        assert_true(ref.find('/') == std::string::npos && ref.find("..") == std::string::npos);
        assert_true(std::filesystem::is_regular_file(dir + "/" + ref));
        if (ref.size() > 4 && ref.compare(ref.size() - 4, 4, ".png") == 0) {
            Image img;
            std::string e;
            assert_true(readPNG(dir + "/" + ref, &img, &e));
            assert_true(img.height == 90 && (img.width == 120 || img.width == 240));
            ++images;
        }
    }
    assert_true(images >= 4); // Loop, control, distance map, points (+ spline, checker)
    if (pair) {
        assert_true(html.find("Holomorphic atlas vs cone atlas") != std::string::npos);
        for (const char *png : {"atlas_holomorphic.png", "atlas_cone.png", "atlas_distance.png"})
            assert_true(std::filesystem::is_regular_file(dir + "/" + png));
    }
    // every file in DIR is one the page uses
    for (const auto &ent : std::filesystem::directory_iterator(dir)) {
        std::string name = ent.path().filename().string();
        if (name == "index.html") continue;
        bool used = false;
        for (const std::string &ref : refs) used |= ref == name;
        assert_true(used);
    }
    osdm_compare_result_destroy(r);
    std::filesystem::remove_all(dir);
    osdm_mesh_destroy(m);
    tm_free(&t);
}

void test_options(void **)
{
    test_mesh t = tm_torus(12, 6, 1.0, 0.4);
    osdm_error err;
    osdm_mesh *m = tm_build(&t, &err);
    osdm_compare_options o;
    osdm_compare_options_default(&o);
    osdm_compare_result *r = nullptr;
    o.rate = 0;
    assert_int_equal(osdm_compare_run(m, &o, &r, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_null(r);
    osdm_compare_options_default(&o);
    o.degree = 5;
    assert_int_equal(osdm_compare_run(m, &o, &r, &err), OSDM_ERR_INVALID_ARGUMENT);
    osdm_compare_options_default(&o);
    o.atlas_pair = 2;
    assert_int_equal(osdm_compare_run(m, &o, &r, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_int_equal(osdm_compare_run(nullptr, &o, &r, &err), OSDM_ERR_INVALID_ARGUMENT);
    // timing only (what `osdm bench` runs): distances and jumps are null
    osdm_compare_options_default(&o);
    o.distances = 0;
    o.smoothness = 0;
    o.bench_points = 2000;
    o.bench_repeats = 1;
    o.progress = 0;
    assert_int_equal(osdm_compare_run(m, &o, &r, &err), OSDM_OK);
    assert_true(std::isnan(osdm_compare_result_value(r, "hausdorff_loop_control")));
    assert_true(osdm_compare_result_value(r, "eval_points_per_second_loop") > 0);
    assert_true(osdm_compare_result_value(r, "non_c2_points_loop") == 0); // a regular torus
    osdm_compare_result_destroy(r);
    osdm_mesh_destroy(m);
    tm_free(&t);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_parser),
        cmocka_unit_test(test_report),
        cmocka_unit_test(test_options),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
