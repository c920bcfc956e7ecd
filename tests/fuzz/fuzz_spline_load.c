/* fuzz_spline_load.c: libFuzzer harness for loading saved splines from memory
 * (osdm_spline_load_ex, osdm_spline_io.h), on one thread. Input: one control byte, then
 * the file's bytes:
 *
 *   ctl bit 0: write the payload size and the FNV-1a checksum into the header first, so
 *              that mutations reach the section parsers, the validation and the patch-table
 *              rebuild instead of stopping at the checksum (a forged file);
 *   ctl bit 1: evaluate the loaded spline: 3 points (core, edge, corner) on each of the first
 *              faces and of the first fill patches' faces, all derivatives, and the basis
 *              weights of one point per face; charts compile on these first evaluations
 *              (the lazy path);
 *   ctl bit 2: read limits of 64 vertices and faces.
 *
 * Seeds: splines of small generated meshes saved by seedgen.c (seeds/saved/, made at test
 * time: no binaries in the repository); data/eight.off's (cones, fills) is replayed once
 * (seeds/saved_large/). Invariants: a refusal carries an input or
 * numerical status and a one-line message and leaves no spline; a loaded spline has
 * consistent counts and patch control points in range, and saving it gives back exactly
 * the bytes it was loaded from (every section is kept as read); evaluation either works
 * or fails with an input / numerical status and one line (a non-evaluable face, a chart
 * whose graph is not the saved size); the basis weights of a point are as many as the
 * patch's control points. Any violation aborts; ASan and UBSan catch reads out of bounds
 * of what the file announced and checked.
 */
#include <stdint.h>
#include <string.h>

#include "fuzz_common.h"
#include "osdm/osdm_spline.h"
#include "osdm/osdm_spline_io.h"
#include "patch.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { EVAL_FACES = 12, MAX_INPUT = 1 << 21 };

static uint64_t fnv1a64(const unsigned char *p, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

static void evaluate(const osdm_spline *s)
{
    const int nf = osdm_spline_num_faces(s), ncp = osdm_spline_num_control_points(s);
    const int nv = osdm_spline_num_base_vertices(s), maxp = osdm_spline_max_patch_size(s);
    osdm_error err = {OSDM_OK, ""};
    double *base = malloc(sizeof(double) * 3 * (size_t)(nv + 1)), *ctrl = malloc(sizeof(double) * 3 * (size_t)(ncp + 1));
    double *w = malloc(sizeof(double) * 6 * (size_t)(maxp + 1));
    FUZZ_CHECK(base && ctrl && w);
    for (int v = 0; v < nv; ++v) {
        base[3 * v] = v % 7;
        base[3 * v + 1] = v % 5 - 2;
        base[3 * v + 2] = v % 3;
    }
    osdm_status st = osdm_spline_control_values(s, base, 3, ctrl, &err);
    fuzz_note("control values", st, &err);
    fuzz_check_error(st, &err, 0);
    if (st) goto done;
    static const double pts[3][2] = {{1.0 / 3, 1.0 / 3}, {0.5, 0}, {0, 0}};
    /* the first faces, then those of the first fill patches */
    const osdm_patch_table *t = osdm_spline_patch_table(s);
    int list[EVAL_FACES], nl = 0;
    for (int f = 0; f < nf && nl < EVAL_FACES / 2; ++f) list[nl++] = f;
    for (int i = 0; i < t->nfillpatches && nl < EVAL_FACES; i += 3) list[nl++] = t->patch[t->fillpatch[i].patch].face;
    int faces[3 * EVAL_FACES], np = 0;
    double uv[6 * EVAL_FACES], out[18 * 3 * EVAL_FACES];
    for (int i = 0; i < nl; ++i)
        for (int j = 0; j < 3; ++j, ++np) {
            faces[np] = list[i];
            uv[2 * np] = pts[j][0];
            uv[2 * np + 1] = pts[j][1];
        }
    const size_t n3 = 3 * (size_t)np;
    osdm_eval_output o = {out, out + n3, out + 2 * n3, out + 3 * n3, out + 4 * n3, out + 5 * n3};
    err = (osdm_error){OSDM_OK, ""};
    st = osdm_spline_evaluate(s, np, faces, uv, ctrl, 3, &o, 1, &err);
    fuzz_note("evaluate", st, &err);
    fuzz_check_error(st, &err, 0);
    for (int i = 0; i < nl; ++i) {
        const int f = list[i], k = osdm_spline_patch_vertices(s, f, NULL);
        FUZZ_CHECK(k >= 0 && k <= maxp);
        err = (osdm_error){OSDM_OK, ""};
        st = osdm_spline_evaluate_basis(s, f, 0.25, 0.125, w, w + k, w + 2 * k, w + 3 * k, w + 4 * k, w + 5 * k, NULL,
                                        &err);
        fuzz_check_error(st, &err, 0);
        FUZZ_CHECK(st != OSDM_OK || osdm_spline_face_evaluable(s, f));
    }
done:
    free(base);
    free(ctrl);
    free(w);
}

static void check_loaded(const osdm_spline *s, const unsigned char *file, size_t size, int ctl)
{
    const int nf = osdm_spline_num_faces(s), ncp = osdm_spline_num_control_points(s);
    const int maxp = osdm_spline_max_patch_size(s);
    const osdm_mesh *m = osdm_spline_base_mesh(s);
    FUZZ_CHECK(m && osdm_mesh_num_triangles(m) == nf && osdm_spline_num_base_vertices(s) == osdm_mesh_num_vertices(m));
    FUZZ_CHECK(ncp >= 0 && maxp >= 0);
    int npatch = 0;
    for (int f = 0; f < nf; ++f) {
        const int *cvs = NULL;
        const int n = osdm_spline_patch_vertices(s, f, &cvs);
        FUZZ_CHECK(n >= 0 && n <= maxp);
        if (!osdm_spline_face_evaluable(s, f)) {
            FUZZ_CHECK(n == 0);
            continue;
        }
        ++npatch;
        FUZZ_CHECK(n > 0 && cvs);
        for (int k = 0; k < n; ++k) FUZZ_CHECKF(cvs[k] >= 0 && cvs[k] < ncp, "face %d cv %d: %d", f, k, cvs[k]);
    }
    FUZZ_CHECK(npatch == osdm_spline_num_patches(s));
    /* saving it gives back its file */
    void *buf = NULL;
    size_t n = 0;
    osdm_error err = {OSDM_OK, ""};
    osdm_status st = osdm_spline_save(s, &buf, &n, &err);
    FUZZ_CHECKF(st == OSDM_OK, "save: %s", err.message);
    FUZZ_CHECKF(n == size && memcmp(buf, file, size) == 0, "saved again: %zu bytes, loaded from %zu (or other bytes)",
                n, size);
    osdm_spline_buffer_free(buf);
    if (ctl & 2) evaluate(s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1 || size > MAX_INPUT) return 0;
    const int ctl = data[0];
    const size_t n = size - 1;
    unsigned char *file = malloc(n + 1);
    FUZZ_CHECK(file);
    memcpy(file, data + 1, n);
    if ((ctl & 1) && n >= OSDM_SPLINE_HEADER_SIZE) {
        const uint64_t payload = n - OSDM_SPLINE_HEADER_SIZE,
                       sum = fnv1a64(file + OSDM_SPLINE_HEADER_SIZE, n - OSDM_SPLINE_HEADER_SIZE);
        memcpy(file + 32, &payload, 8);
        memcpy(file + 48, &sum, 8);
    }
    osdm_read_limits lim = {64, 64};
    osdm_spline_load_options lo = {1, (ctl & 4) ? &lim : NULL};
    osdm_spline *s = (osdm_spline *)(uintptr_t)1;
    osdm_error err = {OSDM_OK, ""};
    osdm_status st = osdm_spline_load_ex(n ? file : NULL, n, &lo, &s, &err);
    fuzz_note("load", st, &err);
    fuzz_check_error(st, &err, 0);
    if (st) {
        FUZZ_CHECK(s == NULL);
    } else {
        FUZZ_CHECK(s != NULL);
        check_loaded(s, file, n, ctl);
        osdm_spline_destroy(s);
    }
    free(file);
    return 0;
}
