/* Low-precision sun ephemeris and cylindrical shadow (see est_sun.h). */
#include "core/estimation/est_sun.h"

#include <math.h>

#include "core/estimation/est_ff.h"
#include "core/estimation/est_orbit.h"

#define DEG_F (ADCS_PI_F / 180.0f)
/* low parts of the float-rounded mean-motion constants [deg/day] */
#define L_RATE_LO 1.9647979e-08f
#define G_RATE_LO 7.3173521e-09f

/* x mod 360 in [0, 360). */
static float wrap360(float x)
{
    return x - 360.0f * __builtin_floorf(x * (1.0f / 360.0f));
}

/* (rate_hi + rate_lo) * days mod 360, with the product kept exact in float-float: the
 * plain float product of ~1e4 deg would lose ~0.01 deg. */
static float mean_rate_deg(float rate_hi, float rate_lo, int64_t days)
{
    float d = (float)(int32_t)days; /* exact below 2^24 days */
    EstFF p = est_ff_two_prod(rate_hi, d);
    float turns = __builtin_floorf(p.hi * (1.0f / 360.0f));
    float red = p.hi - 360.0f * turns; /* exact: 360 * turns is close to p.hi */
    return wrap360(red + p.lo + rate_lo * d);
}

Vec3f est_sun_dir_equinox_of_date(int64_t t_j2000_us)
{
    /* Days since J2000 split into whole days (exact in int64) and a fraction so that the
     * ~1 deg/day rates are reduced before the float sum loses resolution. */
    int64_t d_int = t_j2000_us / EST_US_PER_DAY;
    float d_frac = est_i64_to_f(t_j2000_us - d_int * EST_US_PER_DAY) * (1.0f / 8.64e10f);
    float d = (float)(int32_t)d_int + d_frac;
    float l_deg = wrap360(280.460f + mean_rate_deg(0.9856474f, L_RATE_LO, d_int) +
                          0.9856474f * d_frac);
    float g_deg = wrap360(357.528f + mean_rate_deg(0.9856003f, G_RATE_LO, d_int) +
                          0.9856003f * d_frac);
    float g = g_deg * DEG_F;
    float lam = (l_deg + 1.915f * sinf(g) + 0.020f * sinf(2.0f * g)) * DEG_F;
    float eps = (23.439f - 4.0e-7f * d) * DEG_F;
    float cl = cosf(lam), sl = sinf(lam);
    return v3_make(cl, cosf(eps) * sl, sinf(eps) * sl);
}

float est_sun_gmst_minus_era(int64_t t_j2000_us)
{
    /* IERS Conventions 2003 eq. 5.32 to T^2 (T^3, T^4: < 4e-5" before 2100), T in Julian
     * centuries; float's relative 6e-8 of the ~1200" (2026) is 7e-5". */
    float t = est_i64_to_f(t_j2000_us) * (1.0f / (36525.0f * 8.64e10f));
    return (0.014506f + t * (4612.156534f + t * 1.3915817f)) * (DEG_F / 3600.0f);
}

Vec3f est_sun_dir_N(int64_t t_j2000_us)
{
    Vec3f e = est_sun_dir_equinox_of_date(t_j2000_us);
    /* N's x axis (the CIO, where est_earth_rotation_angle() starts) lies GMST - ERA east of
     * the equinox: right ascensions shift by -(GMST - ERA).  d <= 0.0078 rad before 2035
     * (0.022 in 2100): sin and cos by their series to d^3 and d^2 (error d^4/24 < 1e-8). */
    float d = est_sun_gmst_minus_era(t_j2000_us);
    float d2 = d * d;
    float c = 1.0f - 0.5f * d2, sn = d * (1.0f - d2 * (1.0f / 6.0f));
    return v3_make(c * e.v[0] + sn * e.v[1], c * e.v[1] - sn * e.v[0], e.v[2]);
}

bool est_sun_eclipse(Vec3f r_N_m, Vec3f s_N_unit)
{
    float along = v3_dot(r_N_m, s_N_unit);
    if (along >= 0.0f) {
        return false; /* sunlit hemisphere */
    }
    Vec3f perp = v3_sub(r_N_m, v3_scale(s_N_unit, along));
    return v3_dot(perp, perp) < EST_R_E_M * EST_R_E_M;
}
