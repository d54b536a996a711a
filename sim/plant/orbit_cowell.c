/* Cowell truth orbit: RK4 on a fixed grid from the epoch, quintic Hermite in between, the
 * orbital frame from the interpolated r, v and the model's acceleration.  See orbit_cowell.h. */
#include "plant/orbit_cowell.h"

#include <math.h>
#include <string.h>

#include "plant/sun.h"
#include "plant/atmosphere.h"
#include "plant/dynamics.h"

#define CW_TWO_PI 6.283185307179586476925287
#define CW_DEG (CW_TWO_PI / 360.0)
#define CW_ARCSEC (CW_DEG / 3600.0)

double orbit_zonal_j(int n)
{
    /* J_n = -sqrt(2n+1) C(n,0) (unnormalised from fully normalised zonal coefficients). */
    switch (n) {
    case 2:
        return EARTH_J2;
    case 3:
        return -sqrt(7.0) * EGM96_C30;
    case 4:
        return -3.0 * EGM96_C40;
    case 5:
        return -sqrt(11.0) * EGM96_C50;
    case 6:
        return -sqrt(13.0) * EGM96_C60;
    default:
        return 0.0;
    }
}

/* Legendre P_n(s) and P_n'(s), n = 0..nmax, by the Bonnet recursions. */
static void legendre(double s, int nmax, double p[], double dp[])
{
    p[0] = 1.0;
    dp[0] = 0.0;
    p[1] = s;
    dp[1] = 1.0;
    for (int n = 2; n <= nmax; n++) {
        p[n] = ((2.0 * n - 1.0) * s * p[n - 1] - (n - 1.0) * p[n - 2]) / n;
        dp[n] = n * p[n - 1] + s * dp[n - 1];
    }
}

double orbit_zonal_potential(const double r_N[3], int nmax)
{
    double r = sqrt(r_N[0] * r_N[0] + r_N[1] * r_N[1] + r_N[2] * r_N[2]);
    double p[ORBIT_ZONAL_MAX + 1], dp[ORBIT_ZONAL_MAX + 1];
    if (nmax > ORBIT_ZONAL_MAX) {
        nmax = ORBIT_ZONAL_MAX;
    }
    legendre(r_N[2] / r, nmax < 1 ? 1 : nmax, p, dp);
    double sum = 1.0, q = EGM96_R_M / r, qn = q;
    for (int n = 2; n <= nmax; n++) {
        qn *= q;
        sum -= orbit_zonal_j(n) * qn * p[n];
    }
    return EGM96_GM_M3_S2 / r * sum;
}

void orbit_zonal_accel(const double r_N[3], int nmax, double a_N[3])
{
    /* U = mu/r (1 - sum J_n (R/r)^n P_n(s)), s = z/r.  Its gradient:
     * a = -mu r^/r^2 + mu/r^2 sum J_n (R/r)^n [((n+1) P_n + s P_n') r^ - P_n' z^]. */
    double r2 = r_N[0] * r_N[0] + r_N[1] * r_N[1] + r_N[2] * r_N[2];
    double r = sqrt(r2), s = r_N[2] / r;
    double p[ORBIT_ZONAL_MAX + 1], dp[ORBIT_ZONAL_MAX + 1];
    if (nmax > ORBIT_ZONAL_MAX) {
        nmax = ORBIT_ZONAL_MAX;
    }
    legendre(s, nmax < 1 ? 1 : nmax, p, dp);
    double radial = -1.0, axial = 0.0, q = EGM96_R_M / r, qn = q;
    for (int n = 2; n <= nmax; n++) {
        qn *= q;
        double jq = orbit_zonal_j(n) * qn;
        radial += jq * ((n + 1.0) * p[n] + s * dp[n]);
        axial -= jq * dp[n];
    }
    double k = EGM96_GM_M3_S2 / r2;
    for (int i = 0; i < 3; i++) {
        a_N[i] = k * radial * r_N[i] / r;
    }
    a_N[2] += k * axial;
}

double orbit_cowell_altitude(const double r_N[3])
{
    double r = sqrt(r_N[0] * r_N[0] + r_N[1] * r_N[1] + r_N[2] * r_N[2]);
    double s = r_N[2] / r;
    return r - EARTH_R_EQ_M * (1.0 - WGS84_FLATTENING * s * s);
}

void orbit_moon_position_N(double jd, double m_N[3])
{
    /* Montenbruck & Gill, Satellite Orbits (2000), eq. 3.47-3.49: mean elements of the Moon
     * and the largest periodic terms, ecliptic and equinox of J2000 (the -1.3972 T removes
     * the precession), then about x by the J2000 obliquity.  ~10'' and ~500 km. */
    double T = (jd - 2451545.0) / 36525.0;
    double L0 = (218.31617 + 481267.88088 * T - 1.3972 * T) * CW_DEG;
    double l = (134.96292 + 477198.86753 * T) * CW_DEG;
    double lp = (357.52543 + 35999.04944 * T) * CW_DEG;
    double F = (93.27283 + 483202.01873 * T) * CW_DEG;
    double D = (297.85027 + 445267.11135 * T) * CW_DEG;
    double lam = L0 + CW_ARCSEC * (22640 * sin(l) + 769 * sin(2 * l) - 4586 * sin(l - 2 * D) +
                                   2370 * sin(2 * D) - 668 * sin(lp) - 412 * sin(2 * F) -
                                   212 * sin(2 * l - 2 * D) - 206 * sin(l + lp - 2 * D) +
                                   192 * sin(l + 2 * D) - 165 * sin(lp - 2 * D) +
                                   148 * sin(l - lp) - 125 * sin(D) - 110 * sin(l + lp) -
                                   55 * sin(2 * F - 2 * D));
    double beta = CW_ARCSEC * (18520 * sin(F + lam - L0 + CW_ARCSEC * (412 * sin(2 * F) +
                                                                        541 * sin(lp))) -
                               526 * sin(F - 2 * D) + 44 * sin(l + F - 2 * D) -
                               31 * sin(-l + F - 2 * D) - 25 * sin(-2 * l + F) -
                               23 * sin(lp + F - 2 * D) + 21 * sin(-l + F) +
                               11 * sin(-lp + F - 2 * D));
    double r = 1e3 * (385000 - 20905 * cos(l) - 3699 * cos(2 * D - l) - 2956 * cos(2 * D) -
                      570 * cos(2 * l) + 246 * cos(2 * l - 2 * D) - 205 * cos(lp - 2 * D) -
                      171 * cos(l + 2 * D) - 152 * cos(l + lp - 2 * D));
    double x = r * cos(lam) * cos(beta), y = r * sin(lam) * cos(beta), z = r * sin(beta);
    double ce = cos(ORBIT_OBLIQUITY_J2000_RAD), se = sin(ORBIT_OBLIQUITY_J2000_RAD);
    m_N[0] = x;
    m_N[1] = ce * y - se * z;
    m_N[2] = se * y + ce * z;
}

/* Third body of gravitational parameter mu at s (from the Earth's centre): the difference of
 * its pull on the satellite and on the Earth. */
static void third_body(double mu, const double s[3], const double r[3], double a[3])
{
    double d[3] = {s[0] - r[0], s[1] - r[1], s[2] - r[2]};
    double dn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double sn = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    double kd = mu / (dn * dn * dn), ks = mu / (sn * sn * sn);
    for (int i = 0; i < 3; i++) {
        a[i] += kd * d[i] - ks * s[i];
    }
}

void orbit_cowell_accel(const OrbitElements *el, double t_s, const double r_N[3],
                        const double v_N[3], double a_N[3])
{
    const OrbitCowellParams *c = &el->cowell;
    orbit_zonal_accel(r_N, c->zonal_degree, a_N);
    if (c->third_body) {
        double jd = el->epoch_jd + t_s / 86400.0, s[3];
        sun_position_N(jd, s);
        third_body(ORBIT_GM_SUN_M3_S2, s, r_N, a_N);
        orbit_moon_position_N(jd, s);
        third_body(ORBIT_GM_MOON_M3_S2, s, r_N, a_N);
    }
    if (!c->drag) {
        return;
    }
    double vr[3] = {v_N[0] + EARTH_OMEGA_RAD_S * r_N[1], v_N[1] - EARTH_OMEGA_RAD_S * r_N[0],
                    v_N[2]};
    double vn = sqrt(vr[0] * vr[0] + vr[1] * vr[1] + vr[2] * vr[2]);
    double k = -0.5 * atmos_density_exponential(orbit_cowell_altitude(r_N)) * c->drag_cd *
               c->drag_area_m2 / c->mass_kg * vn;
    for (int i = 0; i < 3; i++) {
        a_N[i] += k * vr[i];
    }
}

void orbit_elements_to_rv(const OrbitElements *el, double r_N[3], double v_N[3])
{
    double e = el->e, ecc = orbit_solve_kepler(el->m0_rad, e);
    double ce = cos(ecc), se = sin(ecc), sq = sqrt(1.0 - e * e);
    double p = el->a_m * (1.0 - e * e);
    double cnu = (ce - e) / (1.0 - e * ce), snu = sq * se / (1.0 - e * ce);
    double r = p / (1.0 + e * cnu), vk = sqrt(EARTH_MU_M3_S2 / p);
    /* Perifocal P (to perigee), Q; r = r (cos nu P + sin nu Q), v = vk (-sin nu P + (e +
     * cos nu) Q). */
    double co = cos(el->raan_rad), so = sin(el->raan_rad), cw = cos(el->argp_rad),
           sw = sin(el->argp_rad), ci = cos(el->i_rad), si = sin(el->i_rad);
    double P[3] = {co * cw - so * sw * ci, so * cw + co * sw * ci, sw * si};
    double Q[3] = {-co * sw - so * cw * ci, -so * sw + co * cw * ci, cw * si};
    for (int k = 0; k < 3; k++) {
        r_N[k] = r * (cnu * P[k] + snu * Q[k]);
        v_N[k] = vk * (-snu * P[k] + (e + cnu) * Q[k]);
    }
}

/* ---------------------------------------------------------------- integration */
static void deriv(const OrbitElements *el, double t, const double y[6], double dy[6])
{
    memcpy(dy, y + 3, 3 * sizeof(double));
    orbit_cowell_accel(el, t, y, y + 3, dy + 3);
}

/* Classical RK4 from node a (its acceleration already evaluated) to node b at t + h. */
static void rk4_step(const OrbitElements *el, const OrbitNode *a, double h, double b_t,
                     OrbitNode *b)
{
    double y[6], k1[6], k2[6], k3[6], k4[6], yt[6];
    memcpy(y, a->r, sizeof a->r);
    memcpy(y + 3, a->v, sizeof a->v);
    memcpy(k1, a->v, sizeof a->v);
    memcpy(k1 + 3, a->a, sizeof a->a);
    for (int i = 0; i < 6; i++) {
        yt[i] = y[i] + 0.5 * h * k1[i];
    }
    deriv(el, a->t_s + 0.5 * h, yt, k2);
    for (int i = 0; i < 6; i++) {
        yt[i] = y[i] + 0.5 * h * k2[i];
    }
    deriv(el, a->t_s + 0.5 * h, yt, k3);
    for (int i = 0; i < 6; i++) {
        yt[i] = y[i] + h * k3[i];
    }
    deriv(el, b_t, yt, k4);
    for (int i = 0; i < 3; i++) {
        b->r[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        b->v[i] = y[i + 3] + h / 6.0 * (k1[i + 3] + 2.0 * k2[i + 3] + 2.0 * k3[i + 3] + k4[i + 3]);
    }
    b->t_s = b_t;
    orbit_cowell_accel(el, b_t, b->r, b->v, b->a);
}

static OrbitNode *slot(OrbitPropagator *p, long k)
{
    return &p->node[k % ORBIT_COWELL_RING];
}

static void restart(OrbitPropagator *p)
{
    OrbitNode *n0 = slot(p, 0);
    n0->t_s = 0.0;
    orbit_elements_to_rv(&p->el, n0->r, n0->v);
    orbit_cowell_accel(&p->el, 0.0, n0->r, n0->v, n0->a);
    p->k_first = p->k_last = 0;
}

int orbit_cowell_prepare(OrbitPropagator *p)
{
    p->restarts = 0;
    p->steps = 0;
    restart(p);
    return 0;
}

/* Extends the grid to node k (k >= k_last), dropping the oldest beyond the ring. */
static void advance_to(OrbitPropagator *p, long k)
{
    const double h = p->el.cowell.step_s;
    while (p->k_last < k) {
        long j = p->k_last + 1;
        OrbitNode next;
        /* t not accumulated: the grid is exactly k h */
        rk4_step(&p->el, slot(p, p->k_last), h, (double)j * h, &next);
        *slot(p, j) = next;
        p->k_last = j;
        if (p->k_last - p->k_first >= ORBIT_COWELL_RING) {
            p->k_first = p->k_last - ORBIT_COWELL_RING + 1;
        }
        p->steps++;
    }
}

void orbit_cowell_propagate(OrbitPropagator *p, double t_s, OrbitSample *out)
{
    const double h = p->el.cowell.step_s;
    if (t_s < 0.0 || t_s / h > 1e15) {
        orbit_fill_nan(out, t_s); /* the model starts at the epoch */
        return;
    }
    long k = (long)floor(t_s / h);
    if (k < p->k_first) {
        p->restarts++;
        restart(p);
    }
    advance_to(p, k + 1);
    const OrbitNode *a = slot(p, k), *b = slot(p, k + 1);

    /* Quintic Hermite in s = (t - t_k)/h through r, h v, h^2 a at both nodes:
     * p(s) = c0 + c1 s + ... + c5 s^5; r, v, acceleration, jerk from p, p'/h, p''/h^2,
     * p'''/h^3 (the acceleration's error, ~h^4 |r^(6)| ~ 1e-8 m/s^2 at 5 s, is far below
     * what the frame needs: no second evaluation of the force model per sample). */
    double s = (t_s - a->t_s) / h, r[3], v[3], acc[3], jerk[3];
    for (int i = 0; i < 3; i++) {
        double c0 = a->r[i], c1 = h * a->v[i], c2 = 0.5 * h * h * a->a[i];
        double d = b->r[i] - c0 - c1 - c2;
        double e = h * (b->v[i] - a->v[i]) - h * h * a->a[i];
        double f = h * h * (b->a[i] - a->a[i]);
        double c3 = 10.0 * d - 4.0 * e + 0.5 * f;
        double c4 = -15.0 * d + 7.0 * e - f;
        double c5 = 6.0 * d - 3.0 * e + 0.5 * f;
        r[i] = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
        v[i] = (c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))) / h;
        acc[i] = (2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5))) / (h * h);
        jerk[i] = (6.0 * c3 + s * (24.0 * c4 + s * 60.0 * c5)) / (h * h * h);
    }

    out->t_s = t_s;
    memcpy(out->r_N, r, sizeof r);
    memcpy(out->v_N, v, sizeof v);

    /* O from r and v: y_O = r^, z_O = -h^, x_O = h^ x r^ (transverse). */
    double hv[3], rn = sqrt(dv3_dot(r, r)), rh[3], hh[3], th[3];
    dv3_cross(r, v, hv);
    double hn = sqrt(dv3_dot(hv, hv));
    for (int i = 0; i < 3; i++) {
        rh[i] = r[i] / rn;
        hh[i] = hv[i] / hn;
    }
    dv3_cross(hh, rh, th);
    for (int i = 0; i < 3; i++) {
        out->dcm_ON[0][i] = th[i];
        out->dcm_ON[1][i] = rh[i];
        out->dcm_ON[2][i] = -hh[i];
    }
    /* omega_ON = (r a_W / |h|) r^ + (|h| / r^2) h^: r^ turns in the plane at |h|/r^2, the
     * plane about r^ at the out-of-plane acceleration's rate.  In O (y = r^, z = -h^). */
    double a_s = dv3_dot(acc, th), a_w = dv3_dot(acc, hh), v_r = dv3_dot(v, rh), j_w = dv3_dot(jerk, hh);
    double w_r = rn * a_w / hn, w_h = hn / (rn * rn);
    out->omega_ON_O[0] = 0.0;
    out->omega_ON_O[1] = w_r;
    out->omega_ON_O[2] = -w_h;
    /* Their derivatives, with d|h|/dt = r a_S, dr/dt = v_R, d(a_W)/dt = j_W - w_r a_S. */
    out->domega_ON_O[0] = 0.0;
    out->domega_ON_O[1] =
        (v_r * a_w + rn * (j_w - w_r * a_s)) / hn - rn * a_w * rn * a_s / (hn * hn);
    out->domega_ON_O[2] = -(rn * a_s) / (rn * rn) + 2.0 * hn * v_r / (rn * rn * rn);

    /* Argument of latitude: from the ascending node n = z x h (x_N if equatorial). */
    double nx = -hh[1], ny = hh[0], nn = sqrt(nx * nx + ny * ny);
    if (nn < 1e-12) {
        nx = 1.0;
        ny = 0.0;
    } else {
        nx /= nn;
        ny /= nn;
    }
    double nvec[3] = {nx, ny, 0.0}, m[3];
    dv3_cross(hh, nvec, m);
    double u = atan2(dv3_dot(rh, m), dv3_dot(rh, nvec));
    out->u_rad = u < 0.0 ? u + CW_TWO_PI : u;
    orbit_fill_earth(p, out);
}
