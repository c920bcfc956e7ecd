// compareReport.cpp: the report of one comparison: renders with one camera
// (spline, Loop, control mesh, the distance between the surfaces as a colour map,
// non-C2 points marked, the chart checkerboard), the SVG plots (distance
// histogram, curvature along a path through an extraordinary vertex, throughput)
// and the figures table.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "charts.h"
#include "pipeline.h"
#include "report.h"
#include "svgPlot.h"

namespace osdm_cmp {

namespace {

std::vector<double> scaled(const std::vector<double> &v, double s)
{
    std::vector<double> o(v);
    for (double &x : o) x *= s;
    return o;
}

} // namespace

Series pathSeries(const CurvaturePath &p, const std::string &name, const std::string &color)
{
    Series s;
    s.name = name;
    s.x = p.s;
    s.y = p.H;
    s.color = color;
    return s;
}

bool writeComparisonReport(Pipeline &p, const osdm_compare_result &r, std::string *warnings)
{
    const std::string dir = p.opt.report_dir;
    std::string err;
    if (!makeDirectories(dir, &err)) {
        *warnings = err;
        return false;
    }
    const bool S = p.spline != nullptr;
    const MeshTopo &topo = p.topo;
    ReportData rep;
    std::string name = p.opt.mesh_name ? p.opt.mesh_name : "mesh";
    rep.title = "Manifold spline vs OpenSubdiv Loop: " + name;
    osdm_component_info tot = osdm_mesh_totals(topo.mesh);
    rep.header = {{"vertices", r.text("vertices")},
                  {"faces", r.text("faces")},
                  {"genus", std::to_string(tot.genus)},
                  {"extraordinary vertices (Loop)", r.text("extraordinary_vertices")},
                  {"Loop isolation", r.text("loop_isolation")},
                  {"tessellation rate", r.text("rate")},
                  {"samples per direction", r.text("samples")},
                  {"threads", r.text("threads")}};
    if (!S) rep.notes.push_back(std::string("The spline could not be measured: ") + r.splineError.message +
                                ". Its columns are n/a; the Loop and control-mesh figures stand alone.");
    else if (p.masked)
        rep.notes.push_back("The spline evaluates " + std::to_string(p.spline->numEvaluableFaces()) + " of " +
                            std::to_string(topo.nf) +
                            " faces (singular regions not filled); spline <-> Loop distances and throughput use "
                            "those faces only.");
    double ratio = r.value("eval_speed_ratio");
    if (std::isfinite(ratio))
        rep.notes.push_back(ratio >= 1 ? "Spline evaluation is " + figureText("%.2f", ratio) +
                                             "x as fast as OpenSubdiv's Loop evaluation (one thread, same points)."
                                       : "Spline evaluation is slower than OpenSubdiv's Loop evaluation: ratio " +
                                             figureText("%.2f", ratio) + " (one thread, same points).");
    rep.notes.push_back("Distances are divided by the control mesh's bounding-box diagonal (" +
                        figureText("%.4g", topo.diag) +
                        "); closest points by Embree point queries with exact point-triangle distances, rays along "
                        "the sampled normals both ways up to " + figureText("%.3g", r.value("ray_far")) + " diag.");
    rep.notes.push_back("Jumps are measured at " + std::to_string(p.opt.edge_points) +
                        " points per interior edge, evaluating from both faces; curvatures are made dimensionless "
                        "with the diagonal (H diag, K diag^2).");

    rep.tableColumns = {"figure", "spline", "Loop"};
    auto row = [&](const std::string &label, const std::string &ks, const std::string &kl) {
        rep.table.push_back({label, ks.empty() ? "" : r.text(ks), kl.empty() ? "" : r.text(kl)});
    };
    row("non-C2 points", "non_c2_points_spline", "non_c2_points_loop");
    row("Hausdorff distance to the control mesh", "hausdorff_spline_control", "hausdorff_loop_control");
    row("RMS distance to the control mesh", "rms_spline_control", "rms_loop_control");
    row("ray Hausdorff distance to the control mesh", "ray_hausdorff_spline_control", "ray_hausdorff_loop_control");
    row("Hausdorff distance spline <-> Loop", "hausdorff_spline_loop", "");
    row("RMS distance spline <-> Loop", "rms_spline_loop", "");
    row("ray Hausdorff distance spline <-> Loop", "ray_hausdorff_spline_loop", "");
    row("ray RMS distance spline <-> Loop", "ray_rms_spline_loop", "");
    row("max normal jump (rad)", "normal_jump_max_spline", "normal_jump_max_loop");
    row("mean normal jump (rad)", "normal_jump_mean_spline", "normal_jump_mean_loop");
    row("max normal jump away from non-C2 points", "normal_jump_max_away_from_non_c2_spline",
        "normal_jump_max_away_from_non_c2_loop");
    row("max mean-curvature jump", "mean_curvature_jump_max_spline", "mean_curvature_jump_max_loop");
    row("max mean-curvature jump away from non-C2 points", "mean_curvature_jump_max_away_from_non_c2_spline",
        "mean_curvature_jump_max_away_from_non_c2_loop");
    row("max |H| near non-C2 points", "abs_mean_curvature_max_near_non_c2_spline",
        "abs_mean_curvature_max_near_non_c2_loop");
    row("max |H| elsewhere", "abs_mean_curvature_max_elsewhere_spline", "abs_mean_curvature_max_elsewhere_loop");
    row("|H| at random face points: max", "abs_mean_curvature_max_sampled_spline", "abs_mean_curvature_max_sampled_loop");
    row("|H| at random face points: 99th percentile", "abs_mean_curvature_p99_sampled_spline",
        "abs_mean_curvature_p99_sampled_loop");
    row("|H| at random face points: mean", "abs_mean_curvature_mean_sampled_spline",
        "abs_mean_curvature_mean_sampled_loop");
    row("construction (s)", "construction_seconds_spline", "construction_seconds_loop");
    row("evaluation P+Du+Dv, 1 thread (points/s)", "eval_points_per_second_spline", "eval_points_per_second_loop");
    row("evaluation P+Du+Dv, all threads (points/s)", "eval_points_per_second_spline_threads",
        "eval_points_per_second_loop_threads");
    row("eval speed ratio spline / Loop (1 thread, all threads)", "eval_speed_ratio", "eval_speed_ratio_threads");

    // Renders, one camera.
    Camera cam;
    cam.width = p.opt.render_width;
    cam.height = p.opt.render_height;
    Framing fr = autoFraming(topo.bmin, topo.bmax);
    auto render = [&](const std::string &file, const std::string &caption, const Tessellation &t, bool smooth,
                      const float *colors, const double *cuv, const std::vector<Marker> &mk, const Legend *lg,
                      int views = 1) {
        std::string e;
        if (t.numTriangles() == 0) return;
        if (renderTessellation(p.device, t, smooth, colors, cuv, mk, cam, fr, lg, dir + "/" + file, &e, views))
            rep.images.push_back({file, caption});
        else
            *warnings += "report: " + e + "\n";
    };
    // tessellations exist when distances were measured; otherwise make them here
    if (p.tLoop.numTriangles() == 0) p.tLoop = tessellate(*p.loop, topo, p.opt.rate, nullptr, p.opt.threads);
    if (p.tControl.numTriangles() == 0) p.tControl = tessellate(p.control, topo, 1, nullptr, p.opt.threads, true);
    if (S && p.tSpline.numTriangles() == 0) p.tSpline = tessellate(*p.spline, topo, p.opt.rate, nullptr, p.opt.threads);
    const std::vector<Marker> none;
    if (S) render("spline.png", "Manifold spline, degree " + r.text("spline_degree"), p.tSpline, true, nullptr, nullptr, none, nullptr);
    render("loop.png", "OpenSubdiv Loop limit surface (adaptive, isolation " + r.text("loop_isolation") +
                           ", Gregory end caps)", p.tLoop, true, nullptr, nullptr, none, nullptr);
    render("control.png", "Control mesh", p.tControl, false, nullptr, nullptr, none, nullptr);
    const Tessellation &colored = S ? p.tSpline : p.tLoop;
    if (p.haveDistances && (int)p.vertexDistance.size() == colored.numVertices()) {
        // colour scale up to the 99.5th percentile, so that one spike does not flatten the rest
        std::vector<double> sorted(p.vertexDistance);
        std::sort(sorted.begin(), sorted.end());
        double dmax = sorted.empty() ? 0 : sorted.back();
        double top = sorted.empty() ? 0 : sorted[(size_t)(0.995 * (sorted.size() - 1))];
        if (!(top > 0)) top = dmax;
        std::vector<float> col(3 * p.vertexDistance.size());
        for (size_t i = 0; i < p.vertexDistance.size(); ++i)
            colormap(top > 0 ? p.vertexDistance[i] / top : 0, &col[3 * i]);
        Legend lg;
        lg.vmin = 0;
        lg.vmax = top / topo.diag;
        lg.title = S ? "DISTANCE TO LOOP / DIAG" : "DISTANCE TO CONTROL / DIAG";
        std::string scale = " Colour scale up to the 99.5th percentile of the vertex distances (" +
                            figureText("%.3g", top / topo.diag) + "); the largest is " + figureText("%.3g", dmax / topo.diag) + ".";
        render("distance.png",
               (S ? "Distance from the spline to the Loop surface (closest point, / diagonal)."
                  : "Distance from the Loop surface to the control mesh (/ diagonal; no spline in this run).") + scale,
               colored, true, col.data(), nullptr, none, &lg);
    }
    {
        std::vector<int> ev, sing;
        for (int v = 0; v < topo.nv; ++v)
            if (topo.loopExtraordinary(v)) ev.push_back(v);
        const float blue[3] = {0.15f, 0.35f, 0.9f}, red[3] = {0.9f, 0.1f, 0.1f};
        std::vector<Marker> mk = vertexMarkers(*p.loop, topo, ev, 0.006 * topo.diag, blue);
        if (S) {
            for (const osdm_spline_singular_point &z : p.spline->singularPoints()) sing.push_back(z.vertex);
            std::vector<Marker> ms = vertexMarkers(*p.loop, topo, sing, 0.016 * topo.diag, red);
            mk.insert(mk.end(), ms.begin(), ms.end());
        }
        render("points.png",
               "Non-C2 points: Loop's " + std::to_string(ev.size()) + " extraordinary vertices (small, blue)" +
                   (S ? ", the spline's " + std::to_string(sing.size()) + " singular points (large, red)" : std::string()) +
                   ", on the Loop surface, front and back",
               p.tLoop, true, nullptr, nullptr, mk, nullptr, 2);
    }
    {
        std::vector<double> base;
        osdm_error e = {OSDM_OK, ""};
        if (holomorphicCornerUV(topo.mesh, 12, &base, &e) == OSDM_OK) {
            const Tessellation &t = S ? p.tSpline : p.tLoop;
            std::vector<double> cuv = tessellationCornerUV(t, base);
            render("checker.png",
                   std::string("Chart checkerboard (holomorphic 1-form, as osdm uv) on the ") + (S ? "spline" : "Loop surface"),
                   t, true, nullptr, cuv.data(), none, nullptr);
        } else {
            rep.notes.push_back(std::string("No chart checkerboard: ") + e.message);
        }
    }

    // Plots
    const double invD = 1 / topo.diag;
    if (p.haveDistances) {
        if (S)
            rep.plots.push_back({svgHistogram({scaled(p.splineLoop.ab.d, invD), scaled(p.splineLoop.ba.d, invD)},
                                              {"spline -> Loop", "Loop -> spline"}, {"#d62728", "#1f77b4"}, 40,
                                              "Distance histogram", "distance / diagonal"),
                                 "Closest-point distances of the area-uniform samples"});
        else
            rep.plots.push_back({svgHistogram({scaled(p.loopControl.ab.d, invD), scaled(p.loopControl.ba.d, invD)},
                                              {"Loop -> control", "control -> Loop"}, {"#1f77b4", "#7f7f7f"}, 40,
                                              "Distance histogram", "distance / diagonal"),
                                 "Closest-point distances (no spline in this run)"});
    }
    if (p.haveSmoothness && p.pathLoop.vertex >= 0) {
        std::vector<Series> ss = {pathSeries(p.pathLoop, "Loop", "#1f77b4")};
        if (S && !p.pathSpline.s.empty()) ss.push_back(pathSeries(p.pathSpline, "spline", "#d62728"));
        int v = p.pathLoop.vertex;
        rep.plots.push_back({svgLines(ss, "Mean curvature through vertex " + std::to_string(v) + " (valence " +
                                              std::to_string(topo.valence[v]) + ")",
                                      "path parameter (0 at the vertex)", "H x diagonal"),
                             "Along the mesh edges " + std::to_string(p.pathLoop.a) + " - " + std::to_string(v) +
                                 " - " + std::to_string(p.pathLoop.b) +
                                 (topo.loopExtraordinary(v) ? ", through the most irregular extraordinary vertex"
                                                            : " (no extraordinary vertex in this mesh)")});
    }
    if (p.haveSmoothness && p.pathLoopSing.vertex >= 0) {
        std::vector<Series> ss = {pathSeries(p.pathLoopSing, "Loop", "#1f77b4"),
                                  pathSeries(p.pathSplineSing, "spline", "#d62728")};
        rep.plots.push_back({svgLines(ss, "Mean curvature through singular point at vertex " +
                                              std::to_string(p.pathLoopSing.vertex),
                                      "path parameter (0 at the vertex)", "H x diagonal"),
                             "Along the mesh edges through the spline's first singular point"});
    }
    if (p.haveBench) {
        double f = 1e-6;
        rep.plots.push_back(
            {svgBars({"Loop, 1 thr", "spline, 1 thr", "Loop, " + std::to_string(p.bench.threads) + " thr",
                      "spline, " + std::to_string(p.bench.threads) + " thr"},
                     {p.bench.one[0].pointsPerSecond * f, S ? p.bench.one[1].pointsPerSecond * f : NAN,
                      p.bench.all[0].pointsPerSecond * f, S ? p.bench.all[1].pointsPerSecond * f : NAN},
                     {"#1f77b4", "#d62728", "#6baed6", "#fc9272"}, "Evaluation throughput, P + Du + Dv",
                     "million points / s"),
             "Median of " + std::to_string(p.bench.repeats) + " alternating repetitions over the same " +
                 std::to_string(p.bench.points) + " (face, u, v) points"});
    }
    if (p.pair) addAtlasPairSection(p, r, cam, fr, rep, warnings);
    for (const auto &it : r.items)
        rep.extra.push_back({it.key, it.isString ? it.str : r.text(it.key)});
    std::string e;
    if (!writeReport(dir, rep, &e)) {
        *warnings += e;
        return false;
    }
    return true;
}

} // namespace osdm_cmp
