// atlasPairReport.cpp: the report section of `osdm compare --cone-vs-holomorphic`:
// the two splines' figures side by side, their renders with the singular points
// marked (one camera), the cone spline coloured by its distance to the holomorphic
// one, and |H| along mesh edges through each atlas's first singular point.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "atlasPair.h"
#include "pipeline.h"
#include "report.h"
#include "svgPlot.h"

namespace osdm_cmp {

namespace {

// "3 x 4 pi" style summary of the cone angles (multiples of pi).
std::string angleSummary(const std::vector<osdm_spline_singular_point> &z)
{
    std::vector<double> k;
    for (const osdm_spline_singular_point &p : z) k.push_back(p.cone_angle / std::acos(-1.0));
    std::sort(k.begin(), k.end());
    std::string s;
    for (size_t i = 0; i < k.size();) {
        size_t j = i;
        while (j < k.size() && std::fabs(k[j] - k[i]) < 1e-6) ++j;
        s += (s.empty() ? "" : ", ") + std::to_string(j - i) + " x " + figureText("%.6g", k[i]) + " pi";
        i = j;
    }
    return s.empty() ? "none" : s;
}

} // namespace

void addAtlasPairSection(Pipeline &p, const osdm_compare_result &r, const Camera &cam, const Framing &frame,
                         ReportData &rep, std::string *warnings)
{
    AtlasPair &ap = *p.pair;
    const MeshTopo &topo = p.topo;
    const std::string dir = p.opt.report_dir;
    ReportSection sec;
    sec.title = "Holomorphic atlas vs cone atlas (--cone-vs-holomorphic)";
    sec.notes.push_back("The spline on the same control mesh with two atlases: the holomorphic 1-form's (its zeros "
                        "are the singular points) and the flat cone metric's (one cone of angle 2 pi (2g - 1) per "
                        "component). Distances use the rate and sample counts above, on the faces both evaluate.");
    for (const AtlasSide &s : ap.side)
        if (!s.spline)
            sec.notes.push_back(std::string("The ") + s.name + " atlas could not be built: " + s.error.message +
                                ". Its column and the distances are n/a.");
    if (ap.haveDistances)
        sec.notes.push_back("Hausdorff distance holomorphic <-> cone: " + r.text("atlas_pair_hausdorff") +
                            " of the diagonal, RMS " + r.text("atlas_pair_rms") + ".");
    sec.notes.push_back("|H| near singular points: fixed samples in the faces around them; the 95th percentile is "
                        "over random points in every face (H x diagonal).");

    sec.tableColumns = {"figure", "holomorphic atlas", "cone atlas"};
    auto row = [&](const std::string &label, const std::string &k) {
        sec.table.push_back({label, r.text(k + "_holomorphic"), r.text(k + "_cone")});
    };
    {
        std::vector<std::string> st = {"built"};
        for (const AtlasSide &s : ap.side) st.push_back(s.spline ? "yes" : std::string("no: ") + s.error.message);
        sec.table.push_back(st);
        std::vector<std::string> an = {"cone angles at the singular points"};
        for (const AtlasSide &s : ap.side) an.push_back(s.spline ? angleSummary(s.spline->singularPoints()) : "n/a");
        sec.table.push_back(an);
    }
    row("singular points", "atlas_pair_singular_points");
    row("singular area fraction", "atlas_pair_singular_area_fraction");
    row("max |H| near singular points", "atlas_pair_abs_mean_curvature_max_near_singular");
    row("mean |H| near singular points", "atlas_pair_abs_mean_curvature_mean_near_singular");
    row("95th percentile of |H| at random face points", "atlas_pair_abs_mean_curvature_p95_sampled");
    row("max |H| near singular points / 95th percentile", "atlas_pair_near_singular_max_over_p95");
    row("mean |H| near singular points / 95th percentile", "atlas_pair_near_singular_mean_over_p95");
    row("max normal jump across edges (rad)", "atlas_pair_normal_jump_max");
    row("max normal jump near singular points (rad)", "atlas_pair_normal_jump_max_near_singular");
    row("construction (s)", "atlas_pair_construction_seconds");
    row("evaluable faces", "atlas_pair_evaluable_faces");
    sec.table.push_back({"distance to the other surface, max / diag", r.text("atlas_pair_holomorphic_to_cone_max"),
                         r.text("atlas_pair_cone_to_holomorphic_max")});
    sec.table.push_back({"distance to the other surface, RMS / diag", r.text("atlas_pair_holomorphic_to_cone_rms"),
                         r.text("atlas_pair_cone_to_holomorphic_rms")});
    sec.table.push_back({"distance to the other surface, 99th percentile / diag",
                         r.text("atlas_pair_holomorphic_to_cone_p99"), r.text("atlas_pair_cone_to_holomorphic_p99")});

    // Renders: the two surfaces with one camera, singular points in red, then the distance map.
    const float red[3] = {0.9f, 0.1f, 0.1f};
    auto render = [&](const std::string &file, const std::string &caption, const Tessellation &t, const float *colors,
                      const std::vector<Marker> &mk, const Legend *lg) {
        std::string e;
        if (t.numTriangles() == 0) return;
        if (renderTessellation(p.device, t, true, colors, nullptr, mk, cam, frame, lg, dir + "/" + file, &e))
            sec.images.push_back({file, caption});
        else
            *warnings += "report: " + e + "\n";
    };
    for (AtlasSide &s : ap.side) {
        if (!s.spline) continue;
        if (s.t.numTriangles() == 0) s.t = tessellate(*s.spline, topo, p.opt.rate, nullptr, p.opt.threads);
        std::vector<int> sing;
        for (const osdm_spline_singular_point &z : s.spline->singularPoints()) sing.push_back(z.vertex);
        render(std::string("atlas_") + s.name + ".png",
               std::string("Spline on the ") + s.name + " atlas; its " + std::to_string(sing.size()) +
                   " singular point" + (sing.size() == 1 ? "" : "s") + " in red (" +
                   angleSummary(s.spline->singularPoints()) + ")",
               s.t, nullptr, vertexMarkers(*s.spline, topo, sing, 0.016 * topo.diag, red), nullptr);
    }
    const Tessellation &tc = ap.side[1].t;
    if (ap.haveDistances && (int)ap.vertexDistance.size() == tc.numVertices()) {
        std::vector<double> sorted(ap.vertexDistance);
        std::sort(sorted.begin(), sorted.end());
        double top = sorted.empty() ? 0 : sorted[(size_t)(0.995 * (sorted.size() - 1))];
        if (!(top > 0)) top = sorted.empty() ? 0 : sorted.back();
        std::vector<float> col(3 * ap.vertexDistance.size());
        for (size_t i = 0; i < ap.vertexDistance.size(); ++i)
            colormap(top > 0 ? ap.vertexDistance[i] / top : 0, &col[3 * i]);
        Legend lg;
        lg.vmin = 0;
        lg.vmax = top / topo.diag;
        lg.title = "DISTANCE TO HOLOMORPHIC / DIAG";
        render("atlas_distance.png",
               "Distance from the cone-atlas spline to the holomorphic-atlas one (closest point, / diagonal; colour "
               "scale up to the 99.5th percentile, " + figureText("%.3g", top / topo.diag) + ")",
               tc, col.data(), {}, &lg);
    }

    // Plots: |H| through each atlas's first singular point, on both surfaces.
    for (const AtlasSide &s : ap.side) {
        if (s.pathOwn.vertex < 0) continue;
        const bool cone = s.atlas == OSDM_ATLAS_CONE;
        std::vector<Series> ss = {pathSeries(s.pathOwn, std::string(s.name) + " atlas", cone ? "#d62728" : "#1f77b4")};
        if (!s.pathOther.s.empty())
            ss.push_back(pathSeries(s.pathOther, std::string(cone ? "holomorphic" : "cone") + " atlas",
                                    cone ? "#1f77b4" : "#d62728"));
        sec.plots.push_back({svgLines(ss, "Mean curvature through the " + std::string(s.name) +
                                              " atlas's singular point at vertex " + std::to_string(s.pathOwn.vertex),
                                      "path parameter (0 at the vertex)", "H x diagonal"),
                             "Along the mesh edges " + std::to_string(s.pathOwn.a) + " - " +
                                 std::to_string(s.pathOwn.vertex) + " - " + std::to_string(s.pathOwn.b)});
    }
    rep.sections.push_back(sec);
}

} // namespace osdm_cmp
