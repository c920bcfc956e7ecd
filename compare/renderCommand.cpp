// renderCommand.cpp: osdm_render_mesh (the `osdm render` entry point) and the
// picture helpers it shares with the report.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>

#include "charts.h"
#include "pipeline.h"

namespace osdm_cmp {

bool renderTessellation(const EmbreeDevice &dev, const Tessellation &t, bool smooth, const float *colors,
                        const double *cornerUV, const std::vector<Marker> &markers, const Camera &cam,
                        const Framing &frame, const Legend *legend, const std::string &path, std::string *err,
                        int views)
{
    RenderMesh rm;
    rm.P = t.P.data();
    rm.nv = t.numVertices();
    rm.tri = t.tri.data();
    rm.nt = t.numTriangles();
    rm.N = smooth ? t.N.data() : nullptr;
    rm.color = colors;
    rm.cornerUV = cornerUV;
    Image img;
    if (!renderImage(dev, rm, markers, cam, frame, legend, &img, err)) return false;
    if (views == 2) {
        Camera back = cam;
        back.azimuth += 180;
        Image b;
        if (!renderImage(dev, rm, markers, back, frame, nullptr, &b, err)) return false;
        Image both(img.width + b.width, img.height, 255);
        for (int y = 0; y < img.height; ++y) {
            std::copy(&img.rgb[3 * (size_t)y * img.width], &img.rgb[3 * ((size_t)y * img.width + img.width)],
                      &both.rgb[3 * (size_t)y * both.width]);
            std::copy(&b.rgb[3 * (size_t)y * b.width], &b.rgb[3 * ((size_t)y * b.width + b.width)],
                      &both.rgb[3 * ((size_t)y * both.width + img.width)]);
        }
        img = std::move(both);
    }
    return writePNG(img, path, err);
}

std::vector<Marker> vertexMarkers(const Surface &s, const MeshTopo &topo, const std::vector<int> &verts,
                                  double radius, const float rgb[3])
{
    std::vector<Marker> m;
    std::vector<int> f;
    std::vector<double> uv;
    for (int v : verts) {
        int face = -1;
        for (int q = topo.vfOffset[v]; q < topo.vfOffset[v + 1] && face < 0; ++q)
            if (s.faceEvaluable(topo.vfFace[q])) face = topo.vfFace[q];
        int k = face >= 0 ? topo.cornerOf(face, v) : 0;
        f.push_back(face);
        uv.push_back(k == 1);
        uv.push_back(k == 2);
    }
    std::vector<double> P(3 * f.size());
    EvalOut o;
    o.P = P.data();
    if (!f.empty()) s.evaluate((int)f.size(), f.data(), uv.data(), o, 1);
    for (size_t i = 0; i < verts.size(); ++i) {
        Marker mk;
        for (int c = 0; c < 3; ++c) {
            double x = P[3 * i + c];
            mk.p[c] = std::isfinite(x) ? x : topo.P[3 * verts[i] + c];
            mk.rgb[c] = rgb[c];
        }
        mk.radius = radius;
        m.push_back(mk);
    }
    return m;
}

} // namespace osdm_cmp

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
} // namespace

extern "C" {

void osdm_render_options_default(osdm_render_options *o)
{
    if (!o) return;
    std::memset(o, 0, sizeof *o);
    o->surface = OSDM_RENDER_SPLINE;
    o->width = 800;
    o->height = 600;
    o->azimuth = 25;
    o->elevation = 20;
    o->distance = 1;
    o->rate = 6;
    o->isolation = 3;
    o->degree = 3;
    o->atlas = 0;
    o->threads = 0;
    o->checker = 0;
    o->markers = 0;
    o->progress = -1;
}

osdm_status osdm_render_mesh(const osdm_mesh *mesh, const osdm_render_options *optIn, const char *png,
                             osdm_error *err)
{
    if (!mesh || !png) return fail(err, OSDM_ERR_INVALID_ARGUMENT, "render: no mesh or no output");
    osdm_render_options o;
    osdm_render_options_default(&o);
    if (optIn) o = *optIn;
    if (o.width < 8 || o.height < 8 || o.width > 16384 || o.height > 16384)
        return fail(err, OSDM_ERR_INVALID_ARGUMENT, "render: width and height must be in 8..16384");
    if (o.rate < 1 || o.rate > 64) return fail(err, OSDM_ERR_INVALID_ARGUMENT, "render: rate must be in 1..64");
    if (o.surface < 0 || o.surface > 2) return fail(err, OSDM_ERR_INVALID_ARGUMENT, "render: unknown surface");
    if (!std::isfinite(o.azimuth) || !std::isfinite(o.elevation) || !(o.distance > 0) || !std::isfinite(o.distance))
        return fail(err, OSDM_ERR_INVALID_ARGUMENT, "render: camera angles must be finite, distance positive");
    if (o.isolation < 1 || o.isolation > 10)
        return fail(err, OSDM_ERR_INVALID_ARGUMENT, "render: isolation level must be in 1..10");
    try {
        Progress prog("osdm render", o.progress);
        MeshTopo topo(mesh);
        EmbreeDevice dev;
        if (!dev.ok()) return fail(err, OSDM_ERR_UNSUPPORTED, dev.lastError());
        ControlSurface control(topo);
        std::unique_ptr<LoopSurface> loop;
        std::unique_ptr<SplineSurface> spline;
        const Surface *s = &control;
        std::vector<int> nonC2;
        prog.stage("building the surface");
        if (o.surface == OSDM_RENDER_LOOP) {
            std::string e;
            loop = LoopSurface::create(topo, o.isolation, &e);
            if (!loop) return fail(err, OSDM_ERR_NUMERICAL, "Loop: " + e);
            s = loop.get();
            for (int v = 0; v < topo.nv; ++v)
                if (topo.loopExtraordinary(v)) nonC2.push_back(v);
        } else if (o.surface == OSDM_RENDER_SPLINE) {
            osdm_error e = {OSDM_OK, ""};
            spline = SplineSurface::create(topo, splineOptions(o.degree, o.atlas, o.threads), &e);
            if (!spline) {
                if (err) *err = e;
                return e.status != OSDM_OK ? e.status : OSDM_ERR_NUMERICAL;
            }
            s = spline.get();
            for (const osdm_spline_singular_point &z : spline->singularPoints()) nonC2.push_back(z.vertex);
        }
        prog.stage("tessellating");
        const bool isControl = o.surface == OSDM_RENDER_CONTROL;
        Tessellation t = tessellate(*s, topo, isControl ? 1 : o.rate, nullptr, o.threads, isControl);
        std::vector<double> cornerUV;
        if (o.checker > 0) {
            std::vector<double> base;
            osdm_status st = holomorphicCornerUV(mesh, o.checker, &base, err);
            if (st) return st;
            cornerUV = tessellationCornerUV(t, base);
        }
        std::vector<Marker> markers;
        if (o.markers) {
            const float red[3] = {0.85f, 0.1f, 0.1f};
            markers = vertexMarkers(*s, topo, nonC2, 0.012 * topo.diag, red);
        }
        prog.stage("ray tracing");
        Camera cam;
        cam.width = o.width;
        cam.height = o.height;
        cam.azimuth = o.azimuth;
        cam.elevation = o.elevation;
        cam.distance = o.distance;
        Framing fr = autoFraming(topo.bmin, topo.bmax);
        std::string e;
        if (!renderTessellation(dev, t, !isControl, nullptr, cornerUV.empty() ? nullptr : cornerUV.data(), markers,
                                cam, fr, nullptr, png, &e))
            return fail(err, OSDM_ERR_IO, e);
        prog.done();
        return OSDM_OK;
    } catch (const std::bad_alloc &) {
        return fail(err, OSDM_ERR_OUT_OF_MEMORY, "render: out of memory");
    } catch (const std::exception &ex) {
        return fail(err, OSDM_ERR_NUMERICAL, std::string("render: ") + ex.what());
    }
}

} // extern "C"
