// meshFile.cpp: osdm_read_mesh_file, the extension dispatcher over core's OBJ/OFF
// readers and OpenMesh's PLY/STL readers (with the checking and normalisation
// described in meshFile.h, and a recording importer instead of read_mesh).
#include "osd_manifold/meshFile.h"

extern "C" {
#include "io_text.h"
}

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cerrno>
#include <cstring>
#include <sys/stat.h>
#include <limits>
#include <new>
#include <string>
#include <vector>

#ifdef OSDM_HAVE_OPENMESH
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/IO/reader/PLYReader.hh>
#include <OpenMesh/Core/IO/reader/STLReader.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <locale>
#include <mutex>
#include <sstream>
#endif

namespace {

struct Buffer {
    char *data = nullptr;
    size_t size = 0;
    ~Buffer() { std::free(data); }
};

std::string lowerExtension(const char *path)
{
    const char *base = osdm_io_basename(path);
    const char *dot = std::strrchr(base, '.');
    if (!dot) return std::string();
    std::string ext(dot + 1);
    for (char &c : ext) c = (char)std::tolower((unsigned char)c);
    return ext;
}

#ifdef OSDM_HAVE_OPENMESH

// Copies the vectors into malloc'ed osdm_mesh_arrays (freed by osdm_mesh_arrays_free).
osdm_status exportArrays(const char *name, const std::vector<double> &pos, const std::vector<int> &fsize,
                         const std::vector<int> &fv, osdm_mesh_arrays *out, osdm_error *err)
{
    osdm_mesh_arrays a;
    std::memset(&a, 0, sizeof a);
    a.num_vertices = (int)(pos.size() / 3);
    a.num_faces = (int)fsize.size();
    a.positions = (double *)std::malloc(pos.size() * sizeof(double) + 1);
    a.face_sizes = (int *)std::malloc(fsize.size() * sizeof(int) + 1);
    a.face_vertices = (int *)std::malloc(fv.size() * sizeof(int) + 1);
    if (!a.positions || !a.face_sizes || !a.face_vertices) {
        osdm_mesh_arrays_free(&a);
        return osdm_io_fail(err, OSDM_ERR_OUT_OF_MEMORY, name, 0, "out of memory");
    }
    if (!pos.empty()) std::memcpy(a.positions, pos.data(), pos.size() * sizeof(double));
    if (!fsize.empty()) std::memcpy(a.face_sizes, fsize.data(), fsize.size() * sizeof(int));
    if (!fv.empty()) std::memcpy(a.face_vertices, fv.data(), fv.size() * sizeof(int));
    *out = a;
    osdm_io_clear_error(err);
    return OSDM_OK;
}

using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;
using OpenMesh::EdgeHandle;
using OpenMesh::Vec2f;
using OpenMesh::Vec3d;
using OpenMesh::Vec3f;
using OpenMesh::Vec3uc;
using OpenMesh::Vec4f;
using OpenMesh::Vec4uc;

// Records what a reader delivers, unchanged: no half-edge structure, so nothing
// is dropped, split or duplicated (unlike OpenMesh's ImporterT).
class RecordingImporter : public OpenMesh::IO::BaseImporter {
public:
    RecordingImporter(long long maxV, long long maxF) : maxV_(maxV), maxF_(maxF) {}

    std::vector<double> pos;
    std::vector<int> fsize, fv;
    bool overflow = false;   // more than the limits
    bool badIndex = false;   // a handle outside the vertices (cannot happen after the checks)

    VertexHandle add_vertex(const Vec3f &p) override { return push(p[0], p[1], p[2]); }
    VertexHandle add_vertex(const Vec3d &p) override { return push(p[0], p[1], p[2]); }
    VertexHandle add_vertex() override { return push(0, 0, 0); }
    HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
    FaceHandle add_face(const VHandles &idx) override
    {
        if ((long long)fsize.size() >= maxF_ || fv.size() + idx.size() > (size_t)std::numeric_limits<int>::max()) {
            overflow = true;
            return FaceHandle();
        }
        for (const VertexHandle &v : idx) {
            if (v.idx() < 0) badIndex = true;
            fv.push_back(v.idx());
        }
        fsize.push_back((int)idx.size());
        return FaceHandle((int)fsize.size() - 1);
    }
    FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
    void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f> &) override {}
    void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f> &) override {}
    void set_face_texindex(FaceHandle, int) override {}
    void set_point(VertexHandle v, const Vec3f &p) override
    {
        size_t i = (size_t)v.idx();
        if (v.idx() >= 0 && 3 * i + 2 < pos.size()) {
            pos[3 * i] = p[0];
            pos[3 * i + 1] = p[1];
            pos[3 * i + 2] = p[2];
        }
    }
    void set_halfedge(VertexHandle, HalfedgeHandle) override {}
    void set_normal(VertexHandle, const Vec3f &) override {}
    void set_normal(VertexHandle, const Vec3d &) override {}
    void set_color(VertexHandle, const Vec3uc &) override {}
    void set_color(VertexHandle, const Vec4uc &) override {}
    void set_color(VertexHandle, const Vec3f &) override {}
    void set_color(VertexHandle, const Vec4f &) override {}
    void set_texcoord(VertexHandle, const Vec2f &) override {}
    void set_status(VertexHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    void set_next(HalfedgeHandle, HalfedgeHandle) override {}
    void set_face(HalfedgeHandle, FaceHandle) override {}
    void request_face_texcoords2D() override {}
    void set_texcoord(HalfedgeHandle, const Vec2f &) override {}
    void set_texcoord(VertexHandle, const Vec3f &) override {}
    void set_texcoord(HalfedgeHandle, const Vec3f &) override {}
    void set_status(HalfedgeHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    void set_color(EdgeHandle, const Vec3uc &) override {}
    void set_color(EdgeHandle, const Vec4uc &) override {}
    void set_color(EdgeHandle, const Vec3f &) override {}
    void set_color(EdgeHandle, const Vec4f &) override {}
    void set_status(EdgeHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    void set_normal(FaceHandle, const Vec3f &) override {}
    void set_normal(FaceHandle, const Vec3d &) override {}
    void set_color(FaceHandle, const Vec3uc &) override {}
    void set_color(FaceHandle, const Vec4uc &) override {}
    void set_color(FaceHandle, const Vec3f &) override {}
    void set_color(FaceHandle, const Vec4f &) override {}
    void set_status(FaceHandle, const OpenMesh::Attributes::StatusInfo &) override {}
    void add_texture_information(int, std::string) override {}
    void reserve(unsigned int nV, unsigned int, unsigned int nF) override
    {
        pos.reserve(3 * (size_t)std::min<long long>(nV, maxV_));
        fsize.reserve((size_t)std::min<long long>(nF, maxF_));
    }
    size_t n_vertices() const override { return pos.size() / 3; }
    size_t n_faces() const override { return fsize.size(); }
    size_t n_edges() const override { return 0; }

private:
    VertexHandle push(double x, double y, double z)
    {
        if ((long long)(pos.size() / 3) >= maxV_) {
            overflow = true;
            return VertexHandle();
        }
        pos.push_back(x);
        pos.push_back(y);
        pos.push_back(z);
        return VertexHandle((int)(pos.size() / 3) - 1);
    }
    long long maxV_, maxF_;
};

// Serialises OpenMesh's singleton readers and keeps their log streams quiet.
class OpenMeshCall {
public:
    OpenMeshCall() : lock_(mutex())
    {
        err_ = ::omerr().is_enabled();
        log_ = ::omlog().is_enabled();
        out_ = ::omout().is_enabled();
        ::omerr().disable();
        ::omlog().disable();
        ::omout().disable();
    }
    ~OpenMeshCall()
    {
        if (err_) ::omerr().enable();
        if (log_) ::omlog().enable();
        if (out_) ::omout().enable();
    }

private:
    static std::mutex &mutex()
    {
        static std::mutex m;
        return m;
    }
    std::lock_guard<std::mutex> lock_;
    bool err_, log_, out_;
};

// ---- PLY ------------------------------------------------------------------

enum PlyType { PLY_NONE, PLY_I8, PLY_U8, PLY_I16, PLY_U16, PLY_I32, PLY_U32, PLY_F32, PLY_F64 };

PlyType plyType(const std::string &s)
{
    if (s == "char" || s == "int8") return PLY_I8;
    if (s == "uchar" || s == "uint8") return PLY_U8;
    if (s == "short" || s == "int16") return PLY_I16;
    if (s == "ushort" || s == "uint16") return PLY_U16;
    if (s == "int" || s == "int32") return PLY_I32;
    if (s == "uint" || s == "uint32") return PLY_U32;
    if (s == "float" || s == "float32") return PLY_F32;
    if (s == "double" || s == "float64") return PLY_F64;
    return PLY_NONE;
}

size_t plySize(PlyType t)
{
    switch (t) {
    case PLY_I8: case PLY_U8: return 1;
    case PLY_I16: case PLY_U16: return 2;
    case PLY_I32: case PLY_U32: case PLY_F32: return 4;
    case PLY_F64: return 8;
    default: return 0;
    }
}

bool plyIsFloat(PlyType t) { return t == PLY_F32 || t == PLY_F64; }

const char *plyName(PlyType t)
{
    static const char *names[] = {"?", "char", "uchar", "short", "ushort", "int", "uint", "float", "double"};
    return names[t];
}

struct PlyProp {
    std::string name;
    bool list = false;
    PlyType type = PLY_NONE;  // scalar type, or the list's item type
    PlyType count = PLY_NONE; // list length type
};

struct PlyElement {
    std::string name;
    long long count = 0;
    long line = 0;
    std::vector<PlyProp> props;
};

enum PlyFormat { PLY_ASCII, PLY_LE, PLY_BE };

struct PlyHeader {
    PlyFormat format = PLY_ASCII;
    std::vector<PlyElement> elements;
    size_t body = 0;      // offset of the first byte after end_header's line
    long bodyLine = 1;    // line number of the body's first line
};

std::vector<std::string> splitBlanks(const char *b, const char *e)
{
    std::vector<std::string> out;
    const char *p = b;
    while (p < e) {
        while (p < e && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\v' || *p == '\f')) p++;
        const char *s = p;
        while (p < e && !(*p == ' ' || *p == '\t' || *p == '\r' || *p == '\v' || *p == '\f')) p++;
        if (p > s) out.emplace_back(s, p);
    }
    return out;
}

std::string shown(const std::string &s)
{
    char q[48];
    return osdm_io_quote(s.data(), s.data() + s.size(), q, sizeof q);
}

osdm_status parsePlyHeader(const char *name, const char *data, size_t size, PlyHeader &h, osdm_error *err)
{
    const char *p = data, *end = data + size;
    long line = 0;
    bool sawFormat = false;
    for (;;) {
        if (p >= end) {
            if (line == 0) return osdm_io_fail(err, OSDM_ERR_EMPTY_MESH, name, 0, "empty file");
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "header has no end_header line");
        }
        const char *nl = (const char *)std::memchr(p, '\n', (size_t)(end - p));
        const char *le = nl ? nl : end;
        line++;
        std::vector<std::string> tok = splitBlanks(p, le);
        const char *next = nl ? nl + 1 : end;
        if (line == 1) {
            if (tok.size() != 1 || tok[0] != "ply")
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, 1, "not a PLY file (the first line must be 'ply')");
        } else if (tok.empty()) {
            // blank line: tolerated
        } else if (tok[0] == "comment" || tok[0] == "obj_info") {
        } else if (tok[0] == "format") {
            if (tok.size() < 3 || sawFormat)
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "malformed format line");
            if (tok[1] == "ascii") h.format = PLY_ASCII;
            else if (tok[1] == "binary_little_endian") h.format = PLY_LE;
            else if (tok[1] == "binary_big_endian") h.format = PLY_BE;
            else
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "unknown PLY format '%s'",
                                    shown(tok[1]).c_str());
            sawFormat = true;
        } else if (tok[0] == "element") {
            if (!sawFormat) return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "element before the format line");
            if (tok.size() != 3) return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "malformed element line");
            PlyElement el;
            el.name = tok[1];
            el.line = line;
            int r = osdm_parse_int_token(tok[2].data(), tok[2].data() + tok[2].size(), &el.count);
            if (r == 0 || el.count < 0)
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "malformed count '%s' of element '%s'",
                                    shown(tok[2]).c_str(), shown(el.name).c_str());
            if (r < 0)
                return osdm_io_fail(err, OSDM_ERR_LIMIT, name, line, "count '%s' of element '%s' is too large",
                                    shown(tok[2]).c_str(), shown(el.name).c_str());
            for (const PlyElement &o : h.elements)
                if (o.name == el.name)
                    return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "element '%s' declared twice",
                                        shown(el.name).c_str());
            h.elements.push_back(el);
        } else if (tok[0] == "property") {
            if (h.elements.empty())
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "property before any element");
            PlyProp pr;
            if (tok.size() == 5 && tok[1] == "list") {
                pr.list = true;
                pr.count = plyType(tok[2]);
                pr.type = plyType(tok[3]);
                pr.name = tok[4];
                if (pr.count == PLY_NONE || plyIsFloat(pr.count))
                    return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "bad list length type '%s'",
                                        shown(tok[2]).c_str());
                if (pr.type == PLY_NONE)
                    return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "unknown type '%s'", shown(tok[3]).c_str());
            } else if (tok.size() == 3 && tok[1] != "list") {
                pr.type = plyType(tok[1]);
                pr.name = tok[2];
                if (pr.type == PLY_NONE)
                    return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "unknown type '%s'", shown(tok[1]).c_str());
            } else {
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "malformed property line");
            }
            for (const PlyProp &o : h.elements.back().props)
                if (o.name == pr.name)
                    return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "property '%s' declared twice",
                                        shown(pr.name).c_str());
            h.elements.back().props.push_back(pr);
        } else if (tok[0] == "end_header") {
            if (tok.size() != 1) return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "malformed end_header line");
            if (!sawFormat) return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "header has no format line");
            h.body = (size_t)(next - data);
            h.bodyLine = line + 1;
            return OSDM_OK;
        } else {
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "unknown header keyword '%s'",
                                shown(tok[0]).c_str());
        }
        p = next;
    }
}

// Reads one binary value (host-independent byte order handling).
struct BinReader {
    const unsigned char *p, *end;
    bool big;
    uint64_t raw(size_t n)
    {
        uint64_t v = 0;
        for (size_t i = 0; i < n; i++) {
            unsigned b = p[big ? i : n - 1 - i];
            v = (v << 8) | b;
        }
        return v;
    }
    // Integer value of an integer-typed datum at p (no bounds check: callers check).
    long long integer(PlyType t)
    {
        uint64_t v = raw(plySize(t));
        switch (t) {
        case PLY_I8: return (int8_t)(uint8_t)v;
        case PLY_U8: return (long long)v;
        case PLY_I16: return (int16_t)(uint16_t)v;
        case PLY_U16: return (long long)v;
        case PLY_I32: return (int32_t)(uint32_t)v;
        case PLY_U32: return (long long)v;
        default: return 0;
        }
    }
};

struct PlyPlan {
    int vertexElem = -1, faceElem = -1;
    int xyz[3] = {-1, -1, -1}; // property indices in the vertex element
    int indices = -1;          // property index of vertex_indices in the face element
};

const char *const kAxis[3] = {"x", "y", "z"};

// Checks the binary body and copies the canonical parts (x, y, z; vertex_indices) to out.
osdm_status walkPlyBinary(const char *name, const char *data, size_t size, const PlyHeader &h, const PlyPlan &plan,
                          std::string &out, osdm_error *err)
{
    BinReader r{(const unsigned char *)data + h.body, (const unsigned char *)data + size, h.format == PLY_BE};
    const long long nv = h.elements[plan.vertexElem].count;
    long long corners = 0;
    for (int ei = 0; ei <= plan.faceElem; ei++) {
        const PlyElement &el = h.elements[ei];
        const bool isV = ei == plan.vertexElem, isF = ei == plan.faceElem;
        for (long long item = 0; item < el.count; item++) {
            for (size_t pi = 0; pi < el.props.size(); pi++) {
                const PlyProp &pr = el.props[pi];
                const size_t left = (size_t)(r.end - r.p);
                if (!pr.list) {
                    size_t n = plySize(pr.type);
                    if (n > left)
                        return osdm_io_fail(err, OSDM_ERR_PARSE, name, 0,
                                            "truncated: data ends in %s %lld of %lld", el.name.c_str(), item,
                                            el.count);
                    if (isV && ((int)pi == plan.xyz[0] || (int)pi == plan.xyz[1] || (int)pi == plan.xyz[2]))
                        out.append((const char *)r.p, n);
                    r.p += n;
                    continue;
                }
                size_t cn = plySize(pr.count), in = plySize(pr.type);
                if (cn > left)
                    return osdm_io_fail(err, OSDM_ERR_PARSE, name, 0, "truncated: data ends in %s %lld of %lld",
                                        el.name.c_str(), item, el.count);
                long long k = r.integer(pr.count);
                if (k < 0)
                    return osdm_io_fail(err, OSDM_ERR_PARSE, name, 0, "%s %lld: negative list length %lld",
                                        el.name.c_str(), item, k);
                if ((unsigned long long)k > (left - cn) / in)
                    return osdm_io_fail(err, OSDM_ERR_PARSE, name, 0,
                                        "truncated: %s %lld announces %lld values, the file ends before",
                                        el.name.c_str(), item, k);
                const bool isIdx = isF && (int)pi == plan.indices;
                if (isIdx) {
                    if (k < 3)
                        return osdm_io_fail(err, OSDM_ERR_FACE_SIZE, name, 0,
                                            "face %lld has %lld corner%s (at least 3 needed)", item, k,
                                            k == 1 ? "" : "s");
                    corners += k;
                    if (corners > std::numeric_limits<int>::max())
                        return osdm_io_fail(err, OSDM_ERR_LIMIT, name, 0, "more than %d face corners",
                                            std::numeric_limits<int>::max());
                    out.append((const char *)r.p, cn);
                }
                r.p += cn;
                for (long long j = 0; j < k; j++) {
                    if (isIdx) {
                        long long idx = r.integer(pr.type);
                        if (idx < 0 || idx >= nv)
                            return osdm_io_fail(err, OSDM_ERR_INDEX_RANGE, name, 0,
                                                "face %lld: vertex index %lld out of range [0, %lld)", item, idx, nv);
                        out.append((const char *)r.p, in);
                    }
                    r.p += in;
                }
            }
        }
    }
    return OSDM_OK;
}

// Checks the ASCII body (one item per line) and writes the canonical parts to out.
osdm_status walkPlyAscii(const char *name, const char *data, size_t size, const PlyHeader &h, const PlyPlan &plan,
                         std::string &out, osdm_error *err)
{
    osdm_text t;
    osdm_text_init(&t, data + h.body, size - h.body, 0);
    t.line = h.bodyLine;
    const long long nv = h.elements[plan.vertexElem].count;
    long long corners = 0;
    char q[48];
    for (int ei = 0; ei <= plan.faceElem; ei++) {
        const PlyElement &el = h.elements[ei];
        const bool isV = ei == plan.vertexElem, isF = ei == plan.faceElem;
        for (long long item = 0; item < el.count; item++) {
            if (!osdm_text_next_statement(&t))
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, t.line, "truncated: found %lld of the %lld %s items",
                                    item, el.count, el.name.c_str());
            const long line = t.line;
            const char *b, *e;
            std::string keep;
            for (size_t pi = 0; pi < el.props.size(); pi++) {
                const PlyProp &pr = el.props[pi];
                if (!osdm_text_token(&t, &b, &e))
                    return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "%s %lld: missing value for '%s'",
                                        el.name.c_str(), item, pr.name.c_str());
                if (!pr.list) {
                    double v;
                    if (!osdm_parse_double_token(b, e, &v))
                        return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "%s %lld: malformed number '%s'",
                                            el.name.c_str(), item, osdm_io_quote(b, e, q, sizeof q));
                    if (isV && ((int)pi == plan.xyz[0] || (int)pi == plan.xyz[1] || (int)pi == plan.xyz[2])) {
                        // OpenMesh reads coordinates with operator>> into a float.
                        if (!std::isfinite(v) || std::fabs(v) > FLT_MAX)
                            return osdm_io_fail(err, OSDM_ERR_PARSE, name, line,
                                                "vertex %lld: coordinate '%s' is not a finite float", item,
                                                osdm_io_quote(b, e, q, sizeof q));
                        keep.append(b, e);
                        keep.push_back(' ');
                    }
                    continue;
                }
                long long k;
                int rk = osdm_parse_int_token(b, e, &k);
                if (rk == 0 || k < 0)
                    return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "%s %lld: malformed list length '%s'",
                                        el.name.c_str(), item, osdm_io_quote(b, e, q, sizeof q));
                const bool isIdx = isF && (int)pi == plan.indices;
                if (isIdx) {
                    if (k < 3)
                        return osdm_io_fail(err, OSDM_ERR_FACE_SIZE, name, line,
                                            "face %lld has %lld corner%s (at least 3 needed)", item, k,
                                            k == 1 ? "" : "s");
                    keep.append(b, e);
                    keep.push_back(' ');
                }
                for (long long j = 0; j < k; j++) { // k is absurd only until the line ends
                    if (!osdm_text_token(&t, &b, &e))
                        return osdm_io_fail(err, OSDM_ERR_PARSE, name, line,
                                            "%s %lld: list '%s' announces %lld values, found %lld", el.name.c_str(),
                                            item, pr.name.c_str(), k, j);
                    if (isIdx) {
                        long long idx;
                        int ri = osdm_parse_int_token(b, e, &idx);
                        if (ri == 0)
                            return osdm_io_fail(err, OSDM_ERR_PARSE, name, line,
                                                "face %lld: malformed vertex index '%s'", item,
                                                osdm_io_quote(b, e, q, sizeof q));
                        if (ri < 0 || idx < 0 || idx >= nv)
                            return osdm_io_fail(err, OSDM_ERR_INDEX_RANGE, name, line,
                                                "face %lld: vertex index %s out of range [0, %lld)", item,
                                                osdm_io_quote(b, e, q, sizeof q), nv);
                        keep.append(b, e);
                        keep.push_back(' ');
                    } else {
                        double v;
                        if (!osdm_parse_double_token(b, e, &v))
                            return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "%s %lld: malformed number '%s'",
                                                el.name.c_str(), item, osdm_io_quote(b, e, q, sizeof q));
                    }
                }
                if (isIdx) {
                    corners += k;
                    if (corners > std::numeric_limits<int>::max())
                        return osdm_io_fail(err, OSDM_ERR_LIMIT, name, line, "more than %d face corners",
                                            std::numeric_limits<int>::max());
                }
            }
            if (osdm_text_token(&t, &b, &e))
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "%s %lld: unexpected extra value '%s'",
                                    el.name.c_str(), item, osdm_io_quote(b, e, q, sizeof q));
            if (isV || isF) {
                keep.back() = '\n';
                out += keep;
            }
            osdm_text_next_line(&t);
        }
    }
    return OSDM_OK;
}

osdm_status readPly(const char *name, const char *data, size_t size, const osdm_read_limits *limits,
                    osdm_mesh_arrays *out, osdm_error *err)
{
    long long maxV, maxF;
    osdm_io_limits(limits, &maxV, &maxF);
    PlyHeader h;
    osdm_status s = parsePlyHeader(name, data, size, h, err);
    if (s != OSDM_OK) return s;

    PlyPlan plan;
    for (size_t i = 0; i < h.elements.size(); i++) {
        if (h.elements[i].name == "vertex") plan.vertexElem = (int)i;
        if (h.elements[i].name == "face") plan.faceElem = (int)i;
    }
    if (plan.vertexElem < 0) return osdm_io_fail(err, OSDM_ERR_PARSE, name, 0, "no 'vertex' element in the header");
    const PlyElement &ve = h.elements[plan.vertexElem];
    for (size_t pi = 0; pi < ve.props.size(); pi++)
        for (int a = 0; a < 3; a++)
            if (ve.props[pi].name == kAxis[a]) {
                if (ve.props[pi].list)
                    return osdm_io_fail(err, OSDM_ERR_PARSE, name, ve.line, "vertex property '%s' is a list",
                                        kAxis[a]);
                plan.xyz[a] = (int)pi;
            }
    for (int a = 0; a < 3; a++)
        if (plan.xyz[a] < 0)
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, ve.line, "vertex element has no '%s' property", kAxis[a]);
    if (h.format != PLY_ASCII)
        for (int a = 0; a < 3; a++)
            if (!plyIsFloat(ve.props[plan.xyz[a]].type))
                return osdm_io_fail(err, OSDM_ERR_UNSUPPORTED, name, ve.line,
                                    "binary '%s' coordinates of type %s: OpenMesh reads only float or double",
                                    kAxis[a], plyName(ve.props[plan.xyz[a]].type));
    if (ve.count > maxV)
        return osdm_io_fail(err, OSDM_ERR_LIMIT, name, ve.line,
                            "header announces %lld vertices, more than the read limit of %lld", ve.count, maxV);
    if (plan.faceElem < 0 || h.elements[plan.faceElem].count == 0)
        return osdm_io_fail(err, OSDM_ERR_EMPTY_MESH, name, 0, "no faces (%lld vertices)", ve.count);
    const PlyElement &fe = h.elements[plan.faceElem];
    if (fe.count > maxF)
        return osdm_io_fail(err, OSDM_ERR_LIMIT, name, fe.line,
                            "header announces %lld faces, more than the read limit of %lld", fe.count, maxF);
    for (size_t pi = 0; pi < fe.props.size(); pi++)
        if (fe.props[pi].list && (fe.props[pi].name == "vertex_indices" || fe.props[pi].name == "vertex_index")) {
            if (plan.indices >= 0)
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, fe.line, "face element has two vertex index lists");
            plan.indices = (int)pi;
        }
    if (plan.indices < 0)
        return osdm_io_fail(err, OSDM_ERR_PARSE, name, fe.line, "face element has no vertex_indices list");
    if (plyIsFloat(fe.props[plan.indices].type))
        return osdm_io_fail(err, OSDM_ERR_PARSE, name, fe.line, "vertex_indices are not integers");
    if (plan.faceElem < plan.vertexElem)
        return osdm_io_fail(err, OSDM_ERR_UNSUPPORTED, name, fe.line,
                            "faces stored before vertices: OpenMesh's PLY reader cannot read that");
    // Elements read before the faces: each item must take room, and all must fit the file.
    const size_t bodySize = size - h.body;
    unsigned long long need = 0;
    for (int ei = 0; ei <= plan.faceElem; ei++) {
        const PlyElement &el = h.elements[ei];
        if (el.count > 0 && el.props.empty())
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, el.line, "element '%s' has no properties",
                                el.name.c_str());
        unsigned long long item = 0;
        for (const PlyProp &pr : el.props)
            item += h.format == PLY_ASCII ? 2 : plySize(pr.list ? pr.count : pr.type);
        if (el.count > 0 && (unsigned long long)el.count > (bodySize + 1 - need) / item)
            return osdm_io_fail(err, OSDM_ERR_LIMIT, name, el.line,
                                "header announces %lld %s items: more than the %zu bytes of data could hold "
                                "(corrupt header or truncated file)",
                                el.count, el.name.c_str(), bodySize);
        need += (unsigned long long)el.count * item;
    }

    // Check the data and build the canonical file OpenMesh will read.
    std::string body;
    s = h.format == PLY_ASCII ? walkPlyAscii(name, data, size, h, plan, body, err)
                              : walkPlyBinary(name, data, size, h, plan, body, err);
    if (s != OSDM_OK) return s;
    const PlyProp &ip = fe.props[plan.indices];
    static const char *countName[] = {"", "uchar", "uint16", "", "int"}; // by size: OpenMesh's list types
    std::string canon = "ply\nformat ";
    canon += h.format == PLY_ASCII ? "ascii" : h.format == PLY_LE ? "binary_little_endian" : "binary_big_endian";
    canon += " 1.0\nelement vertex " + std::to_string(ve.count) + "\n";
    for (size_t pi = 0; pi < ve.props.size(); pi++)
        for (int a = 0; a < 3; a++)
            if ((int)pi == plan.xyz[a])
                canon += std::string("property ") + plyName(ve.props[pi].type) + " " + kAxis[a] + "\n";
    canon += "element face " + std::to_string(fe.count) + "\n";
    canon += std::string("property list ") + countName[plySize(ip.count)] + " " + plyName(ip.type) +
             " vertex_indices\nend_header\n";
    canon += body;
    canon += '\n'; // so that no read of the last value meets the end of the stream

    RecordingImporter imp(maxV, maxF);
    bool ok;
    {
        OpenMeshCall call;
        std::istringstream in(canon, std::ios::in | std::ios::binary);
        in.imbue(std::locale::classic());
        OpenMesh::IO::Options opt;
        ok = OpenMesh::IO::PLYReader().read(in, imp, opt);
    }
    if (!ok || imp.overflow || imp.badIndex || (long long)imp.n_vertices() != ve.count ||
        (long long)imp.n_faces() != fe.count)
        return osdm_io_fail(err, OSDM_ERR_PARSE, name, 0,
                            "OpenMesh's PLY reader failed (%zu of %lld vertices, %zu of %lld faces read)",
                            imp.n_vertices(), ve.count, imp.n_faces(), fe.count);
    return exportArrays(name, imp.pos, imp.fsize, imp.fv, out, err);
}

// ---- STL ------------------------------------------------------------------

float leFloat(const unsigned char *p)
{
    uint32_t u = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

bool equalsNoCase(const std::string &a, const char *b)
{
    size_t n = std::strlen(b);
    if (a.size() != n) return false;
    for (size_t i = 0; i < n; i++)
        if (std::tolower((unsigned char)a[i]) != b[i]) return false;
    return true;
}

// Mirrors how OpenMesh's ASCII STL reader walks the text ('\n'-separated lines,
// a line containing "outer" / "OUTER" is followed by three vertex lines) and
// checks what it would read. Returns the facet count in *facets.
osdm_status checkStlAscii(const char *name, const char *data, size_t size, long long maxF, long long *facets,
                          osdm_error *err)
{
    const char *p = data, *end = data + size;
    long line = 0;
    long long n = 0;
    auto nextLine = [&](const char *&b, const char *&e) -> bool {
        if (p >= end) return false;
        const char *nl = (const char *)std::memchr(p, '\n', (size_t)(end - p));
        b = p;
        e = nl ? nl : end;
        p = nl ? nl + 1 : end;
        line++;
        return true;
    };
    const char *b, *e;
    while (nextLine(b, e)) {
        std::string l(b, e);
        if (l.find("outer") == std::string::npos && l.find("OUTER") == std::string::npos) continue;
        if (n >= maxF)
            return osdm_io_fail(err, OSDM_ERR_LIMIT, name, line, "more than %lld triangles (the read limit)", maxF);
        for (int k = 0; k < 3; k++) {
            if (!nextLine(b, e))
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line, "truncated: facet %lld has %d of 3 vertices", n,
                                    k);
            std::vector<std::string> tok = splitBlanks(b, e);
            bool good = tok.size() >= 4 && equalsNoCase(tok[0], "vertex");
            for (int c = 1; good && c <= 3; c++) {
                double v;
                good = osdm_parse_double_token(tok[c].data(), tok[c].data() + tok[c].size(), &v) &&
                       std::isfinite(v) && std::fabs(v) <= FLT_MAX;
            }
            if (!good) {
                char q[48];
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, line,
                                    "facet %lld: expected 'vertex x y z' with finite float coordinates, found '%s'",
                                    n, osdm_io_quote(b, e, q, sizeof q));
            }
        }
        n++;
    }
    *facets = n;
    return OSDM_OK;
}

osdm_status readStl(const char *name, const char *data, size_t size, const osdm_read_limits *limits,
                    osdm_mesh_arrays *out, osdm_error *err)
{
    long long maxV, maxF;
    osdm_io_limits(limits, &maxV, &maxF);
    if (size == 0) return osdm_io_fail(err, OSDM_ERR_EMPTY_MESH, name, 0, "empty file");
    const unsigned char *u = (const unsigned char *)data;
    unsigned long long nT = 0;
    bool binary = false;
    if (size >= 84) {
        nT = (unsigned long long)u[80] | (unsigned long long)u[81] << 8 | (unsigned long long)u[82] << 16 |
             (unsigned long long)u[83] << 24;
        binary = 84 + 50 * nT == size;
    }
    long long facets = 0;
    if (binary) {
        if ((long long)nT > maxF)
            return osdm_io_fail(err, OSDM_ERR_LIMIT, name, 0, "%llu triangles, more than the read limit of %lld", nT,
                                maxF);
        for (unsigned long long t = 0; t < nT; t++) {
            const unsigned char *rec = u + 84 + 50 * t;
            for (int c = 3; c < 12; c++)
                if (!std::isfinite(leFloat(rec + 4 * c)))
                    return osdm_io_fail(err, OSDM_ERR_NONFINITE, name, 0, "triangle %llu has a NaN or Inf corner", t);
        }
        facets = (long long)nT;
    } else {
        osdm_status s = checkStlAscii(name, data, size, maxF, &facets, err);
        if (s != OSDM_OK) return s;
        if (facets == 0) {
            size_t i = 0;
            while (i < size && std::isspace((unsigned char)data[i])) i++;
            if (size - i >= 5 && std::strncmp(data + i, "solid", 5) == 0)
                return osdm_io_fail(err, OSDM_ERR_EMPTY_MESH, name, 0, "no facets");
            if (size >= 84)
                return osdm_io_fail(err, OSDM_ERR_PARSE, name, 0,
                                    "not an STL file: no 'solid' header, and the size %zu is not the binary size "
                                    "84 + 50 * %llu (truncated binary STL?)",
                                    size, nT);
            return osdm_io_fail(err, OSDM_ERR_PARSE, name, 0, "not an STL file (no 'solid' header, no facets)");
        }
    }
    if (facets == 0) return osdm_io_fail(err, OSDM_ERR_EMPTY_MESH, name, 0, "no triangles");

    RecordingImporter imp(maxV, maxF);
    bool ok;
    {
        OpenMeshCall call;
        std::istringstream in(std::string(data, size), std::ios::in | std::ios::binary);
        in.imbue(std::locale::classic());
        OpenMesh::IO::Options opt;
        if (binary) opt += OpenMesh::IO::Options::Binary;
        ok = OpenMesh::IO::STLReader().read(in, imp, opt);
    }
    if (imp.overflow && (long long)imp.n_vertices() >= maxV)
        return osdm_io_fail(err, OSDM_ERR_LIMIT, name, 0, "more than %lld distinct vertices (the read limit)", maxV);
    if (!ok || imp.overflow || imp.badIndex || (long long)imp.n_faces() > facets)
        return osdm_io_fail(err, OSDM_ERR_PARSE, name, 0, "OpenMesh's STL reader failed (%zu of %lld triangles read)",
                            imp.n_faces(), facets);
    if ((long long)imp.n_faces() < facets)
        return osdm_io_fail(err, OSDM_ERR_DEGENERATE_FACE, name, 0,
                            "%lld of the %lld triangles have two corners at the same position (OpenMesh's STL "
                            "reader drops them once equal points are welded)",
                            facets - (long long)imp.n_faces(), facets);
    return exportArrays(name, imp.pos, imp.fsize, imp.fv, out, err);
}

#endif // OSDM_HAVE_OPENMESH

osdm_status readMeshFile(const char *path, const osdm_read_limits *limits, osdm_mesh_arrays *out, osdm_error *err)
{
    /* What is wrong with the path comes before what is wrong with its name. */
    struct stat st;
    if (stat(path, &st) != 0)
        return osdm_fail(err, OSDM_ERR_IO, "%s: cannot open: %s", path, std::strerror(errno));
    if (S_ISDIR(st.st_mode)) return osdm_fail(err, OSDM_ERR_IO, "%s: is a directory, not a mesh file", path);
    const std::string ext = lowerExtension(path);
    if (ext == "obj") return osdm_read_obj(path, limits, out, err);
    if (ext == "off") return osdm_read_off(path, limits, out, err);
    if (ext == "ply" || ext == "stl") {
#ifndef OSDM_HAVE_OPENMESH
        (void)limits;
        return osdm_fail(err, OSDM_ERR_UNSUPPORTED, "%s: %s input needs a build with OpenMesh",
                         osdm_io_basename(path), ext == "ply" ? "PLY" : "STL");
#else
        Buffer buf;
        osdm_status s = osdm_io_read_file(path, &buf.data, &buf.size, err);
        if (s != OSDM_OK) return s;
        const char *name = osdm_io_basename(path);
        return ext == "ply" ? readPly(name, buf.data, buf.size, limits, out, err)
                            : readStl(name, buf.data, buf.size, limits, out, err);
#endif
    }
    if (ext.empty())
        return osdm_fail(err, OSDM_ERR_UNSUPPORTED, "%s: no file extension (expected .obj, .off, .ply or .stl)",
                         osdm_io_basename(path));
    char q[32];
    return osdm_fail(err, OSDM_ERR_UNSUPPORTED, "%s: unknown mesh file extension '.%s' (expected .obj, .off, .ply or .stl)",
                     osdm_io_basename(path), osdm_io_quote(ext.data(), ext.data() + ext.size(), q, sizeof q));
}

} // namespace

extern "C" osdm_status osdm_read_mesh_file(const char *path, const osdm_read_limits *limits,
                                           osdm_mesh_arrays *out, osdm_error *err)
{
    if (!out) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_read_mesh_file: no output arrays given");
    std::memset(out, 0, sizeof *out);
    if (!path || !*path) return osdm_fail(err, OSDM_ERR_INVALID_ARGUMENT, "osdm_read_mesh_file: no file path given");
    try {
        return readMeshFile(path, limits, out, err);
    } catch (const std::bad_alloc &) {
        osdm_mesh_arrays_free(out);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "%s: out of memory", osdm_io_basename(path));
    } catch (const std::exception &e) {
        osdm_mesh_arrays_free(out);
        return osdm_fail(err, OSDM_ERR_PARSE, "%s: %s", osdm_io_basename(path), e.what());
    } catch (...) {
        osdm_mesh_arrays_free(out);
        return osdm_fail(err, OSDM_ERR_PARSE, "%s: unexpected failure while reading", osdm_io_basename(path));
    }
}
