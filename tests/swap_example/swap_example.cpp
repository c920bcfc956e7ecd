// swap_example.cpp: a program written against OpenSubdiv 3.5 exactly as a renderer
// would use it, built twice (swap_example.h: once with <opensubdiv/...> and
// OpenSubdiv, once with <osd_manifold/...> and OsdManifold). It reads a triangle
// mesh, builds a Loop refiner, refines adaptively with the patch options' refine
// options, builds a patch table with Gregory end caps, fills [base | refined |
// local points] with PrimvarRefiner and the local point stencils, and evaluates
// the limit surface at the coordinates of a Bfr::Tessellation of every face three
// ways: Far (PatchMap + EvaluateBasis, weights sized from the patch descriptors),
// Osd (CpuPatchTable + CpuEvaluator::EvalPatches with BufferDescriptors and
// PatchCoords) and Bfr (RefinerSurfaceFactory + Surface). It writes one line per
// point: face u v, P of each path, Du and Dv of the Far and Osd paths.
//
// usage: swap_example MESH.off|MESH.obj RATE OUT.txt
#include "swap_example.h"

#include SWAP_HEADER(bfr/refinerSurfaceFactory.h)
#include SWAP_HEADER(bfr/surface.h)
#include SWAP_HEADER(bfr/tessellation.h)
#include SWAP_HEADER(far/patchMap.h)
#include SWAP_HEADER(far/patchTableFactory.h)
#include SWAP_HEADER(far/primvarRefiner.h)
#include SWAP_HEADER(far/topologyDescriptor.h)
#include SWAP_HEADER(osd/bufferDescriptor.h)
#include SWAP_HEADER(osd/cpuEvaluator.h)
#include SWAP_HEADER(osd/cpuPatchTable.h)
#include SWAP_HEADER(osd/cpuVertexBuffer.h)
#include SWAP_HEADER(osd/types.h)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace OSD = SWAP_NAMESPACE;
using namespace OSD;

namespace {

// The renderer's vertex: OpenSubdiv's primvar interface.
struct Vertex {
    float p[3];
    void Clear(void * = 0) { p[0] = p[1] = p[2] = 0.0f; }
    void AddWithWeight(Vertex const &src, float w) {
        p[0] += w * src.p[0];
        p[1] += w * src.p[1];
        p[2] += w * src.p[2];
    }
};

// A renderer's own small mesh loader: OFF or OBJ, triangles (Loop's faces).
bool readMesh(const char *path, std::vector<float> &pos, std::vector<int> &tri) {
    std::ifstream in(path);
    if (!in) return false;
    std::string ext = path;
    ext = ext.substr(ext.find_last_of('.') + 1);
    std::string line;
    if (ext == "off") {
        std::string tok;
        int nv = 0, nf = 0, ne = 0;
        in >> tok;
        if (tok != "OFF") return false;
        in >> nv >> nf >> ne;
        pos.resize((size_t)nv * 3);
        for (auto &x : pos) in >> x;
        for (int f = 0; f < nf; ++f) {
            int k;
            in >> k;
            std::vector<int> vs((size_t)k);
            for (auto &v : vs) in >> v;
            for (int j = 1; j + 1 < k; ++j) {
                tri.push_back(vs[0]);
                tri.push_back(vs[(size_t)j]);
                tri.push_back(vs[(size_t)j + 1]);
            }
        }
        return (bool)in;
    }
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string tag;
        ls >> tag;
        if (tag == "v") {
            float x, y, z;
            ls >> x >> y >> z;
            pos.insert(pos.end(), {x, y, z});
        } else if (tag == "f") {
            std::vector<int> vs;
            std::string c;
            while (ls >> c) {
                int i = std::atoi(c.c_str());
                vs.push_back(i > 0 ? i - 1 : (int)(pos.size() / 3) + i);
            }
            for (size_t j = 1; j + 1 < vs.size(); ++j) tri.insert(tri.end(), {vs[0], vs[j], vs[j + 1]});
        }
    }
    return !pos.empty();
}

// osd_manifold reads the domain metric from the descriptor's domainPositions, a
// field OpenSubdiv's descriptor lacks: this sets it where it exists and compiles
// to nothing elsewhere (the one line an OpenSubdiv program adds for osd_manifold).
template <class D>
auto setDomainPositions(D &d, float const *p, int) -> decltype((void)(d.domainPositions = p)) {
    d.domainPositions = p;
}
template <class D>
void setDomainPositions(D &, float const *, long) {}

// Patch coordinates in host memory, for the buffer overload of EvalPatches.
struct PatchCoordBuffer {
    std::vector<Osd::PatchCoord> coords;
    Osd::PatchCoord *BindCpuBuffer() { return coords.data(); }
};

} // namespace

int main(int argc, char **argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s MESH RATE OUT.txt\n", argv[0]);
        return 1;
    }
    std::vector<float> positions;
    std::vector<int> triangles;
    if (!readMesh(argv[1], positions, triangles)) {
        std::fprintf(stderr, "%s: cannot read\n", argv[1]);
        return 2;
    }
    int rate = std::atoi(argv[2]);
    int nverts = (int)positions.size() / 3, nfaces = (int)triangles.size() / 3;
    std::vector<int> vertsPerFace((size_t)nfaces, 3);

    typedef Far::TopologyDescriptor Descriptor;
    Descriptor desc;
    desc.numVertices = nverts;
    desc.numFaces = nfaces;
    desc.numVertsPerFace = vertsPerFace.data();
    desc.vertIndicesPerFace = triangles.data();
    setDomainPositions(desc, positions.data(), 0);

    Sdc::Options sdcOptions;
    sdcOptions.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    Far::TopologyRefiner *refiner = Far::TopologyRefinerFactory<Descriptor>::Create(
        desc, Far::TopologyRefinerFactory<Descriptor>::Options(Sdc::SCHEME_LOOP, sdcOptions));
    if (!refiner) {
        std::fprintf(stderr, "%s: the refiner could not be created\n", argv[1]);
        return 2;
    }

    Far::PatchTableFactory::Options patchOptions(3);
    patchOptions.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
    refiner->RefineAdaptive(patchOptions.GetRefineAdaptiveOptions());
    Far::PatchTable *patchTable = Far::PatchTableFactory::Create(*refiner, patchOptions);

    // [base | refined | local points]
    int nRefinerVertices = refiner->GetNumVerticesTotal();
    int nLocalPoints = patchTable->GetNumLocalPoints();
    std::vector<Vertex> verts((size_t)(nRefinerVertices + nLocalPoints));
    std::memcpy(verts.data(), positions.data(), (size_t)nverts * 3 * sizeof(float));
    Far::PrimvarRefiner primvarRefiner(*refiner);
    Vertex *src = verts.data();
    for (int level = 1; level < refiner->GetNumLevels(); ++level) {
        Vertex *dst = src + refiner->GetLevel(level - 1).GetNumVertices();
        primvarRefiner.Interpolate(level, src, dst);
        src = dst;
    }
    if (nLocalPoints) patchTable->GetLocalPointStencilTable()->UpdateValues(verts.data(), &verts[(size_t)nRefinerVertices]);

    // Weights sized from the patch descriptors.
    int maxCVs = 0;
    for (int a = 0; a < patchTable->GetNumPatchArrays(); ++a)
        maxCVs = std::max(maxCVs, (int)patchTable->GetPatchArrayDescriptor(a).GetNumControlVertices());
    std::vector<float> wP((size_t)maxCVs), wDu((size_t)maxCVs), wDv((size_t)maxCVs);
    Far::PatchMap patchMap(*patchTable);

    // Bfr works from the base mesh: a refiner of its own, not refined.
    Far::TopologyRefiner *baseRefiner = Far::TopologyRefinerFactory<Descriptor>::Create(
        desc, Far::TopologyRefinerFactory<Descriptor>::Options(Sdc::SCHEME_LOOP, sdcOptions));
    typedef Bfr::RefinerSurfaceFactory<> SurfaceFactory;
    SurfaceFactory surfaceFactory(*baseRefiner, SurfaceFactory::Options().SetApproxLevelSmooth(2));
    Bfr::Surface<float> surface;
    Bfr::Surface<float>::PointDescriptor pointDesc(3);
    std::vector<float> patchPoints, tessCoords;

    struct Sample {
        int face;
        float u, v;
        float farP[3], farDu[3], farDv[3], bfrP[3];
    };
    std::vector<Sample> samples;
    PatchCoordBuffer patchCoords;
    for (int face = 0; face < nfaces; ++face) {
        if (!surfaceFactory.InitVertexSurface(face, &surface)) continue;
        patchPoints.resize((size_t)surface.GetNumPatchPoints() * 3);
        surface.PreparePatchPoints(positions.data(), pointDesc, patchPoints.data(), pointDesc);
        Bfr::Tessellation tess(surface.GetParameterization(), rate, Bfr::Tessellation::Options().SetFacetSize(3));
        tessCoords.resize((size_t)tess.GetNumCoords() * 2);
        tess.GetCoords(tessCoords.data());
        for (int i = 0; i < tess.GetNumCoords(); ++i) {
            float u = tessCoords[(size_t)(2 * i)], v = tessCoords[(size_t)(2 * i + 1)];
            Far::PatchTable::PatchHandle const *handle = patchMap.FindPatch(face, u, v);
            if (!handle) continue;
            Sample s;
            s.face = face;
            s.u = u;
            s.v = v;
            // Far
            patchTable->EvaluateBasis(*handle, u, v, wP.data(), wDu.data(), wDv.data());
            Far::ConstIndexArray cvs = patchTable->GetPatchVertices(*handle);
            for (int k = 0; k < 3; ++k) s.farP[k] = s.farDu[k] = s.farDv[k] = 0.0f;
            for (int j = 0; j < cvs.size(); ++j)
                for (int k = 0; k < 3; ++k) {
                    s.farP[k] += wP[(size_t)j] * verts[(size_t)cvs[j]].p[k];
                    s.farDu[k] += wDu[(size_t)j] * verts[(size_t)cvs[j]].p[k];
                    s.farDv[k] += wDv[(size_t)j] * verts[(size_t)cvs[j]].p[k];
                }
            // Bfr
            float du[3], dv[3];
            surface.Evaluate(&tessCoords[(size_t)(2 * i)], patchPoints.data(), pointDesc, s.bfrP, du, dv);
            samples.push_back(s);
            // Osd, below, in one batch
            patchCoords.coords.push_back(Osd::PatchCoord(*handle, u, v));
        }
    }

    // Osd
    int nTotal = nRefinerVertices + nLocalPoints, n = (int)samples.size();
    Osd::CpuVertexBuffer *vertexBuffer = Osd::CpuVertexBuffer::Create(3, nTotal);
    vertexBuffer->UpdateData(&verts[0].p[0], 0, nTotal);
    Osd::CpuVertexBuffer *outP = Osd::CpuVertexBuffer::Create(3, n), *outDu = Osd::CpuVertexBuffer::Create(3, n),
                         *outDv = Osd::CpuVertexBuffer::Create(3, n);
    Osd::CpuPatchTable *cpuPatchTable = Osd::CpuPatchTable::Create(patchTable);
    Osd::BufferDescriptor srcDesc(0, 3, 3), dstDesc(0, 3, 3);
    bool ok = Osd::CpuEvaluator::EvalPatches(vertexBuffer, srcDesc, outP, dstDesc, outDu, dstDesc, outDv, dstDesc, n,
                                             &patchCoords, cpuPatchTable);

    FILE *out = std::fopen(argv[3], "w");
    if (!out) return 2;
    std::fprintf(out, "# face u v  P_far  P_osd  P_bfr  Du_far Dv_far  Du_osd Dv_osd\n");
    float const *P = outP->BindCpuBuffer(), *Du = outDu->BindCpuBuffer(), *Dv = outDv->BindCpuBuffer();
    for (int i = 0; i < n; ++i) {
        Sample const &s = samples[(size_t)i];
        std::fprintf(out, "%d %.9g %.9g", s.face, s.u, s.v);
        float const *cols[7] = {s.farP, &P[3 * i], s.bfrP, s.farDu, s.farDv, &Du[3 * i], &Dv[3 * i]};
        for (int c = 0; c < 7; ++c) std::fprintf(out, "  %.9g %.9g %.9g", cols[c][0], cols[c][1], cols[c][2]);
        std::fprintf(out, "\n");
    }
    std::fclose(out);
    std::printf("%s: %d faces, %d patch arrays, %d patches, %d local points, largest patch %d control vertices, "
                "%d points, EvalPatches %s\n",
                argv[1], nfaces, patchTable->GetNumPatchArrays(), patchTable->GetNumPatchesTotal(), nLocalPoints,
                maxCVs, n, ok ? "ok" : "FAILED");

    delete cpuPatchTable;
    delete outP;
    delete outDu;
    delete outDv;
    delete vertexBuffer;
    delete patchTable;
    delete baseRefiner;
    delete refiner;
    return ok ? 0 : 3;
}
