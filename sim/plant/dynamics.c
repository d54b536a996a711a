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

double dv3_norm(const double a[3])
{
    return sqrt(dv3_dot(a, a));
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
