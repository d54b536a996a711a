/* Geomagnetic field models: the paper's direct dipole, a tilted centred dipole, and IGRF by
 * spherical harmonics (Schmidt semi-normalized Legendre functions by recurrence). */
#include "plant/geomag.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GEOMAG_MAX_EPOCHS 64
#define GEOMAG_LINE_MAX 2048

/* ---------------------------------------------------------------------------------------- */
/* Tables                                                                                    */

void geomag_prepare(GeomagModel *m)
{
    for (int n = 0; n <= GEOMAG_NMAX; n++) {
        for (int k = 0; k <= GEOMAG_NMAX; k++) {
            double a = 0.0, b = 0.0, s = 0.0;
            if (k < n) {
                double d = sqrt((double)(n * n - k * k));
                a = (2.0 * n - 1.0) / d;
                b = sqrt((double)((n - 1) * (n - 1) - k * k)) / d;
                s = d;
            }
            m->f_a[n][k] = a;
            m->f_b[n][k] = b;
            m->f_s[n][k] = s;
        }
        m->f_mm[n] = n >= 2 ? sqrt((2.0 * n - 1.0) / (2.0 * n)) : 1.0;
        m->f_d0[n] = sqrt(0.5 * n * (n + 1.0));
    }
    m->prepared = GEOMAG_PREPARED;
}

void geomag_init_paper_dipole(GeomagModel *m, double b0_T)
{
    memset(m, 0, sizeof *m);
    m->kind = GEOMAG_PAPER_DIPOLE;
    m->b0_T = b0_T;
    m->nmax = 1;
    /* Equivalent axial dipole coefficient (reference radius a) so that the spherical-harmonic
     * helpers give the same field: g10 = -b0 (R_E/a)^3. */
    double q = EARTH_R_MEAN_M / (GEOMAG_IGRF_A_KM * 1e3);
    m->g[1][0] = -b0_T * 1e9 * q * q * q;
    geomag_prepare(m);
}

/* ---------------------------------------------------------------------------------------- */
/* Coefficient file                                                                          */

static int fail(char *err, int err_len, const char *fmt, ...)
{
    if (err != NULL && err_len > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, (size_t)err_len, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* Parses up to max doubles from s; returns the count, or -1 at a token that is not a finite
 * number (its text copied to bad). */
static int parse_doubles(const char *s, double *out, int max, char *bad, size_t bad_len)
{
    int count = 0;
    const char *p = s;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') {
            p++;
        }
        if (*p == '\0') {
            return count;
        }
        char *end = NULL;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno == ERANGE || isnan(v) || isinf(v) ||
            (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n')) {
            size_t k = 0;
            while (p[k] != '\0' && p[k] != ' ' && p[k] != '\t' && p[k] != '\n' &&
                   k + 1 < bad_len) {
                bad[k] = p[k];
                k++;
            }
            bad[k] = '\0';
            return -1;
        }
        if (count >= max) {
            return max + 1;
        }
        out[count++] = v;
        p = end;
    }
}

typedef struct {
    int    nmax;
    int    n_epochs;
    double epochs[GEOMAG_MAX_EPOCHS];
    double sv_until;
    /* [kind 0 = g, 1 = h][n][m][epoch ... , sv] */
    double c[2][GEOMAG_NMAX + 1][GEOMAG_NMAX + 1][GEOMAG_MAX_EPOCHS + 1];
    unsigned char seen[2][GEOMAG_NMAX + 1][GEOMAG_NMAX + 1];
} IgrfTable;

static int read_table(IgrfTable *t, const char *path, char *err, int err_len)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return fail(err, err_len, "%s: cannot open IGRF coefficient file: %s", path,
                    strerror(errno));
    }
    char line[GEOMAG_LINE_MAX];
    char bad[64];
    int lineno = 0;
    int rc = 0;
    t->nmax = -1;
    t->n_epochs = 0;
    t->sv_until = NAN;
    while (fgets(line, sizeof line, f) != NULL) {
        lineno++;
        size_t len = strlen(line);
        if (len + 1 == sizeof line && line[len - 1] != '\n') {
            rc = fail(err, err_len, "%s:%d: line longer than %d characters", path, lineno,
                      GEOMAG_LINE_MAX - 2);
            break;
        }
        char *p = line;
        while (*p == ' ' || *p == '\t') {
            p++;
        }
        if (*p == '#' || *p == '\n' || *p == '\r' || *p == '\0') {
            continue;
        }
        char key[16];
        int off = 0;
        if (sscanf(p, "%15s%n", key, &off) != 1) {
            rc = fail(err, err_len, "%s:%d: unreadable line", path, lineno);
            break;
        }
        const char *rest = p + off;
        double v[GEOMAG_MAX_EPOCHS + 4];
        int nv = parse_doubles(rest, v, GEOMAG_MAX_EPOCHS + 3, bad, sizeof bad);
        if (nv < 0) {
            rc = fail(err, err_len, "%s:%d: '%s': '%s' is not a finite number", path, lineno,
                      key, bad);
            break;
        }
        if (strcmp(key, "nmax") == 0) {
            if (nv != 1 || v[0] != floor(v[0]) || v[0] < 1 || v[0] > GEOMAG_NMAX) {
                rc = fail(err, err_len, "%s:%d: 'nmax' needs one integer in 1..%d", path,
                          lineno, GEOMAG_NMAX);
                break;
            }
            t->nmax = (int)v[0];
        } else if (strcmp(key, "epochs") == 0) {
            if (nv < 1 || nv > GEOMAG_MAX_EPOCHS) {
                rc = fail(err, err_len, "%s:%d: 'epochs' needs 1..%d decimal years", path,
                          lineno, GEOMAG_MAX_EPOCHS);
                break;
            }
            for (int k = 1; k < nv; k++) {
                if (!(v[k] > v[k - 1])) {
                    rc = fail(err, err_len, "%s:%d: 'epochs' must increase", path, lineno);
                    break;
                }
            }
            if (rc != 0) {
                break;
            }
            memcpy(t->epochs, v, (size_t)nv * sizeof v[0]);
            t->n_epochs = nv;
        } else if (strcmp(key, "sv_until") == 0) {
            if (nv != 1) {
                rc = fail(err, err_len, "%s:%d: 'sv_until' needs one decimal year", path,
                          lineno);
                break;
            }
            t->sv_until = v[0];
        } else if (strcmp(key, "g") == 0 || strcmp(key, "h") == 0) {
            int kind = key[0] == 'h';
            if (t->nmax < 0 || t->n_epochs == 0) {
                rc = fail(err, err_len, "%s:%d: coefficient before the 'nmax' and 'epochs' lines",
                          path, lineno);
                break;
            }
            if (nv != 2 + t->n_epochs + 1) {
                rc = fail(err, err_len,
                          "%s:%d: '%s' line has %d numbers, expected n, m, %d epoch values and sv",
                          path, lineno, key, nv, t->n_epochs);
                break;
            }
            int ok = v[0] >= 1.0 && v[0] <= t->nmax && v[1] >= kind && v[1] <= v[0] &&
                     v[0] == floor(v[0]) && v[1] == floor(v[1]);
            int n = ok ? (int)v[0] : 0, mm = ok ? (int)v[1] : 0;
            if (!ok) {
                rc = fail(err, err_len, "%s:%d: bad degree/order '%s %g %g' (need 1<=n<=%d, %d<=m<=n)",
                          path, lineno, key, v[0], v[1], t->nmax, kind);
                break;
            }
            if (t->seen[kind][n][mm]) {
                rc = fail(err, err_len, "%s:%d: duplicate coefficient %s %d %d", path, lineno,
                          key, n, mm);
                break;
            }
            t->seen[kind][n][mm] = 1;
            memcpy(t->c[kind][n][mm], v + 2, (size_t)(t->n_epochs + 1) * sizeof v[0]);
        } else {
            rc = fail(err, err_len, "%s:%d: unknown keyword '%s' (expected nmax, epochs, sv_until, g, h)",
                      path, lineno, key);
            break;
        }
    }
    if (rc == 0 && ferror(f)) {
        rc = fail(err, err_len, "%s: read error", path);
    }
    fclose(f);
    if (rc != 0) {
        return rc;
    }
    if (t->nmax < 0 || t->n_epochs == 0 || isnan(t->sv_until)) {
        return fail(err, err_len, "%s: missing '%s' line", path,
                    t->nmax < 0 ? "nmax" : (t->n_epochs == 0 ? "epochs" : "sv_until"));
    }
    if (t->sv_until < t->epochs[t->n_epochs - 1]) {
        return fail(err, err_len, "%s: sv_until %.2f is before the last epoch", path,
                    t->sv_until);
    }
    for (int n = 1; n <= t->nmax; n++) {
        for (int mm = 0; mm <= n; mm++) {
            for (int kind = 0; kind < 2; kind++) {
                if ((kind == 0 || mm > 0) && !t->seen[kind][n][mm]) {
                    return fail(err, err_len, "%s: coefficient %c %d %d missing", path,
                                kind ? 'h' : 'g', n, mm);
                }
            }
        }
    }
    return 0;
}

int geomag_load_igrf(GeomagModel *m, const char *path, double decimal_year, int nmax,
                     char *err, int err_len)
{
    if (err != NULL && err_len > 0) {
        err[0] = '\0';
    }
    if (m == NULL || path == NULL) {
        return fail(err, err_len, "geomag_load_igrf: NULL argument");
    }
    if (nmax < 1 || nmax > GEOMAG_NMAX) {
        return fail(err, err_len, "%s: requested degree %d outside 1..%d", path, nmax,
                    GEOMAG_NMAX);
    }
    if (isnan(decimal_year) || isinf(decimal_year)) {
        return fail(err, err_len, "%s: decimal year is not finite", path);
    }
    IgrfTable *t = calloc(1, sizeof *t);
    if (t == NULL) {
        return fail(err, err_len, "%s: out of memory", path);
    }
    int rc = read_table(t, path, err, err_len);
    if (rc == 0 && nmax > t->nmax) {
        rc = fail(err, err_len, "%s: file has degree %d, %d requested", path, t->nmax, nmax);
    }
    int last = t->n_epochs - 1;
    if (rc == 0 && (decimal_year < t->epochs[0] || decimal_year > t->sv_until)) {
        rc = fail(err, err_len, "%s: year %.3f outside the model's validity %.1f..%.1f", path,
                  decimal_year, t->epochs[0], t->sv_until);
    }
    if (rc != 0) {
        free(t);
        return rc;
    }
    memset(m, 0, sizeof *m);
    m->kind = GEOMAG_IGRF;
    m->decimal_year = decimal_year;
    m->nmax = nmax;
    /* Linear in time between the 5-year models; after the last one, its SV. */
    int k = 0;
    while (k < last - 1 && decimal_year >= t->epochs[k + 1]) {
        k++;
    }
    for (int n = 1; n <= nmax; n++) {
        for (int mm = 0; mm <= n; mm++) {
            for (int kind = 0; kind < 2; kind++) {
                const double *c = t->c[kind][n][mm];
                double val;
                if (decimal_year >= t->epochs[last]) {
                    val = c[last] + c[last + 1] * (decimal_year - t->epochs[last]);
                } else {
                    double w = (decimal_year - t->epochs[k]) / (t->epochs[k + 1] - t->epochs[k]);
                    val = c[k] + w * (c[k + 1] - c[k]);
                }
                if (kind == 0) {
                    m->g[n][mm] = val;
                } else {
                    m->h[n][mm] = val;
                }
            }
        }
    }
    /* Equatorial dipole at R_E, for users who switch the kind to the paper model. */
    double q = GEOMAG_IGRF_A_KM * 1e3 / EARTH_R_MEAN_M;
    m->b0_T = 1e-9 * q * q * q *
              sqrt(m->g[1][0] * m->g[1][0] + m->g[1][1] * m->g[1][1] + m->h[1][1] * m->h[1][1]);
    free(t);
    geomag_prepare(m);
    return 0;
}

/* ---------------------------------------------------------------------------------------- */
/* Evaluation                                                                                */

/* Spherical-harmonic sum.  Q_nm = P_nm / sin(theta) for m >= 1 keeps every term regular at
 * the poles; dP/dtheta comes from
 * the identity sin(t) dP_nm = n cos(t) P_nm - sqrt(n^2-m^2) P_n-1,m, with no extra recurrence;
 * (a/r)^(n+2) multiplies each degree's sums, built by repeated multiplication (no pow).
 * Row by row (degree n outer, order m inner): the m iterations are independent, so the CPU
 * overlaps them instead of waiting on one long recurrence chain per column. */
static void sph_sum(const GeomagModel *m, int nmax, double r_km, double ct, double st,
                    double cp, double sp, double *b_r, double *b_t, double *b_p)
{
    double ar = GEOMAG_IGRF_A_KM / r_km;
    double cm[GEOMAG_NMAX + 1], sm[GEOMAG_NMAX + 1]; /* cos(m phi), sin(m phi) */
    /* Three row buffers (n, n-1, n-2): column 0 holds P_n0, columns m >= 1 Q_nm; entries
     * beyond a row's degree stay zero.  (a/r)^(n+2) is applied once per row. */
    double rows[3][GEOMAG_NMAX + 2];
    memset(rows, 0, sizeof rows);
    cm[0] = 1.0;
    sm[0] = 0.0;
    for (int k = 1; k <= nmax; k++) {
        cm[k] = cm[k - 1] * cp - sm[k - 1] * sp;
        sm[k] = sm[k - 1] * cp + cm[k - 1] * sp;
    }
    double *q = rows[0], *q1 = rows[1], *q2 = rows[2];
    q1[0] = 1.0; /* P_00 */
    double arn = ar * ar; /* (a/r)^(n+2), advanced at the top of each row */
    double br = 0.0, bt = 0.0, bp = 0.0;
    for (int n = 1; n <= nmax; n++) {
        const double *fa = m->f_a[n], *fb = m->f_b[n], *fs = m->f_s[n];
        const double *gn = m->g[n], *hn = m->h[n];
        arn *= ar;
        for (int k = 0; k < n; k++) {
            q[k] = fa[k] * ct * q1[k] - fb[k] * q2[k];
        }
        q[n] = n == 1 ? 1.0 : m->f_mm[n] * st * q1[n - 1];
        double nct = (double)n * ct;
        /* m = 0: P_n0 and dP_n0 = -sqrt(n(n+1)/2) P_n1 = -f_d0 sin(t) Q_n1 */
        double sq = 0.0; /* sum of Q a: times sin(theta) gives the P-weighted sum */
        double sth = -m->f_d0[n] * st * q[1] * gn[0];
        double sph = 0.0;
        for (int k = 1; k <= n; k++) {
            double a = gn[k] * cm[k] + hn[k] * sm[k];
            double b = gn[k] * sm[k] - hn[k] * cm[k];
            sq += q[k] * a;
            sth += (nct * q[k] - fs[k] * q1[k]) * a;
            sph += (double)k * q[k] * b;
        }
        br += (n + 1.0) * arn * (q[0] * gn[0] + st * sq);
        bt -= arn * sth;
        bp += arn * sph;
        double *t = q2;
        q2 = q1;
        q1 = q;
        q = t;
    }
    *b_r = br;
    *b_t = bt;
    *b_p = bp;
}

void geomag_field_sph(const GeomagModel *m, double r_km, double cos_colat, double sin_colat,
                      double cos_lon, double sin_lon, double *b_r, double *b_theta,
                      double *b_phi)
{
    int nmax = m->kind == GEOMAG_IGRF ? m->nmax : 1;
    if (nmax < 1 || nmax > GEOMAG_NMAX ||
        (m->kind != GEOMAG_IGRF && m->kind != GEOMAG_TILTED_DIPOLE &&
         m->kind != GEOMAG_PAPER_DIPOLE)) {
        *b_r = *b_theta = *b_phi = NAN;
        return;
    }
    if (m->prepared != GEOMAG_PREPARED) {
        /* Hand-filled model: prepare a copy (slow path, still correct). */
        GeomagModel tmp;
        memcpy(&tmp, m, sizeof tmp);
        geomag_prepare(&tmp);
        sph_sum(&tmp, nmax, r_km, cos_colat, sin_colat, cos_lon, sin_lon, b_r, b_theta, b_phi);
        return;
    }
    sph_sum(m, nmax, r_km, cos_colat, sin_colat, cos_lon, sin_lon, b_r, b_theta, b_phi);
}

/* Axial dipole of the paper model, in any frame whose z is the spin axis [T]. */
static void paper_dipole(double b0_T, const double r[3], double b[3])
{
    double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    double rn = sqrt(r2);
    double k = EARTH_R_MEAN_M / rn;
    double s = -b0_T * k * k * k;
    double zr = r[2] / rn; /* sin(latitude) = sin(u) sin(i) on the orbit */
    b[0] = s * 3.0 * zr * r[0] / rn;
    b[1] = s * 3.0 * zr * r[1] / rn;
    b[2] = s * (3.0 * zr * zr - 1.0);
}

void geomag_paper_dipole_O(double b0_T, double r_m, double u_rad, double i_rad, double b_O[3])
{
    double k = EARTH_R_MEAN_M / r_m;
    double s = b0_T * k * k * k, si = sin(i_rad);
    b_O[0] = s * cos(u_rad) * si;
    b_O[1] = -2.0 * s * sin(u_rad) * si;
    b_O[2] = -s * cos(i_rad);
}

static void tilted_dipole(const GeomagModel *m, const double r_E[3], double b_E[3])
{
    double gv[3] = {m->g[1][1], m->h[1][1], m->g[1][0]};
    double rn = sqrt(r_E[0] * r_E[0] + r_E[1] * r_E[1] + r_E[2] * r_E[2]);
    double k = GEOMAG_IGRF_A_KM * 1e3 / rn;
    double k3 = 1e-9 * k * k * k;
    double rh[3] = {r_E[0] / rn, r_E[1] / rn, r_E[2] / rn};
    double gr = gv[0] * rh[0] + gv[1] * rh[1] + gv[2] * rh[2];
    for (int i = 0; i < 3; i++) {
        b_E[i] = k3 * (3.0 * gr * rh[i] - gv[i]);
    }
}

void geomag_field_E(const GeomagModel *m, const double r_E[3], double b_E[3])
{
    if (m->kind == GEOMAG_PAPER_DIPOLE) {
        paper_dipole(m->b0_T, r_E, b_E);
        return;
    }
    if (m->kind == GEOMAG_TILTED_DIPOLE) {
        tilted_dipole(m, r_E, b_E);
        return;
    }
    if (m->kind != GEOMAG_IGRF) {
        b_E[0] = b_E[1] = b_E[2] = NAN; /* unknown model: visible, never silently zero */
        return;
    }
    double x = r_E[0], y = r_E[1], z = r_E[2];
    double rho2 = x * x + y * y;
    double r = sqrt(rho2 + z * z);
    double rho = sqrt(rho2);
    double ct = z / r, st = rho / r;
    double cp = 1.0, sp = 0.0; /* on the axis any meridian gives the same Cartesian field */
    if (rho > 0.0) {
        cp = x / rho;
        sp = y / rho;
    }
    double br, bt, bp;
    geomag_field_sph(m, r * 1e-3, ct, st, cp, sp, &br, &bt, &bp);
    /* r^ = (st cp, st sp, ct), theta^ = (ct cp, ct sp, -st), phi^ = (-sp, cp, 0). */
    double bh = br * st + bt * ct; /* horizontal-plane radial part */
    b_E[0] = 1e-9 * (bh * cp - bp * sp);
    b_E[1] = 1e-9 * (bh * sp + bp * cp);
    b_E[2] = 1e-9 * (br * ct - bt * st);
}

void geomag_field_N(const GeomagModel *m, const OrbitElements *el, const OrbitSample *s,
                    double b_N[3])
{
    (void)el;
    if (m->kind == GEOMAG_PAPER_DIPOLE) {
        /* Axisymmetric: the same in N as in E, no Earth rotation needed. */
        paper_dipole(m->b0_T, s->r_N, b_N);
        return;
    }
    double b_E[3];
    geomag_field_E(m, s->r_E, b_E);
    for (int i = 0; i < 3; i++) {
        b_N[i] = s->dcm_EN[0][i] * b_E[0] + s->dcm_EN[1][i] * b_E[1] +
                 s->dcm_EN[2][i] * b_E[2];
    }
}

void geomag_field_ned_geocentric(const GeomagModel *m, double r_km, double colat_rad,
                                 double lon_rad, double b_ned_nT[3])
{
    double br, bt, bp;
    geomag_field_sph(m, r_km, cos(colat_rad), sin(colat_rad), cos(lon_rad), sin(lon_rad), &br,
                     &bt, &bp);
    b_ned_nT[0] = -bt;
    b_ned_nT[1] = bp;
    b_ned_nT[2] = -br;
}

void geomag_field_ned_geodetic(const GeomagModel *m, double lat_rad, double lon_rad,
                               double alt_m, double b_ned_nT[3])
{
    double sl = sin(lat_rad), cl = cos(lat_rad), so = sin(lon_rad), co = cos(lon_rad);
    double a = GEOMAG_WGS84_A_KM * 1e3, e2 = GEOMAG_WGS84_E2;
    double nu = a / sqrt(1.0 - e2 * sl * sl);
    double r_E[3] = {(nu + alt_m) * cl * co, (nu + alt_m) * cl * so,
                     (nu * (1.0 - e2) + alt_m) * sl};
    double b_E[3];
    geomag_field_E(m, r_E, b_E);
    /* Geodetic NED axes in E. */
    double n_E[3] = {-sl * co, -sl * so, cl};
    double e_E[3] = {-so, co, 0.0};
    double d_E[3] = {-cl * co, -cl * so, -sl};
    b_ned_nT[0] = 1e9 * (n_E[0] * b_E[0] + n_E[1] * b_E[1] + n_E[2] * b_E[2]);
    b_ned_nT[1] = 1e9 * (e_E[0] * b_E[0] + e_E[1] * b_E[1] + e_E[2] * b_E[2]);
    b_ned_nT[2] = 1e9 * (d_E[0] * b_E[0] + d_E[1] * b_E[1] + d_E[2] * b_E[2]);
}
