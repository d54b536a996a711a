/* Gyrostat dynamics and small double-precision helpers (see dynamics.h). */
#include "plant/dynamics.h"

#include <math.h>

const char *phys_status_str(PhysStatus s)
{
    switch (s) {
    case PHYS_OK: return "ok";
    case PHYS_E_NONFINITE: return "non-finite number";
    case PHYS_E_INERTIA_NONPOS: return "inertia: a diagonal element is not positive";
    case PHYS_E_INERTIA_ASYM: return "inertia: tensor is not symmetric";
    case PHYS_E_INERTIA_NOT_PD: return "inertia: tensor is not positive definite";
    case PHYS_E_INERTIA_TRIANGLE: return "inertia: principal moments violate the triangle inequality";
    case PHYS_E_COIL: return "coil parameter out of range";
    case PHYS_E_WHEEL: return "wheel parameter out of range";
    case PHYS_E_INPUT: return "step input out of range";
    case PHYS_E_STAND: return "test-stand parameter out of range";
    }
    return "unknown status";
}

void dv3_cross(const double a[3], const double b[3], double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

double dv3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

double dv3_norm(const double a[3])
{
    return sqrt(dv3_dot(a, a));
}

void dm3_mulv(const double m[3][3], const double v[3], double out[3])
{
    double r[3];
    for (int i = 0; i < 3; i++) {
        r[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
    }
    out[0] = r[0];
    out[1] = r[1];
    out[2] = r[2];
}

void dm3_tmulv(const double m[3][3], const double v[3], double out[3])
{
    double r[3];
    for (int i = 0; i < 3; i++) {
        r[i] = m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2];
    }
    out[0] = r[0];
    out[1] = r[1];
    out[2] = r[2];
}

PhysStatus dm3_inverse(const double m[3][3], double out[3][3])
{
    double c[3][3];
    c[0][0] = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    c[0][1] = m[0][2] * m[2][1] - m[0][1] * m[2][2];
    c[0][2] = m[0][1] * m[1][2] - m[0][2] * m[1][1];
    c[1][0] = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    c[1][1] = m[0][0] * m[2][2] - m[0][2] * m[2][0];
    c[1][2] = m[0][2] * m[1][0] - m[0][0] * m[1][2];
    c[2][0] = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    c[2][1] = m[0][1] * m[2][0] - m[0][0] * m[2][1];
    c[2][2] = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    double det = m[0][0] * c[0][0] + m[0][1] * c[1][0] + m[0][2] * c[2][0];
    /* Singular relative to Hadamard's bound |det| <= product of the row norms, so that a
     * well-conditioned matrix of any size (1e-3 or 1e12 kg m^2) passes. */
    double bound = 1.0;
    for (int i = 0; i < 3; i++) {
        bound *= sqrt(m[i][0] * m[i][0] + m[i][1] * m[i][1] + m[i][2] * m[i][2]);
    }
    if (!isfinite(det) || fabs(det) <= 1e-14 * bound) {
        return PHYS_E_INERTIA_NOT_PD;
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            out[i][j] = c[i][j] / det;
        }
    }
    return PHYS_OK;
}

void dq_mul(const double a[4], const double b[4], double out[4])
{
    double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
    out[0] = w;
    out[1] = x;
    out[2] = y;
    out[3] = z;
}

PhysStatus dq_normalize(double q[4])
{
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!isfinite(n) || n < 1e-12) {
        q[0] = 1.0;
        q[1] = q[2] = q[3] = 0.0;
        return PHYS_E_NONFINITE;
    }
    for (int k = 0; k < 4; k++) {
        q[k] /= n;
    }
    return PHYS_OK;
}

void dq_to_dcm(const double q[4], double d[3][3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    d[0][0] = w * w + x * x - y * y - z * z;
    d[0][1] = 2.0 * (x * y + w * z);
    d[0][2] = 2.0 * (x * z - w * y);
    d[1][0] = 2.0 * (x * y - w * z);
    d[1][1] = w * w - x * x + y * y - z * z;
    d[1][2] = 2.0 * (y * z + w * x);
    d[2][0] = 2.0 * (x * z + w * y);
    d[2][1] = 2.0 * (y * z - w * x);
    d[2][2] = w * w - x * x - y * y + z * z;
}

void dq_derivative(const double q[4], const double w[3], double qdot[4])
{
    double p[4] = {0.0, w[0], w[1], w[2]};
    dq_mul(q, p, qdot);
    for (int k = 0; k < 4; k++) {
        qdot[k] *= 0.5;
    }
}

void dq_from_axis_angle(const double e[3], double angle, double q[4])
{
    double s = sin(0.5 * angle);
    q[0] = cos(0.5 * angle);
    q[1] = s * e[0];
    q[2] = s * e[1];
    q[3] = s * e[2];
}

PhysStatus dyn_inertia_check(const double m[3][3])
{
    double scale = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            if (!isfinite(m[i][j])) {
                return PHYS_E_NONFINITE;
            }
            scale = fmax(scale, fabs(m[i][j]));
        }
    }
    for (int i = 0; i < 3; i++) {
        if (!(m[i][i] > 0.0)) {
            return PHYS_E_INERTIA_NONPOS;
        }
    }
    for (int i = 0; i < 3; i++) {
        for (int j = i + 1; j < 3; j++) {
            if (fabs(m[i][j] - m[j][i]) > 1e-9 * scale) {
                return PHYS_E_INERTIA_ASYM;
            }
        }
    }
    /* Sylvester: leading principal minors positive. */
    double m2 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    double m3 = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (!(m2 > 0.0) || !(m3 > 0.0)) {
        return PHYS_E_INERTIA_NOT_PD;
    }
    /* Triangle inequality on the principal moments.  For a real mass distribution
     * I_k = sum_{j != k} M_jj with M = integral r r^T dm >= 0 (second moments), so the
     * condition is M = tr(I)/2 * 1 - I positive semidefinite: its minors must be >= 0. */
    double half = 0.5 * (m[0][0] + m[1][1] + m[2][2]);
    double s[3][3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            s[i][j] = (i == j ? half : 0.0) - m[i][j];
        }
    }
    double tol = 1e-12 * scale;
    double s2a = s[0][0] * s[1][1] - s[0][1] * s[1][0];
    double s2b = s[0][0] * s[2][2] - s[0][2] * s[2][0];
    double s2c = s[1][1] * s[2][2] - s[1][2] * s[2][1];
    double s3 = s[0][0] * (s[1][1] * s[2][2] - s[1][2] * s[2][1]) -
                s[0][1] * (s[1][0] * s[2][2] - s[1][2] * s[2][0]) +
                s[0][2] * (s[1][0] * s[2][1] - s[1][1] * s[2][0]);
    if (s[0][0] < -tol || s[1][1] < -tol || s[2][2] < -tol || s2a < -tol * scale ||
        s2b < -tol * scale || s2c < -tol * scale || s3 < -tol * scale * scale) {
        return PHYS_E_INERTIA_TRIANGLE;
    }
    return PHYS_OK;
}

void dyn_omega_dot(const double ib[3][3], const double ib_inv[3][3], const double w[3],
                   const double h_w[3], const double hdot_w[3], const double tau_ext[3],
                   double omega_dot[3])
{
    double k[3];
    dm3_mulv(ib, w, k);
    for (int i = 0; i < 3; i++) {
        k[i] += h_w[i];
    }
    double gyro[3];
    dv3_cross(w, k, gyro);
    double rhs[3];
    for (int i = 0; i < 3; i++) {
        rhs[i] = tau_ext[i] - hdot_w[i] - gyro[i];
    }
    dm3_mulv(ib_inv, rhs, omega_dot);
}
