// swap_check.cpp: the swap example's CTest driver. For each mesh it runs both builds
// of swap_example (OpenSubdiv and osd_manifold), reads their point files and checks:
//   1. the osd_manifold build's Far, Osd and Bfr paths agree: P to 1e-6 of the
//      bounding-box diagonal; Du, Dv of Far and Osd to 1e-5 of it (float sums of
//      ~70 terms of a larger magnitude);
//   2. they agree with the C core (osdm_spline_evaluate on the same mesh, same
//      (face, u, v), double precision): P to 1e-6, Du and Dv to 1e-5 of the diagonal;
//   3. the OpenSubdiv (Loop) and osd_manifold (spline) surfaces at the same
//      (face, u, v) are within 5 % of the diagonal of each other, away from the
//      singular points: faces sharing a vertex with a face the spline does not
//      cover (the unfilled singular disks) are reported separately, not asserted.
// usage: swap_check OPENSUBDIV_EXE OSD_MANIFOLD_EXE WORKDIR RATE MESH...
#include "osd_manifold/meshFile.h"
#include "osdm/osdm_mesh.h"
#include "osdm/osdm_spline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

struct Point {
    int face;
    float u, v;
    double c[21]; // P_far P_osd P_bfr Du_far Dv_far Du_osd Dv_osd
};

bool readPoints(std::string const &path, std::vector<Point> &pts)
{
    std::ifstream in(path);
    if (!in) return false;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream ls(line);
        Point p;
        ls >> p.face >> p.u >> p.v;
        for (double &x : p.c) ls >> x;
        if (!ls) return false;
        pts.push_back(p);
    }
    return true;
}

double dist3(double const *a, double const *b)
{
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

} // namespace

int main(int argc, char **argv)
{
    if (argc < 6) {
        std::fprintf(stderr, "usage: %s OPENSUBDIV_EXE OSD_MANIFOLD_EXE WORKDIR RATE MESH...\n", argv[0]);
        return 1;
    }
    const double tolP = 1e-6, tolD = 1e-5, maxDistance = 0.05;
    std::string exeOsd = argv[1], exeOsdm = argv[2], work = argv[3];
    int rate = std::atoi(argv[4]);
    int failures = 0;
    std::printf("P / D (Du, Dv) columns: max distances within the osd_manifold build and to the C core; loop:\n"
                "spline vs Loop at the same (face, u, v), max away from / next to the uncovered or filled (singular) faces,\n"
                "RMS over all. All relative to the bounding-box diagonal.\n");
    std::printf("%-16s %6s %9s %9s %9s %9s %9s %9s %9s %9s\n", "mesh", "points", "P far-osd", "P far-bfr",
                "D far-osd", "P core", "D core", "loop max", "near sing", "loop rms");
    for (int m = 5; m < argc; ++m) {
        std::string mesh = argv[m];
        std::string name = mesh.substr(mesh.find_last_of('/') + 1);
        std::string outA = work + "/swap_opensubdiv_" + name + ".txt", outB = work + "/swap_osd_manifold_" + name + ".txt";
        std::string cmdA = "\"" + exeOsd + "\" \"" + mesh + "\" " + std::to_string(rate) + " \"" + outA + "\"";
        std::string cmdB = "\"" + exeOsdm + "\" \"" + mesh + "\" " + std::to_string(rate) + " \"" + outB + "\"";
        if (std::system(cmdA.c_str()) != 0 || std::system(cmdB.c_str()) != 0) {
            std::printf("%s: an example program failed\n", name.c_str());
            ++failures;
            continue;
        }
        std::vector<Point> A, B;
        if (!readPoints(outA, A) || !readPoints(outB, B) || B.empty()) {
            std::printf("%s: unreadable or empty output\n", name.c_str());
            ++failures;
            continue;
        }

        // The mesh as the programs saw it (float positions), for the diagonal and the core.
        osdm_mesh_arrays arr;
        osdm_error err;
        if (osdm_read_mesh_file(mesh.c_str(), NULL, &arr, &err) != OSDM_OK) {
            std::printf("%s: %s\n", name.c_str(), err.message);
            ++failures;
            continue;
        }
        std::vector<double> pos((size_t)arr.num_vertices * 3);
        double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
        for (size_t i = 0; i < pos.size(); ++i) {
            pos[i] = (double)(float)arr.positions[i];
            lo[i % 3] = std::min(lo[i % 3], pos[i]);
            hi[i % 3] = std::max(hi[i % 3], pos[i]);
        }
        double diag = dist3(lo, hi);
        osdm_mesh_desc md = {arr.num_vertices, pos.data(), arr.num_faces, arr.face_sizes, arr.face_vertices};
        osdm_mesh *om = NULL;
        osdm_spline *sp = NULL;
        osdm_spline_options so;
        osdm_spline_options_default(&so);
        bool coreOk = osdm_mesh_create(&md, &om, &err) == OSDM_OK && osdm_spline_create(om, &so, &sp, &err) == OSDM_OK;
        osdm_mesh_arrays_free(&arr);
        if (!coreOk) {
            std::printf("%s: core: %s\n", name.c_str(), err.message);
            osdm_mesh_destroy(om);
            ++failures;
            continue;
        }

        // 1. Far / Osd / Bfr within the osd_manifold build.
        double farOsd = 0, farBfr = 0, d1 = 0;
        for (Point const &p : B) {
            farOsd = std::max(farOsd, dist3(p.c, p.c + 3));
            farBfr = std::max(farBfr, dist3(p.c, p.c + 6));
            d1 = std::max(d1, std::max(dist3(p.c + 9, p.c + 15), dist3(p.c + 12, p.c + 18)));
        }
        farOsd /= diag;
        farBfr /= diag;
        d1 /= diag;

        // 2. Against the core at the same (face, u, v).
        int n = (int)B.size();
        std::vector<int> faces((size_t)n);
        std::vector<double> uv((size_t)n * 2), ctrl((size_t)osdm_spline_num_control_points(sp) * 3),
            P((size_t)n * 3), Du((size_t)n * 3), Dv((size_t)n * 3);
        for (int i = 0; i < n; ++i) {
            faces[(size_t)i] = B[(size_t)i].face;
            uv[(size_t)(2 * i)] = B[(size_t)i].u;
            uv[(size_t)(2 * i + 1)] = B[(size_t)i].v;
        }
        osdm_spline_control_values(sp, pos.data(), 3, ctrl.data(), NULL);
        osdm_eval_output eo = {P.data(), Du.data(), Dv.data(), NULL, NULL, NULL};
        double vsCore = 0, vsCoreD = 0;
        if (osdm_spline_evaluate(sp, n, faces.data(), uv.data(), ctrl.data(), 3, &eo, 0, &err) != OSDM_OK) {
            std::printf("%s: core evaluation: %s\n", name.c_str(), err.message);
            vsCore = vsCoreD = 1;
        } else {
            for (int i = 0; i < n; ++i) {
                vsCore = std::max(vsCore, dist3(B[(size_t)i].c, &P[(size_t)(3 * i)]));
                vsCoreD = std::max(vsCoreD, dist3(B[(size_t)i].c + 9, &Du[(size_t)(3 * i)]));
                vsCoreD = std::max(vsCoreD, dist3(B[(size_t)i].c + 12, &Dv[(size_t)(3 * i)]));
            }
            vsCore /= diag;
            vsCoreD /= diag;
        }
        // Faces next to the spline's uncovered faces and singular-disk fills (singular neighbourhoods).
        int ntri = osdm_mesh_num_triangles(om);
        int const *tri = osdm_mesh_triangles(om);
        std::vector<char> rimVertex((size_t)osdm_mesh_num_vertices(om), 0), nearSingular((size_t)ntri, 0);
        int uncovered = 0;
        for (int f = 0; f < ntri; ++f)
            if (osdm_spline_patch_type(sp, f) != OSDM_PATCH_SPLINE) {
                uncovered += !osdm_spline_face_evaluable(sp, f);
                for (int k = 0; k < 3; ++k) rimVertex[(size_t)tri[3 * f + k]] = 1;
            }
        for (int f = 0; f < ntri; ++f)
            for (int k = 0; k < 3; ++k)
                if (rimVertex[(size_t)tri[3 * f + k]]) nearSingular[(size_t)f] = 1;
        osdm_spline_destroy(sp);
        osdm_mesh_destroy(om);

        // 3. Loop vs spline at the same (face, u, v).
        std::map<std::tuple<int, float, float>, Point const *> loop;
        for (Point const &p : A) loop[std::make_tuple(p.face, p.u, p.v)] = &p;
        double dmax = 0, dmaxNear = 0, dsum = 0;
        int matched = 0;
        for (Point const &p : B) {
            auto it = loop.find(std::make_tuple(p.face, p.u, p.v));
            if (it == loop.end()) continue;
            double d = dist3(p.c, it->second->c) / diag;
            if (nearSingular[(size_t)p.face])
                dmaxNear = std::max(dmaxNear, d);
            else
                dmax = std::max(dmax, d);
            dsum += d * d;
            ++matched;
        }
        double drms = matched ? std::sqrt(dsum / matched) : 1;

        std::printf("%-16s %6d %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e   (%d of %d Loop points, %d faces "
                    "uncovered)\n",
                    name.c_str(), n, farOsd, farBfr, d1, vsCore, vsCoreD, dmax, dmaxNear, drms, matched, (int)A.size(),
                    uncovered);
        bool ok = farOsd <= tolP && farBfr <= tolP && d1 <= tolD && vsCore <= tolP && vsCoreD <= tolD &&
                  dmax <= maxDistance && matched > 0;
        if (!ok) {
            std::printf("%s: FAILED (P <= %g, derivatives <= %g, Loop distance <= %g of the diagonal)\n",
                        name.c_str(), tolP, tolD, maxDistance);
            ++failures;
        }
    }
    return failures ? 1 : 0;
}
