// charts.h: the chart texture of `osdm uv` for the checkerboard render: per-corner
// texture coordinates of every base triangle from integrating the holomorphic
// 1-form (core's forms.h: osdm_holomorphic_uv), scaled so the surface holds about
// squares x squares unit squares, and carried to the corners of a tessellation.
// Only closed components of genus >= 1 have such a chart.
#ifndef OSDM_COMPARE_CHARTS_H
#define OSDM_COMPARE_CHARTS_H

#include <vector>

#include "osdm/osdm_error.h"
#include "tessellate.h"

namespace osdm_cmp {

// 6 * nf texture coordinates; fails (err filled) where core cannot build the chart.
osdm_status holomorphicCornerUV(const osdm_mesh *mesh, double squares, std::vector<double> *uv, osdm_error *err);

// 6 * nt: corners of the tessellation's triangles, interpolated in their base faces.
std::vector<double> tessellationCornerUV(const Tessellation &t, const std::vector<double> &baseCornerUV);

} // namespace osdm_cmp

#endif
