// image.h: an 8-bit RGB image, PNG in and out (libpng's simplified API), and the
// few drawing primitives the renders need: filled rectangles, a 5x7 bitmap font,
// and the colour map (viridis, 9 stops, linear in between).
#ifndef OSDM_COMPARE_IMAGE_H
#define OSDM_COMPARE_IMAGE_H

#include <cstdint>
#include <string>
#include <vector>

namespace osdm_cmp {

struct Image {
    int width = 0, height = 0;
    std::vector<uint8_t> rgb; // 3 * width * height, rows top to bottom
    Image() = default;
    Image(int w, int h, uint8_t fill = 255) : width(w), height(h), rgb(3 * (size_t)w * h, fill) {}
    void set(int x, int y, const float c[3]);
    void fillRect(int x0, int y0, int x1, int y1, const float c[3]); // [x0, x1) x [y0, y1), clipped
    // Text in the 5x7 font, scale s pixels per font pixel; returns the width drawn.
    int text(int x, int y, const std::string &s, int scale, const float c[3]);
    static int textWidth(const std::string &s, int scale) { return (int)s.size() * 6 * scale; }
};

bool writePNG(const Image &img, const std::string &path, std::string *err);
bool readPNG(const std::string &path, Image *img, std::string *err);

// t in [0, 1] (clamped) to a colour in [0, 1]^3.
void colormap(double t, float c[3]);

} // namespace osdm_cmp

#endif
