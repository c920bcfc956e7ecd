// render.cpp: Embree scene for pictures, camera framing, shading, legend.
#include "render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "parallel.h"

namespace osdm_cmp {

namespace {
const double kPi = 3.14159265358979323846;

struct V {
    double x, y, z;
};
inline V operator+(V a, V b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V operator-(V a, V b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V operator*(double s, V a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(V a, V b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V cross(V a, V b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline V unit(V a)
{
    double l = std::sqrt(dot(a, a));
    return l > 0 ? (1 / l) * a : a;
}
inline V axis(int i) { return {i == 0 ? 1.0 : 0.0, i == 1 ? 1.0 : 0.0, i == 2 ? 1.0 : 0.0}; }
} // namespace

Framing autoFraming(const double bmin[3], const double bmax[3])
{
    Framing f;
    double e[3];
    double r2 = 0;
    for (int k = 0; k < 3; ++k) {
        f.bmin[k] = bmin[k];
        f.bmax[k] = bmax[k];
        f.center[k] = 0.5 * (bmin[k] + bmax[k]);
        e[k] = bmax[k] - bmin[k];
        r2 += 0.25 * e[k] * e[k];
    }
    f.radius = r2 > 0 ? std::sqrt(r2) : 1;
    int order[3] = {0, 1, 2};
    std::stable_sort(order, order + 3, [&](int a, int b) { return e[a] < e[b]; });
    f.depthAxis = order[0];
    f.upAxis = order[1];
    // right = up x depth-towards-camera, so the frame is right-handed
    V r = cross(axis(f.upAxis), axis(f.depthAxis));
    f.rightAxis = std::fabs(r.x) > 0.5 ? 0 : std::fabs(r.y) > 0.5 ? 1 : 2;
    return f;
}

int legendWidth(int height)
{
    const int s = std::max(1, height / 300);
    return 14 * s + 14 * s + Image::textWidth("0.00E-00", s) + 6 * s;
}

void drawLegend(Image &img, const Legend &lg)
{
    const int s = std::max(1, img.height / 300);
    const int barW = 14 * s, barH = img.height / 2;
    const int x0 = img.width - legendWidth(img.height) + 6 * s, y0 = (img.height - barH) / 2;
    const float black[3] = {0.1f, 0.1f, 0.1f};
    for (int y = 0; y < barH; ++y) {
        float c[3];
        colormap(1.0 - (double)y / (barH - 1), c);
        img.fillRect(x0, y0 + y, x0 + barW, y0 + y + 1, c);
    }
    img.fillRect(x0 - 1, y0 - 1, x0 + barW + 1, y0, black);
    img.fillRect(x0 - 1, y0 + barH, x0 + barW + 1, y0 + barH + 1, black);
    img.fillRect(x0 - 1, y0, x0, y0 + barH, black);
    img.fillRect(x0 + barW, y0, x0 + barW + 1, y0 + barH, black);
    for (int i = 0; i <= 4; ++i) {
        double v = lg.vmin + (lg.vmax - lg.vmin) * i / 4.0;
        char buf[32];
        snprintf(buf, sizeof buf, "%.2e", v);
        int y = y0 + barH - 1 - (barH - 1) * i / 4;
        img.fillRect(x0 + barW, y, x0 + barW + 4 * s, y + 1, black);
        img.text(x0 + barW + 6 * s, y - 3 * s, buf, s, black);
    }
    if (!lg.title.empty()) {
        int w = Image::textWidth(lg.title, s);
        int x = std::max(2, std::min(x0, img.width - w - 4));
        img.text(x, y0 - 14 * s, lg.title, s, black);
    }
}

bool renderImage(const EmbreeDevice &dev, const RenderMesh &m, const std::vector<Marker> &markers, const Camera &cam,
                 const Framing &fr, const Legend *legend, Image *out, std::string *err)
{
    if (!dev.ok()) {
        if (err) *err = dev.lastError();
        return false;
    }
    if (cam.width < 8 || cam.height < 8 || cam.width > 16384 || cam.height > 16384) {
        if (err) *err = "image size must be between 8 and 16384 pixels";
        return false;
    }
    if (legend && cam.width > 2 * legendWidth(cam.height)) {
        // the picture on the left, the legend in a strip of its own on the right
        Camera c2 = cam;
        c2.width = cam.width - legendWidth(cam.height);
        Image left;
        if (!renderImage(dev, m, markers, c2, fr, nullptr, &left, err)) return false;
        Image img(cam.width, cam.height, 255);
        for (int y = 0; y < cam.height; ++y)
            std::copy(&left.rgb[3 * (size_t)y * c2.width], &left.rgb[3 * ((size_t)y * c2.width + c2.width)],
                      &img.rgb[3 * (size_t)y * cam.width]);
        drawLegend(img, *legend);
        *out = std::move(img);
        return true;
    }
    RTCScene sc = rtcNewScene(dev.get());
    unsigned triGeom = RTC_INVALID_GEOMETRY_ID, ptGeom = RTC_INVALID_GEOMETRY_ID;
    if (m.nt > 0) {
        RTCGeometry g = rtcNewGeometry(dev.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
        float *vb = (float *)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                     (size_t)m.nv);
        unsigned *ib = (unsigned *)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                          3 * sizeof(unsigned), (size_t)m.nt);
        for (size_t i = 0; i < 3 * (size_t)m.nv; ++i) vb[i] = (float)m.P[i];
        for (size_t i = 0; i < 3 * (size_t)m.nt; ++i) ib[i] = (unsigned)m.tri[i];
        rtcCommitGeometry(g);
        triGeom = rtcAttachGeometry(sc, g);
        rtcReleaseGeometry(g);
    }
    if (!markers.empty()) {
        RTCGeometry g = rtcNewGeometry(dev.get(), RTC_GEOMETRY_TYPE_SPHERE_POINT);
        float *vb = (float *)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float),
                                                     markers.size());
        for (size_t i = 0; i < markers.size(); ++i) {
            vb[4 * i] = (float)markers[i].p[0];
            vb[4 * i + 1] = (float)markers[i].p[1];
            vb[4 * i + 2] = (float)markers[i].p[2];
            vb[4 * i + 3] = (float)markers[i].radius;
        }
        rtcCommitGeometry(g);
        ptGeom = rtcAttachGeometry(sc, g);
        rtcReleaseGeometry(g);
    }
    rtcCommitScene(sc);

    // Camera frame: start looking along -depth (camera on the +depth side), then
    // turn by azimuth about up and lift by elevation.
    const double az = cam.azimuth * kPi / 180, el = cam.elevation * kPi / 180;
    V D = axis(fr.depthAxis), U = axis(fr.upAxis), R = axis(fr.rightAxis);
    V toCam = unit(std::cos(el) * (std::cos(az) * D + std::sin(az) * R) + std::sin(el) * U);
    const double half = 0.5 * cam.fov * kPi / 180;
    const double th = std::tan(half);
    const double aspect = (double)cam.width / cam.height;
    V C = {fr.center[0], fr.center[1], fr.center[2]};
    V fwd = -1.0 * toCam;
    V right = unit(cross(fwd, U));
    if (dot(right, right) < 0.5) right = unit(cross(fwd, D));
    V up = cross(right, fwd);
    // Nearest distance at which all eight box corners fit the view with a margin.
    double dist = 0;
    for (int k = 0; k < 8; ++k) {
        V q = V{(k & 1) ? fr.bmax[0] : fr.bmin[0], (k & 2) ? fr.bmax[1] : fr.bmin[1],
                (k & 4) ? fr.bmax[2] : fr.bmin[2]} - C;
        const double margin = 0.92;
        double need = dot(q, toCam) + std::max(std::fabs(dot(q, right)) / (th * aspect * margin),
                                               std::fabs(dot(q, up)) / (th * margin));
        dist = std::max(dist, need);
    }
    if (!(dist > 0)) dist = fr.radius / std::sin(half);
    dist *= cam.distance > 0 ? cam.distance : 1;
    V eye = C + dist * toCam;
    // key light: upper left, somewhat towards the viewer
    V key = unit((-0.6) * right + 0.8 * up + 0.6 * (-1.0 * fwd));
    const double eps = 1e-4 * fr.radius;
    const int ss = std::max(1, std::min(4, cam.supersample));

    Image img(cam.width, cam.height, 255);
    parallelFor(cam.height, 0, [&](int y0, int y1) {
        for (int py = y0; py < y1; ++py)
            for (int px = 0; px < cam.width; ++px) {
                double acc[3] = {0, 0, 0};
                for (int sy = 0; sy < ss; ++sy)
                    for (int sx = 0; sx < ss; ++sx) {
                        double fx = ((px + (sx + 0.5) / ss) / cam.width * 2 - 1) * th * aspect;
                        double fy = (1 - (py + (sy + 0.5) / ss) / cam.height * 2) * th;
                        V dir = unit(fwd + fx * right + fy * up);
                        RTCIntersectContext ctx;
                        rtcInitIntersectContext(&ctx);
                        RTCRayHit rh;
                        rh.ray.org_x = (float)eye.x;
                        rh.ray.org_y = (float)eye.y;
                        rh.ray.org_z = (float)eye.z;
                        rh.ray.dir_x = (float)dir.x;
                        rh.ray.dir_y = (float)dir.y;
                        rh.ray.dir_z = (float)dir.z;
                        rh.ray.tnear = 0;
                        rh.ray.tfar = 1e30f;
                        rh.ray.time = 0;
                        rh.ray.mask = 0xFFFFFFFFu;
                        rh.ray.id = 0;
                        rh.ray.flags = 0;
                        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                        rtcIntersect1(sc, &ctx, &rh);
                        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
                            acc[0] += 1;
                            acc[1] += 1;
                            acc[2] += 1;
                            continue;
                        }
                        V n = unit(V{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
                        float alb[3] = {m.base[0], m.base[1], m.base[2]};
                        double spec = 0.25;
                        if (rh.hit.geomID == triGeom) {
                            unsigned t = rh.hit.primID;
                            const int *c = m.tri + 3 * (size_t)t;
                            double w[3] = {1.0 - rh.hit.u - rh.hit.v, rh.hit.u, rh.hit.v};
                            if (m.N) {
                                V s{0, 0, 0};
                                for (int k = 0; k < 3; ++k)
                                    s = s + w[k] * V{m.N[3 * c[k]], m.N[3 * c[k] + 1], m.N[3 * c[k] + 2]};
                                if (dot(s, s) > 0) n = unit(s);
                            }
                            if (m.color)
                                for (int q = 0; q < 3; ++q)
                                    alb[q] = (float)(w[0] * m.color[3 * c[0] + q] + w[1] * m.color[3 * c[1] + q] +
                                                     w[2] * m.color[3 * c[2] + q]);
                            if (m.cornerUV) {
                                const double *uv = m.cornerUV + 6 * (size_t)t;
                                double u = w[0] * uv[0] + w[1] * uv[2] + w[2] * uv[4];
                                double v = w[0] * uv[1] + w[1] * uv[3] + w[2] * uv[5];
                                bool odd = ((long long)std::floor(u) + (long long)std::floor(v)) & 1;
                                const float a[3] = {0.93f, 0.47f, 0.16f}, b[3] = {0.97f, 0.96f, 0.92f};
                                for (int q = 0; q < 3; ++q) alb[q] = odd ? a[q] : b[q];
                            }
                        } else if (rh.hit.geomID == ptGeom) {
                            const Marker &mk = markers[rh.hit.primID];
                            for (int q = 0; q < 3; ++q) alb[q] = mk.rgb[q];
                            spec = 0.4;
                        }
                        if (dot(n, dir) > 0) n = -1.0 * n; // two-sided
                        V p = eye + (double)rh.ray.tfar * dir;
                        // soft key light: the light direction jittered per subsample
                        double jx = ((sx + 0.5) / ss - 0.5) * 0.25, jy = ((sy + 0.5) / ss - 0.5) * 0.25;
                        V L = unit(key + jx * right + jy * up);
                        double lk = std::max(0.0, dot(n, L));
                        if (lk > 0) {
                            RTCIntersectContext c2;
                            rtcInitIntersectContext(&c2);
                            RTCRay sr;
                            V o = p + eps * n;
                            sr.org_x = (float)o.x;
                            sr.org_y = (float)o.y;
                            sr.org_z = (float)o.z;
                            sr.dir_x = (float)L.x;
                            sr.dir_y = (float)L.y;
                            sr.dir_z = (float)L.z;
                            sr.tnear = (float)eps;
                            sr.tfar = 1e30f;
                            sr.time = 0;
                            sr.mask = 0xFFFFFFFFu;
                            sr.id = 0;
                            sr.flags = 0;
                            rtcOccluded1(sc, &c2, &sr);
                            if (sr.tfar < 0) lk *= 0.25; // occluded (Embree sets tfar = -inf)
                        }
                        double head = std::max(0.0, -dot(n, dir));
                        V h = unit(L - 1.0 * dir);
                        double sp = lk > 0 ? spec * std::pow(std::max(0.0, dot(n, h)), 40.0) : 0;
                        double diff = 0.16 + 0.42 * head + 0.52 * lk;
                        for (int q = 0; q < 3; ++q) acc[q] += std::min(1.0, alb[q] * diff + sp);
                    }
                float c[3];
                for (int q = 0; q < 3; ++q) c[q] = (float)(acc[q] / (ss * ss));
                img.set(px, py, c);
            }
    });
    rtcReleaseScene(sc);
    if (legend) drawLegend(img, *legend);
    *out = std::move(img);
    return true;
}

} // namespace osdm_cmp
