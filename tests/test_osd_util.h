// test_osd_util.h: helpers shared by the tests/test_osd_*.cpp programs: generated
// meshes as TopologyDescriptors, an error/warning callback that records messages,
// and a primvar type with OpenSubdiv's Clear/AddWithWeight interface.
#ifndef OSDM_TEST_OSD_UTIL_H
#define OSDM_TEST_OSD_UTIL_H

#include "osd_manifold/far/error.h"
#include "osd_manifold/far/topologyDescriptor.h"
#include "osd_manifold/far/topologyRefinerFactory.h"

#include <cmath>
#include <string>
#include <vector>

extern "C" {
#include "test_meshes.h"
}

namespace osdtest {

namespace Far = OsdManifold::Far;

struct Mesh {
    int nv = 0, nf = 0;
    std::vector<float> pos;  // 3 per vertex
    std::vector<int> sizes;  // per face
    std::vector<int> verts;  // face vertices
    double diag = 0;

    Far::TopologyDescriptor Descriptor(bool withDomain = true) const {
        Far::TopologyDescriptor d;
        d.numVertices = nv;
        d.numFaces = nf;
        d.numVertsPerFace = sizes.data();
        d.vertIndicesPerFace = verts.data();
        d.domainPositions = withDomain ? pos.data() : nullptr;
        return d;
    }
};

inline Mesh FromTestMesh(test_mesh t) {
    Mesh m;
    m.nv = t.nv;
    m.nf = t.nf;
    m.pos.assign(t.pos, t.pos + 3 * t.nv);
    m.sizes.assign((size_t)t.nf, 3);
    m.verts.assign(t.tri, t.tri + 3 * t.nf);
    tm_free(&t);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (int v = 0; v < m.nv; ++v)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::fmin(lo[k], m.pos[(size_t)(3 * v + k)]);
            hi[k] = std::fmax(hi[k], m.pos[(size_t)(3 * v + k)]);
        }
    m.diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]));
    return m;
}

// A small closed genus-1 mesh: no singular points, every face has a patch.
inline Mesh Torus(int nu = 12, int nvv = 8) { return FromTestMesh(tm_torus(nu, nvv, 2.0, 0.8)); }

inline Far::TopologyRefiner *CreateRefiner(Mesh const &m, bool withDomain = true) {
    Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Options opts(OsdManifold::Sdc::SCHEME_LOOP);
    return Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(m.Descriptor(withDomain), opts);
}

// Records the messages of Far::Error / Far::Warning.
struct Messages {
    static std::vector<std::string> &errors() {
        static std::vector<std::string> e;
        return e;
    }
    static std::vector<std::string> &warnings() {
        static std::vector<std::string> w;
        return w;
    }
    static void onError(Far::ErrorType, const char *msg) { errors().push_back(msg); }
    static void onWarning(const char *msg) { warnings().push_back(msg); }
    static void install() {
        errors().clear();
        warnings().clear();
        Far::SetErrorCallback(onError);
        Far::SetWarningCallback(onWarning);
    }
    static void uninstall() {
        Far::SetErrorCallback(nullptr);
        Far::SetWarningCallback(nullptr);
    }
};

// An N-component primvar with OpenSubdiv's vertex interface.
template <int N, typename REAL = float>
struct Prim {
    REAL v[N];
    void Clear(void * = nullptr) {
        for (int i = 0; i < N; ++i) v[i] = 0;
    }
    void AddWithWeight(Prim const &s, REAL w) {
        for (int i = 0; i < N; ++i) v[i] += w * s.v[i];
    }
};

} // namespace osdtest
#endif
