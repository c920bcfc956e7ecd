// splineSurface.cpp: osdm_spline behind the Surface interface (or a clean
// "not in this build" when core does not define it yet).
#include "splineSurface.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace osdm_cmp {

#ifdef OSDM_COMPARE_HAVE_SPLINE

bool splineAvailable() { return true; }

osdm_spline_options splineOptions(int degree, int atlas, int threads, int control)
{
    osdm_spline_options o;
    osdm_spline_options_default(&o);
    o.degree = degree;
    o.atlas = (osdm_atlas_kind)atlas;
    o.threads = threads;
    o.control_points = (osdm_control_kind)control;
    return o;
}

std::unique_ptr<SplineSurface> SplineSurface::create(const MeshTopo &topo, const osdm_spline_options &opt,
                                                     osdm_error *err)
{
    std::unique_ptr<SplineSurface> s(new SplineSurface);
    auto t0 = std::chrono::steady_clock::now();
    osdm_error e = {OSDM_OK, ""};
    osdm_status st = osdm_spline_create(topo.mesh, &opt, &s->spline_, &e);
    if (st != OSDM_OK || !s->spline_) {
        if (err) {
            *err = e;
            if (std::strncmp(e.message, "spline", 6) != 0) { // say whose message it is
                char m[OSDM_ERROR_MESSAGE_SIZE];
                snprintf(m, sizeof m, "spline: %s", e.message);
                std::memcpy(err->message, m, sizeof m);
            }
            if (st == OSDM_OK) {
                err->status = OSDM_ERR_NUMERICAL;
                snprintf(err->message, sizeof err->message, "spline: osdm_spline_create gave no spline");
            }
        }
        s->spline_ = nullptr;
        return nullptr;
    }
    const int nv = osdm_mesh_num_vertices(topo.mesh);
    s->control_.assign(3 * (size_t)osdm_spline_num_control_points(s->spline_), 0.0);
    std::vector<double> base(topo.P, topo.P + 3 * (size_t)nv);
    st = osdm_spline_control_values(s->spline_, base.data(), 3, s->control_.data(), &e);
    auto t1 = std::chrono::steady_clock::now();
    if (st != OSDM_OK) {
        if (err) *err = e;
        return nullptr;
    }
    s->seconds_ = std::chrono::duration<double>(t1 - t0).count();
    s->nf_ = topo.nf;
    s->evaluable_.resize(topo.nf);
    for (int f = 0; f < topo.nf; ++f) s->evaluable_[f] = osdm_spline_face_evaluable(s->spline_, f) != 0;
    int ns = osdm_spline_num_singular_points(s->spline_);
    for (int i = 0; i < ns; ++i) s->singular_.push_back(osdm_spline_singular_point_at(s->spline_, i));
    return s;
}

SplineSurface::~SplineSurface()
{
    if (spline_) osdm_spline_destroy(spline_);
}

int SplineSurface::evaluate(int n, const int *faces, const double *uv, const EvalOut &out, int threads) const
{
    osdm_eval_output o = {out.P, out.Du, out.Dv, out.Duu, out.Duv, out.Dvv};
    osdm_error e = {OSDM_OK, ""};
    osdm_status st = osdm_spline_evaluate(spline_, n, faces, uv, control_.data(), 3, &o, threads, &e);
    if (st == OSDM_OK) return 0;
    // Count the points that came back NaN (non-evaluable faces); anything else fails all.
    int bad = 0;
    const double *probe = out.P ? out.P : out.Du ? out.Du : out.Dv;
    for (int i = 0; i < n; ++i) {
        bool nan = st != OSDM_ERR_NOT_EVALUABLE || !probe || !std::isfinite(probe[3 * i]);
        if (!nan) continue;
        ++bad;
        if (st != OSDM_ERR_NOT_EVALUABLE) {
            const double q = std::numeric_limits<double>::quiet_NaN();
            double *a[6] = {out.P, out.Du, out.Dv, out.Duu, out.Duv, out.Dvv};
            for (double *p : a)
                if (p) p[3 * i] = p[3 * i + 1] = p[3 * i + 2] = q;
        }
    }
    return bad;
}

int SplineSurface::degree() const { return osdm_spline_degree(spline_); }
int SplineSurface::numControlPoints() const { return osdm_spline_num_control_points(spline_); }

#else // core has no spline yet

bool splineAvailable() { return false; }

osdm_spline_options splineOptions(int degree, int atlas, int threads, int)
{
    osdm_spline_options o = {};
    o.degree = degree;
    o.atlas = (osdm_atlas_kind)atlas;
    o.threads = threads;
    return o;
}

std::unique_ptr<SplineSurface> SplineSurface::create(const MeshTopo &, const osdm_spline_options &, osdm_error *err)
{
    if (err) {
        err->status = OSDM_ERR_UNSUPPORTED;
        snprintf(err->message, sizeof err->message,
                 "spline: not in this build (core defines no osdm_spline_create yet)");
    }
    return nullptr;
}

SplineSurface::~SplineSurface() = default;

int SplineSurface::evaluate(int n, const int *, const double *, const EvalOut &out, int) const
{
    const double q = std::numeric_limits<double>::quiet_NaN();
    double *a[6] = {out.P, out.Du, out.Dv, out.Duu, out.Duv, out.Dvv};
    for (double *p : a)
        if (p)
            for (int i = 0; i < 3 * n; ++i) p[i] = q;
    return n;
}

int SplineSurface::degree() const { return 0; }
int SplineSurface::numControlPoints() const { return 0; }

#endif

int SplineSurface::numEvaluableFaces() const
{
    int n = 0;
    for (char c : evaluable_) n += c;
    return n;
}

} // namespace osdm_cmp
