/* spline_parts.h (internal): an osdm_spline from parts made elsewhere (a saved spline,
 * spline_io.c), and what saving one needs from a spline (spline.c implements both).
 *
 * The parts are exactly what the patch table is built from (mesh, atlas, knots,
 * control net) plus the figures of the holomorphic form that osdm info prints and,
 * from a saved spline, the patch table's saved figures (osdm_patch_saved: the charts'
 * graph sizes, the fills' coefficients); osdm_spline_assemble runs the last
 * construction stage (osdm_patch_table_create_saved with them: no fill fitting, charts
 * compiled on first use; osdm_patch_table_create without) and fills the singular
 * points and osdm_spline_info as osdm_spline_create does. An assembled spline has no homology
 * basis, and its holomorphic form keeps only the figures (ncomp, stats,
 * coefficients, vertex_order, face_flipped, singular points): omega, basis and
 * conjugate are NULL. Its osdm_spline_info stage seconds are 0 except
 * seconds_patches (the patch table just built). */
#ifndef OSDM_INTERNAL_SPLINE_PARTS_H
#define OSDM_INTERNAL_SPLINE_PARTS_H

#include "osdm/osdm_io.h"
#include "patch.h"

/* What the domain adds to the input (section DOMN of a saved spline): the input mesh when
 * the domain mesh differs from it (phantom strip, refinement, cut stars), the refinement
 * (nv_base, nf_base: its sizes; parent, bary, vedge as in refine.h), the copies of cut
 * stars' vertices (nv_cut - nv_base of them), the phantom strip's figures, the poles'
 * vertices, and the cone-metric atlas's singular points and figures. In parts the arrays
 * and the input mesh are owned; osdm_spline_get_domain lends a spline's. */
typedef struct osdm_spline_domain {
    osdm_mesh *input;       /* NULL: the domain mesh is the input */
    int owns_input;         /* parts: the spline will own input (else borrowed: must outlive it) */
    int nv_base, nf_base, nv_cut;
    int *parent;            /* nf_base (when refined, else NULL) */
    double *bary;           /* 9 nf_base */
    int *vedge;             /* 2 (nv_base - input vertices) */
    int *copy_of;           /* nv_cut - nv_base */
    int nphantom_faces, weak_vertices;
    int npoles;
    int *pole_vertex;       /* npoles */
    int ncones;
    osdm_spline_singular_point *cones; /* ncones */
    double cone_residual, cone_angle_error;
    int cone_iterations;
} osdm_spline_domain;

/* A spline's domain extras, borrowed (read only; valid while the spline lives). */
void osdm_spline_get_domain(const osdm_spline *s, osdm_spline_domain *d);

typedef struct osdm_spline_parts {
    osdm_mesh *mesh;        /* owned by the spline when owns_mesh, else borrowed (must outlive it) */
    int owns_mesh;
    int degree;
    int atlas_kind;         /* osdm_atlas_kind the spline was asked for */
    int chart_faces;        /* effective faces per chart (> 0) */
    double knot_fraction;
    int control_kind;       /* osdm_control_kind */
    osdm_holomorphic h;
    osdm_atlas at;
    osdm_knots kn;
    osdm_controlnet cn;
    int has_table;          /* 1: table holds the saved patch-table figures (arrays owned by the parts) */
    osdm_patch_saved table;
    osdm_spline_domain dom; /* owned */
} osdm_spline_parts;

/* Frees whatever the parts own (the mesh only when owns_mesh) and zeroes them. */
void osdm_spline_parts_free(osdm_spline_parts *p);
/* Frees the arrays of saved patch-table figures that spline_io.c read, and zeroes them. */
void osdm_patch_saved_free(osdm_patch_saved *t);

/* Reads and checks a saved spline (osdm_spline_io.h) into parts that own their mesh;
 * on failure the parts are empty. The _file form prefixes messages with the path. */
osdm_status osdm_spline_parse(const void *buf, size_t size, const osdm_read_limits *limits, osdm_spline_parts *out,
                              osdm_error *err);
osdm_status osdm_spline_parse_file(const char *path, const osdm_read_limits *limits, osdm_spline_parts *out,
                                   osdm_error *err);

/* Builds the spline from the parts, taking ownership of all of them (the parts are
 * zeroed on return, success or failure). threads: patch-table construction threads
 * (0 = all); the result does not depend on it. */
osdm_status osdm_spline_assemble(osdm_spline_parts *parts, int threads, osdm_spline **out, osdm_error *err);

/* The input mesh (osdm_spline_mesh is the domain mesh: the input with phantom faces,
 * refinements, cut stars, when the spline has them). */
const osdm_mesh *osdm_spline_input_mesh(const osdm_spline *s);

/* The options the spline was built with: degree, atlas, knot_fraction and the effective
 * chart_faces (threads 0, no coefficients: the chosen ones are in the holomorphic form). */
osdm_spline_options osdm_spline_used_options(const osdm_spline *s);

#endif
