/* sgp4_print LINE1 LINE2 T_MIN...: the plant's SGP4 (sim/plant/sgp4.c) at each time [min
 * after the TLE epoch], one line "t_min x y z vx vy vz" (TEME, m and m/s, 17 digits) each,
 * for the test against an independent SGP4 (tests/py/test_sgp4_oracle.py).  A refused TLE
 * or a failed propagation: one line "sgp4_print: <reason>" on stderr, exit 1; bad usage 2. */
#include <stdio.h>
#include <stdlib.h>

#include "plant/sgp4.h"

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: sgp4_print LINE1 LINE2 [T_MIN ...]\n");
        return 2;
    }
    TleFields tle;
    Sgp4Sat sat;
    int bad = 0;
    Sgp4Status s = tle_parse(argv[1], argv[2], &tle, &bad);
    if (s != SGP4_OK) {
        fprintf(stderr, "sgp4_print: line %d: %s\n", bad, sgp4_strerror(s));
        return 1;
    }
    s = sgp4_init(&tle, &sat);
    if (s != SGP4_OK) {
        fprintf(stderr, "sgp4_print: %s\n", sgp4_strerror(s));
        return 1;
    }
    printf("epoch_jd %.17g\n", sat.epoch_jd);
    for (int k = 3; k < argc; k++) {
        char *end = NULL;
        double t = strtod(argv[k], &end);
        if (end == argv[k] || *end != '\0') {
            fprintf(stderr, "sgp4_print: not a time in minutes: '%s'\n", argv[k]);
            return 2;
        }
        double r[3], v[3];
        s = sgp4_propagate(&sat, t, r, v);
        if (s != SGP4_OK) {
            fprintf(stderr, "sgp4_print: t = %g min: %s\n", t, sgp4_strerror(s));
            return 1;
        }
        printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, r[0], r[1], r[2], v[0], v[1],
               v[2]);
    }
    return 0;
}
