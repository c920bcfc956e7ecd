// surface.h: the abstract surface the harness measures (a parametric surface over
// the triangles of a control mesh, OpenSubdiv's triangle convention: corner 0 at
// (u, v) = (0, 0), corner 1 at (1, 0), corner 2 at (0, 1)), and the simplest one:
// the control mesh itself as a piecewise-linear surface.
#ifndef OSDM_COMPARE_SURFACE_H
#define OSDM_COMPARE_SURFACE_H

#include <vector>

#include "meshTopo.h"
#include "parallel.h"

namespace osdm_cmp {

// Outputs of a batched evaluation: each non-null array receives 3 * n doubles.
struct EvalOut {
    double *P = nullptr, *Du = nullptr, *Dv = nullptr;
    double *Duu = nullptr, *Duv = nullptr, *Dvv = nullptr;
};

class Surface {
public:
    virtual ~Surface() = default;
    virtual const char *name() const = 0;
    virtual int numFaces() const = 0;
    // False for faces the surface does not cover (e.g. a spline's singular regions).
    virtual bool faceEvaluable(int face) const = 0;
    // Evaluates n points (faces[i], uv[2i], uv[2i+1]) on `threads` threads (0 = all).
    // Points the surface cannot evaluate get NaN outputs; returns their number.
    virtual int evaluate(int n, const int *faces, const double *uv, const EvalOut &out,
                         int threads) const = 0;
    // Seconds spent building the surface from the control mesh.
    virtual double constructionSeconds() const = 0;
};

// The control mesh as a surface: P = (1 - u - v) c0 + u c1 + v c2, no curvature.
class ControlSurface final : public Surface {
public:
    explicit ControlSurface(const MeshTopo &topo) : topo_(topo) {}
    const char *name() const override { return "control"; }
    int numFaces() const override { return topo_.nf; }
    bool faceEvaluable(int face) const override { return face >= 0 && face < topo_.nf; }
    int evaluate(int n, const int *faces, const double *uv, const EvalOut &out, int threads) const override;
    double constructionSeconds() const override { return 0; }

private:
    const MeshTopo &topo_;
};

// Differential geometry at one point from the derivatives: unit normal n = Du x Dv
// / |Du x Dv|, mean curvature H = (E N - 2 F M + G L) / (2 (E G - F^2)) and
// Gaussian curvature K = (L N - M^2) / (E G - F^2), with E, F, G the first and
// L, M, N the second fundamental form (L = Duu . n, ...).
// Returns false where the first fundamental form is singular.
bool curvatures(const double Du[3], const double Dv[3], const double Duu[3], const double Duv[3],
                const double Dvv[3], double n[3], double *H, double *K);

} // namespace osdm_cmp

#endif
