// surface.cpp: the piecewise-linear control surface, thread counts, curvatures.
#include "surface.h"

#include <cmath>
#include <limits>

namespace osdm_cmp {

int resolveThreads(int threads)
{
    if (threads > 0) return threads;
    unsigned h = std::thread::hardware_concurrency();
    return h ? (int)h : 1;
}

int ControlSurface::evaluate(int n, const int *faces, const double *uv, const EvalOut &out, int) const
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    int bad = 0;
    for (int i = 0; i < n; ++i) {
        int f = faces[i];
        bool ok = f >= 0 && f < topo_.nf;
        const double *c0 = ok ? topo_.P + 3 * topo_.tri[3 * f] : nullptr;
        const double *c1 = ok ? topo_.P + 3 * topo_.tri[3 * f + 1] : nullptr;
        const double *c2 = ok ? topo_.P + 3 * topo_.tri[3 * f + 2] : nullptr;
        double u = uv[2 * i], v = uv[2 * i + 1];
        bad += !ok;
        for (int c = 0; c < 3; ++c) {
            double du = ok ? c1[c] - c0[c] : nan, dv = ok ? c2[c] - c0[c] : nan;
            if (out.P) out.P[3 * i + c] = ok ? (1 - u - v) * c0[c] + u * c1[c] + v * c2[c] : nan; // exact at corners
            if (out.Du) out.Du[3 * i + c] = du;
            if (out.Dv) out.Dv[3 * i + c] = dv;
            if (out.Duu) out.Duu[3 * i + c] = ok ? 0 : nan;
            if (out.Duv) out.Duv[3 * i + c] = ok ? 0 : nan;
            if (out.Dvv) out.Dvv[3 * i + c] = ok ? 0 : nan;
        }
    }
    return bad;
}

bool curvatures(const double Du[3], const double Dv[3], const double Duu[3], const double Duv[3],
                const double Dvv[3], double n[3], double *H, double *K)
{
    double c[3] = {Du[1] * Dv[2] - Du[2] * Dv[1], Du[2] * Dv[0] - Du[0] * Dv[2], Du[0] * Dv[1] - Du[1] * Dv[0]};
    double len = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    double E = Du[0] * Du[0] + Du[1] * Du[1] + Du[2] * Du[2];
    double F = Du[0] * Dv[0] + Du[1] * Dv[1] + Du[2] * Dv[2];
    double G = Dv[0] * Dv[0] + Dv[1] * Dv[1] + Dv[2] * Dv[2];
    double det = E * G - F * F;
    if (!(len > 0) || !(det > 1e-300) || !std::isfinite(len)) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        n[0] = n[1] = n[2] = nan;
        if (H) *H = nan;
        if (K) *K = nan;
        return false;
    }
    for (int k = 0; k < 3; ++k) n[k] = c[k] / len;
    double L = Duu[0] * n[0] + Duu[1] * n[1] + Duu[2] * n[2];
    double M = Duv[0] * n[0] + Duv[1] * n[1] + Duv[2] * n[2];
    double N = Dvv[0] * n[0] + Dvv[1] * n[1] + Dvv[2] * n[2];
    if (H) *H = (E * N - 2 * F * M + G * L) / (2 * det);
    if (K) *K = (L * N - M * M) / det;
    return true;
}

} // namespace osdm_cmp
