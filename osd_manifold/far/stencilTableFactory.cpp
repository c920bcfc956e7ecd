// far/stencilTableFactory.cpp: stencil and limit stencil tables over base vertices
// (far/stencilTableFactory.h), instantiated for float and double.
#include "osd_manifold/far/stencilTableFactory.h"

#include "osd_manifold/far/error.h"
#include "osd_manifold/far/splineData.h"

#include <new>

namespace OsdManifold {
namespace Far {

namespace {

// The float tables are the derived StencilTable / LimitStencilTable classes, so the
// static_casts of the float factories are valid downcasts.
template <typename REAL>
struct Tables;
template <>
struct Tables<float> {
    typedef StencilTable Stencils;
    typedef LimitStencilTable Limit;
};
template <>
struct Tables<double> {
    typedef StencilTableReal<double> Stencils;
    typedef LimitStencilTableReal<double> Limit;
};

} // namespace

template <typename REAL>
StencilTableReal<REAL> const *StencilTableFactoryReal<REAL>::Create(TopologyRefiner const &refiner, Options options)
{
    try {
        int nb = refiner.GetNumVerticesTotal();
        if (options.interpolationMode == INTERPOLATE_FACE_VARYING) {
            Error(FAR_CODING_ERROR, "StencilTableFactory::Create: osd_manifold has no face-varying channels");
            return nullptr;
        }
        std::vector<int> sizes;
        std::vector<Index> indices;
        std::vector<REAL> weights;
        if (options.generateControlVerts) {
            sizes.assign((size_t)nb, 1);
            indices.resize((size_t)nb);
            for (int i = 0; i < nb; ++i) indices[(size_t)i] = i;
            weights.assign((size_t)nb, (REAL)1);
        }
        return new typename Tables<REAL>::Stencils(nb, std::move(sizes), std::move(indices), std::move(weights));
    } catch (...) {
        Error(FAR_RUNTIME_ERROR, "StencilTableFactory::Create: out of memory");
    }
    return nullptr;
}

template <typename REAL>
StencilTableReal<REAL> const *StencilTableFactoryReal<REAL>::Create(int numTables,
                                                                    StencilTableReal<REAL> const **tables)
{
    try {
        if (numTables <= 0 || !tables) return nullptr;
        int ncv = -1;
        std::vector<int> sizes;
        std::vector<Index> indices;
        std::vector<REAL> weights;
        for (int i = 0; i < numTables; ++i) {
            StencilTableReal<REAL> const *t = tables[i];
            if (!t) continue;
            if (ncv >= 0 && t->GetNumControlVertices() != ncv) {
                Error(FAR_CODING_ERROR, "StencilTableFactory::Create: tables with different control vertex counts");
                return nullptr;
            }
            ncv = t->GetNumControlVertices();
            sizes.insert(sizes.end(), t->GetSizes().begin(), t->GetSizes().end());
            indices.insert(indices.end(), t->GetControlIndices().begin(), t->GetControlIndices().end());
            weights.insert(weights.end(), t->GetWeights().begin(), t->GetWeights().end());
        }
        if (ncv < 0) return nullptr;
        return new typename Tables<REAL>::Stencils(ncv, std::move(sizes), std::move(indices), std::move(weights));
    } catch (...) {
        Error(FAR_RUNTIME_ERROR, "StencilTableFactory::Create: out of memory");
    }
    return nullptr;
}

template <typename REAL>
StencilTableReal<REAL> const *StencilTableFactoryReal<REAL>::AppendLocalPointStencilTable(
    TopologyRefiner const &refiner, StencilTableReal<REAL> const *baseStencilTable,
    StencilTableReal<REAL> const *localPointStencilTable, bool factorize)
{
    (void)refiner;
    (void)factorize; // local points already refer to base vertices only
    if (!localPointStencilTable || localPointStencilTable->GetNumStencils() == 0) return nullptr;
    if (!baseStencilTable) return nullptr;
    StencilTableReal<REAL> const *both[2] = {baseStencilTable, localPointStencilTable};
    return Create(2, both);
}

template <typename REAL>
LimitStencilTableReal<REAL> const *LimitStencilTableFactoryReal<REAL>::Create(
    TopologyRefiner const &refiner, LocationArrayVec const &locationArrays, StencilTableReal<REAL> const *cvStencils,
    PatchTable const *patchTable, Options options)
{
    (void)cvStencils;
    try {
        if (options.interpolationMode == INTERPOLATE_FACE_VARYING) {
            Error(FAR_CODING_ERROR, "LimitStencilTableFactory::Create: osd_manifold has no face-varying channels");
            return nullptr;
        }
        std::shared_ptr<internal::SplineData const> data =
            patchTable ? patchTable->GetSplineData() : refiner.GetSplineData();
        if (!data) {
            Error(FAR_CODING_ERROR, "LimitStencilTableFactory::Create: the patch table has no spline");
            return nullptr;
        }
        bool d1 = options.generate1stDerivatives, d2 = options.generate2ndDerivatives;
        bool varying = options.interpolationMode == INTERPOLATE_VARYING;
        int nb = data->GetNumBaseVertices(), maxp = data->GetMaxPatchSize();
        internal::SplineData::Topology const &topo = data->GetTopology();

        std::vector<int> sizes;
        std::vector<Index> indices;
        std::vector<REAL> w[6];
        std::vector<double> wb[6];
        for (auto &b : wb) b.resize((size_t)(maxp > 3 ? maxp : 3));
        std::vector<int> mark((size_t)nb, -1), idx;
        std::vector<double> out[6];
        internal::SplineData::Lease lease = data->Acquire();
        for (LocationArray const &la : locationArrays) {
            int t = la.ptexIdx;
            if (t < 0 || t >= data->GetNumTriangles() || la.numLocations <= 0 || !la.s || !la.t) continue;
            if (!varying && data->GetPatchSize(t) == 0) continue; // no patch there: skipped
            for (int i = 0; i < la.numLocations; ++i) {
                double u = (double)la.s[i], v = (double)la.t[i];
                if (varying) {
                    double lw[6][3] = {{1 - u - v, u, v}, {-1, 1, 0}, {-1, 0, 1}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
                    sizes.push_back(3);
                    for (int k = 0; k < 3; ++k) {
                        indices.push_back(topo.triangleCorners[(size_t)(3 * t + k)]);
                        for (int a = 0; a < 6; ++a)
                            if (a == 0 || (a < 3 && d1) || (a >= 3 && d2)) w[a].push_back((REAL)lw[a][k]);
                    }
                    continue;
                }
                double *p[6] = {wb[0].data(),       d1 ? wb[1].data() : 0, d1 ? wb[2].data() : 0,
                                d2 ? wb[3].data() : 0, d2 ? wb[4].data() : 0, d2 ? wb[5].data() : 0};
                if (data->EvaluateBasis(lease, t, u, v, p[0], p[1], p[2], p[3], p[4], p[5]) <= 0) continue;
                double const *pc[6] = {p[0], p[1], p[2], p[3], p[4], p[5]};
                data->ComposeWithStencils(t, 6, pc, idx, out, mark);
                sizes.push_back((int)idx.size());
                indices.insert(indices.end(), idx.begin(), idx.end());
                for (int a = 0; a < 6; ++a)
                    if (pc[a])
                        for (double x : out[a]) w[a].push_back((REAL)x);
            }
        }
        return new typename Tables<REAL>::Limit(nb, std::move(sizes), std::move(indices), std::move(w[0]),
                                                std::move(w[1]), std::move(w[2]), std::move(w[3]), std::move(w[4]),
                                                std::move(w[5]));
    } catch (std::bad_alloc const &) {
        Error(FAR_RUNTIME_ERROR, "LimitStencilTableFactory::Create: out of memory");
    } catch (...) {
        Error(FAR_RUNTIME_ERROR, "LimitStencilTableFactory::Create: internal error");
    }
    return nullptr;
}

template class StencilTableFactoryReal<float>;
template class StencilTableFactoryReal<double>;
template class LimitStencilTableFactoryReal<float>;
template class LimitStencilTableFactoryReal<double>;

} // namespace Far
} // namespace OsdManifold
