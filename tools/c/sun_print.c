/* sun_print JD...: the Sun's direction at each UTC Julian date, for the test against an
 * independent ephemeris (tests/py/test_sun_oracle.py).  One line per date:
 *   jd  precise_N(3)  almanac_N(3)  almanac_equinox_of_date(3)  est_sun_eqx(3)  r_AU
 *   est_sun_N(3)  est_gmst_minus_era
 * precise = sun_direction_precise_N, almanac = the plant's sun_direction_N (both in N: equator
 * of date, x at the CIO) and its mean-equinox axes, est_sun_eqx = the firmware's float almanac
 * in its own mean equinox of date axes at t = (jd - J2000) days, r_AU = |precise| in AU,
 * est_sun_N = the firmware's est_sun_dir_N (its N, x at the CIO) and est_gmst_minus_era its
 * est_sun_gmst_minus_era [rad].
 * sun_print --lit RX RY RZ SX SY SZ: sun_lit_fraction for the position r and the Earth-to-Sun
 * vector s [m], one number (17 digits).
 * Bad usage or an argument that is not a number: exit 2. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/estimation/est_sun.h"
#include "plant/sun.h"

static int lit_mode(int argc, char **argv)
{
    double v[6];
    if (argc != 8) {
        fprintf(stderr, "usage: sun_print --lit RX RY RZ SX SY SZ\n");
        return 2;
    }
    for (int k = 0; k < 6; k++) {
        char *end = NULL;
        v[k] = strtod(argv[k + 2], &end);
        if (end == argv[k + 2] || *end != '\0') {
            fprintf(stderr, "sun_print: not a number: '%s'\n", argv[k + 2]);
            return 2;
        }
    }
    printf("%.17g\n", sun_lit_fraction(v, v + 3));
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "--lit") == 0) {
        return lit_mode(argc, argv);
    }
    if (argc < 2) {
        fprintf(stderr, "usage: sun_print JD [JD ...]\n");
        return 2;
    }
    for (int k = 1; k < argc; k++) {
        char *end = NULL;
        double jd = strtod(argv[k], &end);
        if (end == argv[k] || *end != '\0') {
            fprintf(stderr, "sun_print: not a Julian date: '%s'\n", argv[k]);
            return 2;
        }
        double p[3], r[3], a[3], e[3];
        sun_direction_precise_N(jd, p);
        sun_position_precise_N(jd, r);
        sun_direction_N(jd, a);
        sun_direction_equinox_of_date(jd, e);
        int64_t t_us = (int64_t)llround((jd - 2451545.0) * 86400.0e6);
        Vec3f f = est_sun_dir_equinox_of_date(t_us), fn = est_sun_dir_N(t_us);
        printf("%.10f %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.9g %.9g %.9g "
               "%.12g %.9g %.9g %.9g %.9g\n",
               jd, p[0], p[1], p[2], a[0], a[1], a[2], e[0], e[1], e[2], (double)f.v[0], (double)f.v[1],
               (double)f.v[2], sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) / SUN_AU_M,
               (double)fn.v[0], (double)fn.v[1], (double)fn.v[2],
               (double)est_sun_gmst_minus_era(t_us));
    }
    return 0;
}
