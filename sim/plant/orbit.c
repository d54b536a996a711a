/* Two-body Keplerian orbit in closed form with optional J2 secular drift, Earth rotation
 * angle, and the papers' orbital frame O (x transverse/velocity, y radial, z = x cross y). */
#include "plant/orbit.h"

#include <math.h>

#include "plant/orbit_cowell.h"
#include <string.h>

#define ORBIT_TWO_PI 6.283185307179586476925287
#define ORBIT_KEPLER_MAX_ITER 30
#define ORBIT_KEPLER_TOL 1e-15 /* [rad] Newton step below which E is converged */
#define ORBIT_J2000_JD 2451545.0
/* d(ERA)/dt: 2 pi x 1.00273781191135448 rev per UT1 day. */
#define ORBIT_ERA_RATE_RAD_S (ORBIT_TWO_PI * 1.00273781191135448 / 86400.0)

double orbit_mean_motion(double a_m)
{
    return sqrt(EARTH_MU_M3_S2 / (a_m * a_m * a_m));
}

static bool finite_d(double x)
{
    return !isnan(x) && !isinf(x);
}

int orbit_elements_check(const OrbitElements *el)
{
    if (el == NULL) {
        return -1;
    }
    if (!finite_d(el->a_m) || !finite_d(el->e) || !finite_d(el->i_rad) ||
        !finite_d(el->raan_rad) || !finite_d(el->argp_rad) || !finite_d(el->m0_rad) ||
        !finite_d(el->epoch_jd)) {
        return -1;
    }
    if (el->e < 0.0 || el->e >= 1.0) {
        return -1;
    }
    if (el->model != ORBIT_MODEL_KEPLER && el->model != ORBIT_MODEL_MEAN_J2 &&
        el->model != ORBIT_MODEL_COWELL) {
        return -1;
    }
    if (el->model == ORBIT_MODEL_COWELL) {
        const OrbitCowellParams *c = &el->cowell;
        if (c->zonal_degree < 2 || c->zonal_degree > ORBIT_ZONAL_MAX ||
            !(c->step_s >= ORBIT_COWELL_STEP_MIN_S && c->step_s <= ORBIT_COWELL_STEP_MAX_S)) {
            return -1;
        }
        if (c->drag && !(c->drag_cd > 0.0 && c->drag_cd < 10.0 && c->drag_area_m2 > 0.0 &&
                         c->drag_area_m2 < 1e4 && c->mass_kg > 0.0 && c->mass_kg < 1e6)) {
            return -1;
        }
    }
    /* The perigee, not only a, must clear the Earth. */
    if (el->a_m <= EARTH_R_MEAN_M || el->a_m * (1.0 - el->e) <= EARTH_R_MEAN_M) {
        return -1;
    }
    if (el->i_rad < 0.0 || el->i_rad > 0.5 * ORBIT_TWO_PI) {
        return -1;
    }
    /* Julian dates before year 0 or after 3000 are surely a unit mistake. */
    if (el->epoch_jd < 1721057.5 || el->epoch_jd > 2816787.5) {
        return -1;
    }
    return 0;
}

void orbit_elements_default(OrbitElements *el)
{
    memset(el, 0, sizeof *el);
    el->a_m = EARTH_R_MEAN_M + ORBIT_DEFAULT_ALT_M;
    el->e = 0.0;
    el->i_rad = 0.25 * ORBIT_TWO_PI;
    el->model = ORBIT_MODEL_KEPLER;
    orbit_cowell_params_default(&el->cowell);
    el->epoch_jd = ORBIT_DEFAULT_EPOCH_JD;
}

void orbit_cowell_params_default(OrbitCowellParams *c)
{
    c->zonal_degree = ORBIT_ZONAL_MAX;
    c->drag = true;
    c->third_body = false;
    c->drag_cd = 2.2;
    c->drag_area_m2 = 1.0;
    c->mass_kg = 100.0;
    c->step_s = ORBIT_COWELL_STEP_DEFAULT_S;
}

void orbit_secular_rates(const OrbitElements *el, double *raan_dot, double *argp_dot,
                         double *m_dot)
{
    double n = orbit_mean_motion(el->a_m);
    double rd = 0.0, wd = 0.0, md = n;
    if (el->model == ORBIT_MODEL_MEAN_J2) {
        /* First-order secular J2 rates (Vallado 4th ed., eq. 9-41, with mean elements). */
        double p = el->a_m * (1.0 - el->e * el->e);
        double k = 1.5 * n * EARTH_J2 * (EARTH_R_EQ_M / p) * (EARTH_R_EQ_M / p);
        double ci = cos(el->i_rad), si2 = 1.0 - ci * ci;
        rd = -k * ci;
        wd = k * (2.0 - 2.5 * si2);
        md = n + 0.5 * k * sqrt(1.0 - el->e * el->e) * (3.0 * ci * ci - 1.0);
    }
    if (raan_dot) {
        *raan_dot = rd;
    }
    if (argp_dot) {
        *argp_dot = wd;
    }
    if (m_dot) {
        *m_dot = md;
    }
}

double orbit_solve_kepler(double m_rad, double e)
{
    double m = fmod(m_rad, ORBIT_TWO_PI);
    if (m < 0.0) {
        m += ORBIT_TWO_PI;
    }
    /* Start at pi for high e (Newton from M can overshoot near perigee). */
    double ecc = e > 0.8 ? 0.5 * ORBIT_TWO_PI : m + e * sin(m);
    for (int k = 0; k < ORBIT_KEPLER_MAX_ITER; k++) {
        double f = ecc - e * sin(ecc) - m;
        double d = f / (1.0 - e * cos(ecc));
        ecc -= d;
        if (fabs(d) < ORBIT_KEPLER_TOL) {
            break;
        }
    }
    return ecc;
}

void orbit_fill_nan(OrbitSample *out, double t_s)
{
    double nan = NAN;
    out->t_s = t_s;
    out->u_rad = nan;
    for (int i = 0; i < 3; i++) {
        out->r_N[i] = out->v_N[i] = out->r_E[i] = nan;
        out->omega_ON_O[i] = out->domega_ON_O[i] = nan;
        for (int j = 0; j < 3; j++) {
            out->dcm_ON[i][j] = out->dcm_EN[i][j] = nan;
        }
    }
}

int orbit_prepare(const OrbitElements *el, OrbitPropagator *p)
{
    memset(p, 0, sizeof *p);
    if (orbit_elements_check(el) != 0) {
        return -1;
    }
    p->el = *el;
    orbit_secular_rates(el, &p->raan_dot, &p->argp_dot, &p->m_dot);
    p->ci = cos(el->i_rad);
    p->si = sin(el->i_rad);
    p->co0 = cos(el->raan_rad);
    p->so0 = sin(el->raan_rad);
    p->sq = sqrt(1.0 - el->e * el->e);
    p->era0_rad = earth_rotation_angle(el->epoch_jd);
    p->valid = 1;
    if (el->model == ORBIT_MODEL_COWELL) {
        orbit_cowell_prepare(p);
    }
    return 0;
}

void orbit_fill_earth(const OrbitPropagator *p, OrbitSample *out)
{
    /* ERA advanced from its epoch value in seconds (keeps the sub-ms digits a JD loses). */
    double era = fmod(p->era0_rad + ORBIT_ERA_RATE_RAD_S * out->t_s, ORBIT_TWO_PI);
    if (era < 0.0) {
        era += ORBIT_TWO_PI;
    }
    earth_dcm_EN(era, out->dcm_EN);
    for (int k = 0; k < 3; k++) {
        out->r_E[k] = out->dcm_EN[k][0] * out->r_N[0] + out->dcm_EN[k][1] * out->r_N[1] +
                      out->dcm_EN[k][2] * out->r_N[2];
    }
}

void orbit_propagate(OrbitPropagator *p, double t_s, OrbitSample *out)
{
    if (!p->valid || !finite_d(t_s)) {
        orbit_fill_nan(out, t_s);
        return;
    }
    if (p->el.model == ORBIT_MODEL_COWELL) {
        orbit_cowell_propagate(p, t_s, out);
        return;
    }
    const OrbitElements *el = &p->el;
    double raan_dot = p->raan_dot, argp_dot = p->argp_dot, m_dot = p->m_dot;
    double e = el->e, sq = p->sq;
    double argp = el->argp_rad + argp_dot * t_s;
    double m_an = el->m0_rad + m_dot * t_s;
    double r, cnu, snu, u, cu, su, ce, se;
    if (e == 0.0) {
        /* Circular: E = nu = M; one sin/cos pair. */
        u = argp + m_an;
        cu = cos(u);
        su = sin(u);
        r = el->a_m;
        ce = 1.0;
        se = 0.0;
        cnu = 1.0;
        snu = 0.0;
    } else {
        double ecc = orbit_solve_kepler(m_an, e);
        ce = cos(ecc);
        se = sin(ecc);
        r = el->a_m * (1.0 - e * ce);
        /* True anomaly from E without atan2 ambiguity: cos/sin directly. */
        cnu = (ce - e) / (1.0 - e * ce);
        snu = sq * se / (1.0 - e * ce);
        u = argp + atan2(snu, cnu);
        cu = cos(u);
        su = sin(u);
    }
    double co = p->co0, so = p->so0;
    if (raan_dot != 0.0) {
        double raan = el->raan_rad + raan_dot * t_s;
        co = cos(raan);
        so = sin(raan);
    }
    double ci = p->ci, si = p->si;

    /* Unit radial r^, transverse t^ = h^ x r^, orbit normal h^ in N. */
    double rh[3] = {co * cu - so * su * ci, so * cu + co * su * ci, su * si};
    double th[3] = {-co * su - so * cu * ci, -so * su + co * cu * ci, cu * si};
    double hh[3] = {so * si, -co * si, ci};

    /* Rates: E-dot from M-dot; nu-dot = dnu/dM * M-dot. */
    double edot = m_dot / (1.0 - e * ce);
    double rdot = el->a_m * e * se * edot;
    double one_ecnu = 1.0 + e * cnu;
    double sq3 = sq * sq * sq;
    double nudot = m_dot * one_ecnu * one_ecnu / sq3;
    double udot = argp_dot + nudot;
    double nuddot = m_dot * 2.0 * one_ecnu * (-e * snu) * nudot / sq3;

    out->t_s = t_s;
    out->u_rad = fmod(u, ORBIT_TWO_PI);
    if (out->u_rad < 0.0) {
        out->u_rad += ORBIT_TWO_PI;
    }
    /* Velocity = exact time derivative of the modelled position (includes RAAN drift):
     * d r^/dt = u-dot t^ + raan-dot (z x r^). */
    double zxr[3] = {-rh[1], rh[0], 0.0};
    for (int k = 0; k < 3; k++) {
        out->r_N[k] = r * rh[k];
        out->v_N[k] = rdot * rh[k] + r * (udot * th[k] + raan_dot * zxr[k]);
        out->dcm_ON[0][k] = th[k];  /* x_O: transverse */
        out->dcm_ON[1][k] = rh[k];  /* y_O: radial up */
        out->dcm_ON[2][k] = -hh[k]; /* z_O = x_O x y_O = -h^ */
    }
    /* omega_ON = raan-dot z_N + u-dot h^; z_N in O = (cos u sin i, sin u sin i, -cos i). */
    out->omega_ON_O[0] = raan_dot * cu * si;
    out->omega_ON_O[1] = raan_dot * su * si;
    out->omega_ON_O[2] = -raan_dot * ci - udot;
    out->domega_ON_O[0] = -raan_dot * udot * su * si;
    out->domega_ON_O[1] = raan_dot * udot * cu * si;
    out->domega_ON_O[2] = -nuddot;
    orbit_fill_earth(p, out);
}

void orbit_eval(const OrbitElements *el, double t_s, OrbitSample *out)
{
    OrbitPropagator p;
    if (orbit_prepare(el, &p) != 0) {
        orbit_fill_nan(out, t_s);
        return;
    }
    orbit_propagate(&p, t_s, out);
}

double earth_rotation_angle(double jd_ut1)
{
    /* IERS Conventions 2003 (eq. 5.15), split so that the large integer day count does not
     * eat the fraction: ERA = 2 pi (frac(Tu) + 0.7790572732640 + 0.00273781191135448 Tu). */
    double tu = jd_ut1 - ORBIT_J2000_JD;
    double f = fmod(tu, 1.0);
    double era = ORBIT_TWO_PI * (f + 0.7790572732640 + 0.00273781191135448 * tu);
    era = fmod(era, ORBIT_TWO_PI);
    if (era < 0.0) {
        era += ORBIT_TWO_PI;
    }
    return era;
}

void earth_dcm_EN(double era_rad, double dcm_EN[3][3])
{
    double c = cos(era_rad), s = sin(era_rad);
    dcm_EN[0][0] = c;
    dcm_EN[0][1] = s;
    dcm_EN[0][2] = 0.0;
    dcm_EN[1][0] = -s;
    dcm_EN[1][1] = c;
    dcm_EN[1][2] = 0.0;
    dcm_EN[2][0] = 0.0;
    dcm_EN[2][1] = 0.0;
    dcm_EN[2][2] = 1.0;
}

double jd_from_calendar(int year, int month, int day, double hour_utc)
{
    /* Meeus, Astronomical Algorithms, ch. 7 (Gregorian calendar). */
    int y = year, mo = month;
    if (mo <= 2) {
        y -= 1;
        mo += 12;
    }
    int a = y / 100;
    int b = 2 - a + a / 4;
    return floor(365.25 * (y + 4716)) + floor(30.6001 * (mo + 1)) + day + b - 1524.5 +
           hour_utc / 24.0;
}

static int is_leap(int y)
{
    return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}

double jd_to_decimal_year(double jd)
{
    /* Calendar year from JD (Meeus ch. 7), then year + elapsed days / days in that year:
     * the convention IGRF tables and ppigrf use. */
    if (!finite_d(jd) || jd < 0.0 || jd > 1e8) {
        return NAN;
    }
    double z = floor(jd + 0.5);
    double alpha = floor((z - 1867216.25) / 36524.25);
    double a = z + 1.0 + alpha - floor(alpha / 4.0);
    double b = a + 1524.0;
    double c = floor((b - 122.1) / 365.25);
    double d = floor(365.25 * c);
    double e = floor((b - d) / 30.6001);
    int month = (int)(e < 14.0 ? e - 1.0 : e - 13.0);
    int year = (int)(month > 2 ? c - 4716.0 : c - 4715.0);
    double jd0 = jd_from_calendar(year, 1, 1, 0.0);
    double days = is_leap(year) ? 366.0 : 365.0;
    return year + (jd - jd0) / days;
}
