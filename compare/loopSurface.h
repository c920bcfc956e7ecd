// loopSurface.h: the reference surface, OpenSubdiv's Loop limit surface of the
// control mesh (Sdc::SCHEME_LOOP, VTX_BOUNDARY_EDGE_ONLY), built the way a renderer
// builds it: feature-adaptive refinement to an isolation level, a double-precision
// Far::PatchTable with Gregory-basis end caps, one stencil table that makes every
// refined vertex and local point from the base vertices, and evaluation by
// Far::PatchMap::FindPatch + PatchTable::EvaluateBasis + the weighted sum over the
// patch's control vertices. A second, independent path through Bfr::Surface
// (Bfr::RefinerSurfaceFactory, approximation level = isolation level) is the
// cross-check. Face f is the mesh's triangle f, which for Loop on a triangle mesh
// is also the ptex face f (checked at construction with Far::PtexIndices).
#ifndef OSDM_COMPARE_LOOPSURFACE_H
#define OSDM_COMPARE_LOOPSURFACE_H

#include <memory>
#include <string>

#include "surface.h"

namespace osdm_cmp {

class LoopSurface final : public Surface {
public:
    struct Stats {
        int isolation = 0;
        int refinedLevels = 0;
        int refinedVertices = 0; // beyond the base level, all levels
        int localPoints = 0;
        int patches = 0, regularPatches = 0, gregoryPatches = 0, otherPatches = 0;
        int maxPatchVertices = 0;
        double refineSeconds = 0, patchTableSeconds = 0, stencilSeconds = 0, totalSeconds = 0;
    };

    // Returns null and fills *err when OpenSubdiv refuses the mesh.
    static std::unique_ptr<LoopSurface> create(const MeshTopo &topo, int isolation, std::string *err);
    ~LoopSurface() override;

    const char *name() const override { return "loop"; }
    int numFaces() const override;
    bool faceEvaluable(int face) const override;
    int evaluate(int n, const int *faces, const double *uv, const EvalOut &out, int threads) const override;
    double constructionSeconds() const override { return stats_.totalSeconds; }

    // The Bfr::Surface path (one thread, for checks; builds its factory on first use).
    int evaluateBfr(int n, const int *faces, const double *uv, const EvalOut &out) const;

    const Stats &stats() const { return stats_; }

    struct Impl;

private:
    LoopSurface() = default;
    std::unique_ptr<Impl> impl_;
    Stats stats_;
};

} // namespace osdm_cmp

#endif
