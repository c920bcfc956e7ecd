// pipeline.h: the state of one comparison run (surfaces, tessellations, measured
// figures) shared by the steps in compare.cpp, the report assembly in
// compareReport.cpp and the picture helper in renderCommand.cpp.
#ifndef OSDM_COMPARE_PIPELINE_H
#define OSDM_COMPARE_PIPELINE_H

#include <memory>
#include <string>
#include <vector>

#include "atlasPair.h"
#include "bench.h"
#include "compare.h"
#include "distance.h"
#include "loopSurface.h"
#include "progress.h"
#include "render.h"
#include "result.h"
#include "smoothness.h"
#include "splineSurface.h"
#include "svgPlot.h"

namespace osdm_cmp {

struct Pipeline {
    explicit Pipeline(const osdm_mesh *m) : topo(m), control(topo) {}
    osdm_compare_options opt{};
    MeshTopo topo;
    ControlSurface control;
    std::unique_ptr<LoopSurface> loop;
    std::unique_ptr<SplineSurface> spline;
    EmbreeDevice device;

    std::vector<char> mask; // faces the spline evaluates (all when there is no spline)
    std::vector<char> rayFaces; // faces not touching a left-out face (rays from them are meaningful)
    bool masked = false;
    std::vector<char> loopNonC2, splineNonC2;

    Tessellation tLoop, tLoopMasked, tSpline, tControl, tControlMasked;
    bool haveDistances = false;
    TwoSided splineLoop, splineControl, loopControl;
    std::vector<double> vertexDistance; // per vertex of the coloured tessellation (spline, or Loop)
    double rayFar = 0;

    bool haveSmoothness = false;
    Smoothness smLoop, smSpline;
    CurvaturePath pathLoop, pathSpline;         // through the most irregular extraordinary vertex
    CurvaturePath pathLoopSing, pathSplineSing; // through the first singular point

    bool haveBench = false;
    BenchResult bench; // surfaces {loop, spline}

    std::unique_ptr<AtlasPair> pair; // opt.atlas_pair: the spline on both atlases
};

// Writes one picture of a tessellation (shared by the report and `osdm render`);
// views = 2 puts the view from the opposite side (azimuth + 180) to its right.
bool renderTessellation(const EmbreeDevice &dev, const Tessellation &t, bool smooth, const float *colors,
                        const double *cornerUV, const std::vector<Marker> &markers, const Camera &cam,
                        const Framing &frame, const Legend *legend, const std::string &path, std::string *err,
                        int views = 1);

// Marker positions: the surface evaluated at the vertex (corner of one of its
// faces), the control vertex where that fails.
std::vector<Marker> vertexMarkers(const Surface &s, const MeshTopo &topo, const std::vector<int> &verts,
                                  double radius, const float rgb[3]);

// Writes the report into p.opt.report_dir; problems go to *warnings.
bool writeComparisonReport(Pipeline &p, const osdm_compare_result &r, std::string *warnings);
// |H| along a curvature path as a plot series (the main report's and the atlas pair's plots).
Series pathSeries(const CurvaturePath &p, const std::string &name, const std::string &color);

} // namespace osdm_cmp

#endif
