/* conemetric.h (internal): flat cone metrics conformal to the mesh's metric
 * (DESIGN 4.4), by discrete conformal equivalence (Springborn, Schroeder and
 * Pinkall 2008), the placement of the cones, and the cone-metric atlas.
 *
 * Discrete conformal equivalence. Per-vertex log scale factors u change the
 * length of edge ij to l_ij = l0_ij exp((u_i + u_j) / 2). With x = log l the
 * per-triangle function
 *     f(x_1, x_2, x_3) = sum_k (alpha_k x_k + Lob(alpha_k)),
 * alpha_k the angle opposite edge k, Lob the Lobachevsky function
 * Lob(a) = -int_0^a log|2 sin t| dt, has df/dx_k = alpha_k, and
 *     E(u) = sum_t (2 f(x~_t) - pi sum_k x~_tk) + sum_i Theta_i u_i
 * is convex with gradient dE/du_i = Theta_i - (angle sum at i) and Hessian the
 * cotangent Laplacian of the current metric (w_ij = (cot a + cot b) / 2,
 * L_ii = sum_j w_ij, L_ij = -w_ij: positive semidefinite, kernel the constants
 * of each component). Where a triangle's scaled lengths violate the triangle
 * inequality its angles are taken as 0, 0, pi (pi opposite the longest edge;
 * Bobenko, Pinkall and Springborn 2015): E stays convex and C^1, and such a
 * triangle adds nothing to the Hessian.
 *
 * Newton's method: H d = -g over the free vertices (CHOLMOD through solver.h,
 * simplicial LL' with its pivot checks), H the cotangent Laplacian except that
 * the edges of a degenerate triangle get the stand-in weight 0.05 (cotangent
 * 0.1) instead of 0 (a positive definite modification: d stays a descent
 * direction where whole stars are degenerate; the true Hessian is used wherever
 * no triangle is degenerate, so convergence is quadratic there). Measured on
 * fertility.off's 14 pi cone (59 degenerate faces at the minimum): with the
 * weight 1/2 the tail converged linearly, residual x 0.86 a step, 173 steps;
 * with 0.05, 41 steps (eight.off's 6 pi cone: 12 -> 9). If the factorisation is
 * refused anyway, the step is retried with a diagonal shift 1e-12, 1e-10, ...
 * times the largest diagonal entry (counted in `shifted_steps`). The step is
 * capped so that no u_i changes by more than 2 in one step (a full step into
 * a region of degenerate stars can stall Newton; measured: cap 1 takes 10
 * steps on the 6 pi cone of a 98k-face eight, cap 2 seven, no cap nine), then
 * a backtracking line search on the ENERGY: t = t0, t0/2, ... until
 *     E(u + t d) <= E(u) + 1e-4 t g.d + 32 eps sum_t |E_t|
 * (the last term the roundoff of the sum), or, when the predicted decrease
 * t |g.d| is below 1e4 eps sum_t |E_t| (the energy's roundoff noise: on an
 * 80k-face torus E ~ 1e6 and |g.d| ~ 4e-8 two steps in, so energies can no
 * longer tell steps apart), until the gradient norm decreases:
 *     |g(u + t d)|_2 <= (1 - 1e-4 t) |g(u)|_2.
 * At most 60 halvings; then OSDM_ERR_NUMERICAL. Converged when max_i |angle sum_i -
 * Theta_i| over free vertices is <= tolerance; the reported residual also
 * counts the pinned vertices against their own targets (Gauss-Bonnet makes
 * them agree to roundoff). Divergence: where the targets fail the existence
 * condition on this triangulation (see osdm_conemetric_cone_slack: E is then
 * unbounded below, linearly, along -1 on some vertex set around a cone) u runs
 * off; the solve stops with OSDM_ERR_NUMERICAL ("flat metric diverges: ...")
 * once some |u_i - u_initial_i| exceeds 30.
 *
 * Free, fixed and excluded. A vertex whose target is NaN is fixed (Dirichlet:
 * u_i = u_initial[i], or 0). Faces with in_domain[t] == 0 are removed from the
 * problem; vertices in no domain face are ignored. Each connected component of
 * the domain (faces joined through shared vertices) without a fixed vertex has
 * one vertex pinned (the smallest free vertex id) and its targets must satisfy
 * Gauss-Bonnet: sum_i Theta_i = pi F (F its faces), which on a closed component
 * is sum_i (2 pi - Theta_i) = 2 pi chi; otherwise OSDM_ERR_INVALID_ARGUMENT.
 * After convergence u is shifted by a constant on each such component so that
 * its flat area equals its original area (angles do not change).
 */
#ifndef OSDM_INTERNAL_CONEMETRIC_H
#define OSDM_INTERNAL_CONEMETRIC_H

#include "atlas.h"
#include "mesh.h"

/* Lobachevsky function Lob(a) = -int_0^a log|2 sin t| dt (pi-periodic, odd), to ~1e-16. */
double osdm_lobachevsky(double a);

typedef struct osdm_conemetric_options {
    /* nv target angle sums Theta_i; NaN = fixed vertex. NULL: 2 pi at the
     * vertices interior to the domain, fixed at the domain's boundary vertices
     * (mesh boundary or next to an excluded face). */
    const double *target;
    const double *u_initial;        /* nv or NULL (0): start of the free u, value of the fixed ones */
    const unsigned char *in_domain; /* nf or NULL (all faces) */
    double tolerance;               /* on max |angle sum - target|; <= 0: 1e-10 */
    int max_iterations;             /* Newton steps; <= 0: 200 */
    /* osdm_atlas_from_cone_metric only: 1 = degenerate faces after convergence do not fail;
     * the atlas comes back with them flipped (report->solve.degenerate_faces says how many),
     * for a caller that re-lays their neighbourhood out. Default 0. */
    int allow_degenerate;
    /* osdm_atlas_from_cone_metric only: 1 = the domain boundary of a closed component (faces
     * removed by in_domain, e.g. a genus-0 pole's star) is free instead of u = 0: its vertices
     * get the targets pi - kappa_i, kappa_i = 2 pi chi (l_prev + l_next) / (2 L) (chi the
     * domain component's Euler characteristic, l the 3-D lengths of the cut edges at i, L their
     * total): the rim turns uniformly per length and the scale factors find their own level
     * there (u = 0 on a small rim forces steep factors next to it: degenerate triangles on
     * bunny.off and decimated-knight.off). Mesh boundaries keep u = 0. Default 0. */
    int free_cut_boundary;
} osdm_conemetric_options;

void osdm_conemetric_options_default(osdm_conemetric_options *opt);

typedef struct osdm_conemetric_result {
    int nv, ne;
    double *u;              /* nv: log scale factors (0 for ignored vertices) */
    double *length;         /* ne: l0 exp((u_i + u_j) / 2) */
    double *angle_sum;      /* nv: angle sums of the flat metric over the domain faces (0 elsewhere) */
    int iterations;         /* Newton steps taken */
    double residual;        /* max |angle sum - target| over free and pinned vertices */
    int residual_vertex;    /* where (-1 if there is no free vertex) */
    int degenerate_faces;   /* domain faces whose final lengths violate the triangle inequality */
    int first_degenerate;   /* the first of them, -1 if none */
    int free_vertices, fixed_vertices, pinned_vertices;
    int domain_components;
    int line_search_halvings; /* total over all steps */
    int shifted_steps;      /* steps whose factorisation needed a diagonal shift */
    double seconds;         /* wall clock of the solve */
} osdm_conemetric_result;

/* Solves for the flat metric. length0 (ne, or NULL: the mesh's own metric,
 * osdm_mesh_he_length) must be positive and finite. On success `out` owns
 * its arrays (osdm_conemetric_result_free) and out->degenerate_faces says
 * whether the result is a valid triangulated metric: a caller that needs one
 * fails with OSDM_ERR_NUMERICAL ("flat metric: triangle inequality fails at
 * face N after convergence"). Errors: OSDM_ERR_INVALID_ARGUMENT (bad sizes,
 * lengths, targets, Gauss-Bonnet), OSDM_ERR_NUMERICAL ("flat metric did not
 * converge: residual R after N Newton steps", "flat metric diverges: ...",
 * line search or solver failure),
 * OSDM_ERR_OUT_OF_MEMORY. On failure the arrays are freed (NULL) but the
 * figures (iterations, residual, ...) describe where the solve stopped. */
osdm_status osdm_conemetric_solve(const osdm_mesh *m, const double *length0, const osdm_conemetric_options *opt,
                                  osdm_conemetric_result *out, osdm_error *err);
void osdm_conemetric_result_free(osdm_conemetric_result *r);

/* The energy at u (nv) with the same conventions (NaN targets count as 0),
 * for tests: *energy, gradient[nv] (Theta_i - angle sum_i; 0 at vertices in no
 * domain face; may be NULL) and, when x and hx are both given, hx = H x with H
 * the full (unpinned) cotangent Laplacian of the scaled metric. Degenerate
 * triangles are counted in *degenerate (may be NULL). */
osdm_status osdm_conemetric_energy(const osdm_mesh *m, const double *length0, const unsigned char *in_domain,
                                   const double *target, const double *u, double *energy, double *gradient,
                                   const double *x, double *hx, int *degenerate, osdm_error *err);

/* ---- cone placement -------------------------------------------------------- */

/* The cone vertex of a closed component of genus g >= 2 (one cone of angle
 * 2 pi (2g - 1)). Rule: the face angles at the cone sum to Theta = 2 pi (2g-1)
 * and each must stay below pi (a flat triangle's angle reaches pi exactly when
 * its triangle inequality fails), so the cone needs valence d > Theta / pi =
 * 2 (2g - 1), i.e. d >= 4g - 1, and the larger d the further the mean angle
 * Theta / d stays from pi (the best-shaped triangles around the cone). So: the
 * vertex of largest valence (faces of the component around it, domain faces
 * only when in_domain is given), then the one nearest the component's
 * area-weighted centroid (3-D positions; ties and meshes without positions:
 * the smallest id). Returns it and its valence (*valence, may be NULL); the
 * caller checks valence >= 4g - 1 (else refine around it, see
 * osdm_conemetric_split_star). -1 for a component without faces (or out of
 * memory). */
int osdm_conemetric_choose_cone(const osdm_mesh *m, int component, const unsigned char *in_domain,
                                int *valence);

/* Rounds of osdm_conemetric_split_star for a cone of angle 2 pi (2g - 1) at a vertex of
 * this valence: the smallest r >= 0 with valence 2^r >= 4 (2g - 1), i.e. a mean face angle
 * at the cone of at most pi / 2. Measured: eight.off (g = 2, valence 8) and 3holes.off
 * (g = 3, valence 10) need r = 1 and then solve with no degenerate triangle, while a
 * second round leaves 3 and 7 degenerate triangles (the halved faces next to the star get
 * too thin); fertility.off (g = 4, valence 9, r = 2) still diverges after it: the star's
 * valence is not the only condition, every vertex set around the cone needs enough
 * boundary (osdm_conemetric_cone_slack), and ring 2 of its cone has 14 vertices, one
 * short of 4g - 1 = 15, which star splits do not change. Returns -1 for genus < 2 or
 * valence < 1. */
int osdm_conemetric_split_rounds(int valence, int genus);

/* Raises vertex p's valence by splitting, `rounds` times, every edge opposite
 * p in its star at its midpoint (both faces of that edge are halved: one new
 * vertex and two new faces per split; the polyhedral metric is unchanged
 * since every new vertex lies on a flat edge). Valence d becomes d 2^rounds.
 * Input and output are plain arrays (pos may be NULL: new vertices then have
 * no position and the metric is not kept). Outputs, malloc'ed: *pos_out (3 nv'
 * or NULL), *tri_out (3 nf'), *parent_out (nf': the input triangle each output
 * triangle lies in) and *bary_out (9 nf': barycentric coordinates of the output
 * triangle's three corners in its parent). Faces keep their orientation. */
osdm_status osdm_conemetric_split_star(int nv, const double *pos, int nf, const int *tri, int p, int rounds,
                                       int *nv_out, double **pos_out, int *nf_out, int **tri_out,
                                       int **parent_out, double **bary_out, osdm_error *err);

/* The existence condition around a cone. Springborn-Schroeder-Pinkall's energy, with the
 * Bobenko-Pinkall-Springborn extension to degenerate triangles, has a minimum (a flat metric
 * on this triangulation, possibly with degenerate triangles) iff for every nonempty proper
 * vertex set V1
 *     Theta(V1) < pi |F(V1)|,   F(V1) = the faces with a vertex in V1
 * (letting u -> -oo on V1 drives the angle sum of V1 to pi |F(V1)|; where the condition fails
 * the energy falls without bound along that direction and u runs off: "flat metric diverges").
 * Away from a cone it holds on any reasonable mesh (a disk-shaped F(V1) with |B| boundary
 * vertices has pi |F(V1)| - Theta(V1) = pi (|B| - 2)); a set holding a cone of angle
 * 2 pi (2g - 1) needs |B| >= 4g - 1 boundary vertices (pi (|B| - 2) - 2 pi (2g - 2)) on every
 * disk around it, not only on its star: splitting the star's edges raises the valence but not
 * the rings beyond it. Measured: fertility.off (g = 4) has 14 vertices on ring 2 of the
 * rule's cone (cone 2700): a set of 19 vertices around the cone after one star split round has
 * pi |F(V1)| - Theta(V1) = -2 pi, and the solve diverges along it.
 *
 * This computes, in units of pi, the smallest slack
 *     min |F(V1)| - Theta(V1) / pi
 * over the sets V1 that hold the cone and no vertex `rings` or more edges away from it (at most
 * its component's farthest ring, so V1 = the whole component, slack 0, never counts), with
 * Theta = theta_pi pi at the cone and 2 pi elsewhere (a closed component): a minimum cut
 * (source -> vertex, capacity Theta / pi; vertex -> its faces, unbounded; face -> sink, 1; the
 * cone on the source side, the far vertices on the sink side; Dinic's max flow). Returns the
 * smallest minimising set's size and faces, and the boundary edges of F(V1) (the edges a -> b
 * of its faces with a, b outside V1 whose other face is not in F(V1)): splitting one at its
 * midpoint raises that set's slack by 1 and no set's slack falls (an edge split adds one
 * vertex and two faces). Plain arrays as osdm_conemetric_split_star. */
typedef struct osdm_cone_obstruction {
    int slack;     /* in units of pi: > 0 is the condition, on the sets examined */
    int set_size;  /* |V1| of the minimiser */
    int set_faces; /* |F(V1)| */
    int nedges;    /* boundary edges of F(V1) */
    int *edge;     /* 2 nedges: their ends a, b */
} osdm_cone_obstruction;

osdm_status osdm_conemetric_cone_slack(int nv, int nf, const int *tri, int cone, int theta_pi, int rings,
                                       osdm_cone_obstruction *out, osdm_error *err);
void osdm_cone_obstruction_free(osdm_cone_obstruction *o);

/* ---- the cone-metric atlas --------------------------------------------------- */

typedef struct osdm_cone_report {
    int ncones;
    int *cone_vertex;       /* ncones */
    double *cone_angle;     /* ncones: target 2 pi (2g - 1) */
    int *cone_component;    /* ncones */
    double max_cone_error;  /* max |angle sum - target| at the cones, in the atlas frames */
    int uncovered_components; /* closed genus-0 components left outside the domain */
    osdm_conemetric_result solve; /* the figures of the solve (arrays freed) */
    double *edge_length;    /* ne: the flat metric's edge lengths (on success; NULL otherwise) */
    double *u;              /* nv: its log scale factors (on success; NULL otherwise) */
} osdm_cone_report;

/* Everything for OSDM_ATLAS_CONE, per component (domain = in_domain, or all faces):
 *   - a component with domain boundary (mesh boundary loops, or faces removed by
 *     in_domain): no cone, 2 pi at its domain-interior vertices, u = 0 on its
 *     domain-boundary vertices (boundary lengths kept);
 *   - closed genus 1: no cone (a flat torus);
 *   - closed genus g >= 2: one cone 2 pi (2g - 1) at osdm_conemetric_choose_cone's
 *     vertex (OSDM_ERR_UNSUPPORTED naming the valence needed when there is none);
 *   - closed genus 0 (nothing removed): left outside the domain and counted in
 *     report->uncovered_components (the caller removes a star, see DESIGN 4.4);
 *     OSDM_ERR_TOPOLOGY when that leaves nothing to cover.
 * Then osdm_conemetric_solve and osdm_atlas_from_metric (vertex_order 2g - 2 at
 * each cone, 0 elsewhere). Degenerate faces after convergence give
 * OSDM_ERR_NUMERICAL ("flat metric: triangle inequality fails at face N after
 * convergence"), unless opt->allow_degenerate. opt may be NULL (tolerance
 * 1e-10, 200 steps; its target and in_domain are ignored, its u_initial, when given, is
 * the start of the free vertices: a warm start, e.g. the last solve's u carried over a
 * refinement; the domain-boundary vertices keep u = 0 whatever it says). report
 * may be NULL; otherwise free it with osdm_cone_report_free (also after a
 * failure). Measured (conemetric tests and by hand): torus.off, knot.obj,
 * rocker_arm.off, face.off and spot.obj without a vertex star work as they
 * are; eight.off and 3holes.off need osdm_conemetric_split_star around the
 * cone first (eight.off as it is converges with 3 degenerate faces in the
 * cone's star; 3holes.off has no vertex of valence 11), fertility.off diverges
 * even then (the existence condition fails on ring 2, slack -2 pi; with the
 * 12 edges osdm_conemetric_cone_slack names halved, slack 2 pi, it converges
 * with 55 degenerate faces, which the spline refines away, spline.c);
 * eight.hole.off (u = 0 on its 6-vertex hole, which must take all
 * the curvature) and bunny.off / decimated-knight.off without the star of
 * vertex 0 / 123 converge with 1, 4 and 4 degenerate faces (steep scale factors
 * next to a small rim, near-degenerate input faces). */
osdm_status osdm_atlas_from_cone_metric(const osdm_mesh *m, const unsigned char *in_domain,
                                        const osdm_conemetric_options *opt, osdm_atlas *out,
                                        osdm_cone_report *report, osdm_error *err);
void osdm_cone_report_free(osdm_cone_report *r);

/* For OSDM_ATLAS_AUTO on meshes mixing components: copies every face that `src`
 * covers (in_domain) into `dst` (corners, to_face of its half-edges, flipped) and
 * the vertex data of src's domain vertices (angle_sum, vertex_order); dst becomes
 * translation_only = 0 when src covers any face. The two must be atlases of the same
 * mesh covering disjoint sets of components (e.g. the holomorphic atlas, and the
 * cone atlas built with in_domain = the faces of the other components).
 * OSDM_ERR_INVALID_ARGUMENT if the sizes differ or a face is covered by both. Merge
 * after osdm_atlas_regularize_singular, which only touches translation atlases. */
osdm_status osdm_atlas_merge_components(osdm_atlas *dst, const osdm_atlas *src, const osdm_mesh *m,
                                        osdm_error *err);

#endif
