// compare.cpp: osdm_compare_run, the comparison pipeline: Loop and spline surfaces
// on the same mesh, tessellations, distances, smoothness, throughput, result keys.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>

#include "pipeline.h"

using namespace osdm_cmp;

namespace {

osdm_status fail(osdm_error *err, osdm_status s, const std::string &msg)
{
    if (err) {
        err->status = s;
        snprintf(err->message, sizeof err->message, "%s", msg.c_str());
    }
    return s;
}

osdm_status checkOptions(const osdm_compare_options &o, osdm_error *err)
{
    auto bad = [&](const char *m) { return fail(err, OSDM_ERR_INVALID_ARGUMENT, m); };
    if (o.rate < 1 || o.rate > 64) return bad("compare: rate must be in 1..64");
    if (o.samples < 1 || o.samples > 20000000) return bad("compare: samples must be in 1..20000000");
    if (o.isolation < 1 || o.isolation > 10) return bad("compare: isolation level must be in 1..10");
    if (o.degree != 2 && o.degree != 3) return bad("compare: degree must be 2 or 3");
    if (o.atlas < 0 || o.atlas > 2) return bad("compare: unknown atlas");
    if (o.threads < 0 || o.threads > 1024) return bad("compare: threads must be in 0..1024");
    if (o.edge_points < 1 || o.edge_points > 100) return bad("compare: edge points must be in 1..100");
    if (o.bench_points < 1 || o.bench_points > 100000000) return bad("compare: bench points must be in 1..1e8");
    if (o.bench_repeats < 1 || o.bench_repeats > 99) return bad("compare: bench repeats must be in 1..99");
    if (o.atlas_pair != 0 && o.atlas_pair != 1) return bad("compare: atlas_pair must be 0 or 1");
    if (o.control != OSDM_CONTROL_GREVILLE && o.control != OSDM_CONTROL_FIT)
        return bad("compare: control must be OSDM_CONTROL_GREVILLE or OSDM_CONTROL_FIT");
    if (o.render_width < 8 || o.render_height < 8 || o.render_width > 8192 || o.render_height > 8192)
        return bad("compare: render size must be in 8..8192");
    return OSDM_OK;
}

// The interior vertex with the largest |valence - 6| (-1 when there is none).
int mostIrregularVertex(const MeshTopo &t)
{
    int best = -1, score = 0;
    for (int v = 0; v < t.nv; ++v) {
        if (!t.used[v] || t.boundary[v]) continue;
        int s = std::abs(t.valence[v] - 6);
        if (s > score) {
            score = s;
            best = v;
        }
    }
    return best;
}

void measureDistances(Pipeline &p, Progress &prog)
{
    const osdm_compare_options &o = p.opt;
    const int th = o.threads;
    const double D = p.topo.diag;
    prog.stage("tessellating");
    p.tLoop = tessellate(*p.loop, p.topo, o.rate, nullptr, th);
    p.tControl = tessellate(p.control, p.topo, 1, nullptr, th, true);
    if (p.masked) {
        p.tLoopMasked = tessellate(*p.loop, p.topo, o.rate, &p.mask, th);
        p.tControlMasked = tessellate(p.control, p.topo, 1, &p.mask, th, true);
    }
    const Tessellation &tL = p.masked ? p.tLoopMasked : p.tLoop;
    const Tessellation &tCm = p.masked ? p.tControlMasked : p.tControl;
    if (p.spline) p.tSpline = tessellate(*p.spline, p.topo, o.rate, nullptr, th);

    prog.stage("building Embree scenes");
    TriangleScene sLoopAll(p.device, p.tLoop.P.data(), p.tLoop.numVertices(), p.tLoop.tri.data(), p.tLoop.numTriangles());
    TriangleScene sControl(p.device, p.tControl.P.data(), p.tControl.numVertices(), p.tControl.tri.data(),
                           p.tControl.numTriangles());
    std::unique_ptr<TriangleScene> sLoopMask, sSpline;
    if (p.masked) sLoopMask.reset(new TriangleScene(p.device, tL.P.data(), tL.numVertices(), tL.tri.data(), tL.numTriangles()));
    const TriangleScene &sL = p.masked ? *sLoopMask : sLoopAll;
    if (p.spline && p.tSpline.numTriangles() > 0)
        sSpline.reset(new TriangleScene(p.device, p.tSpline.P.data(), p.tSpline.numVertices(), p.tSpline.tri.data(),
                                        p.tSpline.numTriangles()));
    if (!sLoopAll.ok() || !sControl.ok()) throw std::runtime_error("Embree: " + p.device.lastError());

    p.rayFar = 0.05 * D;
    // rays from faces next to a hole (a face the spline leaves out) would pass through it
    p.rayFaces.assign(p.topo.nf, 1);
    if (p.masked)
        for (int f = 0; f < p.topo.nf; ++f)
            for (int k = 0; k < 3 && p.rayFaces[f]; ++k) {
                int v = p.topo.tri[3 * f + k];
                for (int q = p.topo.vfOffset[v]; q < p.topo.vfOffset[v + 1]; ++q)
                    if (!p.mask[p.topo.vfFace[q]]) p.rayFaces[f] = 0;
            }
    const std::vector<char> *rf = p.masked ? &p.rayFaces : nullptr;
    const uint64_t seed = o.seed;
    prog.stage("distances Loop <-> control mesh");
    Samples smpL = sampleArea(p.tLoop, o.samples, seed * 8 + 1);
    Samples smpC = sampleArea(p.tControl, o.samples, seed * 8 + 2);
    p.loopControl.ab = measureRefined(p.tLoop, smpL, sControl, p.rayFar, th, !p.spline);
    p.loopControl.ba = measureRefined(p.tControl, smpC, sLoopAll, p.rayFar, th, !p.spline);
    if (sSpline) {
        prog.stage("distances spline <-> Loop");
        Samples smpS = sampleArea(p.tSpline, o.samples, seed * 8 + 3, nullptr, rf);
        Samples smpLm = p.masked ? sampleArea(tL, o.samples, seed * 8 + 4, nullptr, rf) : smpL;
        p.splineLoop.ab = measureRefined(p.tSpline, smpS, sL, p.rayFar, th, true);
        p.splineLoop.ba = measureRefined(tL, smpLm, *sSpline, p.rayFar, th, true);
        prog.stage("distances spline <-> control mesh");
        Samples smpCm = p.masked ? sampleArea(tCm, o.samples, seed * 8 + 5, nullptr, rf) : smpC;
        p.splineControl.ab = measureRefined(p.tSpline, smpS, sControl, p.rayFar, th, false);
        p.splineControl.ba = measureRefined(tCm, smpCm, *sSpline, p.rayFar, th, false);
        // per-vertex distance of the spline tessellation to Loop, for the colour map
        p.vertexDistance.assign(p.tSpline.numVertices(), 0.0);
        parallelFor(p.tSpline.numVertices(), th, [&](int b, int e) {
            for (int i = b; i < e; ++i) p.vertexDistance[i] = sL.closest(&p.tSpline.P[3 * (size_t)i]);
        });
    } else {
        p.vertexDistance.assign(p.tLoop.numVertices(), 0.0);
        parallelFor(p.tLoop.numVertices(), th, [&](int b, int e) {
            for (int i = b; i < e; ++i) p.vertexDistance[i] = sControl.closest(&p.tLoop.P[3 * (size_t)i]);
        });
    }
    p.haveDistances = true;
}

void measureSmoothnessAll(Pipeline &p, Progress &prog)
{
    const osdm_compare_options &o = p.opt;
    prog.stage("smoothness (Loop)");
    p.smLoop = measureSmoothness(*p.loop, p.topo, p.loopNonC2, p.masked ? &p.mask : nullptr, o.edge_points, o.threads);
    int v = mostIrregularVertex(p.topo);
    if (v < 0) // no extraordinary vertex: a path through a regular one still shows the level of noise
        for (int w = 0; w < p.topo.nv && v < 0; ++w)
            if (p.topo.used[w] && !p.topo.boundary[w]) v = w;
    if (v >= 0) p.pathLoop = curvaturePath(*p.loop, p.topo, v, 40);
    if (p.spline) {
        prog.stage("smoothness (spline)");
        p.smSpline = measureSmoothness(*p.spline, p.topo, p.splineNonC2, nullptr, o.edge_points, o.threads);
        if (v >= 0) p.pathSpline = curvaturePath(*p.spline, p.topo, v, 40);
        if (!p.spline->singularPoints().empty()) {
            int z = p.spline->singularPoints()[0].vertex;
            p.pathLoopSing = curvaturePath(*p.loop, p.topo, z, 40);
            p.pathSplineSing = curvaturePath(*p.spline, p.topo, z, 40);
        }
    }
    p.haveSmoothness = true;
}

void fillResult(const Pipeline &p, osdm_compare_result &r)
{
    const double D = p.topo.diag;
    const bool S = p.spline != nullptr;
    const double nan = NAN;
    osdm_component_info tot = osdm_mesh_totals(p.topo.mesh);
    r.str("mesh", p.opt.mesh_name ? p.opt.mesh_name : "");
    r.integer("vertices", osdm_mesh_num_used_vertices(p.topo.mesh));
    r.integer("faces", p.topo.nf);
    r.integer("genus", tot.genus);
    r.integer("boundary_loops", tot.boundary_loops);
    r.integer("extraordinary_vertices", p.topo.numLoopExtraordinary());
    r.num("bounding_box_diagonal", D);
    r.str("spline_control", p.opt.control == OSDM_CONTROL_FIT ? "fit" : "greville");

    // DESIGN section 6 keys first
    const bool dist = p.haveDistances;
    r.num("hausdorff_spline_loop", dist && S ? p.splineLoop.hausdorff() / D : nan);
    r.num("rms_spline_loop", dist && S ? p.splineLoop.rms() / D : nan);
    r.num("hausdorff_spline_control", dist && S ? p.splineControl.hausdorff() / D : nan);
    r.num("hausdorff_loop_control", dist ? p.loopControl.hausdorff() / D : nan);
    const bool sm = p.haveSmoothness;
    r.num("normal_jump_max_spline", sm && S && p.smSpline.all.points ? p.smSpline.all.normalMax : nan);
    r.num("normal_jump_max_loop", sm && p.smLoop.all.points ? p.smLoop.all.normalMax : nan);
    r.integer("non_c2_points_spline", S ? (double)p.spline->singularPoints().size() : nan);
    r.integer("non_c2_points_loop", p.topo.numLoopExtraordinary());
    r.num("construction_seconds_spline", S ? p.spline->constructionSeconds() : nan);
    r.num("construction_seconds_loop", p.loop->constructionSeconds());
    const bool b = p.haveBench;
    double pl1 = b ? p.bench.one[0].pointsPerSecond : nan, ps1 = b && S ? p.bench.one[1].pointsPerSecond : nan;
    double plN = b ? p.bench.all[0].pointsPerSecond : nan, psN = b && S ? p.bench.all[1].pointsPerSecond : nan;
    r.num("eval_points_per_second_spline", ps1);
    r.num("eval_points_per_second_loop", pl1);
    r.num("eval_speed_ratio", ps1 / pl1);

    // distances, more detail (all / diag)
    auto oneSided = [&](const char *name, const OneSided &o, bool ok) {
        std::string n(name);
        r.num(n + "_max", ok ? o.max / D : nan);
        r.num(n + "_rms", ok ? o.rms / D : nan);
        r.num(n + "_mean", ok ? o.mean / D : nan);
        r.num(n + "_p99", ok ? o.p99 / D : nan);
        r.num(n + "_ray_max", ok && o.rayHits ? o.rayMax / D : nan);
        r.num(n + "_ray_p99", ok && o.rayHits ? o.rayP99 / D : nan);
    };
    oneSided("spline_to_loop", p.splineLoop.ab, dist && S);
    oneSided("loop_to_spline", p.splineLoop.ba, dist && S);
    oneSided("spline_to_control", p.splineControl.ab, dist && S);
    oneSided("control_to_spline", p.splineControl.ba, dist && S);
    oneSided("loop_to_control", p.loopControl.ab, dist);
    oneSided("control_to_loop", p.loopControl.ba, dist);
    r.num("rms_spline_control", dist && S ? p.splineControl.rms() / D : nan);
    r.num("rms_loop_control", dist ? p.loopControl.rms() / D : nan);
    r.num("ray_hausdorff_spline_loop", dist && S ? p.splineLoop.rayHausdorff() / D : nan);
    r.num("ray_rms_spline_loop", dist && S ? p.splineLoop.rayRms() / D : nan);
    r.integer("ray_misses_spline_loop", dist && S ? p.splineLoop.ab.rayMisses + p.splineLoop.ba.rayMisses : nan);
    r.num("ray_hausdorff_spline_control", dist && S ? p.splineControl.rayHausdorff() / D : nan);
    r.num("ray_hausdorff_loop_control", dist ? p.loopControl.rayHausdorff() / D : nan);
    r.num("ray_rms_loop_control", dist ? p.loopControl.rayRms() / D : nan);
    r.integer("ray_misses_loop_control", dist ? p.loopControl.ab.rayMisses + p.loopControl.ba.rayMisses : nan);
    r.num("ray_far", dist ? p.rayFar / D : nan);

    // smoothness detail
    auto smooth = [&](const char *suffix, const Smoothness &s, bool ok) {
        std::string x(suffix);
        // a statistic over no points is null, not 0
        auto J = [&](const JumpStats &j, double v) { return ok && j.points > 0 ? v : nan; };
        auto C = [&](const CurvatureStats &c, double v) { return ok && c.points > 0 ? v : nan; };
        r.num("normal_jump_mean_" + x, J(s.all, s.all.normalMean));
        r.num("normal_jump_max_away_from_non_c2_" + x, J(s.away, s.away.normalMax));
        r.num("normal_jump_max_near_non_c2_" + x, J(s.nearNonC2, s.nearNonC2.normalMax));
        r.num("mean_curvature_jump_max_" + x, J(s.all, s.all.meanCurvMax));
        r.num("mean_curvature_jump_mean_" + x, J(s.all, s.all.meanCurvMean));
        r.num("mean_curvature_jump_max_away_from_non_c2_" + x, J(s.away, s.away.meanCurvMax));
        r.num("mean_curvature_jump_max_near_non_c2_" + x, J(s.nearNonC2, s.nearNonC2.meanCurvMax));
        r.num("gaussian_curvature_jump_max_" + x, J(s.all, s.all.gaussCurvMax));
        r.num("gaussian_curvature_jump_max_away_from_non_c2_" + x, J(s.away, s.away.gaussCurvMax));
        r.num("abs_mean_curvature_max_near_non_c2_" + x, C(s.curvNearNonC2, s.curvNearNonC2.absMeanMax));
        r.num("abs_mean_curvature_mean_near_non_c2_" + x, C(s.curvNearNonC2, s.curvNearNonC2.absMeanAvg));
        r.num("abs_gaussian_curvature_max_near_non_c2_" + x, C(s.curvNearNonC2, s.curvNearNonC2.absGaussMax));
        r.num("abs_mean_curvature_max_elsewhere_" + x, C(s.curvElsewhere, s.curvElsewhere.absMeanMax));
        r.num("abs_mean_curvature_mean_elsewhere_" + x, C(s.curvElsewhere, s.curvElsewhere.absMeanAvg));
        r.num("abs_gaussian_curvature_max_elsewhere_" + x, C(s.curvElsewhere, s.curvElsewhere.absGaussMax));
        r.num("abs_mean_curvature_max_sampled_" + x, C(s.curvSampled, s.curvSampled.absMeanMax));
        r.num("abs_mean_curvature_p99_sampled_" + x, C(s.curvSampled, s.curvSampled.absMeanP99));
        r.num("abs_mean_curvature_mean_sampled_" + x, C(s.curvSampled, s.curvSampled.absMeanAvg));
        r.integer("smoothness_edges_" + x, ok ? s.edges : nan);
        r.integer("smoothness_failed_points_" + x, ok ? s.failedPoints : nan);
    };
    smooth("spline", p.smSpline, sm && S);
    smooth("loop", p.smLoop, sm);

    // cost detail
    r.num("eval_points_per_second_spline_threads", psN);
    r.num("eval_points_per_second_loop_threads", plN);
    r.num("eval_speed_ratio_threads", psN / plN);
    r.integer("threads", b ? p.bench.threads : resolveThreads(p.opt.threads));
    r.integer("bench_points", b ? p.bench.points : nan);
    r.integer("bench_repeats", b ? p.bench.repeats : nan);
    const LoopSurface::Stats &ls = p.loop->stats();
    r.num("loop_refine_seconds", ls.refineSeconds);
    r.num("loop_patch_table_seconds", ls.patchTableSeconds);
    r.num("loop_stencil_seconds", ls.stencilSeconds);
    r.integer("loop_isolation", ls.isolation);
    r.integer("loop_patches", ls.patches);
    r.integer("loop_regular_patches", ls.regularPatches);
    r.integer("loop_gregory_patches", ls.gregoryPatches);
    r.integer("loop_refined_vertices", ls.refinedVertices);
    r.integer("loop_local_points", ls.localPoints);
    r.integer("spline_degree", S ? p.spline->degree() : nan);
    r.integer("spline_control_points", S ? p.spline->numControlPoints() : nan);
    r.integer("spline_evaluable_faces", S ? p.spline->numEvaluableFaces() : nan);
    r.integer("rate", p.opt.rate);
    r.integer("samples", p.opt.samples);
    r.integer("seed", (double)p.opt.seed);
    r.integer("tessellation_failed_points_spline", S && dist ? p.tSpline.failedPoints : nan);
    r.integer("tessellation_failed_points_loop", dist ? p.tLoop.failedPoints : nan);
    r.str("spline_status", osdm_status_name(r.splineError.status));
    r.str("spline_error", r.splineError.message);
}

} // namespace

extern "C" {

void osdm_compare_options_default(osdm_compare_options *o)
{
    if (!o) return;
    std::memset(o, 0, sizeof *o);
    o->rate = 8;
    o->samples = 60000;
    o->seed = 1;
    o->isolation = 3;
    o->degree = 3;
    o->atlas = 0;
    o->control = OSDM_CONTROL_FIT;
    o->threads = 0;
    o->edge_points = 5;
    o->bench_points = 100000;
    o->bench_repeats = 5;
    o->distances = 1;
    o->smoothness = 1;
    o->bench = 1;
    o->render_width = 640;
    o->render_height = 480;
    o->progress = -1;
}

int osdm_compare_spline_available(void) { return splineAvailable() ? 1 : 0; }

osdm_status osdm_compare_run(const osdm_mesh *mesh, const osdm_compare_options *optIn, osdm_compare_result **out,
                             osdm_error *err)
{
    if (out) *out = nullptr;
    if (!mesh || !out) return fail(err, OSDM_ERR_INVALID_ARGUMENT, "compare: no mesh or no output");
    osdm_compare_options opt;
    osdm_compare_options_default(&opt);
    if (optIn) opt = *optIn;
    if (osdm_status s = checkOptions(opt, err)) return s;
    try {
        Progress prog("osdm compare", opt.progress);
        Pipeline p(mesh);
        p.opt = opt;
        if (!p.device.ok()) return fail(err, OSDM_ERR_UNSUPPORTED, p.device.lastError());
        std::unique_ptr<osdm_compare_result> r(new osdm_compare_result);

        prog.stage("building the Loop surface (OpenSubdiv)");
        std::string lerr;
        p.loop = LoopSurface::create(p.topo, opt.isolation, &lerr);
        if (!p.loop) return fail(err, OSDM_ERR_NUMERICAL, "Loop: " + lerr);
        p.loopNonC2.assign(p.topo.nv, 0);
        for (int v = 0; v < p.topo.nv; ++v) p.loopNonC2[v] = p.topo.loopExtraordinary(v);

        prog.stage("building the spline");
        osdm_error serr = {OSDM_OK, ""};
        p.spline = SplineSurface::create(p.topo, splineOptions(opt.degree, opt.atlas, opt.threads, opt.control), &serr);
        if (!p.spline) {
            if (serr.status == OSDM_OK) serr.status = OSDM_ERR_NUMERICAL;
            r->splineError = serr;
        }
        p.mask.assign(p.topo.nf, 1);
        p.splineNonC2.assign(p.topo.nv, 0);
        if (p.spline) {
            for (int f = 0; f < p.topo.nf; ++f) p.mask[f] = p.spline->faceEvaluable(f);
            p.masked = p.spline->numEvaluableFaces() < p.topo.nf;
            for (const osdm_spline_singular_point &z : p.spline->singularPoints())
                if (z.vertex >= 0 && z.vertex < p.topo.nv) p.splineNonC2[z.vertex] = 1;
            if (p.spline->numEvaluableFaces() == 0) {
                r->splineError = {OSDM_ERR_NOT_EVALUABLE, "spline: no face is evaluable"};
                p.spline.reset();
                p.mask.assign(p.topo.nf, 1);
                p.masked = false;
            }
        }

        if (opt.atlas_pair) buildAtlasPair(p, r->splineError, prog);

        if (opt.distances) measureDistances(p, prog);
        if (opt.smoothness) measureSmoothnessAll(p, prog);
        if (p.pair) measureAtlasPair(p, prog);
        if (opt.bench) {
            prog.stage("timing evaluation");
            BenchPoints pts = benchPoints(p.topo, &p.mask, opt.bench_points, opt.seed + 1000);
            p.bench = benchmark({p.loop.get(), p.spline.get()}, pts, opt.bench_repeats, opt.threads);
            p.haveBench = true;
        }
        fillResult(p, *r);
        if (p.pair) {
            fillAtlasPairResult(p, *r);
            r->atlasPairError = p.pair->error;
        }
        if (opt.report_dir) {
            prog.stage("writing the report");
            std::string w;
            if (!writeComparisonReport(p, *r, &w)) {
                prog.done();
                return fail(err, OSDM_ERR_IO, w);
            }
            r->warnings += w;
        }
        r->buildJson();
        prog.done();
        *out = r.release();
        return OSDM_OK;
    } catch (const std::bad_alloc &) {
        return fail(err, OSDM_ERR_OUT_OF_MEMORY, "compare: out of memory");
    } catch (const std::exception &e) {
        return fail(err, OSDM_ERR_NUMERICAL, std::string("compare: ") + e.what());
    }
}

} // extern "C"
