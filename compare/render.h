// render.h: an Embree ray-traced, shaded picture of a triangle mesh: a white
// background, a headlight plus a soft key light from the upper left (jittered
// shadow rays, 2x2 supersampling per pixel by default), smooth normals when given,
// optional per-vertex colours (with a colour-bar legend drawn into the image), a
// checkerboard from per-corner UVs, and markers (small spheres, Embree point
// geometry). Framing is automatic from a bounding box: the camera looks along the
// box's thinnest axis with the middle axis up, turned by azimuth and elevation, at
// the nearest distance where the whole box fits (times the distance factor).
#ifndef OSDM_COMPARE_RENDER_H
#define OSDM_COMPARE_RENDER_H

#include <string>
#include <vector>

#include "distance.h"
#include "image.h"

namespace osdm_cmp {

struct Camera {
    double azimuth = 25, elevation = 20; // degrees
    double distance = 1.0;               // factor on the automatic distance
    double fov = 30;                     // vertical field of view, degrees
    int width = 800, height = 600;
    int supersample = 2;                 // per axis
};

struct Framing {
    double bmin[3] = {-1, -1, -1}, bmax[3] = {1, 1, 1};
    double center[3] = {0, 0, 0};
    double radius = 1;
    int depthAxis = 2, upAxis = 1, rightAxis = 0;
};
Framing autoFraming(const double bmin[3], const double bmax[3]);

struct RenderMesh {
    const double *P = nullptr;
    int nv = 0;
    const int *tri = nullptr;
    int nt = 0;
    const double *N = nullptr;        // 3 * nv unit normals: smooth shading; null: flat
    const float *color = nullptr;     // 3 * nv RGB in [0, 1]; null: base colour
    const double *cornerUV = nullptr; // 6 * nt: checkerboard of unit squares
    float base[3] = {0.78f, 0.80f, 0.86f};
};

struct Marker {
    double p[3];
    double radius; // model units
    float rgb[3];
};

struct Legend {
    double vmin = 0, vmax = 1;
    std::string title;
};

bool renderImage(const EmbreeDevice &dev, const RenderMesh &mesh, const std::vector<Marker> &markers,
                 const Camera &cam, const Framing &frame, const Legend *legend, Image *out, std::string *err);

// Legend drawn into an existing image (right edge), and the width it takes.
void drawLegend(Image &img, const Legend &legend);
int legendWidth(int height);

} // namespace osdm_cmp

#endif
