// image.cpp: RGB images, PNG through libpng's simplified API, a 5x7 font, viridis.
#include "image.h"

#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

namespace osdm_cmp {

void Image::set(int x, int y, const float c[3])
{
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    uint8_t *p = &rgb[3 * ((size_t)y * width + x)];
    for (int k = 0; k < 3; ++k) p[k] = (uint8_t)std::lround(std::min(1.0f, std::max(0.0f, c[k])) * 255.0f);
}

void Image::fillRect(int x0, int y0, int x1, int y1, const float c[3])
{
    for (int y = std::max(0, y0); y < std::min(height, y1); ++y)
        for (int x = std::max(0, x0); x < std::min(width, x1); ++x) set(x, y, c);
}

namespace {
// 5x7 glyphs, one string of 7 rows x 5 columns ('#' = on).
struct Glyph {
    char c;
    const char *rows[7];
};
const Glyph kFont[] = {
    {'0', {" ### ", "#   #", "#  ##", "# # #", "##  #", "#   #", " ### "}},
    {'1', {"  #  ", " ##  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "}},
    {'2', {" ### ", "#   #", "    #", "   # ", "  #  ", " #   ", "#####"}},
    {'3', {"#####", "   # ", "  #  ", "   # ", "    #", "#   #", " ### "}},
    {'4', {"   # ", "  ## ", " # # ", "#  # ", "#####", "   # ", "   # "}},
    {'5', {"#####", "#    ", "#### ", "    #", "    #", "#   #", " ### "}},
    {'6', {"  ## ", " #   ", "#    ", "#### ", "#   #", "#   #", " ### "}},
    {'7', {"#####", "    #", "   # ", "  #  ", " #   ", " #   ", " #   "}},
    {'8', {" ### ", "#   #", "#   #", " ### ", "#   #", "#   #", " ### "}},
    {'9', {" ### ", "#   #", "#   #", " ####", "    #", "   # ", " ##  "}},
    {'.', {"     ", "     ", "     ", "     ", "     ", " ##  ", " ##  "}},
    {',', {"     ", "     ", "     ", "     ", " ##  ", "  #  ", " #   "}},
    {'-', {"     ", "     ", "     ", "#####", "     ", "     ", "     "}},
    {'+', {"     ", "  #  ", "  #  ", "#####", "  #  ", "  #  ", "     "}},
    {':', {"     ", " ##  ", " ##  ", "     ", " ##  ", " ##  ", "     "}},
    {'/', {"     ", "    #", "   # ", "  #  ", " #   ", "#    ", "     "}},
    {'=', {"     ", "     ", "#####", "     ", "#####", "     ", "     "}},
    {'(', {"   # ", "  #  ", " #   ", " #   ", " #   ", "  #  ", "   # "}},
    {')', {" #   ", "  #  ", "   # ", "   # ", "   # ", "  #  ", " #   "}},
    {'%', {"##   ", "##  #", "   # ", "  #  ", " #   ", "#  ##", "   ##"}},
    {'_', {"     ", "     ", "     ", "     ", "     ", "     ", "#####"}},
    {'A', {" ### ", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"}},
    {'B', {"#### ", "#   #", "#   #", "#### ", "#   #", "#   #", "#### "}},
    {'C', {" ### ", "#   #", "#    ", "#    ", "#    ", "#   #", " ### "}},
    {'D', {"###  ", "#  # ", "#   #", "#   #", "#   #", "#  # ", "###  "}},
    {'E', {"#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#####"}},
    {'F', {"#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#    "}},
    {'G', {" ### ", "#   #", "#    ", "# ###", "#   #", "#   #", " ####"}},
    {'H', {"#   #", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"}},
    {'I', {" ### ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "}},
    {'J', {"  ###", "   # ", "   # ", "   # ", "   # ", "#  # ", " ##  "}},
    {'K', {"#   #", "#  # ", "# #  ", "##   ", "# #  ", "#  # ", "#   #"}},
    {'L', {"#    ", "#    ", "#    ", "#    ", "#    ", "#    ", "#####"}},
    {'M', {"#   #", "## ##", "# # #", "# # #", "#   #", "#   #", "#   #"}},
    {'N', {"#   #", "#   #", "##  #", "# # #", "#  ##", "#   #", "#   #"}},
    {'O', {" ### ", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "}},
    {'P', {"#### ", "#   #", "#   #", "#### ", "#    ", "#    ", "#    "}},
    {'Q', {" ### ", "#   #", "#   #", "#   #", "# # #", "#  # ", " ## #"}},
    {'R', {"#### ", "#   #", "#   #", "#### ", "# #  ", "#  # ", "#   #"}},
    {'S', {" ####", "#    ", "#    ", " ### ", "    #", "    #", "#### "}},
    {'T', {"#####", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  "}},
    {'U', {"#   #", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "}},
    {'V', {"#   #", "#   #", "#   #", "#   #", "#   #", " # # ", "  #  "}},
    {'W', {"#   #", "#   #", "#   #", "# # #", "# # #", "# # #", " # # "}},
    {'X', {"#   #", "#   #", " # # ", "  #  ", " # # ", "#   #", "#   #"}},
    {'Y', {"#   #", "#   #", " # # ", "  #  ", "  #  ", "  #  ", "  #  "}},
    {'Z', {"#####", "    #", "   # ", "  #  ", " #   ", "#    ", "#####"}},
};

const Glyph *glyph(char c)
{
    char u = (char)std::toupper((unsigned char)c);
    for (const Glyph &g : kFont)
        if (g.c == u) return &g;
    return nullptr;
}
} // namespace

int Image::text(int x, int y, const std::string &s, int scale, const float c[3])
{
    int x0 = x;
    for (char ch : s) {
        const Glyph *g = glyph(ch);
        if (g)
            for (int r = 0; r < 7; ++r)
                for (int q = 0; q < 5; ++q)
                    if (g->rows[r][q] == '#') fillRect(x + q * scale, y + r * scale, x + (q + 1) * scale, y + (r + 1) * scale, c);
        x += 6 * scale;
    }
    return x - x0;
}

bool writePNG(const Image &img, const std::string &path, std::string *err)
{
    png_image pi;
    std::memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    pi.width = (png_uint_32)img.width;
    pi.height = (png_uint_32)img.height;
    pi.format = PNG_FORMAT_RGB;
    if (!png_image_write_to_file(&pi, path.c_str(), 0, img.rgb.data(), 3 * img.width, nullptr)) {
        if (err) *err = path + ": cannot write PNG: " + pi.message;
        png_image_free(&pi);
        return false;
    }
    return true;
}

bool readPNG(const std::string &path, Image *img, std::string *err)
{
    png_image pi;
    std::memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&pi, path.c_str())) {
        if (err) *err = path + ": not a readable PNG: " + pi.message;
        return false;
    }
    pi.format = PNG_FORMAT_RGB;
    Image out((int)pi.width, (int)pi.height, 0);
    if (!png_image_finish_read(&pi, nullptr, out.rgb.data(), 3 * out.width, nullptr)) {
        if (err) *err = path + ": PNG decode failed: " + pi.message;
        png_image_free(&pi);
        return false;
    }
    *img = std::move(out);
    return true;
}

void colormap(double t, float c[3])
{
    static const float stops[9][3] = {{68, 1, 84},     {71, 44, 122},   {59, 81, 139},
                                      {44, 113, 142},  {33, 144, 141},  {39, 173, 129},
                                      {92, 200, 99},   {170, 220, 50},  {253, 231, 37}};
    if (!(t >= 0)) t = 0; // NaN too
    if (t > 1) t = 1;
    double x = t * 8;
    int i = std::min(7, (int)x);
    double f = x - i;
    for (int k = 0; k < 3; ++k) c[k] = (float)(((1 - f) * stops[i][k] + f * stops[i + 1][k]) / 255.0);
}

} // namespace osdm_cmp
