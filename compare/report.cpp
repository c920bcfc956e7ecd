// report.cpp: the HTML page of a comparison.
#include "report.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "svgPlot.h"

namespace osdm_cmp {

std::string figureText(const char *f, double v)
{
    if (!std::isfinite(v)) return "n/a";
    char b[64];
    snprintf(b, sizeof b, f, v);
    return b;
}

bool makeDirectories(const std::string &dir, std::string *err)
{
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir)) {
        if (err) *err = dir + ": cannot create directory" + (ec ? ": " + ec.message() : std::string());
        return false;
    }
    return true;
}

namespace {

using Pairs = std::vector<std::pair<std::string, std::string>>;

void writeNotes(std::ostringstream &o, const std::vector<std::string> &notes)
{
    if (notes.empty()) return;
    o << "<ul class=\"note\">\n";
    for (const std::string &n : notes) o << "<li>" << htmlEscape(n) << "</li>\n";
    o << "</ul>\n";
}

void writeTable(std::ostringstream &o, const char *h, const char *heading, const std::vector<std::string> &columns,
                const std::vector<std::vector<std::string>> &rows)
{
    if (rows.empty()) return;
    o << "<" << h << ">" << heading << "</" << h << ">\n<table>\n<tr>";
    for (const std::string &c : columns) o << "<th>" << htmlEscape(c) << "</th>";
    o << "</tr>\n";
    for (const auto &row : rows) {
        o << "<tr>";
        for (const std::string &c : row) o << "<td>" << htmlEscape(c) << "</td>";
        o << "</tr>\n";
    }
    o << "</table>\n";
}

void writeImages(std::ostringstream &o, const char *h, const char *heading, const Pairs &images)
{
    if (images.empty()) return;
    o << "<" << h << ">" << heading << "</" << h << ">\n<div>\n";
    for (const auto &im : images)
        o << "<figure><img src=\"" << htmlEscape(im.first) << "\" alt=\"" << htmlEscape(im.second)
          << "\"><figcaption>" << htmlEscape(im.second) << "</figcaption></figure>\n";
    o << "</div>\n";
}

void writePlots(std::ostringstream &o, const char *h, const char *heading, const Pairs &plots)
{
    if (plots.empty()) return;
    o << "<" << h << ">" << heading << "</" << h << ">\n<div>\n";
    for (const auto &p : plots)
        o << "<figure>" << p.first << "<figcaption>" << htmlEscape(p.second) << "</figcaption></figure>\n";
    o << "</div>\n";
}

bool imageInDir(const std::string &dir, const std::string &file)
{
    return file.find('/') == std::string::npos && std::filesystem::is_regular_file(dir + "/" + file);
}

} // namespace

bool writeReport(const std::string &dir, const ReportData &r, std::string *err)
{
    if (!makeDirectories(dir, err)) return false;
    std::vector<std::string> files;
    for (const auto &im : r.images) files.push_back(im.first);
    for (const ReportSection &sec : r.sections)
        for (const auto &im : sec.images) files.push_back(im.first);
    for (const std::string &file : files) {
        if (!imageInDir(dir, file)) {
            if (err) *err = "report: image " + file + " is not a file in " + dir;
            return false;
        }
    }
    std::ostringstream o;
    o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << htmlEscape(r.title)
      << "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:24px;color:#222;max-width:1400px}\n"
         "table{border-collapse:collapse;margin:12px 0}\n"
         "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right;font-size:13px}\n"
         "th{background:#eee}\ntd:first-child,th:first-child{text-align:left}\n"
         "figure{display:inline-block;margin:8px;vertical-align:top}\n"
         "figcaption{font-size:13px;max-width:520px}\nimg{max-width:520px;border:1px solid #ccc}\n"
         ".note{font-size:13px;color:#555}\n</style>\n</head>\n<body>\n";
    o << "<h1>" << htmlEscape(r.title) << "</h1>\n<p>";
    for (size_t i = 0; i < r.header.size(); ++i)
        o << (i ? " &middot; " : "") << "<b>" << htmlEscape(r.header[i].first) << "</b> "
          << htmlEscape(r.header[i].second);
    o << "</p>\n";
    writeNotes(o, r.notes);
    writeTable(o, "h2", "Figures", r.tableColumns, r.table);
    writeImages(o, "h2", "Renders", r.images);
    writePlots(o, "h2", "Plots", r.plots);
    for (const ReportSection &sec : r.sections) {
        o << "<h2>" << htmlEscape(sec.title) << "</h2>\n";
        writeNotes(o, sec.notes);
        writeTable(o, "h3", "Figures", sec.tableColumns, sec.table);
        writeImages(o, "h3", "Renders", sec.images);
        writePlots(o, "h3", "Plots", sec.plots);
    }
    if (!r.extra.empty()) {
        o << "<h2>All figures</h2>\n<table>\n<tr><th>key</th><th>value</th></tr>\n";
        for (const auto &kv : r.extra)
            o << "<tr><td>" << htmlEscape(kv.first) << "</td><td>" << htmlEscape(kv.second) << "</td></tr>\n";
        o << "</table>\n";
    }
    o << "</body>\n</html>\n";
    std::string path = dir + "/index.html";
    std::ofstream f(path, std::ios::binary);
    f << o.str();
    f.close();
    if (!f) {
        if (err) *err = path + ": cannot write";
        return false;
    }
    return true;
}

std::vector<std::string> htmlReferences(const std::string &html)
{
    std::vector<std::string> refs;
    auto lower = [](char c) { return (char)std::tolower((unsigned char)c); };
    for (size_t i = 0; i < html.size(); ++i) {
        for (const char *attr : {"src", "href"}) {
            size_t n = std::char_traits<char>::length(attr);
            if (i + n + 1 >= html.size()) continue;
            bool match = true;
            for (size_t k = 0; k < n; ++k)
                if (lower(html[i + k]) != attr[k]) match = false;
            if (!match) continue;
            if (i > 0 && (std::isalnum((unsigned char)html[i - 1]) || html[i - 1] == '-'))
                continue; // part of another attribute name (xlink:href still counts)
            size_t j = i + n;
            while (j < html.size() && std::isspace((unsigned char)html[j])) ++j;
            if (j >= html.size() || html[j] != '=') continue;
            ++j;
            while (j < html.size() && std::isspace((unsigned char)html[j])) ++j;
            if (j >= html.size()) continue;
            std::string v;
            if (html[j] == '"' || html[j] == '\'') {
                char q = html[j++];
                while (j < html.size() && html[j] != q) v += html[j++];
            } else {
                while (j < html.size() && !std::isspace((unsigned char)html[j]) && html[j] != '>') v += html[j++];
            }
            refs.push_back(v);
        }
    }
    return refs;
}

} // namespace osdm_cmp
