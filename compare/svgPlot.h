// svgPlot.h: small self-contained SVG plots for the report (no scripts, no
// external fonts or files): a histogram (up to the 99.9th percentile, the rest in
// its last bin), a line plot with several series (NaN breaks a line) and a bar chart.
#ifndef OSDM_COMPARE_SVGPLOT_H
#define OSDM_COMPARE_SVGPLOT_H

#include <string>
#include <vector>

namespace osdm_cmp {

struct Series {
    std::string name;
    std::vector<double> x, y;
    std::string color; // "#rrggbb"
};

std::string svgHistogram(const std::vector<std::vector<double>> &data, const std::vector<std::string> &names,
                         const std::vector<std::string> &colors, int bins, const std::string &title,
                         const std::string &xlabel);
std::string svgLines(const std::vector<Series> &series, const std::string &title, const std::string &xlabel,
                     const std::string &ylabel);
std::string svgBars(const std::vector<std::string> &labels, const std::vector<double> &values,
                    const std::vector<std::string> &colors, const std::string &title, const std::string &ylabel);

std::string htmlEscape(const std::string &s);

} // namespace osdm_cmp

#endif
