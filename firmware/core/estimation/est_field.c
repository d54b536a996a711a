/* On-board IGRF (n <= 8) / tilted dipole in float (see est_field.h). */
#include "core/estimation/est_field.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* IGRF-14 (IAGA V-MOD, 2024), Schmidt semi-normalized [nT], main field 2025.0 and the
 * predictive secular variation 2025-2030 [nT/yr], from IGRF14.shc of the ppigrf package
 * (columns 2025.0 and 2030.0, SV = difference / 5).  Index [n][m]. */
static const float IGRF14_G[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {
    {0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {-29350.00f, -1410.30f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {-2556.20f, 2950.90f, 1648.70f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {1360.90f, -2404.20f, 1243.80f, 453.40f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {894.70f, 799.60f, 55.80f, -281.10f, 12.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {-232.90f, 369.00f, 187.20f, -138.70f, -141.90f, 20.90f, 0.00f, 0.00f, 0.00f},
    {64.30f, 63.80f, 76.70f, -115.70f, -40.90f, 14.90f, -60.80f, 0.00f, 0.00f},
    {79.60f, -76.90f, -8.80f, 59.30f, 15.80f, 2.50f, -11.20f, 14.30f, 0.00f},
    {23.10f, 10.90f, -17.50f, 2.00f, -21.80f, 16.90f, 14.90f, -16.80f, 1.00f},
};
static const float IGRF14_H[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {
    {0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, 4545.50f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, -3133.60f, -814.20f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, -56.90f, 237.60f, -549.60f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, 278.60f, -134.00f, 212.00f, -375.40f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, 45.30f, 220.00f, -122.90f, 42.90f, 106.20f, 0.00f, 0.00f, 0.00f},
    {0.00f, -18.40f, 16.80f, 48.90f, -59.80f, 10.90f, 72.80f, 0.00f, 0.00f},
    {0.00f, -48.90f, -14.40f, -1.00f, 23.50f, -7.40f, -25.10f, -2.20f, 0.00f},
    {0.00f, 7.20f, -12.60f, 11.50f, -9.70f, 12.70f, 0.70f, -5.20f, 3.90f},
};
static const float IGRF14_GDOT[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {
    {0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {12.60f, 10.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {-11.20f, -5.30f, -8.30f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {-1.50f, -4.40f, 0.40f, -15.60f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {-1.70f, -2.30f, -5.80f, 5.40f, -6.80f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.60f, 1.30f, 0.00f, 0.70f, 2.30f, 1.00f, 0.00f, 0.00f, 0.00f},
    {-0.20f, -0.30f, 0.80f, 1.20f, -0.80f, 0.40f, 0.90f, 0.00f, 0.00f},
    {-0.10f, -0.10f, -0.10f, 0.50f, -0.10f, -0.80f, -0.80f, 0.90f, 0.00f},
    {-0.10f, 0.20f, 0.00f, 0.40f, -0.10f, 0.30f, 0.10f, 0.00f, 0.30f},
};
static const float IGRF14_HDOT[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {
    {0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, -21.50f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, -27.30f, -11.10f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, 3.80f, -0.20f, -3.90f, 0.00f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, -1.30f, 4.10f, 1.60f, -4.10f, 0.00f, 0.00f, 0.00f, 0.00f},
    {0.00f, -0.50f, 2.10f, 0.50f, 1.70f, 1.90f, 0.00f, 0.00f, 0.00f},
    {0.00f, 0.30f, -1.60f, -0.40f, 0.80f, 0.70f, 0.90f, 0.00f, 0.00f},
    {0.00f, 0.60f, 0.50f, -0.70f, 0.00f, -0.90f, 0.50f, -0.30f, 0.00f},
    {0.00f, -0.30f, 0.40f, -0.30f, 0.40f, -0.50f, -0.60f, 0.30f, 0.20f},
};
/* Schmidt recursion factors: K_INV[n][m] = 1/sqrt(n^2 - m^2) (m < n),
 * K_PREV[n][m] = sqrt((n-1)^2 - m^2) (m < n - 1), K_DIAG[n] = sqrt((2n-1)/(2n)), n >= 2. */
static const float K_INV[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {0.5f, 0.577350269f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {0.333333333f, 0.353553391f, 0.447213595f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {0.25f, 0.25819889f, 0.288675135f, 0.377964473f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {0.2f, 0.204124145f, 0.21821789f, 0.25f, 0.333333333f, 0.0f, 0.0f, 0.0f, 0.0f},
    {0.166666667f, 0.169030851f, 0.176776695f, 0.19245009f, 0.223606798f, 0.301511345f, 0.0f, 0.0f, 0.0f},
    {0.142857143f, 0.144337567f, 0.149071198f, 0.158113883f, 0.174077656f, 0.204124145f, 0.277350098f, 0.0f, 0.0f},
    {0.125f, 0.125988158f, 0.129099445f, 0.134839972f, 0.144337567f, 0.160128154f, 0.188982237f, 0.25819889f, 0.0f},
};
static const float K_PREV[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1] = {
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {2.0f, 1.73205081f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {3.0f, 2.82842712f, 2.23606798f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {4.0f, 3.87298335f, 3.46410162f, 2.64575131f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {5.0f, 4.89897949f, 4.58257569f, 4.0f, 3.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    {6.0f, 5.91607978f, 5.65685425f, 5.19615242f, 4.47213595f, 3.31662479f, 0.0f, 0.0f, 0.0f},
    {7.0f, 6.92820323f, 6.70820393f, 6.32455532f, 5.74456265f, 4.89897949f, 3.60555128f, 0.0f, 0.0f},
};
static const float K_DIAG[EST_FIELD_NMAX + 1] = {1.0f, 1.0f, 0.866025404f, 0.912870929f, 0.935414347f, 0.948683298f, 0.957427108f, 0.963624112f, 0.968245837f};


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
        float kd = K_DIAG[n];
        P[n][n] = kd * st * P[n - 1][n - 1];
        dP[n][n] = kd * (st * dP[n - 1][n - 1] + ct * P[n - 1][n - 1]);
        float k1 = (float)(2 * n - 1);
        for (int m = 0; m < n; m++) {
            float p2 = (n >= 2) ? P[n - 2][m] : 0.0f; /* P[n-2][n-1] = 0 anyway */
            float d2 = (n >= 2) ? dP[n - 2][m] : 0.0f;
            P[n][m] = (k1 * ct * P[n - 1][m] - K_PREV[n][m] * p2) * K_INV[n][m];
            dP[n][m] = (k1 * (ct * dP[n - 1][m] - st * P[n - 1][m]) - K_PREV[n][m] * d2) *
                       K_INV[n][m];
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
    float rho = adcs_sqrtf(x * x + y * y);
    float r = adcs_sqrtf(rho * rho + z * z);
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
