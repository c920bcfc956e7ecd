// smoothness.h: how smooth a Surface is across the edges of its control mesh.
// At a few points of every interior edge (evenly spaced, plus three near each
// end, where Loop's end-cap patches are) the surface is evaluated from both
// adjacent faces at the same point ((u, v) of edge point t in each face by
// OpenSubdiv's convention); the normal jump is the angle between the two normals
// (radians) and the curvature jumps are the differences of mean curvature H and
// Gaussian curvature K (from the first and second fundamental forms), made
// dimensionless with the bounding-box diagonal D (H D, K D^2). Edges are split into
// those next to a non-C2 point (one of their faces has it as a corner: Loop's
// extraordinary vertices, the spline's singular points) and the others.
// Curvature statistics near a point use fixed barycentric samples in its faces;
// random points inside the faces show curvature concentrated away from the edges.
#ifndef OSDM_COMPARE_SMOOTHNESS_H
#define OSDM_COMPARE_SMOOTHNESS_H

#include <vector>

#include "surface.h"

namespace osdm_cmp {

struct JumpStats {
    int points = 0;
    double normalMax = 0, normalMean = 0; // radians
    double meanCurvMax = 0, meanCurvMean = 0; // |dH| D
    double gaussCurvMax = 0, gaussCurvMean = 0; // |dK| D^2
};

struct CurvatureStats {
    int points = 0;
    double absMeanMax = 0, absMeanAvg = 0, absMeanP99 = 0; // |H| D
    double absGaussMax = 0, absGaussAvg = 0;               // |K| D^2
    std::vector<double> absMean;                           // every |H| D (for the percentile)
};

struct Smoothness {
    int edges = 0, failedPoints = 0;
    int nonC2Points = 0;
    JumpStats all, nearNonC2, away;
    CurvatureStats curvNearNonC2, curvElsewhere; // around non-C2 vertices vs around the others
    CurvatureStats curvSampled;                  // random points inside the faces (4 per face, fixed seed)
};

// nonC2[v] marks the vertices where the surface is not C2; faces with mask[f] == 0
// (or not evaluable) are left out.
Smoothness measureSmoothness(const Surface &s, const MeshTopo &topo, const std::vector<char> &nonC2,
                             const std::vector<char> *mask, int pointsPerEdge, int threads);

// Neighbours of interior vertex v in counter-clockwise order (empty on the boundary).
std::vector<int> vertexRing(const MeshTopo &topo, int v);

// Curvature along the path a -> v -> b through vertex v (b opposite a in v's
// ring), `samples` points per edge; s in [-1, 1] (0 at v). H and K dimensionless,
// NaN where the surface cannot be evaluated.
struct CurvaturePath {
    int vertex = -1, a = -1, b = -1;
    std::vector<double> s, H, K;
};
CurvaturePath curvaturePath(const Surface &s, const MeshTopo &topo, int v, int samples);

} // namespace osdm_cmp

#endif
