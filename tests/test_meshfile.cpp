// test_meshfile.cpp: osdm_read_mesh_file (osd_manifold/meshFile.h): PLY (ASCII, binary
// little / big endian) and STL (ASCII, binary) through OpenMesh, written by the test;
// welding of STL soup, hostile and truncated PLY, non-manifold input kept for the
// validation, extension dispatch and its errors, and OBJ/OFF giving exactly what the
// direct core readers give.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "osd_manifold/meshFile.h"
#include "osdm/osdm_io.h"
#include "osdm/osdm_mesh.h"

#ifdef OSDM_HAVE_OPENMESH
#include <OpenMesh/Core/System/omstream.hh>
#endif

// last: cmocka defines macros (fail, ...) that clash with the C++ library
extern "C" {
#include <cmocka.h>
}

namespace {

std::string g_dir;

std::string path(const std::string &name) { return g_dir + "/" + name; }

void writeFile(const std::string &p, const std::string &data)
{
    FILE *f = std::fopen(p.c_str(), "wb");
    assert_non_null(f);
    assert_int_equal(std::fwrite(data.data(), 1, data.size(), f), data.size());
    std::fclose(f);
}

void assertContains(const char *hay, const char *needle)
{
    if (!std::strstr(hay, needle)) fail_msg("'%s' does not contain '%s'", hay, needle);
}

struct Arrays {
    osdm_mesh_arrays a{};
    osdm_error err{};
    osdm_status st = OSDM_OK;
    Arrays() = default;
    Arrays(const Arrays &) = delete;
    Arrays &operator=(const Arrays &) = delete;
    ~Arrays() { osdm_mesh_arrays_free(&a); }
    osdm_status read(const std::string &p, const osdm_read_limits *lim = nullptr)
    {
        osdm_mesh_arrays_free(&a);
        std::memset(&err, 0, sizeof err);
        st = osdm_read_mesh_file(p.c_str(), lim, &a, &err);
        if (st != OSDM_OK) {
            assert_int_equal(a.num_vertices, 0);
            assert_int_equal(a.num_faces, 0);
            assert_null(a.positions);
            assert_null(a.face_sizes);
            assert_null(a.face_vertices);
            assert_int_equal(err.status, st);
            assert_true(std::strlen(err.message) > 0);
            assert_null(std::strchr(err.message, '\n'));
        }
        return st;
    }
};

const float kTetP[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const int kTetF[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

const float kCubeP[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const int kCubeQ[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

[[maybe_unused]] void assertTetra(const osdm_mesh_arrays &a)
{
    assert_int_equal(a.num_vertices, 4);
    assert_int_equal(a.num_faces, 4);
    for (int v = 0; v < 4; v++)
        for (int c = 0; c < 3; c++) assert_true(a.positions[3 * v + c] == kTetP[v][c]);
    for (int f = 0; f < 4; f++) {
        assert_int_equal(a.face_sizes[f], 3);
        for (int k = 0; k < 3; k++) assert_int_equal(a.face_vertices[3 * f + k], kTetF[f][k]);
    }
}

void assertCubeQuads(const osdm_mesh_arrays &a)
{
    assert_int_equal(a.num_vertices, 8);
    assert_int_equal(a.num_faces, 6);
    for (int v = 0; v < 8; v++)
        for (int c = 0; c < 3; c++) assert_true(a.positions[3 * v + c] == kCubeP[v][c]);
    for (int f = 0; f < 6; f++) {
        assert_int_equal(a.face_sizes[f], 4);
        for (int k = 0; k < 4; k++) assert_int_equal(a.face_vertices[4 * f + k], kCubeQ[f][k]);
    }
}

// ---- binary helpers -------------------------------------------------------

// [[maybe_unused]]: builds without OpenMesh only check that PLY/STL are refused.
template <typename T> void put(std::string &s, T v, bool big)
{
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T)); // the host is little endian (x86-64)
    if (big)
        for (size_t i = 0; i < sizeof(T); i++) s.push_back((char)b[sizeof(T) - 1 - i]);
    else
        s.append((const char *)b, sizeof(T));
}

[[maybe_unused]] std::string tetraPlyAscii()
{
    std::string s = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
    for (auto &p : kTetP) s += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    for (auto &f : kTetF) s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
    return s;
}

// A binary cube with what trips OpenMesh's own reader: a comment right before
// end_header, double colours, a texcoord list on the faces, an extra element.
[[maybe_unused]] std::string cubePlyBinary(bool big)
{
    std::string s = std::string("ply\r\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\r\ncomment made by test_meshfile\r\nobj_info element property\r\n"
                    "element vertex 8\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n"
                    "property double red\r\nproperty int16 quality\r\n"
                    "element face 6\r\nproperty uchar flags\r\nproperty list uint8 uint16 vertex_indices\r\n"
                    "property list int float texcoord\r\n"
                    "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
                    "comment just before end_header\r\nend_header\r\n";
    for (auto &p : kCubeP) {
        for (int c = 0; c < 3; c++) put<double>(s, p[c], big);
        put<double>(s, 0.75, big);
        put<int16_t>(s, -7, big);
    }
    for (auto &q : kCubeQ) {
        put<uint8_t>(s, 1, big);
        put<uint8_t>(s, 4, big);
        for (int k = 0; k < 4; k++) put<uint16_t>(s, (uint16_t)q[k], big);
        put<int32_t>(s, 8, big);
        for (int k = 0; k < 8; k++) put<float>(s, 0.5f, big);
    }
    put<int32_t>(s, 0, big);
    put<int32_t>(s, 1, big);
    return s;
}

[[maybe_unused]] std::string stlAscii(const std::vector<std::array<std::array<float, 3>, 3>> &tris)
{
    std::string s = "solid test\n";
    char line[200];
    for (auto &t : tris) {
        s += "  facet normal 0 0 0\n    outer loop\n";
        for (auto &v : t) {
            std::snprintf(line, sizeof line, "      vertex %.9g %.9g %.9g\n", v[0], v[1], v[2]);
            s += line;
        }
        s += "    endloop\n  endfacet\n";
    }
    return s + "endsolid test\n";
}

[[maybe_unused]] std::string stlBinary(const std::vector<std::array<std::array<float, 3>, 3>> &tris)
{
    std::string s(80, ' ');
    std::memcpy(&s[0], "binary STL from test_meshfile", 29);
    put<uint32_t>(s, (uint32_t)tris.size(), false);
    for (auto &t : tris) {
        for (int c = 0; c < 3; c++) put<float>(s, 0.0f, false);
        for (auto &v : t)
            for (int c = 0; c < 3; c++) put<float>(s, v[c], false);
        put<uint16_t>(s, 0, false);
    }
    return s;
}

using Soup = std::vector<std::array<std::array<float, 3>, 3>>;

[[maybe_unused]] Soup tetraSoup()
{
    Soup s;
    for (auto &f : kTetF) {
        std::array<std::array<float, 3>, 3> t;
        for (int k = 0; k < 3; k++)
            for (int c = 0; c < 3; c++) t[k][c] = kTetP[f[k]][c];
        s.push_back(t);
    }
    return s;
}

[[maybe_unused]] Soup cubeSoup()
{
    Soup s;
    for (auto &q : kCubeQ)
        for (int t = 0; t < 2; t++) {
            int idx[3] = {q[0], q[t + 1], q[t + 2]};
            std::array<std::array<float, 3>, 3> tri;
            for (int k = 0; k < 3; k++)
                for (int c = 0; c < 3; c++) tri[k][c] = kCubeP[idx[k]][c];
            s.push_back(tri);
        }
    return s;
}

// Welded STL: every face is a triangle whose corners sit where the soup's are.
[[maybe_unused]] void assertSoup(const osdm_mesh_arrays &a, const Soup &soup, int welded)
{
    assert_int_equal(a.num_vertices, welded);
    assert_int_equal(a.num_faces, (int)soup.size());
    for (size_t f = 0; f < soup.size(); f++) {
        assert_int_equal(a.face_sizes[f], 3);
        for (int k = 0; k < 3; k++) {
            int v = a.face_vertices[3 * f + k];
            assert_true(v >= 0 && v < a.num_vertices);
            for (int c = 0; c < 3; c++) assert_true(a.positions[3 * v + c] == soup[f][k][c]);
        }
    }
}

int setupDir(void **)
{
    char tmpl[] = "/tmp/osdm_test_meshfile_XXXXXX";
    if (!mkdtemp(tmpl)) return -1;
    g_dir = tmpl;
    return 0;
}

int teardownDir(void **)
{
    std::string cmd = "rm -rf '" + g_dir + "'";
    return std::system(cmd.c_str()) == 0 ? 0 : -1;
}

// ---- tests ----------------------------------------------------------------

#ifdef OSDM_HAVE_OPENMESH

void plyAscii(void **)
{
    Arrays r;
    writeFile(path("tetra.ply"), tetraPlyAscii());
    assert_int_equal(r.read(path("tetra.ply")), OSDM_OK);
    assertTetra(r.a);

    // CRLF, comments, permuted coordinates among other properties, colours, a face list
    // property after the indices, quads.
    std::string s = "ply\r\nformat ascii 1.0\r\ncomment hello\r\nelement vertex 8\r\nproperty float nx\r\n"
                    "property float z\r\nproperty uchar red\r\nproperty float x\r\nproperty double y\r\n"
                    "element face 6\r\nproperty list uchar int vertex_indices\r\nproperty list uchar float texcoord\r\n"
                    "property uchar red\r\nend_header\r\n";
    for (auto &p : kCubeP)
        s += "0.5 " + std::to_string(p[2]) + " 200 " + std::to_string(p[0]) + " " + std::to_string(p[1]) + "\r\n";
    for (auto &q : kCubeQ) {
        s += "4";
        for (int k = 0; k < 4; k++) s += " " + std::to_string(q[k]);
        s += " 2 0.25 0.75 9\r\n";
    }
    writeFile(path("cube.ply"), s);
    assert_int_equal(r.read(path("cube.ply")), OSDM_OK);
    assertCubeQuads(r.a);
}

void plyBinary(void **)
{
    Arrays r;
    writeFile(path("cube_le.ply"), cubePlyBinary(false));
    assert_int_equal(r.read(path("cube_le.ply")), OSDM_OK);
    assertCubeQuads(r.a);
    writeFile(path("cube_be.PLY"), cubePlyBinary(true));
    assert_int_equal(r.read(path("cube_be.PLY")), OSDM_OK);
    assertCubeQuads(r.a);

    // double coordinates pass through OpenMesh as float
    std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                    "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const double P[3][3] = {{0.1, 0, 0}, {1, 0, 0}, {0, 1, 1e-3}};
    for (auto &p : P)
        for (int c = 0; c < 3; c++) put<double>(s, p[c], false);
    put<uint8_t>(s, 3, false);
    for (int k = 0; k < 3; k++) put<int32_t>(s, k, false);
    writeFile(path("double.ply"), s);
    assert_int_equal(r.read(path("double.ply")), OSDM_OK);
    assert_int_equal(r.a.num_vertices, 3);
    assert_true(r.a.positions[0] == (double)0.1f);
    assert_true(r.a.positions[8] == (double)1e-3f);
}

void plyTruncatedAndHostile(void **)
{
    Arrays r;
    const std::string cube = cubePlyBinary(false);
    const size_t header = cube.find("\r\nend_header\r\n") + 14;
    // cut inside the face data: OpenMesh would read past the end
    for (size_t cut : {(size_t)1, (size_t)5, (size_t)60}) {
        writeFile(path("cut.ply"), cube.substr(0, cube.size() - 8 - cut)); // 8 bytes: the edge element
        assert_int_equal(r.read(path("cut.ply")), OSDM_ERR_PARSE);
        assertContains(r.err.message, "truncated");
        assertContains(r.err.message, "cut.ply: ");
    }
    // header only, or cut in the vertices: more announced than the file could hold
    writeFile(path("cut.ply"), cube.substr(0, header));
    assert_int_equal(r.read(path("cut.ply")), OSDM_ERR_LIMIT);
    writeFile(path("cut.ply"), cube.substr(0, header + 100));
    assert_int_equal(r.read(path("cut.ply")), OSDM_ERR_LIMIT);
    // every prefix fails cleanly
    for (size_t k = 0; k + 9 < cube.size(); k += 7) {
        writeFile(path("cut.ply"), cube.substr(0, k));
        assert_int_not_equal(r.read(path("cut.ply")), OSDM_OK);
    }
    // an ASCII file cut short
    std::string tet = tetraPlyAscii();
    writeFile(path("cut.ply"), tet.substr(0, tet.size() - 7));
    assert_int_equal(r.read(path("cut.ply")), OSDM_ERR_PARSE);

    const std::string head = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\n";
    const std::string verts = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
    struct Case {
        std::string data;
        osdm_status st;
        const char *msg;
    } cases[] = {
        // no end_header: OpenMesh loops forever on both
        {head, OSDM_ERR_PARSE, "no end_header"},
        {head + verts + "3 0 1 2\n", OSDM_ERR_PARSE, "unknown header keyword '0'"},
        {"", OSDM_ERR_EMPTY_MESH, "empty"},
        {"PLY?\n", OSDM_ERR_PARSE, "not a PLY file"},
        {"ply\nformat binary_middle_endian 1.0\nend_header\n", OSDM_ERR_PARSE, "format"},
        {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", OSDM_ERR_PARSE, "type"},
        {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nbogus\nend_header\n", OSDM_ERR_PARSE, "bogus"},
        {head + "end_header\n" + verts + "3 0 1 4\n", OSDM_ERR_INDEX_RANGE, "[0, 4)"},
        {head + "end_header\n" + verts + "3 0 -1 2\n", OSDM_ERR_INDEX_RANGE, "face 0"},
        {head + "end_header\n" + verts + "2 0 1\n", OSDM_ERR_FACE_SIZE, "face 0"},
        {head + "end_header\n" + verts + "3 0 1 2 7\n", OSDM_ERR_PARSE, "extra"},
        {head + "end_header\n" + verts + "3 0 1 x\n", OSDM_ERR_PARSE, "'x'"},
        {head + "end_header\n0 0 0\n1 0 0\n0 1 z\n0 0 1\n3 0 1 2\n", OSDM_ERR_PARSE, "'z'"},
        {head + "end_header\n0 0 0\n1 0 0\n0 1 1e39\n0 0 1\n3 0 1 2\n", OSDM_ERR_PARSE, "float"},
        {head + "end_header\n" + verts + "4000000000 0 1 2\n", OSDM_ERR_PARSE, "announces 4000000000"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "end_header\n0 0 0\n1 0 0\n0 1 0\n",
         OSDM_ERR_EMPTY_MESH, "no faces"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float z\nend_header\n",
         OSDM_ERR_PARSE, "'y'"},
        {"ply\nformat ascii 1.0\nelement vertex 3000000000000\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
         OSDM_ERR_LIMIT, "3000000000000"},
        {"ply\nformat ascii 1.0\nelement vertex 30000\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n",
         OSDM_ERR_LIMIT, "bytes"},
        {"ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nelement vertex 3\n"
         "property float x\nproperty float y\nproperty float z\nend_header\n3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n",
         OSDM_ERR_UNSUPPORTED, "before vertices"},
        {"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty int x\nproperty int y\n"
         "property int z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" +
             std::string(49, '\0'),
         OSDM_ERR_UNSUPPORTED, "float or double"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
         OSDM_ERR_PARSE, "integers"},
        {"ply\nformat ascii 1.0\nelement junk 1000000\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
         OSDM_ERR_PARSE, "no properties"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        writeFile(path("bad.ply"), cases[i].data);
        auto t0 = std::chrono::steady_clock::now();
        osdm_status st = r.read(path("bad.ply"));
        double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (st != cases[i].st) fail_msg("case %zu: status %d (%s)", i, (int)st, r.err.message);
        assertContains(r.err.message, cases[i].msg);
        assert_true(secs < 1.0);
    }
    // binary list length of 2e9 (OpenMesh itself dies of bad_alloc)
    std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n";
    for (int k = 0; k < 9; k++) put<float>(s, k == 3 || k == 7 ? 1.0f : 0.0f, false);
    put<int32_t>(s, 2000000000, false);
    for (int k = 0; k < 3; k++) put<int32_t>(s, k, false);
    writeFile(path("huge.ply"), s);
    assert_int_equal(r.read(path("huge.ply")), OSDM_ERR_PARSE);
    assertContains(r.err.message, "truncated");
    // limits
    writeFile(path("tetra.ply"), tetraPlyAscii());
    osdm_read_limits lim = {3, 0};
    assert_int_equal(r.read(path("tetra.ply"), &lim), OSDM_ERR_LIMIT);
    lim = {4, 3};
    assert_int_equal(r.read(path("tetra.ply"), &lim), OSDM_ERR_LIMIT);
    lim = {4, 4};
    assert_int_equal(r.read(path("tetra.ply"), &lim), OSDM_OK);
}

void plyNonManifoldKept(void **)
{
    // Three triangles on edge 0-1: OpenMesh's read_mesh would give 8 vertices (the third
    // face on copies); here the file's topology reaches the validation, which refuses it.
    Arrays r;
    std::string s = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";
    writeFile(path("nm.ply"), s);
    assert_int_equal(r.read(path("nm.ply")), OSDM_OK);
    assert_int_equal(r.a.num_vertices, 5);
    assert_int_equal(r.a.num_faces, 3);
    const int fv[9] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    for (int i = 0; i < 9; i++) assert_int_equal(r.a.face_vertices[i], fv[i]);
    osdm_mesh_desc d = {r.a.num_vertices, r.a.positions, r.a.num_faces, r.a.face_sizes, r.a.face_vertices};
    osdm_mesh *m = nullptr;
    osdm_error err;
    assert_int_equal(osdm_mesh_create(&d, &m, &err), OSDM_ERR_NONMANIFOLD_EDGE);
    osdm_mesh_destroy(m);

    // opposite orientations and a repeated corner are passed through as well
    s = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 2 3\n3 3 3 1\n";
    writeFile(path("odd.ply"), s);
    assert_int_equal(r.read(path("odd.ply")), OSDM_OK);
    assert_int_equal(r.a.num_vertices, 4);
    assert_int_equal(r.a.num_faces, 3);
    assert_int_equal(r.a.face_vertices[6], 3);
    assert_int_equal(r.a.face_vertices[7], 3);
}

void stlAsciiAndBinary(void **)
{
    Arrays r;
    writeFile(path("tetra.stl"), stlAscii(tetraSoup()));
    assert_int_equal(r.read(path("tetra.stl")), OSDM_OK);
    assertSoup(r.a, tetraSoup(), 4);
    writeFile(path("tetra_b.stl"), stlBinary(tetraSoup()));
    assert_int_equal(r.read(path("tetra_b.stl")), OSDM_OK);
    assertSoup(r.a, tetraSoup(), 4);
    writeFile(path("cube.STL"), stlBinary(cubeSoup()));
    assert_int_equal(r.read(path("cube.STL")), OSDM_OK);
    assertSoup(r.a, cubeSoup(), 8);
    writeFile(path("cube_a.stl"), stlAscii(cubeSoup()));
    assert_int_equal(r.read(path("cube_a.stl")), OSDM_OK);
    assertSoup(r.a, cubeSoup(), 8);
    // -0 and +0 weld
    Soup neg = tetraSoup();
    neg[1][0][0] = -0.0f;
    writeFile(path("neg.stl"), stlBinary(neg));
    assert_int_equal(r.read(path("neg.stl")), OSDM_OK);
    assert_int_equal(r.a.num_vertices, 4);
    // CRLF ASCII
    std::string crlf;
    for (char c : stlAscii(tetraSoup())) {
        if (c == '\n') crlf += '\r';
        crlf += c;
    }
    writeFile(path("crlf.stl"), crlf);
    assert_int_equal(r.read(path("crlf.stl")), OSDM_OK);
    assertSoup(r.a, tetraSoup(), 4);
}

void stlErrors(void **)
{
    Arrays r;
    Soup deg = tetraSoup();
    deg[2][1] = deg[2][0]; // two equal corners: OpenMesh drops the triangle
    writeFile(path("deg.stl"), stlAscii(deg));
    assert_int_equal(r.read(path("deg.stl")), OSDM_ERR_DEGENERATE_FACE);
    assertContains(r.err.message, "1 of the 4 triangles");
    writeFile(path("deg_b.stl"), stlBinary(deg));
    assert_int_equal(r.read(path("deg_b.stl")), OSDM_ERR_DEGENERATE_FACE);

    Soup nan = tetraSoup();
    nan[3][2][1] = std::nanf("");
    writeFile(path("nan.stl"), stlBinary(nan));
    assert_int_equal(r.read(path("nan.stl")), OSDM_ERR_NONFINITE);
    assertContains(r.err.message, "triangle 3");

    std::string a = stlAscii(tetraSoup());
    std::string bad = a;
    bad.replace(bad.find("vertex 1 0 0"), 12, "vertex 1 0 q");
    writeFile(path("bad.stl"), bad);
    assert_int_equal(r.read(path("bad.stl")), OSDM_ERR_PARSE);
    assertContains(r.err.message, "line ");
    writeFile(path("short.stl"), a.substr(0, a.find("endloop")) + "endloop\n");
    assert_int_equal(r.read(path("short.stl")), OSDM_OK); // the file ends after a complete facet
    writeFile(path("short.stl"), a.substr(0, a.rfind("vertex")));
    assert_int_equal(r.read(path("short.stl")), OSDM_ERR_PARSE);
    assertContains(r.err.message, "facet 3");
    writeFile(path("short.stl"), a.substr(0, a.rfind("      vertex")));
    assert_int_equal(r.read(path("short.stl")), OSDM_ERR_PARSE);
    assertContains(r.err.message, "truncated");

    std::string b = stlBinary(cubeSoup());
    writeFile(path("cut.stl"), b.substr(0, b.size() - 10));
    assert_int_equal(r.read(path("cut.stl")), OSDM_ERR_PARSE);
    assertContains(r.err.message, "84 + 50");
    writeFile(path("empty.stl"), "solid nothing\nendsolid nothing\n");
    assert_int_equal(r.read(path("empty.stl")), OSDM_ERR_EMPTY_MESH);
    writeFile(path("empty.stl"), "");
    assert_int_equal(r.read(path("empty.stl")), OSDM_ERR_EMPTY_MESH);
    writeFile(path("zero.stl"), stlBinary(Soup()));
    assert_int_equal(r.read(path("zero.stl")), OSDM_ERR_EMPTY_MESH);
    writeFile(path("text.stl"), "hello world\n");
    assert_int_equal(r.read(path("text.stl")), OSDM_ERR_PARSE);

    osdm_read_limits lim = {0, 11};
    assert_int_equal(r.read(path("cube.STL"), &lim), OSDM_ERR_LIMIT);
    assert_int_equal(r.read(path("cube_a.stl"), &lim), OSDM_ERR_LIMIT);
    lim = {7, 12};
    assert_int_equal(r.read(path("cube.STL"), &lim), OSDM_ERR_LIMIT);
    lim = {8, 12};
    assert_int_equal(r.read(path("cube.STL"), &lim), OSDM_OK);
}

void openMeshLogRestored(void **)
{
    bool before = omerr().is_enabled();
    Arrays r;
    writeFile(path("nm2.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nend_header\n");
    r.read(path("nm2.ply"));
    writeFile(path("tetra.stl"), stlAscii(tetraSoup()));
    assert_int_equal(r.read(path("tetra.stl")), OSDM_OK);
    assert_true(omerr().is_enabled() == before);
}

#else // no OpenMesh

void withoutOpenMesh(void **)
{
    Arrays r;
    writeFile(path("x.ply"), tetraPlyAscii());
    assert_int_equal(r.read(path("x.ply")), OSDM_ERR_UNSUPPORTED);
    assertContains(r.err.message, "PLY input needs a build with OpenMesh");
    writeFile(path("x.stl"), "solid x\nendsolid x\n");
    assert_int_equal(r.read(path("x.stl")), OSDM_ERR_UNSUPPORTED);
    assertContains(r.err.message, "STL input needs a build with OpenMesh");
}

#endif

void dispatchErrors(void **)
{
    Arrays r;
    writeFile(path("mesh.xyz"), "whatever");
    assert_int_equal(r.read(path("mesh.xyz")), OSDM_ERR_UNSUPPORTED);
    assertContains(r.err.message, "'.xyz'");
    assertContains(r.err.message, "mesh.xyz");
    writeFile(path("noext"), "v 0 0 0\n");
    assert_int_equal(r.read(path("noext")), OSDM_ERR_UNSUPPORTED);
    assertContains(r.err.message, "extension");
    assert_int_equal(r.read(path("dir.d/mesh")), OSDM_ERR_IO); /* a missing path is an I/O error first */
    assert_int_equal(r.read(path("missing.obj")), OSDM_ERR_IO);
    assertContains(r.err.message, "missing.obj");
    assertContains(r.err.message, "No such file");
    assert_int_equal(r.read(path("missing.off")), OSDM_ERR_IO);
#ifdef OSDM_HAVE_OPENMESH
    assert_int_equal(r.read(path("missing.ply")), OSDM_ERR_IO);
    assertContains(r.err.message, "No such file");
    assert_int_equal(r.read(path("missing.stl")), OSDM_ERR_IO);
    assert_int_equal(mkdir(path("folder.ply").c_str(), 0755), 0);
    assert_int_equal(r.read(path("folder.ply")), OSDM_ERR_IO);
    assertContains(r.err.message, "directory");
#endif
    assert_int_equal(mkdir(path("folder.obj").c_str(), 0755), 0);
    assert_int_equal(r.read(path("folder.obj")), OSDM_ERR_IO);
    osdm_error err;
    osdm_mesh_arrays a;
    assert_int_equal(osdm_read_mesh_file(nullptr, nullptr, &a, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_int_equal(osdm_read_mesh_file("", nullptr, &a, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_int_equal(osdm_read_mesh_file("x.obj", nullptr, nullptr, &err), OSDM_ERR_INVALID_ARGUMENT);
    assert_int_equal(osdm_read_mesh_file(path("missing.obj").c_str(), nullptr, &a, nullptr), OSDM_ERR_IO);
    // upper-case extensions
    FILE *f = std::fopen(OSDM_TEST_DATA "/cube_quads.obj", "rb");
    assert_non_null(f);
    std::string data;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, n);
    std::fclose(f);
    writeFile(path("CUBE.OBJ"), data);
    assert_int_equal(r.read(path("CUBE.OBJ")), OSDM_OK);
    assertCubeQuads(r.a);
}

void sameAsDirectReaders(void **)
{
    std::vector<std::string> files = {OSDM_TEST_DATA "/cube_quads.obj", OSDM_TEST_DATA "/tetra_coff.off"};
    for (const char *m : {"spot.obj", "bunny.off", "torus.off", "knot.obj", "rocker_arm.off", "eight.off", "3holes.off",
                          "fertility.off", "eight.hole.off", "face.off", "decimated-knight.off", "bad/moebius.obj",
                          "bad/hourglass_ico.obj", "bad/cow-pinched.obj"})
        files.push_back(std::string(OSDM_SHARED_MESHES) + "/" + m);
    for (const std::string &p : files) {
        bool off = p.size() > 4 && p.compare(p.size() - 4, 4, ".off") == 0;
        Arrays viaFile, direct;
        assert_int_equal(viaFile.read(p), OSDM_OK);
        direct.st = off ? osdm_read_off(p.c_str(), nullptr, &direct.a, &direct.err)
                        : osdm_read_obj(p.c_str(), nullptr, &direct.a, &direct.err);
        assert_int_equal(direct.st, OSDM_OK);
        const osdm_mesh_arrays &x = viaFile.a, &y = direct.a;
        assert_int_equal(x.num_vertices, y.num_vertices);
        assert_int_equal(x.num_faces, y.num_faces);
        assert_memory_equal(x.positions, y.positions, 3 * (size_t)x.num_vertices * sizeof(double));
        assert_memory_equal(x.face_sizes, y.face_sizes, (size_t)x.num_faces * sizeof(int));
        size_t corners = 0;
        for (int i = 0; i < x.num_faces; i++) corners += (size_t)x.face_sizes[i];
        assert_memory_equal(x.face_vertices, y.face_vertices, corners * sizeof(int));
    }
    // errors too: same status, same message
    writeFile(path("broken.obj"), "v 0 0 0\nf 1 2 0\n");
    Arrays viaFile, direct;
    viaFile.read(path("broken.obj"));
    direct.st = osdm_read_obj(path("broken.obj").c_str(), nullptr, &direct.a, &direct.err);
    assert_int_equal(viaFile.st, OSDM_ERR_INDEX_RANGE);
    assert_int_equal(direct.st, viaFile.st);
    assert_string_equal(direct.err.message, viaFile.err.message);
}

} // namespace

int main()
{
    const struct CMUnitTest tests[] = {
#ifdef OSDM_HAVE_OPENMESH
        cmocka_unit_test(plyAscii),
        cmocka_unit_test(plyBinary),
        cmocka_unit_test(plyTruncatedAndHostile),
        cmocka_unit_test(plyNonManifoldKept),
        cmocka_unit_test(stlAsciiAndBinary),
        cmocka_unit_test(stlErrors),
        cmocka_unit_test(openMeshLogRestored),
#else
        cmocka_unit_test(withoutOpenMesh),
#endif
        cmocka_unit_test(dispatchErrors),
        cmocka_unit_test(sameAsDirectReaders),
    };
    return cmocka_run_group_tests(tests, setupDir, teardownDir);
}
