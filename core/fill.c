/* fill.c: cone stars, the sector rule and the geometry of singular-disk fills:
 * the uniformising map, the blend weight and the jets of the fill polynomial's
 * monomials (fill.h). The fitting of the fills to the spline lives with the
 * patch table (patch.c), which owns the patches it evaluates. */
#include "fill.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

#define FILL_PI 3.14159265358979323846

void osdm_cones_free(osdm_cones *c)
{
    if (!c) return;
    free(c->cone);
    free(c->face);
    free(c->corner);
    free(c->theta);
    free(c->alpha);
    free(c->cone_of_vertex);
    memset(c, 0, sizeof *c);
}

static double angle_of(const double a[2], const double b[2])
{
    return atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1]);
}

osdm_status osdm_cones_create(const osdm_mesh *m, const osdm_atlas *a, osdm_cones *out, osdm_error *err)
{
    memset(out, 0, sizeof *out);
    out->cone_of_vertex = malloc(sizeof(int) * (size_t)(m->nv + 1));
    if (!out->cone_of_vertex) return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    int nc = 0, total = 0;
    for (int v = 0; v < m->nv; ++v) {
        out->cone_of_vertex[v] = -1;
        if (a->vertex_order[v] >= 1) {
            ++nc;
            int h0 = m->vert_he[v], h = h0;
            do {
                ++total;
                h = osdm_he_rotate_ccw(m, h);
            } while (h >= 0 && h != h0);
        }
    }
    out->cone = calloc((size_t)nc + 1, sizeof *out->cone);
    out->face = malloc(sizeof(int) * (size_t)(total + 1));
    out->corner = malloc(sizeof(int) * (size_t)(total + 1));
    out->theta = malloc(sizeof(double) * (size_t)(total + 1));
    out->alpha = malloc(sizeof(double) * (size_t)(total + 1));
    if (!out->cone || !out->face || !out->corner || !out->theta || !out->alpha) {
        osdm_cones_free(out);
        return osdm_fail(err, OSDM_ERR_OUT_OF_MEMORY, "out of memory");
    }
    int off = 0;
    for (int v = 0; v < m->nv; ++v) {
        if (a->vertex_order[v] < 1) continue;
        int h0 = m->vert_he[v], h = h0, n = 0, ok = h0 >= 0;
        double th = 0;
        do {
            int t = h / 3, c = h % 3;
            if (!a->in_domain[t] || a->flipped[t]) ok = 0;
            const double *q = a->corner + 6 * t;
            double ea[2] = {q[2 * ((c + 1) % 3)] - q[2 * c], q[2 * ((c + 1) % 3) + 1] - q[2 * c + 1]};
            double eb[2] = {q[2 * ((c + 2) % 3)] - q[2 * c], q[2 * ((c + 2) % 3) + 1] - q[2 * c + 1]};
            double al = angle_of(ea, eb);
            if (!(al > 0)) ok = 0;
            for (int k = 1; k < 3; ++k)
                if (k != c && a->vertex_order[m->tri[3 * t + (c + k) % 3]] != 0) ok = 0;
            out->face[off + n] = t;
            out->corner[off + n] = c;
            out->theta[off + n] = th;
            out->alpha[off + n] = al;
            th += al;
            ++n;
            h = osdm_he_rotate_ccw(m, h);
        } while (h >= 0 && h != h0);
        if (h < 0) ok = 0; /* boundary vertex */
        if (!ok || fabs(th - 2 * FILL_PI * (a->vertex_order[v] + 1)) > 1e-6) continue;
        osdm_cone *cz = &out->cone[out->ncones];
        cz->vertex = v;
        cz->order = a->vertex_order[v];
        cz->nfaces = n;
        cz->off = off;
        cz->total = th;
        out->cone_of_vertex[v] = out->ncones++;
        off += n;
    }
    return OSDM_OK;
}

int osdm_cones_of_face(const osdm_mesh *m, const osdm_cones *c, int t, int *corner, int *star_index)
{
    int found = -1;
    for (int k = 0; k < 3; ++k) {
        int ci = c->cone_of_vertex[m->tri[3 * t + k]];
        if (ci < 0) continue;
        if (found >= 0) return -1;
        found = ci;
        if (corner) *corner = k;
    }
    if (found < 0) return -1;
    const osdm_cone *cz = &c->cone[found];
    for (int i = 0; i < cz->nfaces; ++i)
        if (c->face[cz->off + i] == t) {
            if (star_index) *star_index = i;
            return found;
        }
    return -1;
}

int osdm_cones_face_ring(const osdm_mesh *m, const osdm_cones *c, int t, int *faces, int cap)
{
    int corner, si;
    int ci = c ? osdm_cones_of_face(m, c, t, &corner, &si) : -1;
    if (ci < 0) return osdm_atlas_face_ring(m, t, faces, cap);
    int tmp[1024];
    int n = osdm_atlas_face_ring(m, t, tmp, 1024);
    if (n > 1024) return n;
    const osdm_cone *cz = &c->cone[ci];
    const double T = cz->total, a0 = c->alpha[cz->off + si], m0 = c->theta[cz->off + si] + a0 / 2;
    int k = 0;
    for (int i = 0; i < n; ++i) {
        int f = tmp[i], keep = 1;
        for (int j = 0; j < cz->nfaces; ++j) {
            if (c->face[cz->off + j] != f) continue;
            const double aj = c->alpha[cz->off + j];
            double d = c->theta[cz->off + j] + aj / 2 - m0;
            d -= T * floor(d / T + 0.5); /* into [-T/2, T/2) */
            keep = fabs(d) < (a0 + aj) / 2 + OSDM_FILL_SECTOR_MARGIN;
            break;
        }
        if (!keep) continue;
        if (k < cap) faces[k] = f;
        ++k;
    }
    return k;
}

/* ------------------------------------------------------------------ geometry */

void osdm_fill_geom_init_outer(osdm_fill_geom *g, const double z[2], const double a[2], double theta, int k,
                               double rho)
{
    memset(g, 0, sizeof *g);
    g->order = k;
    g->z[0] = z[0];
    g->z[1] = z[1];
    double ea[2] = {a[0] - z[0], a[1] - z[1]}, la = hypot(ea[0], ea[1]);
    g->ea[0] = ea[0] / la;
    g->ea[1] = ea[1] / la;
    g->theta = theta;
    g->rho = rho;
    g->ra = OSDM_FILL_RA * rho;
    g->rb = OSDM_FILL_RB * rho;
    osdm_fill_geom_set_radii(g, OSDM_FILL_R1 * rho, OSDM_FILL_R2 * rho);
}

void osdm_fill_geom_init(osdm_fill_geom *g, const double q[6], int corner, double theta, double alpha, int k,
                         double rho)
{
    const int c = corner;
    const double *z = q + 2 * c, *qa = q + 2 * ((c + 1) % 3), *qb = q + 2 * ((c + 2) % 3);
    osdm_fill_geom_init_outer(g, z, qa, theta, k, rho);
    /* the piecewise linear map of this face: L [ea eb] = [A B] */
    double ea[2] = {qa[0] - z[0], qa[1] - z[1]}, eb[2] = {qb[0] - z[0], qb[1] - z[1]};
    double la = hypot(ea[0], ea[1]), lb = hypot(eb[0], eb[1]);
    const double p = 1.0 / (k + 1);
    const double lam = pow(g->rb, p - 1);
    double A[2] = {lam * la * cos(theta * p), lam * la * sin(theta * p)};
    double B[2] = {lam * lb * cos((theta + alpha) * p), lam * lb * sin((theta + alpha) * p)};
    double det = ea[0] * eb[1] - ea[1] * eb[0];
    /* inverse of [ea eb] = [[eb1, -eb0], [-ea1, ea0]] / det */
    double i00 = eb[1] / det, i01 = -eb[0] / det, i10 = -ea[1] / det, i11 = ea[0] / det;
    g->lin[0] = A[0] * i00 + B[0] * i10;
    g->lin[1] = A[0] * i01 + B[0] * i11;
    g->lin[2] = A[1] * i00 + B[1] * i10;
    g->lin[3] = A[1] * i01 + B[1] * i11;
}

void osdm_fill_geom_set_radii(osdm_fill_geom *g, double r1, double r2)
{
    g->r1 = r1;
    g->r2 = r2;
    g->scale = pow(r2, 1.0 / (g->order + 1));
}

int osdm_fill_region(const osdm_fill_geom *g, const double x[2])
{
    double r = hypot(x[0] - g->z[0], x[1] - g->z[1]);
    return r >= g->r2 ? 0 : (r <= g->r1 ? 2 : 1);
}

void osdm_jet_mul(const double a[6], const double b[6], int nderiv, double out[6])
{
    double o[6] = {a[0] * b[0], 0, 0, 0, 0, 0};
    if (nderiv >= 1) {
        o[1] = a[1] * b[0] + a[0] * b[1];
        o[2] = a[2] * b[0] + a[0] * b[2];
    }
    if (nderiv >= 2) {
        o[3] = a[3] * b[0] + 2 * a[1] * b[1] + a[0] * b[3];
        o[4] = a[4] * b[0] + a[1] * b[2] + a[2] * b[1] + a[0] * b[4];
        o[5] = a[5] * b[0] + 2 * a[2] * b[2] + a[0] * b[5];
    }
    memcpy(out, o, sizeof o);
}

void osdm_fill_smoothstep(double t, double s[3])
{
    if (t <= 0) {
        s[0] = s[1] = s[2] = 0;
        return;
    }
    if (t >= 1) {
        s[0] = 1;
        s[1] = s[2] = 0;
        return;
    }
    s[0] = t * t * t * (10 + t * (-15 + 6 * t));
    s[1] = 30 * t * t * (1 - t) * (1 - t);
    s[2] = 60 * t * (1 - t) * (1 - 2 * t);
}

/* Jet of f(r(x)) given f, f', f'' at r, the offset d = x - z and the edge vectors e. */
static void radial_jet(const double f[3], const double d[2], double r, const double e[4], int nderiv, double out[6])
{
    memset(out, 0, 6 * sizeof(double));
    out[0] = f[0];
    if (nderiv < 1) return;
    double ru = (d[0] * e[0] + d[1] * e[1]) / r, rv = (d[0] * e[2] + d[1] * e[3]) / r;
    out[1] = f[1] * ru;
    out[2] = f[1] * rv;
    if (nderiv < 2) return;
    double ruu = (e[0] * e[0] + e[1] * e[1] - ru * ru) / r;
    double ruv = (e[0] * e[2] + e[1] * e[3] - ru * rv) / r;
    double rvv = (e[2] * e[2] + e[3] * e[3] - rv * rv) / r;
    out[3] = f[2] * ru * ru + f[1] * ruu;
    out[4] = f[2] * ru * rv + f[1] * ruv;
    out[5] = f[2] * rv * rv + f[1] * rvv;
}

/* The conformal part psi = q^(1/(k+1)), q = r exp(i Theta), and its jets (2 components). */
static void conformal_jet(const osdm_fill_geom *g, const double d[2], double r, const double e[4], int nderiv,
                          double px[6], double py[6])
{
    const double p = 1.0 / (g->order + 1);
    double rel = atan2(g->ea[0] * d[1] - g->ea[1] * d[0], g->ea[0] * d[0] + g->ea[1] * d[1]);
    double th = g->theta + rel;
    double complex q = r * cexp(I * th);
    double complex psi = pow(r, p) * cexp(I * th * p);
    memset(px, 0, 6 * sizeof(double));
    memset(py, 0, 6 * sizeof(double));
    px[0] = creal(psi);
    py[0] = cimag(psi);
    if (nderiv < 1) return;
    /* q = omega (d_x + i d_y) with omega = exp(i (theta - phi_a)) */
    double complex omega = cexp(I * (g->theta - atan2(g->ea[1], g->ea[0])));
    double complex qu = omega * (e[0] + I * e[1]), qv = omega * (e[2] + I * e[3]);
    double complex d1 = p * psi / q, d2 = p * (p - 1) * psi / (q * q);
    double complex v[5] = {d1 * qu, d1 * qv, d2 * qu * qu, d2 * qu * qv, d2 * qv * qv};
    int rows = nderiv >= 2 ? 5 : 2;
    for (int i = 0; i < rows; ++i) {
        px[1 + i] = creal(v[i]);
        py[1 + i] = cimag(v[i]);
    }
}

static void psi_jet(const osdm_fill_geom *g, const double x[2], const double e[4], int nderiv, double px[6],
                    double py[6])
{
    const double d[2] = {x[0] - g->z[0], x[1] - g->z[1]};
    const double r = hypot(d[0], d[1]);
    if (r >= g->rb) {
        conformal_jet(g, d, r, e, nderiv, px, py);
        return;
    }
    const double *L = g->lin;
    double lx[6] = {L[0] * d[0] + L[1] * d[1], L[0] * e[0] + L[1] * e[1], L[0] * e[2] + L[1] * e[3], 0, 0, 0};
    double ly[6] = {L[2] * d[0] + L[3] * d[1], L[2] * e[0] + L[3] * e[1], L[2] * e[2] + L[3] * e[3], 0, 0, 0};
    if (r <= g->ra) {
        memcpy(px, lx, sizeof lx);
        memcpy(py, ly, sizeof ly);
        return;
    }
    double cx[6], cy[6], s[3], cj[6];
    conformal_jet(g, d, r, e, nderiv, cx, cy);
    const double w = g->rb - g->ra;
    osdm_fill_smoothstep((r - g->ra) / w, s);
    double f[3] = {s[0], s[1] / w, s[2] / (w * w)};
    radial_jet(f, d, r, e, nderiv, cj);
    for (int i = 0; i < 6; ++i) {
        cx[i] -= lx[i];
        cy[i] -= ly[i];
    }
    osdm_jet_mul(cj, cx, nderiv, px);
    osdm_jet_mul(cj, cy, nderiv, py);
    for (int i = 0; i < 6; ++i) {
        px[i] += lx[i];
        py[i] += ly[i];
    }
}

/* Monomials x^i y^j of total degree <= OSDM_FILL_DEGREE, by degree then decreasing i. */
static void monomial_exponents(int m, int *i, int *j)
{
    int d = 0;
    while ((d + 1) * (d + 2) / 2 <= m) ++d;
    int k = m - d * (d + 1) / 2;
    *i = d - k;
    *j = k;
}

static double ipow(double x, int n)
{
    double r = 1;
    for (int k = 0; k < n; ++k) r *= x;
    return r;
}

void osdm_fill_monomials_at(const osdm_fill_geom *g, const double x[2], double *mono)
{
    double px[6], py[6];
    psi_jet(g, x, (const double[4]){1, 0, 0, 1}, 0, px, py);
    double a = px[0] / g->scale, b = py[0] / g->scale;
    for (int m = 0; m < OSDM_FILL_NMONO; ++m) {
        int i, j;
        monomial_exponents(m, &i, &j);
        mono[m] = ipow(a, i) * ipow(b, j);
    }
}

void osdm_fill_monomial_jets(const double px[6], const double py[6], int nderiv, double *mono)
{
    const double a = px[0], c = py[0];
    for (int m = 0; m < OSDM_FILL_NMONO; ++m) {
        int i, j;
        monomial_exponents(m, &i, &j);
        double *o = mono + 6 * m;
        memset(o, 0, 6 * sizeof(double));
        double f = ipow(a, i) * ipow(c, j);
        o[0] = f;
        if (nderiv < 1) continue;
        double fx = i ? i * ipow(a, i - 1) * ipow(c, j) : 0;
        double fy = j ? j * ipow(a, i) * ipow(c, j - 1) : 0;
        o[1] = fx * px[1] + fy * py[1];
        o[2] = fx * px[2] + fy * py[2];
        if (nderiv < 2) continue;
        double fxx = i > 1 ? i * (i - 1) * ipow(a, i - 2) * ipow(c, j) : 0;
        double fyy = j > 1 ? j * (j - 1) * ipow(a, i) * ipow(c, j - 2) : 0;
        double fxy = i && j ? i * j * ipow(a, i - 1) * ipow(c, j - 1) : 0;
        o[3] = fxx * px[1] * px[1] + 2 * fxy * px[1] * py[1] + fyy * py[1] * py[1] + fx * px[3] + fy * py[3];
        o[4] = fxx * px[1] * px[2] + fxy * (px[1] * py[2] + px[2] * py[1]) + fyy * py[1] * py[2] + fx * px[4] +
               fy * py[4];
        o[5] = fxx * px[2] * px[2] + 2 * fxy * px[2] * py[2] + fyy * py[2] * py[2] + fx * px[5] + fy * py[5];
    }
}

void osdm_fill_radial_step(const double d[2], double lo, double hi, const double e[4], int nderiv, double b[6])
{
    const double r = hypot(d[0], d[1]);
    memset(b, 0, 6 * sizeof(double));
    if (r >= hi) {
        b[0] = 1;
    } else if (r > lo) {
        double s[3], w = hi - lo;
        osdm_fill_smoothstep((r - lo) / w, s);
        double f[3] = {s[0], s[1] / w, s[2] / (w * w)};
        radial_jet(f, d, r, e, nderiv, b);
    }
}

void osdm_fill_jets(const osdm_fill_geom *g, const double x[2], const double e[4], int nderiv, double b[6],
                    double *mono)
{
    const double d[2] = {x[0] - g->z[0], x[1] - g->z[1]};
    double up[6];
    osdm_fill_radial_step(d, g->r1, g->r2, e, nderiv, up);
    for (int i = 0; i < 6; ++i) b[i] = (i == 0) - up[i];
    double px[6], py[6];
    psi_jet(g, x, e, nderiv, px, py);
    for (int i = 0; i < 6; ++i) {
        px[i] /= g->scale;
        py[i] /= g->scale;
    }
    osdm_fill_monomial_jets(px, py, nderiv, mono);
}

/* Solves the SPD system N X = R (N nm x nm, R nm x ncol, both overwritten; X in R) by Cholesky; -1 if not SPD. */
int osdm_fill_spd_solve(double *N, int nm, double *R, int ncol)
{
    for (int j = 0; j < nm; ++j) {
        double d = N[j * nm + j];
        for (int q = 0; q < j; ++q) d -= N[j * nm + q] * N[j * nm + q];
        if (!(d > 1e-14 * fabs(N[0]))) return -1;
        d = sqrt(d);
        N[j * nm + j] = d;
        for (int i = j + 1; i < nm; ++i) {
            double x = N[i * nm + j];
            for (int q = 0; q < j; ++q) x -= N[i * nm + q] * N[j * nm + q];
            N[i * nm + j] = x / d;
        }
    }
    for (int c = 0; c < ncol; ++c) {
        for (int i = 0; i < nm; ++i) {
            double x = R[i * ncol + c];
            for (int q = 0; q < i; ++q) x -= N[i * nm + q] * R[q * ncol + c];
            R[i * ncol + c] = x / N[i * nm + i];
        }
        for (int i = nm - 1; i >= 0; --i) {
            double x = R[i * ncol + c];
            for (int q = i + 1; q < nm; ++q) x -= N[q * nm + i] * R[q * ncol + c];
            R[i * ncol + c] = x / N[i * nm + i];
        }
    }
    return 0;
}

void osdm_fill_regularize(double *N, int nm)
{
    const double mu = OSDM_FILL_SMOOTHING;
    double *T = calloc((size_t)nm * nm, sizeof *T);
    if (!T) return;
    const int NR = 24, NA = 48;
    for (int ir = 0; ir < NR; ++ir)
        for (int ia = 0; ia < NA; ++ia) {
            double r = (ir + 0.5) / NR, ph = 2 * 3.14159265358979323846 * (ia + 0.5) / NA, x = r * cos(ph), y = r * sin(ph);
            double wgt = r / NR * (2 * 3.14159265358979323846 / NA), h[OSDM_FILL_NMONO][3];
            for (int m = 0; m < nm; ++m) {
                int i, j;
                monomial_exponents(m, &i, &j);
                h[m][0] = i > 1 ? i * (i - 1) * pow(x, i - 2) * pow(y, j) : 0;
                h[m][1] = i && j ? i * j * pow(x, i - 1) * pow(y, j - 1) : 0;
                h[m][2] = j > 1 ? j * (j - 1) * pow(x, i) * pow(y, j - 2) : 0;
            }
            for (int a = 0; a < nm; ++a)
                for (int b = 0; b < nm; ++b)
                    T[a * nm + b] += wgt * (h[a][0] * h[b][0] + 2 * h[a][1] * h[b][1] + h[a][2] * h[b][2]);
        }
    double tn = 0, tt = 0;
    for (int a = 0; a < nm; ++a) {
        tn += N[a * nm + a];
        tt += T[a * nm + a];
    }
    for (int i = 0; i < nm * nm; ++i) N[i] += mu * tn / tt * T[i];
    free(T);
}

void osdm_fill_fix_constants(double *R, int nm, int ncl)
{
    for (int a = 0; a < nm; ++a) {
        double sum = 0;
        for (int l = 0; l < ncl; ++l) sum += R[a * ncl + l];
        const double corr = (sum - (a == 0)) / ncl;
        for (int l = 0; l < ncl; ++l) R[a * ncl + l] -= corr;
    }
}
