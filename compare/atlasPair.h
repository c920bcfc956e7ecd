// atlasPair.h: the spline on both atlases of one closed mesh (`osdm compare
// --cone-vs-holomorphic`): the holomorphic atlas (the 1-form's zeros as singular
// points) and the flat cone metric (one cone of angle 2 pi (2g - 1) per component),
// measured against each other: distances both ways (the same tessellation rate,
// sample count and Embree code as spline <-> Loop), each surface's singular area
// fraction, singular points and cone angles, and |H| near the singular points
// against the surface's 95th percentile. A side that cannot be built leaves its
// keys (and the distances) null; atlas_pair_status / atlas_pair_error say why. The
// pipeline's own spline is reused for the side whose atlas it was built with.
#ifndef OSDM_COMPARE_ATLASPAIR_H
#define OSDM_COMPARE_ATLASPAIR_H

#include <memory>
#include <string>
#include <vector>

#include "distance.h"
#include "smoothness.h"
#include "splineSurface.h"
#include "tessellate.h"

struct osdm_compare_result;

namespace osdm_cmp {

struct Pipeline;
class Progress;
struct ReportData;
struct Camera;
struct Framing;

struct AtlasSide {
    const char *name = "";                  // "holomorphic" or "cone"
    int atlas = 0;                          // osdm_atlas_kind
    std::unique_ptr<SplineSurface> own;     // built here (null when the pipeline's spline is reused)
    const SplineSurface *spline = nullptr;  // the surface (own, or the pipeline's), null on failure
    osdm_error error = {OSDM_OK, ""};
    std::vector<char> nonC2;                // its singular vertices
    double singularAreaFraction = 0;        // NaN when it could not be measured
    double coneAngleError = 0, coneMetricResidual = 0; // osdm_spline_info (cone atlas)
    int coneMetricIterations = 0;
    Smoothness sm;
    bool haveSmoothness = false;
    double absMeanP95 = 0;                  // 95th percentile of |H| D at random face points
    Tessellation t;                         // on the faces both sides evaluate
    CurvaturePath pathOwn, pathOther;       // through this side's first singular point: this surface, the other
};

struct AtlasPair {
    AtlasSide side[2];                      // holomorphic, cone
    osdm_error error = {OSDM_OK, ""};       // the first failure ("cone atlas: ..."), OSDM_OK when both built
    bool haveDistances = false;
    TwoSided dist;                          // ab: holomorphic -> cone, ba: cone -> holomorphic
    std::vector<double> vertexDistance;     // per vertex of the cone side's tessellation, to the holomorphic one
    std::vector<char> mask;                 // faces both sides evaluate
    bool masked = false;
    bool ok() const { return side[0].spline && side[1].spline; }
};

// Builds the two splines (after the pipeline's own spline, which it may reuse;
// splineError: why that one failed, if it did).
void buildAtlasPair(Pipeline &p, const osdm_error &splineError, Progress &prog);
// Distances, singular areas, curvature (after the pipeline's smoothness step).
void measureAtlasPair(Pipeline &p, Progress &prog);
// The atlas_pair_ keys.
void fillAtlasPairResult(const Pipeline &p, osdm_compare_result &r);
// The report's section: table, renders side by side, curvature plots; problems to *warnings.
void addAtlasPairSection(Pipeline &p, const osdm_compare_result &r, const Camera &cam, const Framing &frame,
                         ReportData &rep, std::string *warnings);

} // namespace osdm_cmp

#endif
