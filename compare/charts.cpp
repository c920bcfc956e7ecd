// charts.cpp: holomorphic-chart texture coordinates from core, for checkerboards.
#include "charts.h"

#include <cmath>
#include <cstdio>

extern "C" {
#include "forms.h"
#include "topology.h"
}

namespace osdm_cmp {

osdm_status holomorphicCornerUV(const osdm_mesh *m, double squares, std::vector<double> *uv, osdm_error *err)
{
    const int nf = osdm_mesh_num_triangles(m);
    int eligible = 0;
    for (int c = 0; c < osdm_mesh_num_components(m); ++c) eligible += osdm_holomorphic_eligible(m, c) != 0;
    if (!eligible) {
        if (err) {
            err->status = OSDM_ERR_TOPOLOGY;
            snprintf(err->message, sizeof err->message, "no closed component of genus >= 1: no holomorphic chart");
        }
        return OSDM_ERR_TOPOLOGY;
    }
    osdm_homology hb;
    osdm_holomorphic h;
    osdm_status st = osdm_homology_compute(m, &hb, err);
    if (st) return st;
    st = osdm_holomorphic_compute(m, &hb, nullptr, &h, err);
    if (st) {
        osdm_homology_free(&hb);
        return st;
    }
    uv->assign(6 * (size_t)nf, 0.0);
    st = osdm_holomorphic_uv(m, &hb, &h, 1.0, uv->data(), err);
    osdm_holomorphic_free(&h);
    osdm_homology_free(&hb);
    if (st) return st;
    double area = 0;
    for (int t = 0; t < nf; ++t) {
        const double *a = uv->data() + 6 * t;
        area += 0.5 * std::fabs((a[2] - a[0]) * (a[5] - a[1]) - (a[4] - a[0]) * (a[3] - a[1]));
    }
    double s = area > 0 && squares > 0 ? squares / std::sqrt(area) : 1;
    for (double &x : *uv) x *= s;
    return OSDM_OK;
}

std::vector<double> tessellationCornerUV(const Tessellation &t, const std::vector<double> &base)
{
    const int nt = t.numTriangles();
    std::vector<double> out(6 * (size_t)nt);
    for (int i = 0; i < nt; ++i) {
        const double *b = &base[6 * (size_t)t.triFace[i]];
        for (int k = 0; k < 3; ++k) {
            double u = t.triUV[6 * i + 2 * k], v = t.triUV[6 * i + 2 * k + 1], w = 1 - u - v;
            out[6 * i + 2 * k] = w * b[0] + u * b[2] + v * b[4];
            out[6 * i + 2 * k + 1] = w * b[1] + u * b[3] + v * b[5];
        }
    }
    return out;
}

} // namespace osdm_cmp
