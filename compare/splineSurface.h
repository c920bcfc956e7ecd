// splineSurface.h: the manifold spline (core's osdm_spline, osdm/osdm_spline.h) as a
// Surface: built from the validated mesh, control points from the base vertices
// through its stencils, batched evaluation through osdm_spline_evaluate. Faces the
// spline does not cover (singular regions not yet filled) are not evaluable. In a
// build whose core has no osdm_spline_create yet, create() fails with
// OSDM_ERR_UNSUPPORTED and a message saying so.
#ifndef OSDM_COMPARE_SPLINESURFACE_H
#define OSDM_COMPARE_SPLINESURFACE_H

#include <memory>
#include <vector>

#include "osdm/osdm_spline.h"
#include "surface.h"

namespace osdm_cmp {

// True when this build links the spline implementation.
bool splineAvailable();

// osdm_spline_options with the given degree, atlas, thread count and control point kind
// (osdm_control_kind), the rest default.
osdm_spline_options splineOptions(int degree, int atlas, int threads, int control = 0);

class SplineSurface final : public Surface {
public:
    static std::unique_ptr<SplineSurface> create(const MeshTopo &topo, const osdm_spline_options &opt,
                                                 osdm_error *err);
    ~SplineSurface() override;

    const char *name() const override { return "spline"; }
    int numFaces() const override { return nf_; }
    bool faceEvaluable(int face) const override
    {
        return face >= 0 && face < nf_ && evaluable_[face];
    }
    int evaluate(int n, const int *faces, const double *uv, const EvalOut &out, int threads) const override;
    double constructionSeconds() const override { return seconds_; }

    int numEvaluableFaces() const;
    int degree() const;
    int numControlPoints() const;
    // Singular points: vertex ids and orders.
    const std::vector<osdm_spline_singular_point> &singularPoints() const { return singular_; }
    const osdm_spline *spline() const { return spline_; }

private:
    SplineSurface() = default;
    osdm_spline *spline_ = nullptr;
    int nf_ = 0;
    std::vector<char> evaluable_;
    std::vector<double> control_; // 3 * control points
    std::vector<osdm_spline_singular_point> singular_;
    double seconds_ = 0;
};

} // namespace osdm_cmp

#endif
