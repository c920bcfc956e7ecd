// report.h: DIR/index.html of a comparison: the figures as a table, PNG renders
// (files the caller wrote into DIR, referenced by bare file name), inline SVG
// plots and notes, then further sections (a title each, with their own notes,
// table, renders and plots). No scripts, styles inline, no external assets, so it opens
// from disk. htmlReferences lists every src= / href= value of a page (the test
// that the report references only files it wrote uses it).
#ifndef OSDM_COMPARE_REPORT_H
#define OSDM_COMPARE_REPORT_H

#include <string>
#include <utility>
#include <vector>

namespace osdm_cmp {

// A part of the page under its own heading (e.g. the atlas pair of
// `osdm compare --cone-vs-holomorphic`), written after the main plots.
struct ReportSection {
    std::string title;
    std::vector<std::string> notes;
    std::vector<std::string> tableColumns;
    std::vector<std::vector<std::string>> table;
    std::vector<std::pair<std::string, std::string>> images; // file name in DIR, caption
    std::vector<std::pair<std::string, std::string>> plots;  // SVG text, caption
};

struct ReportData {
    std::string title;
    std::vector<std::pair<std::string, std::string>> header;        // short facts under the title
    std::vector<std::vector<std::string>> table;                    // rows: figure, spline, loop, note...
    std::vector<std::string> tableColumns;
    std::vector<std::pair<std::string, std::string>> images;        // file name in DIR, caption
    std::vector<std::pair<std::string, std::string>> plots;         // SVG text, caption
    std::vector<std::string> notes;
    std::vector<ReportSection> sections;
    std::vector<std::pair<std::string, std::string>> extra;         // key, value: every figure
};

// Writes DIR/index.html (creating DIR); fails when an image it references is not a file in DIR.
bool writeReport(const std::string &dir, const ReportData &r, std::string *err);

std::vector<std::string> htmlReferences(const std::string &html);

// A figure for the page: v by the printf format f, or "n/a" when v is not finite.
std::string figureText(const char *f, double v);

// mkdir -p
bool makeDirectories(const std::string &dir, std::string *err);

} // namespace osdm_cmp

#endif
