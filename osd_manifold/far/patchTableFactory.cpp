// far/patchTableFactory.cpp: one patch per evaluable base triangle, grouped by size;
// local point stencils from the spline's control stencils (far/patchTableFactory.h).
#include "osd_manifold/far/patchTableFactory.h"

#include "osd_manifold/far/error.h"
#include "osd_manifold/far/splineData.h"

#include <map>
#include <utility>
#include <new>

namespace OsdManifold {
namespace Far {

PatchTable *PatchTableFactory::Create(TopologyRefiner const &refiner, Options options,
                                      ConstIndexArray selectedFaces)
{
    (void)options;
    try {
        std::shared_ptr<internal::SplineData const> const &data = refiner.GetSplineData();
        internal::SplineData::Topology const &topo = data->GetTopology();
        int ntri = data->GetNumTriangles(), nb = data->GetNumBaseVertices();

        std::vector<char> selected((size_t)ntri, selectedFaces.empty() ? 1 : 0);
        for (int i = 0; i < selectedFaces.size(); ++i) {
            int f = selectedFaces[i];
            if (f < 0 || f + 1 >= (int)topo.faceOffsets.size()) {
                Error(FAR_CODING_ERROR, "PatchTableFactory::Create: selected face %d out of range", f);
                return nullptr;
            }
            int k = topo.faceOffsets[(size_t)f + 1] - topo.faceOffsets[(size_t)f];
            for (int j = 0; j + 2 < k; ++j) selected[(size_t)(topo.faceFirstTriangle[(size_t)f] + j)] = 1;
        }

        // (type, size) -> triangles: spline patches first, then fill patches, each by size
        std::map<std::pair<int, int>, std::vector<int>> bySize;
        for (int t = 0; t < ntri; ++t)
            if (selected[(size_t)t] && data->GetPatchSize(t) > 0) {
                int type = data->IsFillPatch(t) ? PatchDescriptor::MANIFOLD_FILL : PatchDescriptor::MANIFOLD_SPLINE;
                bySize[std::make_pair(type, data->GetPatchSize(t))].push_back(t);
            }

        std::unique_ptr<PatchTable> table(new PatchTable());
        table->_data = data;
        table->_numPtexFaces = ntri;
        table->_maxValence = topo.maxValence;
        PatchTable::PatchHandle none;
        none.arrayIndex = none.patchIndex = none.vertIndex = -1;
        table->_faceHandle.assign((size_t)ntri, none);
        for (auto const &kv : bySize) {
            PatchTable::PatchArray a;
            const int size = kv.first.second;
            a.desc = PatchDescriptor(kv.first.first, size);
            a.numPatches = (int)kv.second.size();
            a.patchIndex = (int)table->_paramTable.size();
            a.vertIndex = (int)table->_patchVerts.size();
            int arrayIndex = (int)table->_arrays.size();
            table->_arrays.push_back(a);
            for (int t : kv.second) {
                PatchTable::PatchHandle &h = table->_faceHandle[(size_t)t];
                h.arrayIndex = arrayIndex;
                h.patchIndex = (int)table->_paramTable.size();
                h.vertIndex = (int)table->_patchVerts.size();
                int const *cvs = data->GetPatchControlPoints(t);
                for (int j = 0; j < size; ++j) table->_patchVerts.push_back(nb + cvs[j]);
                PatchParam p;
                p.Set(t, 0, 0, 0, false, 0, 0, true);
                table->_paramTable.push_back(p);
                for (int k = 0; k < 3; ++k) table->_varyingVerts.push_back(topo.triangleCorners[(size_t)(3 * t + k)]);
            }
        }

        // Local point stencils: control point i from base vertices.
        int ncp = data->GetNumControlPoints();
        int const *off = data->GetStencilOffsets(), *idx = data->GetStencilIndices();
        double const *w = data->GetStencilWeights();
        std::vector<int> sizes((size_t)ncp);
        for (int i = 0; i < ncp; ++i) sizes[(size_t)i] = off[i + 1] - off[i];
        std::vector<Index> indices(idx, idx + off[ncp]);
        std::vector<double> wd(w, w + off[ncp]);
        std::vector<float> wf(wd.begin(), wd.end());
        table->_localStencils.reset(new StencilTable(nb, sizes, indices, std::move(wf)));
        table->_localStencilsDouble.reset(
            new StencilTableReal<double>(nb, std::move(sizes), std::move(indices), std::move(wd)));
        return table.release();
    } catch (std::bad_alloc const &) {
        Error(FAR_RUNTIME_ERROR, "PatchTableFactory::Create: out of memory");
    } catch (...) {
        Error(FAR_RUNTIME_ERROR, "PatchTableFactory::Create: internal error");
    }
    return nullptr;
}

} // namespace Far
} // namespace OsdManifold
