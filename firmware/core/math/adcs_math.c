/** @file adcs_math.c  @brief Float linear algebra and attitude parameterizations. */
#include "core/math/adcs_math.h"

#include <math.h>

bool adcs_isfinitef(float x) { return isfinite(x) != 0; }

float adcs_clampf(float x, float lo, float hi)
{
    if (!(x >= lo)) { /* also catches NaN: clamp to the safe low end */
        return (x > hi) ? hi : lo;
    }
    return (x > hi) ? hi : x;
}

Vec3f v3_make(float x, float y, float z)
{
    Vec3f r = {{x, y, z}};
    return r;
}

Vec3f v3_zero(void) { return v3_make(0.0f, 0.0f, 0.0f); }

Vec3f v3_add(Vec3f a, Vec3f b) { return v3_make(a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2]); }
Vec3f v3_sub(Vec3f a, Vec3f b) { return v3_make(a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2]); }
Vec3f v3_scale(Vec3f a, float s) { return v3_make(a.v[0] * s, a.v[1] * s, a.v[2] * s); }
float v3_dot(Vec3f a, Vec3f b) { return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2]; }

Vec3f v3_cross(Vec3f a, Vec3f b)
{
    return v3_make(a.v[1] * b.v[2] - a.v[2] * b.v[1],
                   a.v[2] * b.v[0] - a.v[0] * b.v[2],
                   a.v[0] * b.v[1] - a.v[1] * b.v[0]);
}

float v3_norm(Vec3f a) { return adcs_sqrtf(v3_dot(a, a)); }

bool v3_is_finite(Vec3f a)
{
    return adcs_isfinitef(a.v[0]) && adcs_isfinitef(a.v[1]) && adcs_isfinitef(a.v[2]);
}

AdcsStatus v3_normalize(Vec3f a, Vec3f *out)
{
    *out = v3_zero();
    if (!v3_is_finite(a)) {
        return ADCS_E_NONFINITE;
    }
    float n = v3_norm(a);
    if (!(n > ADCS_NORM_EPS_F) || !adcs_isfinitef(n)) {
        return ADCS_E_ZERO;
    }
    *out = v3_scale(a, 1.0f / n);
    return ADCS_OK;
}

Mat3f m3_identity(void)
{
    Mat3f r = {{{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    return r;
}

Mat3f m3_mul(Mat3f a, Mat3f b)
{
    Mat3f r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
        }
    }
    return r;
}

Vec3f m3_mulv(Mat3f a, Vec3f v)
{
    Vec3f r;
    for (int i = 0; i < 3; i++) {
        r.v[i] = a.m[i][0] * v.v[0] + a.m[i][1] * v.v[1] + a.m[i][2] * v.v[2];
    }
    return r;
}

Vec3f m3_tmulv(Mat3f a, Vec3f v)
{
    Vec3f r;
    for (int i = 0; i < 3; i++) {
        r.v[i] = a.m[0][i] * v.v[0] + a.m[1][i] * v.v[1] + a.m[2][i] * v.v[2];
    }
    return r;
}

Mat3f m3_transpose(Mat3f a)
{
    Mat3f r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a.m[j][i];
        }
    }
    return r;
}

Mat3f m3_add(Mat3f a, Mat3f b)
{
    Mat3f r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a.m[i][j] + b.m[i][j];
        }
    }
    return r;
}

Mat3f m3_scale(Mat3f a, float s)
{
    Mat3f r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a.m[i][j] * s;
        }
    }
    return r;
}

Mat3f m3_skew(Vec3f v)
{
    Mat3f r = {{{0.0f, -v.v[2], v.v[1]}, {v.v[2], 0.0f, -v.v[0]}, {-v.v[1], v.v[0], 0.0f}}};
    return r;
}

Vec3f m3_vee(Mat3f a)
{
    return v3_make(0.5f * (a.m[2][1] - a.m[1][2]), 0.5f * (a.m[0][2] - a.m[2][0]),
                   0.5f * (a.m[1][0] - a.m[0][1]));
}

float m3_det(Mat3f a)
{
    return a.m[0][0] * (a.m[1][1] * a.m[2][2] - a.m[1][2] * a.m[2][1])
         - a.m[0][1] * (a.m[1][0] * a.m[2][2] - a.m[1][2] * a.m[2][0])
         + a.m[0][2] * (a.m[1][0] * a.m[2][1] - a.m[1][1] * a.m[2][0]);
}

bool m3_is_finite(Mat3f a)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            if (!adcs_isfinitef(a.m[i][j])) {
                return false;
            }
        }
    }
    return true;
}

AdcsStatus m3_inverse(Mat3f a, Mat3f *out)
{
    *out = m3_identity();
    if (!m3_is_finite(a)) {
        return ADCS_E_NONFINITE;
    }
    /* Relative singularity test: |det| against the scale of the matrix. */
    float scale = 0.0f;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            scale = fmaxf(scale, adcs_fabsf(a.m[i][j]));
        }
    }
    float det = m3_det(a);
    if (!(scale > 0.0f) || !(adcs_fabsf(det) > 1.0e-6f * scale * scale * scale)) {
        return ADCS_E_SINGULAR;
    }
    float k = 1.0f / det;
    Mat3f r;
    r.m[0][0] = (a.m[1][1] * a.m[2][2] - a.m[1][2] * a.m[2][1]) * k;
    r.m[0][1] = (a.m[0][2] * a.m[2][1] - a.m[0][1] * a.m[2][2]) * k;
    r.m[0][2] = (a.m[0][1] * a.m[1][2] - a.m[0][2] * a.m[1][1]) * k;
    r.m[1][0] = (a.m[1][2] * a.m[2][0] - a.m[1][0] * a.m[2][2]) * k;
    r.m[1][1] = (a.m[0][0] * a.m[2][2] - a.m[0][2] * a.m[2][0]) * k;
    r.m[1][2] = (a.m[0][2] * a.m[1][0] - a.m[0][0] * a.m[1][2]) * k;
    r.m[2][0] = (a.m[1][0] * a.m[2][1] - a.m[1][1] * a.m[2][0]) * k;
    r.m[2][1] = (a.m[0][1] * a.m[2][0] - a.m[0][0] * a.m[2][1]) * k;
    r.m[2][2] = (a.m[0][0] * a.m[1][1] - a.m[0][1] * a.m[1][0]) * k;
    *out = r;
    return ADCS_OK;
}

Quatf q_identity(void)
{
    Quatf r = {{1.0f, 0.0f, 0.0f, 0.0f}};
    return r;
}

Quatf q_mul(Quatf a, Quatf b)
{
    const float *p = a.q, *r = b.q;
    Quatf o = {{p[0] * r[0] - p[1] * r[1] - p[2] * r[2] - p[3] * r[3],
                p[0] * r[1] + p[1] * r[0] + p[2] * r[3] - p[3] * r[2],
                p[0] * r[2] - p[1] * r[3] + p[2] * r[0] + p[3] * r[1],
                p[0] * r[3] + p[1] * r[2] - p[2] * r[1] + p[3] * r[0]}};
    return o;
}

Quatf q_conj(Quatf a)
{
    Quatf r = {{a.q[0], -a.q[1], -a.q[2], -a.q[3]}};
    return r;
}

AdcsStatus q_normalize(Quatf a, Quatf *out)
{
    *out = q_identity();
    for (int i = 0; i < 4; i++) {
        if (!adcs_isfinitef(a.q[i])) {
            return ADCS_E_NONFINITE;
        }
    }
    float n = adcs_sqrtf(a.q[0] * a.q[0] + a.q[1] * a.q[1] + a.q[2] * a.q[2] + a.q[3] * a.q[3]);
    if (!(n > ADCS_NORM_EPS_F)) {
        return ADCS_E_ZERO;
    }
    float k = 1.0f / n;
    Quatf r = {{a.q[0] * k, a.q[1] * k, a.q[2] * k, a.q[3] * k}};
    *out = r;
    return ADCS_OK;
}

Quatf q_from_axis_angle(Vec3f axis_unit, float angle)
{
    float s = sinf(0.5f * angle);
    Quatf r = {{cosf(0.5f * angle), axis_unit.v[0] * s, axis_unit.v[1] * s, axis_unit.v[2] * s}};
    return r;
}

float q_angle(Quatf q)
{
    float vn = adcs_sqrtf(q.q[1] * q.q[1] + q.q[2] * q.q[2] + q.q[3] * q.q[3]);
    /* atan2 is accurate at small angles where acos(w) is not. */
    return 2.0f * atan2f(vn, adcs_fabsf(q.q[0]));
}

Mat3f q_to_dcm(Quatf q)
{
    float w = q.q[0], x = q.q[1], y = q.q[2], z = q.q[3];
    Mat3f r = {{{w * w + x * x - y * y - z * z, 2.0f * (x * y + w * z), 2.0f * (x * z - w * y)},
                {2.0f * (x * y - w * z), w * w - x * x + y * y - z * z, 2.0f * (y * z + w * x)},
                {2.0f * (x * z + w * y), 2.0f * (y * z - w * x), w * w - x * x - y * y + z * z}}};
    return r;
}

AdcsStatus q_from_dcm(Mat3f d, Quatf *out)
{
    *out = q_identity();
    if (!m3_is_finite(d)) {
        return ADCS_E_NONFINITE;
    }
    /* Shepperd: pick the largest of 4w^2, 4x^2, 4y^2, 4z^2 to avoid cancellation. */
    float tr = d.m[0][0] + d.m[1][1] + d.m[2][2];
    float c[4] = {tr, d.m[0][0], d.m[1][1], d.m[2][2]};
    int k = 0;
    for (int i = 1; i < 4; i++) {
        if (c[i] > c[k]) {
            k = i;
        }
    }
    Quatf r;
    if (k == 0) {
        float s = 2.0f * adcs_sqrtf(1.0f + tr);
        r.q[0] = 0.25f * s;
        r.q[1] = (d.m[1][2] - d.m[2][1]) / s;
        r.q[2] = (d.m[2][0] - d.m[0][2]) / s;
        r.q[3] = (d.m[0][1] - d.m[1][0]) / s;
    } else if (k == 1) {
        float s = 2.0f * adcs_sqrtf(1.0f + d.m[0][0] - d.m[1][1] - d.m[2][2]);
        r.q[0] = (d.m[1][2] - d.m[2][1]) / s;
        r.q[1] = 0.25f * s;
        r.q[2] = (d.m[0][1] + d.m[1][0]) / s;
        r.q[3] = (d.m[2][0] + d.m[0][2]) / s;
    } else if (k == 2) {
        float s = 2.0f * adcs_sqrtf(1.0f - d.m[0][0] + d.m[1][1] - d.m[2][2]);
        r.q[0] = (d.m[2][0] - d.m[0][2]) / s;
        r.q[1] = (d.m[0][1] + d.m[1][0]) / s;
        r.q[2] = 0.25f * s;
        r.q[3] = (d.m[1][2] + d.m[2][1]) / s;
    } else {
        float s = 2.0f * adcs_sqrtf(1.0f - d.m[0][0] - d.m[1][1] + d.m[2][2]);
        r.q[0] = (d.m[0][1] - d.m[1][0]) / s;
        r.q[1] = (d.m[2][0] + d.m[0][2]) / s;
        r.q[2] = (d.m[1][2] + d.m[2][1]) / s;
        r.q[3] = 0.25f * s;
    }
    if (r.q[0] < 0.0f) { /* q and -q are the same attitude; keep w >= 0 */
        for (int i = 0; i < 4; i++) {
            r.q[i] = -r.q[i];
        }
    }
    return q_normalize(r, out);
}

Quatf q_derivative(Quatf q, Vec3f omega)
{
    Quatf w = {{0.0f, omega.v[0], omega.v[1], omega.v[2]}};
    Quatf d = q_mul(q, w);
    for (int i = 0; i < 4; i++) {
        d.q[i] *= 0.5f;
    }
    return d;
}

Mat3f euler_yzx_to_dcm(EulerYzxf e)
{
    float ca = cosf(e.alpha), sa = sinf(e.alpha);
    float cb = cosf(e.beta), sb = sinf(e.beta);
    float cg = cosf(e.gamma), sg = sinf(e.gamma);
    Mat3f r = {{{cb * ca, sb, -cb * sa},
                {-cg * sb * ca + sg * sa, cg * cb, cg * sb * sa + sg * ca},
                {sg * sb * ca + cg * sa, -sg * cb, -sg * sb * sa + cg * ca}}};
    return r;
}

AdcsStatus dcm_to_euler_yzx(Mat3f d, EulerYzxf *out)
{
    out->alpha = out->beta = out->gamma = 0.0f;
    if (!m3_is_finite(d)) {
        return ADCS_E_NONFINITE;
    }
    out->beta = asinf(adcs_clampf(d.m[0][1], -1.0f, 1.0f));
    out->alpha = atan2f(-d.m[0][2], d.m[0][0]);
    out->gamma = atan2f(-d.m[2][1], d.m[1][1]);
    /* Near cos(beta) = 0 alpha and gamma are not separable. */
    return (adcs_fabsf(d.m[0][1]) > 0.99999f) ? ADCS_E_SINGULAR : ADCS_OK;
}

AdcsStatus euler_yzx_rates(EulerYzxf e, Vec3f w, EulerYzxf *rates)
{
    rates->alpha = rates->beta = rates->gamma = 0.0f;
    float cb = cosf(e.beta);
    if (!(adcs_fabsf(cb) > 1.0e-5f)) {
        return ADCS_E_SINGULAR;
    }
    float cg = cosf(e.gamma), sg = sinf(e.gamma);
    float a = w.v[1] * cg - w.v[2] * sg;
    rates->alpha = a / cb;
    rates->beta = w.v[1] * sg + w.v[2] * cg;
    rates->gamma = w.v[0] - tanf(e.beta) * a;
    return ADCS_OK;
}
