/* osdm_spline_io.h: saved splines. A spline is saved with everything evaluation
 * needs (its mesh, the options it was built with, the affine atlas, the knot clouds,
 * the control net, the figures of its holomorphic form, and of its patch table what
 * costs evaluations to remake: the fills' fitted coefficients and each chart's DMS
 * graph size), and loaded without being built again: loading skips the homology, the
 * holomorphic form, the atlas, the knot sweeps and the control net, and remakes the
 * patch table from the saved parts by the construction's own code, except for its
 * two costly steps: the fills take the saved coefficients (no fitting), and each
 * chart's DMS domain (the compiled graph of simplex splines, most of the construction
 * time) is compiled on the first evaluation that needs it instead of at load. So the
 * format holds no patch table internals beyond those figures, and README.md gives the
 * measured load / build ratios, with and without a first full evaluation.
 * A loaded spline evaluates bit-identically to the one that was saved (same control
 * stencils, same osdm_spline_evaluate results, for any thread count) and owns a copy
 * of its mesh (osdm_spline_base_mesh).
 *
 * Charts compiled on first use: a point in a face's core (the Bezier fast path) needs
 * no chart; any other compiles its face's chart, once (a lock per chart: concurrent
 * evaluations are safe, one thread compiles while the others needing that chart
 * wait), so the first evaluations of a loaded spline cost what the build's compilation
 * would have, spread over the charts they touch. A compilation that fails (out of
 * memory; a graph of another size than the file says: OSDM_ERR_PARSE, "saved spline
 * corrupted or of a build with other DMS graphs: ...", since the graph depends on the
 * knots' geometry) fails that evaluation with its error. osdm_spline_info's
 * memory figures (memory_bytes, memory_bytes_graph, workspace_bytes) are those of the
 * spline with every chart compiled, the same as the built spline's: what it holds once
 * every chart has been evaluated; until then each uncompiled chart holds its
 * development instead of its graph (at most 2 % of its size).
 *
 * What a loaded spline lacks: the homology basis and the holomorphic form's per-edge
 * data (the form itself, its harmonic basis and conjugates), which only `osdm uv`
 * needs; the figures osdm info prints (singular points, conformal figures,
 * coefficients, spline figures) are all there. Its osdm_spline_info stage seconds
 * are 0 except seconds_patches, the patch table built by the load.
 *
 * ---------------------------------------------------------------------------
 * File format, version 3 (OSDM_SPLINE_FORMAT_VERSION; version 2 had no DOMN section,
 * version 1 no PTBL either)
 *
 * Integers (i32: int32, u8/u16/u32/u64: unsigned) and doubles (f64: IEEE 754
 * binary64) are stored in the byte order of the machine that wrote the file;
 * the header records it, and a machine of another byte order or other type sizes
 * refuses the file (OSDM_ERR_VERSION) rather than misreading it. Fields are
 * packed one after the other, with no padding; "[n]" is an array of n values.
 *
 * Header, 64 bytes:
 *   off  size  field
 *     0     8  magic          the bytes 'O' 'S' 'D' 'M' '-' 'S' 'P' 'L' (OSDM_SPLINE_MAGIC)
 *     8     4  u32 version    3
 *    12     4  u32 byte_order 0x01020304 as the writer stores it (reads back as 0x04030201 swapped)
 *    16     1  u8  int_size   sizeof(int) = 4
 *    17     1  u8  double_size sizeof(double) = 8
 *    18     2  u16 reserved   0
 *    20     4  u32 header_size 64
 *    24     8  f64 probe      -1.5 (checks the floating-point format)
 *    32     8  u64 payload_size bytes after the header: the file is exactly 64 + payload_size bytes
 *    40     4  u32 section_count 8
 *    44     4  u32 flags      0
 *    48     8  u64 checksum   FNV-1a 64 (offset basis 0xcbf29ce484222325, prime 0x100000001b3)
 *                             over the payload bytes, one byte at a time
 *    56     8  u64 reserved   0
 *
 * Payload: eight sections in this order, each a 16-byte section header
 *     u32 tag (four ASCII bytes, in file order), u32 reserved (0), u64 size (bytes of the body)
 * followed by its body, whose size must be exactly the one the counts below give.
 * nv = number of vertices, nf = number of triangles (from MESH), n = degree (from OPTS).
 *
 *   "OPTS"  the options the spline was built with (24 bytes)
 *       i32 degree         1 .. 8 (2 or 3 in practice)
 *       i32 atlas          osdm_atlas_kind asked for: 0 auto, 1 holomorphic, 2 cone
 *       i32 chart_faces    effective faces per shared development (> 0), as the patch table is rebuilt
 *       i32 control_points osdm_control_kind: 0 Greville, 1 fitted (0 before it existed)
 *       f64 knot_fraction  in (0, 0.5)
 *   "MESH"  the mesh, enough for osdm_mesh_create to rebuild it exactly (24 + 24 nv [positions] + 16 nf bytes)
 *       i32 num_vertices   nv >= 1 (as given, unused vertices included)
 *       i32 num_triangles  nf >= 1
 *       i32 num_input_faces faces before fan triangulation (1 .. nf)
 *       i32 num_reoriented triangles osdm_mesh_create re-oriented (osdm_mesh_num_reoriented_faces)
 *       i32 has_positions  1: positions follow; 0: the mesh had none (equilateral metric)
 *       i32 reserved       0
 *       f64 positions[3 nv]  only when has_positions
 *       i32 triangles[3 nf]  osdm_mesh_triangles: consistently oriented (rebuilding re-orients nothing)
 *       i32 triangle_faces[nf] osdm_mesh_triangle_faces: input face of each triangle (0, then +0 or +1
 *                          per triangle, ending at num_input_faces - 1)
 *   "FORM"  the holomorphic form's figures (16 + 88 ncomp + 8 ncoef + 12 nsing + 4 nv + nf bytes)
 *       i32 ncomp, ncoef, nsing, reserved (0)
 *       ncomp conformal records (forms.h osdm_conformal_stats), 88 bytes each:
 *           i32 component, genus, laplacian, negative_weights, delaunay_flips, flipped_faces,
 *               coef_offset, reserved (0);
 *           f64 closed_residual, coclosed_residual, star_deviation, period_det,
 *               angle_distortion_mean, angle_distortion_max, uniformity
 *       f64 coefficients[ncoef]   the chosen form of each component (2 genus from coef_offset)
 *       nsing singular points, 12 bytes each: i32 vertex, order, component
 *       i32 vertex_order[nv]      zero order of the form at each vertex
 *       u8  face_flipped[nf]      0 or 1
 *   "ATLS"  the affine atlas (atlas.h; 8 + 144 nf + 2 nf + 12 nv bytes)
 *       i32 translation_only (0 or 1), reserved (0)
 *       f64 corner[6 nf]          corner k of face t at (corner[6t + 2k], corner[6t + 2k + 1])
 *       f64 to_face[12 nf]        per half-edge h = 3t + k: c, s, tx, ty of the map from face(twin h)'s frame
 *       u8  in_domain[nf]         0 or 1, the same on every face of a component
 *       u8  flipped[nf]           0 or 1
 *       i32 vertex_order[nv]      cone excess in units of 2 pi
 *       f64 angle_sum[nv]
 *   "KNOT"  the knot clouds (knots.h; 24 + 8 nv + 16 n nv + 48 nf bytes)
 *       i32 degree (= OPTS degree), min_face, violations, sweep_levels
 *       f64 min_margin
 *       f64 rho[nv]               cloud radii (>= 0)
 *       f64 offset[2 n nv]        t_{v,j} - v in v's reference frame
 *       f64 rot[6 nf]             (c, s) per half-edge
 *   "CNET"  the control net (controlnet.h; 24 + 28 ncp + 4 + 12 nnz bytes)
 *       i32 degree (= OPTS degree), ncp, nvert, nedge, nface, nnz
 *       ncp keys, 20 bytes each: i32 kind, id, beta[3]
 *       i32 stencil_offset[ncp + 1]  CSR (0, non-decreasing, ending at nnz)
 *       i32 stencil_index[nnz]       base vertices
 *       f64 stencil_weight[nnz]
 *       i32 greville_face[ncp]
 *     The per-vertex / per-edge / per-face maps to control points are not stored: they
 *     follow from the mesh, the atlas's in_domain and the degree, and the loader
 *     recomputes them and requires the counts and every key to agree with them.
 *   "PTBL"  the patch table's saved figures (16 + 24 ncharts + 8 nfills + 8 nmono S bytes,
 *           S the sum of the fills' ncp)
 *       i32 ncharts        shared developments (DMS domains), 0 .. nf
 *       i32 nfills         fills of singular disks, 0 .. nv
 *       i32 nmono          monomials of a fill polynomial (fill.h OSDM_FILL_NMONO; another
 *                          count is refused with OSDM_ERR_VERSION)
 *       i32 reserved       0
 *       ncharts records, 24 bytes each: i32 faces (of the chart's domain, 1 .. nf),
 *           i32 nodes (of its DMS graph, >= faces), u64 graph_bytes (osdm_dms_graph_bytes,
 *           nodes .. 2^40), u64 cells_bytes (the compiled cells of its patches, core/dms_cells.h,
 *           0 .. 2^40; built with the chart and checked against this)
 *       nfills records, 8 bytes each: i32 cone (index among the atlas's cones, 0 .. nv - 1),
 *           i32 ncp (the fill's control points, 1 .. CNET ncp)
 *       f64 coef[nmono S]          each fill's block in turn, monomial m's coefficient on
 *                                  control point l at m ncp + l (finite)
 *     The loader rebuilds the patch table from the sections above and requires the same
 *     number of charts with these face counts, and the same fills (cone, ncp, in order);
 *     A chart's graph, when it compiles, must have exactly these nodes and bytes (the
 *     evaluation that compiles it fails otherwise, see above).
 *   "DOMN"  what the domain adds to the input (80 + [24 nvi] + [16 nfi] + [76 nfb + 8 (nvb - nvi)]
 *           + 4 (nvc - nvb) + 4 npoles + 24 ncones bytes). MESH, ATLS, KNOT, CNET and PTBL above
 *           describe the domain mesh: the input with its phantom strip (core/phantom.h), its
 *           refinement (core/refine.h) and its poles' cut stars (core/pole.h); CNET's stencils
 *           are over the input's vertices. 16 i32, then 2 f64:
 *       i32 has_input      1: the input mesh follows (the domain mesh differs from it), else 0
 *                          (then nvi, nfi are MESH's nv, nf)
 *       i32 nvi, nfi, npoly, nreoriented, has_positions   the input mesh's counts (as MESH's)
 *       i32 nvb, nfb       the refined mesh's vertices and triangles (nvi <= nvb <= nv, nfi <= nfb <= nf)
 *       i32 nvc            vertices up to the cut stars' copies (nvb <= nvc <= nv)
 *       i32 refined        1 iff nvb > nvi or nfb > nfi
 *       i32 phantom_faces, weak_vertices   the phantom strip's figures
 *       i32 npoles, ncones                 genus-0 poles; singular points of the cone-metric atlas
 *       i32 newton_steps   of the flat metric;  i32 reserved 0
 *       f64 angle_residual, cone_angle_error   of the flat metric
 *       [has_input] f64 positions[3 nvi] (if has_positions), i32 tri[3 nfi], i32 tri_face[nfi]
 *       [refined]   i32 parent[nfb] (input triangle of each refined one; t itself for t < nfi),
 *                   f64 bary[9 nfb] (its corners' barycentric coordinates in the parent: rows in
 *                   [0, 1] summing to 1), i32 edge[2 (nvb - nvi)] (the ends of the edge each new
 *                   vertex halves, both earlier vertices)
 *       i32 copy_of[nvc - nvb]   the refined vertex each cut-star copy stands for
 *       i32 pole[npoles]         the poles' vertices (refined ids)
 *       ncones records, 24 bytes each: i32 vertex (refined id), i32 order (>= -2), i32 component,
 *           i32 reserved 0, f64 cone_angle
 *
 * Loading checks, in this order, each failure one line in err->message:
 *   fewer than 8 bytes or other first bytes    OSDM_ERR_PARSE    "not a saved spline (no OSDM-SPL magic)"
 *                                                                 (or "saved spline truncated: ..." when the
 *                                                                 bytes present are a prefix of the magic)
 *   shorter than the header                     OSDM_ERR_PARSE    "saved spline truncated: N bytes, ..."
 *   version other than 3                        OSDM_ERR_VERSION  "saved spline of format version V: this
 *                                                                 build reads version 3"
 *   other byte order, type sizes or doubles     OSDM_ERR_VERSION  "saved spline written on a machine of ..."
 *   any other header field not as above        OSDM_ERR_PARSE    "saved spline header corrupted: ..."
 *   file size not 64 + payload_size             OSDM_ERR_PARSE    "saved spline truncated: ..." / "... bytes
 *                                                                 after its end"
 *   checksum mismatch                           OSDM_ERR_CHECKSUM "saved spline corrupted: checksum ..."
 *   a section or value out of place (sizes are checked before anything of that size is allocated;
 *   indices, counts, keys, finiteness; the mesh must rebuild exactly; the patch table the
 *   parts give must have the saved charts and fills)
 *                                               OSDM_ERR_PARSE    "saved spline corrupted: ..."
 *   fills of another number of monomials        OSDM_ERR_VERSION  "saved spline with fills of M monomials: ..."
 *   more vertices or faces than the limits      OSDM_ERR_LIMIT
 *   the patch table's own failures (as osdm_spline_create's last stage; a development the DMS
 *   compilation would refuse is refused at load: OSDM_ERR_NONFINITE, OSDM_ERR_DEGENERATE_FACE)
 * osdm_spline_load_file adds OSDM_ERR_IO for a file that cannot be opened or read.
 * The file functions prefix the message with the path.
 */
#ifndef OSDM_SPLINE_IO_H
#define OSDM_SPLINE_IO_H

#include <stddef.h>

#include "osdm/osdm_error.h"
#include "osdm/osdm_io.h"
#include "osdm/osdm_spline.h"

#ifdef __cplusplus
extern "C" {
#endif

#define OSDM_SPLINE_MAGIC "OSDM-SPL"      /* the first 8 bytes of a saved spline */
#define OSDM_SPLINE_MAGIC_SIZE 8
#define OSDM_SPLINE_FORMAT_VERSION 3
#define OSDM_SPLINE_HEADER_SIZE 64

/* The saved form of s in a new buffer (*buf, *size bytes; release it with
 * osdm_spline_buffer_free). */
osdm_status osdm_spline_save(const osdm_spline *s, void **buf, size_t *size, osdm_error *err);
void osdm_spline_buffer_free(void *buf);
/* Writes the saved form to a file (replaced if it exists). */
osdm_status osdm_spline_save_file(const osdm_spline *s, const char *path, osdm_error *err);

/* Loads a saved spline from memory (buf need not be aligned; it is not kept). */
osdm_status osdm_spline_load(const void *buf, size_t size, osdm_spline **out, osdm_error *err);
osdm_status osdm_spline_load_file(const char *path, osdm_spline **out, osdm_error *err);

typedef struct osdm_spline_load_options {
    int threads;                        /* patch-table construction threads; 0 = all (results do not depend on it) */
    const osdm_read_limits *limits;     /* NULL: the defaults of osdm_io.h */
} osdm_spline_load_options;
/* The same with options (opt may be NULL: all threads, default limits). */
osdm_status osdm_spline_load_ex(const void *buf, size_t size, const osdm_spline_load_options *opt,
                                osdm_spline **out, osdm_error *err);
osdm_status osdm_spline_load_file_ex(const char *path, const osdm_spline_load_options *opt, osdm_spline **out,
                                     osdm_error *err);

/* 1 if the bytes begin with the saved-spline magic (at least OSDM_SPLINE_MAGIC_SIZE of them). */
int osdm_spline_is_saved(const void *buf, size_t size);
/* 1 if the file begins with the magic, 0 otherwise (also when it cannot be read). */
int osdm_spline_file_is_saved(const char *path);

/* The mesh of a spline: for a loaded one its own copy (freed with it), the mesh
 * osdm_spline_create borrowed otherwise. Its positions are the base data of
 * osdm_spline_control_values (osdm_mesh_positions). */
const osdm_mesh *osdm_spline_base_mesh(const osdm_spline *s);

#ifdef __cplusplus
}
#endif
#endif
