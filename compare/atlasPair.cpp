// atlasPair.cpp: the two splines of `osdm compare --cone-vs-holomorphic` (the
// holomorphic and the cone-metric atlas on the same mesh), their distances, singular
// areas and curvature near the singular points, and the atlas_pair_ result keys.
#include "atlasPair.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "pipeline.h"

namespace osdm_cmp {

namespace {

void setError(osdm_error &e, osdm_status s, const std::string &msg)
{
    e.status = s;
    snprintf(e.message, sizeof e.message, "%s", msg.c_str());
}

// The atlas the pipeline's spline was built with (-1: none, or a mix).
int mainAtlas(const Pipeline &p)
{
    if (p.opt.atlas == OSDM_ATLAS_HOLOMORPHIC || p.opt.atlas == OSDM_ATLAS_CONE) return p.opt.atlas;
#ifdef OSDM_COMPARE_HAVE_SPLINE
    if (!p.spline) return -1;
    osdm_spline_info info;
    osdm_spline_get_info(p.spline->spline(), &info);
    if (info.holomorphic_components > 0 && info.cone_components == 0 && info.uncovered_components == 0)
        return OSDM_ATLAS_HOLOMORPHIC;
    if (info.cone_components > 0 && info.holomorphic_components == 0 && info.uncovered_components == 0)
        return OSDM_ATLAS_CONE;
#endif
    return -1;
}

// Figures of a built side that come from the library itself.
void sideFacts(const MeshTopo &topo, AtlasSide &s)
{
    s.nonC2.assign(topo.nv, 0);
    for (const osdm_spline_singular_point &z : s.spline->singularPoints())
        if (z.vertex >= 0 && z.vertex < topo.nv) s.nonC2[z.vertex] = 1;
    s.singularAreaFraction = NAN;
#ifdef OSDM_COMPARE_HAVE_SPLINE
    double f = NAN;
    osdm_error e = {OSDM_OK, ""};
    if (osdm_spline_singular_area_fraction(s.spline->spline(), &f, &e) == OSDM_OK) s.singularAreaFraction = f;
    osdm_spline_info info;
    osdm_spline_get_info(s.spline->spline(), &info);
    s.coneAngleError = info.cone_angle_error;
    s.coneMetricResidual = info.cone_metric_residual;
    s.coneMetricIterations = info.cone_metric_iterations;
#endif
}

double percentile(std::vector<double> v, double q)
{
    if (v.empty()) return NAN;
    size_t k = (size_t)(q * (double)(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + (long)k, v.end());
    return v[k];
}

std::string listAngles(const std::vector<osdm_spline_singular_point> &z)
{
    std::string s;
    for (const osdm_spline_singular_point &p : z) {
        char b[40];
        snprintf(b, sizeof b, "%.17g", p.cone_angle);
        s += (s.empty() ? "" : " ") + std::string(b);
    }
    return s;
}

std::string listVertices(const std::vector<osdm_spline_singular_point> &z)
{
    std::string s;
    for (const osdm_spline_singular_point &p : z) s += (s.empty() ? "" : " ") + std::to_string(p.vertex);
    return s;
}

} // namespace

void buildAtlasPair(Pipeline &p, const osdm_error &splineError, Progress &prog)
{
    p.pair.reset(new AtlasPair);
    AtlasPair &ap = *p.pair;
    ap.side[0].name = "holomorphic";
    ap.side[0].atlas = OSDM_ATLAS_HOLOMORPHIC;
    ap.side[1].name = "cone";
    ap.side[1].atlas = OSDM_ATLAS_CONE;
    osdm_component_info tot = osdm_mesh_totals(p.topo.mesh);
    if (tot.boundary_loops > 0 || tot.genus < 1) {
        char m[160];
        snprintf(m, sizeof m,
                 "atlas pair: needs a closed mesh of genus >= 1 (this one: genus %d, %d boundary loop%s)", tot.genus,
                 tot.boundary_loops, tot.boundary_loops == 1 ? "" : "s");
        setError(ap.error, OSDM_ERR_TOPOLOGY, m);
        for (AtlasSide &s : ap.side) s.error = ap.error;
        return;
    }
    const int reuse = mainAtlas(p);
    for (AtlasSide &s : ap.side) {
        if (reuse == s.atlas && p.spline) {
            s.spline = p.spline.get();
        } else if (s.atlas == p.opt.atlas && splineError.status != OSDM_OK) {
            s.error = splineError; // the pipeline tried this very atlas already
        } else {
            prog.stage(std::string("building the spline (") + s.name + " atlas)");
            osdm_error e = {OSDM_OK, ""};
            s.own = SplineSurface::create(p.topo, splineOptions(p.opt.degree, s.atlas, p.opt.threads, p.opt.control), &e);
            if (!s.own) {
                if (e.status == OSDM_OK) e.status = OSDM_ERR_NUMERICAL;
                s.error = e;
            } else if (s.own->numEvaluableFaces() == 0) {
                setError(s.error, OSDM_ERR_NOT_EVALUABLE, "spline: no face is evaluable");
                s.own.reset();
            }
            s.spline = s.own.get();
        }
        if (s.spline) sideFacts(p.topo, s);
        else if (ap.error.status == OSDM_OK)
            setError(ap.error, s.error.status, std::string(s.name) + " atlas: " + s.error.message);
    }
}

void measureAtlasPair(Pipeline &p, Progress &prog)
{
    AtlasPair &ap = *p.pair;
    const osdm_compare_options &o = p.opt;
    const int th = o.threads;
    const MeshTopo &topo = p.topo;
    for (int i = 0; i < 2; ++i) {
        AtlasSide &s = ap.side[i];
        if (!s.spline) continue;
        if (s.spline == p.spline.get() && p.haveSmoothness) {
            s.sm = p.smSpline;
        } else {
            prog.stage(std::string("smoothness (") + s.name + " atlas)");
            s.sm = measureSmoothness(*s.spline, topo, s.nonC2, nullptr, o.edge_points, th);
        }
        s.haveSmoothness = true;
        s.absMeanP95 = percentile(s.sm.curvSampled.absMean, 0.95);
        const AtlasSide &other = ap.side[1 - i];
        if (!s.spline->singularPoints().empty()) {
            int z = s.spline->singularPoints()[0].vertex;
            s.pathOwn = curvaturePath(*s.spline, topo, z, 40);
            if (other.spline) s.pathOther = curvaturePath(*other.spline, topo, z, 40);
        }
    }
    if (!ap.ok()) return;

    prog.stage("tessellating (atlas pair)");
    AtlasSide &H = ap.side[0], &C = ap.side[1];
    ap.mask.assign(topo.nf, 1);
    for (int f = 0; f < topo.nf; ++f) {
        ap.mask[f] = H.spline->faceEvaluable(f) && C.spline->faceEvaluable(f);
        if (!ap.mask[f]) ap.masked = true;
    }
    const std::vector<char> *mask = ap.masked ? &ap.mask : nullptr;
    H.t = tessellate(*H.spline, topo, o.rate, mask, th);
    C.t = tessellate(*C.spline, topo, o.rate, mask, th);
    if (H.t.numTriangles() == 0 || C.t.numTriangles() == 0) return;

    prog.stage("distances holomorphic <-> cone atlas");
    TriangleScene sH(p.device, H.t.P.data(), H.t.numVertices(), H.t.tri.data(), H.t.numTriangles());
    TriangleScene sC(p.device, C.t.P.data(), C.t.numVertices(), C.t.tri.data(), C.t.numTriangles());
    if (!sH.ok() || !sC.ok()) throw std::runtime_error("Embree: " + p.device.lastError());
    // as for spline <-> Loop: no rays from faces next to a face left out
    std::vector<char> rayFaces(topo.nf, 1);
    if (ap.masked)
        for (int f = 0; f < topo.nf; ++f)
            for (int k = 0; k < 3 && rayFaces[f]; ++k) {
                int v = topo.tri[3 * f + k];
                for (int q = topo.vfOffset[v]; q < topo.vfOffset[v + 1]; ++q)
                    if (!ap.mask[topo.vfFace[q]]) rayFaces[f] = 0;
            }
    const std::vector<char> *rf = ap.masked ? &rayFaces : nullptr;
    const double rayFar = 0.05 * topo.diag;
    Samples smpH = sampleArea(H.t, o.samples, o.seed * 8 + 6, nullptr, rf);
    Samples smpC = sampleArea(C.t, o.samples, o.seed * 8 + 7, nullptr, rf);
    ap.dist.ab = measureRefined(H.t, smpH, sC, rayFar, th, true);
    ap.dist.ba = measureRefined(C.t, smpC, sH, rayFar, th, true);
    ap.vertexDistance.assign(C.t.numVertices(), 0.0);
    parallelFor(C.t.numVertices(), th, [&](int b, int e) {
        for (int i = b; i < e; ++i) ap.vertexDistance[i] = sH.closest(&C.t.P[3 * (size_t)i]);
    });
    ap.haveDistances = true;
}

void fillAtlasPairResult(const Pipeline &p, osdm_compare_result &r)
{
    const AtlasPair &ap = *p.pair;
    const double D = p.topo.diag;
    const double nan = NAN;
    r.str("atlas_pair_status", osdm_status_name(ap.error.status));
    r.str("atlas_pair_error", ap.error.message);
    const bool d = ap.haveDistances;
    r.num("atlas_pair_hausdorff", d ? ap.dist.hausdorff() / D : nan);
    r.num("atlas_pair_rms", d ? ap.dist.rms() / D : nan);
    auto oneSided = [&](const std::string &n, const OneSided &o) {
        r.num(n + "_max", d ? o.max / D : nan);
        r.num(n + "_rms", d ? o.rms / D : nan);
        r.num(n + "_mean", d ? o.mean / D : nan);
        r.num(n + "_p99", d ? o.p99 / D : nan);
    };
    oneSided("atlas_pair_holomorphic_to_cone", ap.dist.ab);
    oneSided("atlas_pair_cone_to_holomorphic", ap.dist.ba);
    const bool rays = d && (ap.dist.ab.rayHits || ap.dist.ba.rayHits);
    r.num("atlas_pair_ray_hausdorff", rays ? ap.dist.rayHausdorff() / D : nan);
    r.integer("atlas_pair_evaluable_faces", d ? (double)std::count(ap.mask.begin(), ap.mask.end(), 1) : nan);
    for (const AtlasSide &s : ap.side) {
        const std::string x = std::string("_") + s.name;
        const bool S = s.spline != nullptr;
        const std::vector<osdm_spline_singular_point> none;
        const std::vector<osdm_spline_singular_point> &z = S ? s.spline->singularPoints() : none;
        double amin = nan, amax = nan;
        for (const osdm_spline_singular_point &q : z) {
            amin = std::isnan(amin) ? q.cone_angle : std::fmin(amin, q.cone_angle);
            amax = std::isnan(amax) ? q.cone_angle : std::fmax(amax, q.cone_angle);
        }
        r.integer("atlas_pair_built" + x, S ? 1 : 0);
        r.str("atlas_pair_error" + x, s.error.message);
        r.integer("atlas_pair_singular_points" + x, S ? (double)z.size() : nan);
        r.str("atlas_pair_singular_vertices" + x, listVertices(z));
        r.str("atlas_pair_cone_angles" + x, listAngles(z));
        r.num("atlas_pair_cone_angle_min" + x, amin);
        r.num("atlas_pair_cone_angle_max" + x, amax);
        r.num("atlas_pair_singular_area_fraction" + x, S ? s.singularAreaFraction : nan);
        const bool sm = S && s.haveSmoothness;
        const CurvatureStats &cn = s.sm.curvNearNonC2;
        const bool near = sm && cn.points > 0;
        const double p95 = sm && s.sm.curvSampled.points > 0 ? s.absMeanP95 : nan;
        r.num("atlas_pair_abs_mean_curvature_max_near_singular" + x, near ? cn.absMeanMax : nan);
        r.num("atlas_pair_abs_mean_curvature_mean_near_singular" + x, near ? cn.absMeanAvg : nan);
        r.num("atlas_pair_abs_mean_curvature_p95_sampled" + x, p95);
        r.num("atlas_pair_near_singular_max_over_p95" + x, near ? cn.absMeanMax / p95 : nan);
        r.num("atlas_pair_near_singular_mean_over_p95" + x, near ? cn.absMeanAvg / p95 : nan);
        r.num("atlas_pair_normal_jump_max" + x, sm && s.sm.all.points ? s.sm.all.normalMax : nan);
        r.num("atlas_pair_normal_jump_max_near_singular" + x,
              sm && s.sm.nearNonC2.points ? s.sm.nearNonC2.normalMax : nan);
        r.num("atlas_pair_construction_seconds" + x, S ? s.spline->constructionSeconds() : nan);
        r.integer("atlas_pair_evaluable_faces" + x, S ? s.spline->numEvaluableFaces() : nan);
        if (s.atlas == OSDM_ATLAS_CONE) {
            r.num("atlas_pair_cone_angle_error_cone", S ? s.coneAngleError : nan);
            r.num("atlas_pair_cone_metric_residual_cone", S ? s.coneMetricResidual : nan);
            r.integer("atlas_pair_cone_metric_newton_steps_cone", S ? s.coneMetricIterations : nan);
        }
    }
}

} // namespace osdm_cmp
