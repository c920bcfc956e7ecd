// svgPlot.cpp: histogram, line and bar plots as inline SVG text.
#include "svgPlot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace osdm_cmp {

std::string htmlEscape(const std::string &s)
{
    std::string o;
    for (char c : s) {
        switch (c) {
        case '&': o += "&amp;"; break;
        case '<': o += "&lt;"; break;
        case '>': o += "&gt;"; break;
        case '"': o += "&quot;"; break;
        default: o += c;
        }
    }
    return o;
}

namespace {
const int W = 520, H = 320, L = 80, Rm = 20, T = 34, B = 50; // L: room for the y label and "%.2e" ticks

std::string num(double v)
{
    char b[32];
    if (v == 0) return "0";
    double a = std::fabs(v);
    if (a >= 1e-2 && a < 1e4) snprintf(b, sizeof b, "%.3g", v);
    else snprintf(b, sizeof b, "%.2e", v);
    return b;
}

struct Frame {
    double x0, x1, y0, y1;
    double px(double x) const { return L + (x - x0) / (x1 - x0) * (W - L - Rm); }
    double py(double y) const { return H - B - (y - y0) / (y1 - y0) * (H - T - B); }
};

void header(std::ostringstream &o, const std::string &title)
{
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
      << " " << H << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
      << "<rect width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n"
      << "<text x=\"" << W / 2 << "\" y=\"18\" text-anchor=\"middle\" font-size=\"13\">" << htmlEscape(title)
      << "</text>\n";
}

void axes(std::ostringstream &o, const Frame &f, const std::string &xl, const std::string &yl)
{
    o << "<g stroke=\"#333\" fill=\"none\"><line x1=\"" << L << "\" y1=\"" << H - B << "\" x2=\"" << W - Rm
      << "\" y2=\"" << H - B << "\"/><line x1=\"" << L << "\" y1=\"" << T << "\" x2=\"" << L << "\" y2=\"" << H - B
      << "\"/></g>\n";
    for (int i = 0; i <= 4; ++i) {
        double x = f.x0 + (f.x1 - f.x0) * i / 4, y = f.y0 + (f.y1 - f.y0) * i / 4;
        // the last x tick ends at the axis end: centred, a wide label would leave the SVG
        o << "<text x=\"" << f.px(x) << "\" y=\"" << H - B + 15 << "\" text-anchor=\"" << (i == 4 ? "end" : "middle")
          << "\">" << num(x)
          << "</text>\n";
        o << "<text x=\"" << L - 5 << "\" y=\"" << f.py(y) + 4 << "\" text-anchor=\"end\">" << num(y) << "</text>\n";
        o << "<line x1=\"" << L << "\" y1=\"" << f.py(y) << "\" x2=\"" << W - Rm << "\" y2=\"" << f.py(y)
          << "\" stroke=\"#ddd\"/>\n";
    }
    o << "<text x=\"" << (L + W - Rm) / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">" << htmlEscape(xl)
      << "</text>\n";
    o << "<text x=\"14\" y=\"" << (T + H - B) / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 14 "
      << (T + H - B) / 2 << ")\">" << htmlEscape(yl) << "</text>\n";
}

void legend(std::ostringstream &o, const std::vector<std::string> &names, const std::vector<std::string> &colors)
{
    for (size_t i = 0; i < names.size(); ++i) {
        int y = T + 6 + 16 * (int)i;
        o << "<rect x=\"" << W - Rm - 130 << "\" y=\"" << y << "\" width=\"12\" height=\"10\" fill=\""
          << htmlEscape(colors[i % colors.size()]) << "\"/><text x=\"" << W - Rm - 112 << "\" y=\"" << y + 9
          << "\">" << htmlEscape(names[i]) << "</text>\n";
    }
}
} // namespace

std::string svgHistogram(const std::vector<std::vector<double>> &data, const std::vector<std::string> &names,
                         const std::vector<std::string> &colors, int bins, const std::string &title,
                         const std::string &xlabel)
{
    std::ostringstream o;
    header(o, title);
    // range up to the 99.9th percentile of all values; larger ones go to the last bin
    std::vector<double> all;
    for (const auto &d : data)
        for (double v : d)
            if (std::isfinite(v)) all.push_back(v);
    double hi = 0, top = 0;
    if (!all.empty()) {
        size_t k = (size_t)(0.999 * (double)(all.size() - 1));
        std::nth_element(all.begin(), all.begin() + (long)k, all.end());
        hi = all[k];
        top = *std::max_element(all.begin(), all.end());
    }
    if (!(hi > 0)) hi = top > 0 ? top : 1;
    std::string xl = xlabel;
    if (top > hi) xl += " (last bin: up to " + num(top) + ")";
    bins = std::max(1, bins);
    std::vector<std::vector<double>> frac(data.size(), std::vector<double>(bins, 0.0));
    double ymax = 0;
    for (size_t s = 0; s < data.size(); ++s) {
        int n = 0;
        for (double v : data[s])
            if (std::isfinite(v)) {
                frac[s][std::min(bins - 1, (int)(v / hi * bins))] += 1;
                ++n;
            }
        for (double &f : frac[s]) {
            f = n ? f / n : 0;
            ymax = std::max(ymax, f);
        }
    }
    Frame f{0, hi, 0, ymax > 0 ? ymax * 1.05 : 1};
    axes(o, f, xl, "fraction of samples");
    for (size_t s = 0; s < data.size(); ++s) {
        o << "<path fill=\"none\" stroke-width=\"1.5\" stroke=\"" << htmlEscape(colors[s % colors.size()])
          << "\" d=\"M" << f.px(0) << " " << f.py(0);
        for (int b = 0; b < bins; ++b) {
            double x0 = hi * b / bins, x1 = hi * (b + 1) / bins;
            o << " L" << f.px(x0) << " " << f.py(frac[s][b]) << " L" << f.px(x1) << " " << f.py(frac[s][b]);
        }
        o << " L" << f.px(hi) << " " << f.py(0) << "\"/>\n";
    }
    legend(o, names, colors);
    o << "</svg>\n";
    return o.str();
}

std::string svgLines(const std::vector<Series> &series, const std::string &title, const std::string &xlabel,
                     const std::string &ylabel)
{
    std::ostringstream o;
    header(o, title);
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (const Series &s : series)
        for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
            if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
                x0 = std::min(x0, s.x[i]);
                x1 = std::max(x1, s.x[i]);
                y0 = std::min(y0, s.y[i]);
                y1 = std::max(y1, s.y[i]);
            }
    if (!(x1 > x0)) {
        x0 = 0;
        x1 = 1;
    }
    if (!(y1 > y0)) {
        y0 = std::isfinite(y0) ? y0 - 1 : 0;
        y1 = y0 + 2;
    }
    double pad = 0.05 * (y1 - y0);
    Frame f{x0, x1, y0 - pad, y1 + pad};
    axes(o, f, xlabel, ylabel);
    std::vector<std::string> names, colors;
    for (const Series &s : series) {
        names.push_back(s.name);
        colors.push_back(s.color);
        o << "<path fill=\"none\" stroke-width=\"1.6\" stroke=\"" << htmlEscape(s.color) << "\" d=\"";
        bool pen = false;
        for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
                pen = false;
                continue;
            }
            o << (pen ? " L" : " M") << f.px(s.x[i]) << " " << f.py(s.y[i]);
            pen = true;
        }
        o << "\"/>\n";
    }
    legend(o, names, colors);
    o << "</svg>\n";
    return o.str();
}

std::string svgBars(const std::vector<std::string> &labels, const std::vector<double> &values,
                    const std::vector<std::string> &colors, const std::string &title, const std::string &ylabel)
{
    std::ostringstream o;
    header(o, title);
    double ymax = 0;
    for (double v : values)
        if (std::isfinite(v)) ymax = std::max(ymax, v);
    Frame f{0, 1, 0, ymax > 0 ? ymax * 1.1 : 1};
    o << "<g stroke=\"#333\"><line x1=\"" << L << "\" y1=\"" << H - B << "\" x2=\"" << W - Rm << "\" y2=\"" << H - B
      << "\"/><line x1=\"" << L << "\" y1=\"" << T << "\" x2=\"" << L << "\" y2=\"" << H - B << "\"/></g>\n";
    for (int i = 0; i <= 4; ++i) {
        double y = f.y1 * i / 4;
        o << "<text x=\"" << L - 5 << "\" y=\"" << f.py(y) + 4 << "\" text-anchor=\"end\">" << num(y) << "</text>\n"
          << "<line x1=\"" << L << "\" y1=\"" << f.py(y) << "\" x2=\"" << W - Rm << "\" y2=\"" << f.py(y)
          << "\" stroke=\"#ddd\"/>\n";
    }
    o << "<text x=\"14\" y=\"" << (T + H - B) / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 14 "
      << (T + H - B) / 2 << ")\">" << htmlEscape(ylabel) << "</text>\n";
    const size_t n = labels.size();
    const double slot = n ? (double)(W - L - Rm) / n : 1;
    for (size_t i = 0; i < n; ++i) {
        double v = i < values.size() && std::isfinite(values[i]) ? values[i] : 0;
        double x = L + slot * i + slot * 0.15, w = slot * 0.7;
        o << "<rect x=\"" << x << "\" y=\"" << f.py(v) << "\" width=\"" << w << "\" height=\"" << f.py(0) - f.py(v)
          << "\" fill=\"" << htmlEscape(colors[i % colors.size()]) << "\"/>\n"
          << "<text x=\"" << x + w / 2 << "\" y=\"" << f.py(v) - 4 << "\" text-anchor=\"middle\">"
          << (i < values.size() && std::isfinite(values[i]) ? num(values[i]) : std::string("n/a")) << "</text>\n"
          << "<text x=\"" << x + w / 2 << "\" y=\"" << H - B + 15 << "\" text-anchor=\"middle\">"
          << htmlEscape(labels[i]) << "</text>\n";
    }
    o << "</svg>\n";
    return o.str();
}

} // namespace osdm_cmp
