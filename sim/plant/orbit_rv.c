/* Osculating elements from r, v (see orbit_rv.h): angular momentum, node and eccentricity
 * vectors, the angles measured in the orbit plane from the node (Vallado, "rv2coe"). */
#include "plant/orbit_rv.h"

#include <math.h>

#include "plant/dynamics.h"

#define TWO_PI_D 6.28318530717958647692

static double wrap(double x)
{
    double y = fmod(x, TWO_PI_D);
    y = y < 0.0 ? y + TWO_PI_D : y;
    return y < TWO_PI_D ? y : 0.0; /* -1e-17 + 2 pi rounds to 2 pi */
}

int orbit_elements_from_rv(double mu, const double r_N[3], const double v_N[3], double epoch_jd,
                           OrbitElements *el)
{
    for (int k = 0; k < 3; k++) {
        if (!isfinite(r_N[k]) || !isfinite(v_N[k])) {
            return -1;
        }
    }
    const double r = sqrt(dv3_dot(r_N, r_N)), v2 = dv3_dot(v_N, v_N), rv = dv3_dot(r_N, v_N);
    double h[3];
    dv3_cross(r_N, v_N, h);
    const double hn = sqrt(dv3_dot(h, h));
    if (!(r > 0.0) || !(mu > 0.0) || !(hn > 1e-9 * r * sqrt(v2))) {
        return -1;
    }
    double e_vec[3];
    for (int k = 0; k < 3; k++) {
        e_vec[k] = ((v2 - mu / r) * r_N[k] - rv * v_N[k]) / mu;
    }
    const double e = sqrt(dv3_dot(e_vec, e_vec));
    const double inv_a = 2.0 / r - v2 / mu;
    if (!(e < 1.0) || !(inv_a > 0.0)) {
        return -1;
    }
    const double i = acos(fmax(-1.0, fmin(1.0, h[2] / hn)));
    /* in-plane basis: p along the ascending node (x for an equatorial orbit), q = h x p */
    double p[3] = {1.0, 0.0, 0.0}, hu[3] = {h[0] / hn, h[1] / hn, h[2] / hn}, q[3];
    const double nn = sqrt(h[0] * h[0] + h[1] * h[1]);
    double raan = 0.0;
    if (i > 1e-10 && i < 3.14159265358979323846 - 1e-10) {
        p[0] = -h[1] / nn;
        p[1] = h[0] / nn;
        raan = atan2(p[1], p[0]);
    }
    dv3_cross(hu, p, q);
    const double u = atan2(dv3_dot(r_N, q), dv3_dot(r_N, p)); /* argument of latitude */
    const double argp = e > 1e-12 ? atan2(dv3_dot(e_vec, q), dv3_dot(e_vec, p)) : 0.0;
    const double nu = u - argp;
    const double ecc_anom = atan2(sqrt(1.0 - e * e) * sin(nu), e + cos(nu));
    el->a_m = 1.0 / inv_a;
    el->e = e;
    el->i_rad = i;
    el->raan_rad = wrap(raan);
    el->argp_rad = wrap(argp);
    el->m0_rad = wrap(ecc_anom - e * sin(ecc_anom));
    el->model = ORBIT_MODEL_KEPLER;
    el->epoch_jd = epoch_jd;
    return 0;
}
