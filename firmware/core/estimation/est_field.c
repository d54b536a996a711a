/* On-board IGRF (n <= 4) / tilted dipole in float (see est_field.h). */
#include "core/estimation/est_field.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* IGRF-14 (IAGA V-MOD, 2024), Schmidt semi-normalized [nT], main field 2025.0 and the
 * predictive secular variation 2025-2030 [nT/yr], from IGRF14.shc of the ppigrf package
 * (columns 2025.0 and 2030.0, SV = difference / 5).  Index [n][m]. */
static const float IGRF14_G[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {
    {0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {-29350.00f, -1410.30f, 0.00f, 0.00f, 0.00f},
    {-2556.20f, 2950.90f, 1648.70f, 0.00f, 0.00f},
    {1360.90f, -2404.20f, 1243.80f, 453.40f, 0.00f},
    {894.70f, 799.60f, 55.80f, -281.10f, 12.00f},
};
static const float IGRF14_H[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {
    {0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, 4545.50f, 0.00f, 0.00f, 0.00f},
    {0.00f, -3133.60f, -814.20f, 0.00f, 0.00f},
    {0.00f, -56.90f, 237.60f, -549.60f, 0.00f},
    {0.00f, 278.60f, -134.00f, 212.00f, -375.40f},
};
static const float IGRF14_GDOT[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {
    {0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {12.60f, 10.00f, 0.00f, 0.00f, 0.00f},
    {-11.20f, -5.30f, -8.30f, 0.00f, 0.00f},
    {-1.50f, -4.40f, 0.40f, -15.60f, 0.00f},
    {-1.70f, -2.30f, -5.80f, 5.40f, -6.80f},
};
static const float IGRF14_HDOT[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {
    {0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, -21.50f, 0.00f, 0.00f, 0.00f},
    {0.00f, -27.30f, -11.10f, 0.00f, 0.00f},
    {0.00f, 3.80f, -0.20f, -3.90f, 0.00f},
    {0.00f, -1.30f, 4.10f, 1.60f, -4.10f},
};

/* sqrt factors of the Schmidt recursion, tabulated once at code-writing time would be
 * slightly faster; at n <= 4 sqrtf on the M4F FPU (14 cycles) is cheap enough. */

void est_field_params_default(EstFieldParams *p)
{
    if (p == NULL) {
        return;
    }
    p->nmax = EST_FIELD_NMAX;
    p->epoch_year = 2025.0f;
    memcpy(p->g, IGRF14_G, sizeof p->g);
    memcpy(p->h, IGRF14_H, sizeof p->h);
    memcpy(p->gdot, IGRF14_GDOT, sizeof p->gdot);
    memcpy(p->hdot, IGRF14_HDOT, sizeof p->hdot);
}

AdcsStatus est_field_params_check(const EstFieldParams *p)
{
    if (p == NULL || p->nmax < 1u || p->nmax > EST_FIELD_NMAX) {
        return ADCS_E_PARAM;
    }
    if (!adcs_isfinitef(p->epoch_year) || p->epoch_year < 1900.0f || p->epoch_year > 2100.0f) {
        return ADCS_E_RANGE;
    }
    for (int n = 0; n <= EST_FIELD_NMAX; n++) {
        for (int m = 0; m <= EST_FIELD_NMAX; m++) {
            if (!adcs_isfinitef(p->g[n][m]) || !adcs_isfinitef(p->h[n][m]) ||
                !adcs_isfinitef(p->gdot[n][m]) || !adcs_isfinitef(p->hdot[n][m])) {
                return ADCS_E_NONFINITE;
            }
            if (adcs_fabsf(p->g[n][m]) > 1.0e5f || adcs_fabsf(p->h[n][m]) > 1.0e5f ||
                adcs_fabsf(p->gdot[n][m]) > 1.0e3f || adcs_fabsf(p->hdot[n][m]) > 1.0e3f) {
                return ADCS_E_RANGE;
            }
        }
    }
    /* The dipole term must be there, or the field has no reliable direction. */
    if (adcs_fabsf(p->g[1][0]) < 1.0e3f) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

/* Synthesis from cos/sin of colatitude and longitude (no trig): (Br, Btheta, Bphi) [nT]. */
static Vec3f synth_rtp(const EstFieldParams *p, float year, float r_km, float ct, float st,
                       float cp, float sp)
{
    const int nmax = p->nmax;
    float dy = year - p->epoch_year;
    float P[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {{0.0f}};
    float dP[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {{0.0f}};
    float cm[EST_FIELD_NMAX + 1], sm[EST_FIELD_NMAX + 1];
    cm[0] = 1.0f;
    sm[0] = 0.0f;
    for (int m = 1; m <= nmax; m++) {
        cm[m] = cm[m - 1] * cp - sm[m - 1] * sp;
        sm[m] = sm[m - 1] * cp + cm[m - 1] * sp;
    }
    /* Schmidt semi-normalized P_n^m(cos theta) and d/dtheta, standard recursions. */
    P[0][0] = 1.0f;
    for (int n = 1; n <= nmax; n++) {
        float fn = (float)n;
        float kd = (n == 1) ? 1.0f : sqrtf((2.0f * fn - 1.0f) / (2.0f * fn));
        P[n][n] = kd * st * P[n - 1][n - 1];
        dP[n][n] = kd * (st * dP[n - 1][n - 1] + ct * P[n - 1][n - 1]);
        for (int m = 0; m < n; m++) {
            float fm = (float)m;
            float inv = 1.0f / sqrtf(fn * fn - fm * fm);
            float k2 = (n >= 2) ? sqrtf((fn - 1.0f) * (fn - 1.0f) - fm * fm) : 0.0f;
            float p2 = (n >= 2) ? P[n - 2][m] : 0.0f;
            float d2 = (n >= 2) ? dP[n - 2][m] : 0.0f;
            P[n][m] = ((2.0f * fn - 1.0f) * ct * P[n - 1][m] - k2 * p2) * inv;
            dP[n][m] = ((2.0f * fn - 1.0f) * (ct * dP[n - 1][m] - st * P[n - 1][m]) - k2 * d2) *
                       inv;
        }
    }
    float ar = EST_FIELD_REF_KM / r_km;
    float arn = ar * ar; /* (a/r)^(n+2) starting at n = 1 */
    float br = 0.0f, bt = 0.0f, bp = 0.0f;
    for (int n = 1; n <= nmax; n++) {
        arn *= ar;
        float sr = 0.0f, stt = 0.0f, sp_ = 0.0f;
        for (int m = 0; m <= n; m++) {
            float g = p->g[n][m] + p->gdot[n][m] * dy;
            float h = p->h[n][m] + p->hdot[n][m] * dy;
            float c = g * cm[m] + h * sm[m];
            sr += c * P[n][m];
            stt += c * dP[n][m];
            sp_ += (float)m * (-g * sm[m] + h * cm[m]) * P[n][m];
        }
        br += (float)(n + 1) * arn * sr;
        bt -= arn * stt;
        bp -= arn * sp_;
    }
    /* P_n^m / sin(theta) is finite at the poles for m >= 1; the guard only avoids 0/0. */
    float st_g = (st < 1.0e-6f) ? 1.0e-6f : st;
    return v3_make(br, bt, bp / st_g);
}

AdcsStatus est_field_eval_rtp(const EstFieldParams *p, float year, float r_km, float colat_rad,
                              float lon_rad, Vec3f *b_rtp_nT)
{
    if (b_rtp_nT == NULL) {
        return ADCS_E_PARAM;
    }
    *b_rtp_nT = v3_zero();
    if (p == NULL || p->nmax < 1u || p->nmax > EST_FIELD_NMAX) {
        return ADCS_E_PARAM;
    }
    if (!adcs_isfinitef(year) || !adcs_isfinitef(r_km) || !adcs_isfinitef(colat_rad) ||
        !adcs_isfinitef(lon_rad)) {
        return ADCS_E_NONFINITE;
    }
    if (r_km < 1000.0f) {
        return ADCS_E_RANGE;
    }
    *b_rtp_nT = synth_rtp(p, year, r_km, cosf(colat_rad), sinf(colat_rad), cosf(lon_rad),
                          sinf(lon_rad));
    return ADCS_OK;
}

AdcsStatus est_field_eval_E(const EstFieldParams *p, float year, Vec3f r_E_m, Vec3f *b_E_T)
{
    if (b_E_T == NULL) {
        return ADCS_E_PARAM;
    }
    *b_E_T = v3_zero();
    if (p == NULL || p->nmax < 1u || p->nmax > EST_FIELD_NMAX) {
        return ADCS_E_PARAM;
    }
    if (!v3_is_finite(r_E_m) || !adcs_isfinitef(year)) {
        return ADCS_E_NONFINITE;
    }
    float x = r_E_m.v[0], y = r_E_m.v[1], z = r_E_m.v[2];
    float rho = sqrtf(x * x + y * y);
    float r = sqrtf(rho * rho + z * z);
    if (r < 1.0e6f) {
        return ADCS_E_RANGE;
    }
    float ct = z / r, st = rho / r;
    float cp = 1.0f, sp = 0.0f;
    if (rho > 1.0e-3f) {
        cp = x / rho;
        sp = y / rho;
    }
    Vec3f b = synth_rtp(p, year, r * 1.0e-3f, ct, st, cp, sp);
    Vec3f rh = v3_make(st * cp, st * sp, ct);
    Vec3f th = v3_make(ct * cp, ct * sp, -st);
    Vec3f ph = v3_make(-sp, cp, 0.0f);
    Vec3f bE = v3_add(v3_add(v3_scale(rh, b.v[0]), v3_scale(th, b.v[1])), v3_scale(ph, b.v[2]));
    *b_E_T = v3_scale(bE, 1.0e-9f);
    return ADCS_OK;
}
