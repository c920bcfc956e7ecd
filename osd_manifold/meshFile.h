/* meshFile.h: one entry point that reads any supported mesh file into
 * osdm_mesh_arrays (the input of osdm_mesh_create), dispatching on the file
 * name's extension, case-insensitively:
 *
 *   .obj  -> osdm_read_obj (core)        .off  -> osdm_read_off (core)
 *   .ply  -> OpenMesh's PLY reader       .stl  -> OpenMesh's STL reader
 *            (ASCII, binary little/big endian)    (ASCII and binary)
 *
 * Plain C: callable from C and C++; no exception ever leaves it.
 *
 * Status per case:
 *   - unknown or missing extension -> OSDM_ERR_UNSUPPORTED naming it;
 *   - .ply / .stl in a build without OpenMesh -> OSDM_ERR_UNSUPPORTED
 *     ("PLY input needs a build with OpenMesh");
 *   - missing, unreadable file, a directory -> OSDM_ERR_IO "PATH: cannot open|read: strerror"
 *     (checked by reading the file ourselves, before OpenMesh sees anything);
 *   - malformed, truncated or corrupt PLY / STL data -> OSDM_ERR_PARSE;
 *   - counts above the limits, or more than the file could hold -> OSDM_ERR_LIMIT
 *     (before anything of that size is allocated);
 *   - no faces -> OSDM_ERR_EMPTY_MESH; a PLY face of < 3 corners -> OSDM_ERR_FACE_SIZE;
 *     a PLY index outside [0, V) -> OSDM_ERR_INDEX_RANGE;
 *   - PLY layouts OpenMesh cannot read (faces stored before vertices, binary
 *     integer coordinates) -> OSDM_ERR_UNSUPPORTED;
 *   - a binary STL with a NaN/Inf corner -> OSDM_ERR_NONFINITE; STL triangles with
 *     two corners at the same position -> OSDM_ERR_DEGENERATE_FACE (see below).
 *   - everything else (non-manifold, non-orientable, degenerate PLY faces...) is
 *     passed through unchanged for osdm_mesh_create to refuse with its own status.
 * OBJ and OFF behave exactly as osdm_read_obj / osdm_read_off (same arrays,
 * same statuses and messages).
 *
 * What OpenMesh 9.0 does, measured on this installation, and what we do about it:
 *   - OpenMesh::IO::read_mesh into a PolyMesh/TriMesh goes through its ImporterT,
 *     which cannot represent non-manifold input: a face it cannot add (an edge
 *     already used twice, a pinched vertex, or merely an orientation opposite to
 *     a neighbour's) is added anyway on fresh copies of its vertices (3 faces on
 *     one edge, 5 vertices -> 3 faces, 8 vertices; two triangles of opposite
 *     orientation -> 7 vertices), faces with a repeated or invalid index are
 *     dropped, and only a line on omerr says so. The validation in core would then
 *     see a different, silently "repaired" mesh. So we do not use read_mesh: the
 *     readers are run with our own OpenMesh::IO::BaseImporter that records the
 *     vertices and face-vertex lists exactly as the reader delivers them, and core
 *     sees the file's real topology (and reports non-manifold edges/vertices,
 *     orientation and degenerate faces itself).
 *   - Vertex order: the PLY reader delivers vertices in file order, so indices
 *     are the file's (with read_mesh too, except for the duplicated copies, which
 *     are appended). Face order and face sizes are the file's (polygons are kept).
 *   - Coordinates pass through OpenMesh as float (its readers store Vec3f):
 *     double PLY coordinates lose precision beyond float's 24 bits.
 *   - STL is triangle soup. OpenMesh's STL reader already welds corners whose float
 *     positions are equal (a std::map with tolerance FLT_MIN, so exact equality;
 *     -0 == +0): a tetrahedron soup gives 4 vertices, a cube 8. Vertices are
 *     numbered in order of first appearance. It then silently drops every triangle
 *     left with two equal corners; we count the triangles in the file and report
 *     OSDM_ERR_DEGENERATE_FACE when any was dropped. Binary vs ASCII is decided as
 *     OpenMesh does: binary iff the size is exactly 84 + 50 * (triangle count).
 *   - OpenMesh's PLY reader is not safe on hostile input, and misreads some valid
 *     files, all silently (read_mesh returns true), as measured here: a header
 *     without end_header loops forever; a binary list length of 2e9 ends in an
 *     uncaught std::bad_alloc; a comment line just before end_header shifts binary
 *     data by one byte (garbage positions, no faces); a list property other than
 *     vertex_indices (e.g. per-face texcoords) is skipped as one value, losing the
 *     faces after it; binary int coordinates and double colours are not consumed
 *     (no faces). So the PLY file is first checked and
 *     normalised here: the header is parsed, every value of the vertex and face
 *     elements is checked (truncation, list lengths, index range, number syntax),
 *     and OpenMesh is handed a canonical PLY holding only x, y, z and
 *     vertex_indices, with the values' original bytes / digits. Likewise the
 *     ASCII STL lines OpenMesh reads ("outer loop" then three "vertex x y z") are
 *     checked first, since OpenMesh turns unreadable numbers into 0.
 *   - OpenMesh's readers are singletons with per-file state: calls are serialised
 *     by a mutex. omerr/omlog/omout are disabled during the call and restored.
 *     OpenMesh's ASCII STL reader parses numbers with the global C++ locale (the
 *     program never changes it); the PLY data is read with the classic locale.
 */
#ifndef OSD_MANIFOLD_MESH_FILE_H
#define OSD_MANIFOLD_MESH_FILE_H

#include "osdm/osdm_io.h"

#ifdef __cplusplus
extern "C" {
#endif

/* limits may be NULL (defaults); err may be NULL. On failure *out is left empty
 * (all zero/NULL); on success free it with osdm_mesh_arrays_free. */
osdm_status osdm_read_mesh_file(const char *path, const osdm_read_limits *limits,
                                osdm_mesh_arrays *out, osdm_error *err);

#ifdef __cplusplus
}
#endif
#endif
