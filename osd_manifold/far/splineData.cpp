// far/splineData.cpp: construction of the shared mesh + spline object, base-level
// topology tables, corner-order mapping, pooled evaluation (far/splineData.h).
#include "osd_manifold/far/splineData.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace OsdManifold {
namespace Far {
namespace internal {

namespace {

// Barycentric coordinate i of (u, v) in the caller's corner order: grad and constant.
const double kGrad[3][2] = {{-1, -1}, {1, 0}, {0, 1}};
const double kConst[3] = {1, 0, 0};

void clampToTriangle(double &u, double &v)
{
    if (u < 0) u = 0;
    if (v < 0) v = 0;
    double s = u + v;
    if (s > 1) {
        u /= s;
        v /= s;
    }
}

} // namespace

SplineData::Lease::~Lease()
{
    if (_s && _owner) {
        std::lock_guard<std::mutex> g(_owner->_poolMutex);
        _owner->_pool.push_back(_s);
    }
}

SplineData::Lease SplineData::Acquire() const
{
    {
        std::lock_guard<std::mutex> g(_poolMutex);
        if (!_pool.empty()) {
            Scratch *s = _pool.back();
            _pool.pop_back();
            return Lease(this, s);
        }
    }
    Scratch *s = new Scratch;
    osdm_error err;
    if (osdm_spline_workspace_create(_spline, &s->ws, &err) != OSDM_OK) s->ws = nullptr; // the core then allocates per call
    s->buf.resize((size_t)5 * (size_t)(_maxPatch > 0 ? _maxPatch : 1));
    return Lease(this, s);
}

SplineData::~SplineData()
{
    for (Scratch *s : _pool) {
        if (s->ws) osdm_spline_workspace_destroy(s->ws);
        delete s;
    }
    osdm_spline_destroy(_spline);
    osdm_mesh_destroy(_mesh);
}

std::shared_ptr<SplineData> SplineData::Create(Input const &in, std::string *message)
{
    auto fail = [&](std::string const &m) {
        if (message) *message = m;
        return std::shared_ptr<SplineData>();
    };
    if (in.numVertices <= 0 || in.numFaces <= 0)
        return fail("empty mesh: numVertices and numFaces must be positive");
    if (!in.numVertsPerFace || !in.vertIndicesPerFace)
        return fail("numVertsPerFace or vertIndicesPerFace is null");

    // Without domainPositions the domain metric is equilateral (the core's NULL positions).
    std::vector<double> pos(in.domainPositions ? (size_t)in.numVertices * 3 : 0);
    for (size_t i = 0; i < pos.size(); ++i) pos[i] = (double)in.domainPositions[i];

    std::shared_ptr<SplineData> d(new SplineData());
    osdm_error err;
    osdm_mesh_desc md = {in.numVertices, pos.empty() ? nullptr : pos.data(), in.numFaces, in.numVertsPerFace,
                         in.vertIndicesPerFace};
    osdm_status st = osdm_mesh_create(&md, &d->_mesh, &err);
    if (st != OSDM_OK) {
        d->_mesh = nullptr;
        return fail(std::string("invalid topology (") + osdm_status_name(st) + "): " + err.message);
    }
    st = osdm_spline_create(d->_mesh, &in.splineOptions, &d->_spline, &err);
    if (st != OSDM_OK) {
        d->_spline = nullptr;
        return fail(std::string("the manifold spline could not be built (") + osdm_status_name(st) + "): " +
                    err.message);
    }
    d->_nv = osdm_spline_num_base_vertices(d->_spline);
    d->_ntri = osdm_spline_num_faces(d->_spline);
    d->_ncp = osdm_spline_num_control_points(d->_spline);
    d->_degree = osdm_spline_degree(d->_spline);
    d->_maxPatch = osdm_spline_max_patch_size(d->_spline);
    osdm_spline_control_stencils(d->_spline, &d->_stOffsets, &d->_stIndices, &d->_stWeights);

    d->_patchSize.resize((size_t)d->_ntri);
    d->_patchCvs.resize((size_t)d->_ntri);
    d->_patchFill.resize((size_t)d->_ntri);
    for (int t = 0; t < d->_ntri; ++t) {
        int const *cvs = nullptr;
        int n = osdm_spline_patch_vertices(d->_spline, t, &cvs);
        d->_patchSize[(size_t)t] = n > 0 ? n : 0;
        d->_patchCvs[(size_t)t] = n > 0 ? cvs : nullptr;
        d->_patchFill[(size_t)t] = osdm_spline_patch_type(d->_spline, t) == OSDM_PATCH_FILL;
        d->_maxPatch = std::max(d->_maxPatch, n);
    }
    d->buildTopology(in);

    // Corner order: the core's triangle t is the caller's fan triangle t, possibly
    // re-oriented (corners permuted). Record which caller corners are the core's 1 and 2.
    const int *ctri = osdm_mesh_triangles(d->_mesh);
    d->_perm.assign((size_t)d->_ntri * 2, 0);
    for (int t = 0; t < d->_ntri; ++t) {
        const int *mine = &d->_topo.triangleCorners[(size_t)t * 3];
        for (int k = 1; k < 3; ++k) {
            int which = k; // identity unless found elsewhere
            for (int j = 0; j < 3; ++j)
                if (mine[j] == ctri[3 * t + k]) which = j;
            d->_perm[(size_t)t * 2 + (size_t)(k - 1)] = (signed char)which;
        }
    }
    return d;
}

void SplineData::buildTopology(Input const &in)
{
    Topology &T = _topo;
    int nf = in.numFaces, nv = in.numVertices;
    T.faceOffsets.resize((size_t)nf + 1);
    T.faceOffsets[0] = 0;
    for (int f = 0; f < nf; ++f) T.faceOffsets[(size_t)f + 1] = T.faceOffsets[(size_t)f] + in.numVertsPerFace[f];
    size_t nfv = (size_t)T.faceOffsets[(size_t)nf];
    T.faceVerts.assign(in.vertIndicesPerFace, in.vertIndicesPerFace + nfv);

    // Triangles in fan order.
    T.faceFirstTriangle.resize((size_t)nf);
    for (int f = 0; f < nf; ++f) {
        int o = T.faceOffsets[(size_t)f], k = in.numVertsPerFace[f];
        T.faceFirstTriangle[(size_t)f] = (int)T.triangleFace.size();
        for (int j = 0; j + 2 < k; ++j) {
            T.triangleFace.push_back(f);
            T.triangleCorners.push_back(T.faceVerts[(size_t)o]);
            T.triangleCorners.push_back(T.faceVerts[(size_t)(o + j + 1)]);
            T.triangleCorners.push_back(T.faceVerts[(size_t)(o + j + 2)]);
        }
    }

    // Edges: sorted unique vertex pairs.
    std::vector<std::pair<uint64_t, int>> keys(nfv);
    for (int f = 0; f < nf; ++f) {
        int o = T.faceOffsets[(size_t)f], k = in.numVertsPerFace[f];
        for (int j = 0; j < k; ++j) {
            uint32_t a = (uint32_t)T.faceVerts[(size_t)(o + j)], b = (uint32_t)T.faceVerts[(size_t)(o + (j + 1) % k)];
            if (a > b) std::swap(a, b);
            keys[(size_t)(o + j)] = {((uint64_t)a << 32) | b, o + j};
        }
    }
    std::sort(keys.begin(), keys.end());
    T.faceEdges.resize(nfv);
    int ne = 0;
    for (size_t i = 0; i < keys.size(); ++i) {
        if (i == 0 || keys[i].first != keys[i - 1].first) {
            T.edgeVerts.push_back((int)(keys[i].first >> 32));
            T.edgeVerts.push_back((int)(keys[i].first & 0xffffffffu));
            ++ne;
        }
        T.faceEdges[(size_t)keys[i].second] = ne - 1;
    }
    // Edge -> faces, vertex -> faces, vertex -> edges (CSR, in face / edge order).
    T.edgeFaceOffsets.assign((size_t)ne + 1, 0);
    T.vertFaceOffsets.assign((size_t)nv + 1, 0);
    T.vertEdgeOffsets.assign((size_t)nv + 1, 0);
    for (size_t i = 0; i < nfv; ++i) {
        ++T.edgeFaceOffsets[(size_t)T.faceEdges[i] + 1];
        ++T.vertFaceOffsets[(size_t)T.faceVerts[i] + 1];
    }
    for (int e = 0; e < ne; ++e) {
        ++T.vertEdgeOffsets[(size_t)T.edgeVerts[(size_t)(2 * e)] + 1];
        ++T.vertEdgeOffsets[(size_t)T.edgeVerts[(size_t)(2 * e + 1)] + 1];
    }
    for (int e = 0; e < ne; ++e) T.edgeFaceOffsets[(size_t)e + 1] += T.edgeFaceOffsets[(size_t)e];
    for (int v = 0; v < nv; ++v) {
        T.vertFaceOffsets[(size_t)v + 1] += T.vertFaceOffsets[(size_t)v];
        T.vertEdgeOffsets[(size_t)v + 1] += T.vertEdgeOffsets[(size_t)v];
    }
    T.edgeFaces.resize(nfv);
    T.edgeFaceLocal.resize(nfv);
    T.vertFaces.resize(nfv);
    T.vertFaceLocal.resize(nfv);
    T.vertEdges.resize((size_t)ne * 2);
    T.vertEdgeLocal.resize((size_t)ne * 2);
    std::vector<int> fillE(T.edgeFaceOffsets.begin(), T.edgeFaceOffsets.end() - 1);
    std::vector<int> fillV(T.vertFaceOffsets.begin(), T.vertFaceOffsets.end() - 1);
    std::vector<int> fillVE(T.vertEdgeOffsets.begin(), T.vertEdgeOffsets.end() - 1);
    for (int f = 0; f < nf; ++f) {
        int o = T.faceOffsets[(size_t)f], k = in.numVertsPerFace[f];
        for (int j = 0; j < k; ++j) {
            int e = T.faceEdges[(size_t)(o + j)], v = T.faceVerts[(size_t)(o + j)];
            int pe = fillE[(size_t)e]++, pv = fillV[(size_t)v]++;
            T.edgeFaces[(size_t)pe] = f;
            T.edgeFaceLocal[(size_t)pe] = (unsigned short)j;
            T.vertFaces[(size_t)pv] = f;
            T.vertFaceLocal[(size_t)pv] = (unsigned short)j;
        }
    }
    for (int e = 0; e < ne; ++e)
        for (int end = 0; end < 2; ++end) {
            int v = T.edgeVerts[(size_t)(2 * e + end)];
            int p = fillVE[(size_t)v]++;
            T.vertEdges[(size_t)p] = e;
            T.vertEdgeLocal[(size_t)p] = (unsigned short)end;
        }
    T.edgeBoundary.assign((size_t)ne, 0);
    T.vertBoundary.assign((size_t)nv, 0);
    for (int e = 0; e < ne; ++e)
        if (T.edgeFaceOffsets[(size_t)e + 1] - T.edgeFaceOffsets[(size_t)e] == 1) {
            T.edgeBoundary[(size_t)e] = 1;
            T.vertBoundary[(size_t)T.edgeVerts[(size_t)(2 * e)]] = 1;
            T.vertBoundary[(size_t)T.edgeVerts[(size_t)(2 * e + 1)]] = 1;
        }
    T.maxValence = 0;
    for (int v = 0; v < nv; ++v)
        T.maxValence = std::max(T.maxValence, T.vertEdgeOffsets[(size_t)v + 1] - T.vertEdgeOffsets[(size_t)v]);
}

int SplineData::EvaluateBasis(Lease &lease, int t, double u, double v, double *wP, double *wDu, double *wDv,
                              double *wDuu, double *wDuv, double *wDvv) const
{
    if (t < 0 || t >= _ntri) return 0;
    int n = _patchSize[(size_t)t];
    if (n == 0) return 0;
    clampToTriangle(u, v);
    Scratch *s = lease.get();
    osdm_error err;
    osdm_status st;
    int i1 = _perm[(size_t)t * 2], i2 = _perm[(size_t)t * 2 + 1];
    if (i1 == 1 && i2 == 2) {
        st = osdm_spline_evaluate_basis(_spline, t, u, v, wP, wDu, wDv, wDuu, wDuv, wDvv, s->ws, &err);
    } else {
        // Core coordinates: u' = lambda_{i1}(u, v), v' = lambda_{i2}(u, v); M = d(u', v') / d(u, v).
        double M11 = kGrad[i1][0], M12 = kGrad[i1][1], M21 = kGrad[i2][0], M22 = kGrad[i2][1];
        double uc = M11 * u + M12 * v + kConst[i1], vc = M21 * u + M22 * v + kConst[i2];
        bool d1 = wDu || wDv, d2 = wDuu || wDuv || wDvv;
        if (s->buf.size() < (size_t)5 * (size_t)n) s->buf.resize((size_t)5 * (size_t)n);
        double *a = s->buf.data(), *b = a + n, *c = b + n, *e = c + n, *g = e + n;
        st = osdm_spline_evaluate_basis(_spline, t, uc, vc, wP, d1 ? a : nullptr, d1 ? b : nullptr, d2 ? c : nullptr,
                                        d2 ? e : nullptr, d2 ? g : nullptr, s->ws, &err);
        if (st == OSDM_OK) {
            for (int i = 0; i < n; ++i) {
                if (wDu) wDu[i] = M11 * a[i] + M21 * b[i];
                if (wDv) wDv[i] = M12 * a[i] + M22 * b[i];
                if (wDuu) wDuu[i] = M11 * M11 * c[i] + 2 * M11 * M21 * e[i] + M21 * M21 * g[i];
                if (wDuv) wDuv[i] = M11 * M12 * c[i] + (M11 * M22 + M21 * M12) * e[i] + M21 * M22 * g[i];
                if (wDvv) wDvv[i] = M12 * M12 * c[i] + 2 * M12 * M22 * e[i] + M22 * M22 * g[i];
            }
        }
    }
    if (st != OSDM_OK) {
        double nan = std::numeric_limits<double>::quiet_NaN();
        double *outs[6] = {wP, wDu, wDv, wDuu, wDuv, wDvv};
        for (double *o : outs)
            if (o) std::fill(o, o + n, nan);
        return -1;
    }
    return n;
}

void SplineData::ComposeWithStencils(int t, int nw, double const *const *w, std::vector<int> &idx,
                                     std::vector<double> *out, std::vector<int> &mark) const
{
    idx.clear();
    for (int a = 0; a < nw; ++a) out[a].clear();
    int n = _patchSize[(size_t)t];
    int const *cvs = _patchCvs[(size_t)t];
    for (int j = 0; j < n; ++j) {
        int cp = cvs[j];
        for (int k = _stOffsets[cp]; k < _stOffsets[cp + 1]; ++k) {
            int b = _stIndices[k];
            if (mark[(size_t)b] < 0) {
                mark[(size_t)b] = (int)idx.size();
                idx.push_back(b);
                for (int a = 0; a < nw; ++a) out[a].push_back(0.0);
            }
            size_t p = (size_t)mark[(size_t)b];
            for (int a = 0; a < nw; ++a)
                if (w[a]) out[a][p] += w[a][j] * _stWeights[k];
        }
    }
    for (int b : idx) mark[(size_t)b] = -1;
}

SplineData::VertexLimit const &SplineData::GetVertexLimit() const
{
    std::call_once(_limitOnce, [this]() {
        VertexLimit &L = _limit;
        std::vector<int> tri((size_t)_nv, -1), corner((size_t)_nv, -1);
        for (int t = 0; t < _ntri; ++t) {
            if (_patchSize[(size_t)t] == 0) continue;
            for (int k = 0; k < 3; ++k) {
                int v = _topo.triangleCorners[(size_t)(3 * t + k)];
                if (tri[(size_t)v] < 0) {
                    tri[(size_t)v] = t;
                    corner[(size_t)v] = k;
                }
            }
        }
        std::vector<double> wP((size_t)_maxPatch), wDu((size_t)_maxPatch), wDv((size_t)_maxPatch);
        std::vector<int> mark((size_t)_nv, -1), idx;
        std::vector<double> out[3];
        Lease lease = Acquire();
        L.offsets.assign(1, 0);
        for (int v = 0; v < _nv; ++v) {
            int t = tri[(size_t)v];
            bool ok = false;
            if (t >= 0) {
                static const double cu[3] = {0, 1, 0}, cv[3] = {0, 0, 1};
                int k = corner[(size_t)v];
                if (EvaluateBasis(lease, t, cu[k], cv[k], wP.data(), wDu.data(), wDv.data(), nullptr, nullptr,
                                  nullptr) > 0) {
                    double const *w[3] = {wP.data(), wDu.data(), wDv.data()};
                    ComposeWithStencils(t, 3, w, idx, out, mark);
                    for (size_t i = 0; i < idx.size(); ++i) {
                        L.indices.push_back(idx[i]);
                        L.w.push_back(out[0][i]);
                        L.du.push_back(out[1][i]);
                        L.dv.push_back(out[2][i]);
                    }
                    ok = true;
                }
            }
            if (!ok) { // no evaluable face: the vertex itself
                L.indices.push_back(v);
                L.w.push_back(1.0);
                L.du.push_back(0.0);
                L.dv.push_back(0.0);
            }
            L.offsets.push_back((int)L.indices.size());
        }
    });
    return _limit;
}

} // namespace internal
} // namespace Far
} // namespace OsdManifold
