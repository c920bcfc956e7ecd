// result.cpp: JSON and table output of a comparison result, and its C accessors.
#include "result.h"

#include <cstdio>
#include <cstring>

namespace {
std::string jsonString(const std::string &s)
{
    std::string o = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += (char)c;
        } else if (c < 0x20) {
            char b[8];
            snprintf(b, sizeof b, "\\u%04x", c);
            o += b;
        } else {
            o += (char)c;
        }
    }
    return o + "\"";
}

std::string number(double v, bool integer)
{
    if (!std::isfinite(v)) return "null";
    char b[40];
    if (integer) snprintf(b, sizeof b, "%.0f", v);
    else snprintf(b, sizeof b, "%.9g", v);
    return b;
}
} // namespace

std::string osdm_compare_result::text(const std::string &k) const
{
    const Item *i = find(k);
    if (!i) return "n/a";
    if (i->isString) return i->str;
    if (!std::isfinite(i->num)) return "n/a";
    char b[40];
    if (i->isInteger) snprintf(b, sizeof b, "%.0f", i->num);
    else snprintf(b, sizeof b, "%.4g", i->num);
    return b;
}

void osdm_compare_result::buildJson()
{
    json = "{\n";
    for (size_t n = 0; n < items.size(); ++n) {
        const Item &i = items[n];
        json += "  " + jsonString(i.key) + ": " + (i.isString ? jsonString(i.str) : number(i.num, i.isInteger));
        json += n + 1 < items.size() ? ",\n" : "\n";
    }
    json += "}\n";
}

extern "C" {

void osdm_compare_result_destroy(osdm_compare_result *r) { delete r; }

const char *osdm_compare_result_json(const osdm_compare_result *r) { return r ? r->json.c_str() : "{}"; }

double osdm_compare_result_value(const osdm_compare_result *r, const char *key)
{
    return r && key ? r->value(key) : NAN;
}

osdm_status osdm_compare_result_spline_error(const osdm_compare_result *r, osdm_error *err)
{
    if (!r) return OSDM_ERR_INVALID_ARGUMENT;
    if (err) *err = r->splineError;
    return r->splineError.status;
}

osdm_status osdm_compare_result_atlas_pair_error(const osdm_compare_result *r, osdm_error *err)
{
    if (!r) return OSDM_ERR_INVALID_ARGUMENT;
    if (err) *err = r->atlasPairError;
    return r->atlasPairError.status;
}

const char *osdm_compare_result_warnings(const osdm_compare_result *r) { return r ? r->warnings.c_str() : ""; }

void osdm_compare_result_print_table(const osdm_compare_result *r, FILE *f)
{
    if (!r || !f) return;
    struct Row {
        const char *label, *spline, *loop;
    };
    static const Row rows[] = {
        {"non-C2 points", "non_c2_points_spline", "non_c2_points_loop"},
        {"Hausdorff to control mesh / diag", "hausdorff_spline_control", "hausdorff_loop_control"},
        {"max normal jump across edges (rad)", "normal_jump_max_spline", "normal_jump_max_loop"},
        {"max mean-curvature jump x diag", "mean_curvature_jump_max_spline", "mean_curvature_jump_max_loop"},
        {"construction (s)", "construction_seconds_spline", "construction_seconds_loop"},
        {"eval P+Du+Dv, 1 thread (points/s)", "eval_points_per_second_spline", "eval_points_per_second_loop"},
        {"eval P+Du+Dv, all threads (points/s)", "eval_points_per_second_spline_threads",
         "eval_points_per_second_loop_threads"},
    };
    fprintf(f, "%s: %s vertices, %s faces, genus %s, %s extraordinary vertices (Loop)\n",
            r->text("mesh").c_str(), r->text("vertices").c_str(), r->text("faces").c_str(), r->text("genus").c_str(),
            r->text("extraordinary_vertices").c_str());
    fprintf(f, "%-40s %14s %14s\n", "", "spline", "Loop");
    for (const Row &row : rows)
        fprintf(f, "%-40s %14s %14s\n", row.label, r->text(row.spline).c_str(), r->text(row.loop).c_str());
    fprintf(f, "%-40s %14s\n", "Hausdorff spline <-> Loop / diag", r->text("hausdorff_spline_loop").c_str());
    fprintf(f, "%-40s %14s\n", "RMS spline <-> Loop / diag", r->text("rms_spline_loop").c_str());
    fprintf(f, "%-40s %14s\n", "eval speed ratio spline / Loop", r->text("eval_speed_ratio").c_str());
    if (r->splineError.status != OSDM_OK) fprintf(f, "spline: unavailable: %s\n", r->splineError.message);
    if (r->find("atlas_pair_status")) {
        fprintf(f, "\n%-40s %14s %14s\n", "atlas pair (--cone-vs-holomorphic)", "holomorphic", "cone");
        static const Row pair[] = {
            {"singular points", "atlas_pair_singular_points_holomorphic", "atlas_pair_singular_points_cone"},
            {"largest cone angle (rad)", "atlas_pair_cone_angle_max_holomorphic", "atlas_pair_cone_angle_max_cone"},
            {"singular area fraction", "atlas_pair_singular_area_fraction_holomorphic",
             "atlas_pair_singular_area_fraction_cone"},
            {"max |H| near singular points x diag", "atlas_pair_abs_mean_curvature_max_near_singular_holomorphic",
             "atlas_pair_abs_mean_curvature_max_near_singular_cone"},
            {"95th percentile of |H| x diag", "atlas_pair_abs_mean_curvature_p95_sampled_holomorphic",
             "atlas_pair_abs_mean_curvature_p95_sampled_cone"},
            {"this -> the other, max / diag", "atlas_pair_holomorphic_to_cone_max",
             "atlas_pair_cone_to_holomorphic_max"},
        };
        for (const Row &row : pair)
            fprintf(f, "%-40s %14s %14s\n", row.label, r->text(row.spline).c_str(), r->text(row.loop).c_str());
        fprintf(f, "%-40s %14s\n", "Hausdorff holomorphic <-> cone / diag", r->text("atlas_pair_hausdorff").c_str());
        fprintf(f, "%-40s %14s\n", "RMS holomorphic <-> cone / diag", r->text("atlas_pair_rms").c_str());
        if (r->atlasPairError.status != OSDM_OK)
            fprintf(f, "atlas pair: unavailable: %s\n", r->atlasPairError.message);
    }
}

} // extern "C"
