/* Check suite for sim/scenario/scenario: every error path names file, line and key and leaves
 * the outputs untouched; unit conversions; fw.* pass-through; includes and overrides; the
 * shipped scenarios load, carry the papers' numbers and round-trip through
 * scenario_write. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scenario/scenario.h"
#include "test_util.h"

#define PI 3.14159265358979323846

static PlantConfig pc;
static RunConfig rc;
static char err[SCN_ERR_MAX];

/* Parses text expecting failure; checks the message has `want` and that nothing was written. */
static void expect_fail(const char *text, const char *want)
{
    memset(&pc, 0xAB, sizeof pc);
    memset(&rc, 0xAB, sizeof rc);
    err[0] = '\0';
    int r = scenario_parse_text(text, "t.scn", &pc, &rc, err, sizeof err);
    ck_assert_msg(r == -1, "accepted: %s", text);
    ck_assert_msg(strstr(err, want) != NULL, "error '%s' lacks '%s'", err, want);
    /* One comparison per struct (a ck_assert per byte took seconds under load). */
    static PlantConfig pc_untouched;
    static RunConfig rc_untouched;
    memset(&pc_untouched, 0xAB, sizeof pc_untouched);
    memset(&rc_untouched, 0xAB, sizeof rc_untouched);
    ck_assert_msg(memcmp(&pc, &pc_untouched, sizeof pc) == 0, "PlantConfig written on error (%s)",
                  text);
    ck_assert_msg(memcmp(&rc, &rc_untouched, sizeof rc) == 0, "RunConfig written on error (%s)",
                  text);
}

static void expect_ok(const char *text)
{
    int r = scenario_parse_text(text, "t.scn", &pc, &rc, err, sizeof err);
    ck_assert_msg(r == 0, "rejected: %s -> %s", text, err);
}

/* The firmware's view (no plant): the same table checks on every line, no plant
 * cross-check, and the fw.* lines as the plant-bound parser keeps them. */
START_TEST(test_without_plant)
{
    const char *bad_key = "orbit.altitude = 550 km\nfoo.bar = 1 m\n";
    ck_assert_int_eq(scenario_parse_text_with(NULL, bad_key, "t.scn", NULL, &rc, err, sizeof err), -1);
    ck_assert_msg(strstr(err, "t.scn:2: foo.bar: unknown key") != NULL, "%s", err);
    ck_assert_int_eq(scenario_parse_text_with(NULL, "orbit.altitude = 5 km\n", "t.scn", NULL, &rc, err,
                                              sizeof err), -1);
    ck_assert_msg(strstr(err, "orbit.altitude: 5 km (= 5000 m) out of range") != NULL, "%s", err);
    /* consistent key by key, inconsistent as a whole: only the plant refuses it */
    const char *text = "body.inertia = 1 1 5 kg*m^2\nrun.duration = 2 orbit\n"
                       "fw.magctrl.k_s = 0.004 N*m\nfw.slew_axis = -0.8 0.33 0.47 -\n";
    ck_assert_int_eq(scenario_parse_text(text, "t.scn", &pc, &rc, err, sizeof err), -1);
    ck_assert_int_eq(scenario_parse_text_with(NULL, text, "t.scn", NULL, &rc, err, sizeof err), 0);
    ck_assert_int_eq(rc.n_fw, 2);
    ck_assert_str_eq(rc.fw[0].name, "magctrl.k_s");
    ck_assert_str_eq(rc.fw[0].value, "0.004 N*m");
    ck_assert_int_eq(rc.fw[1].line, 4);
    ck_assert_str_eq(rc.fw[1].value, "-0.8 0.33 0.47 -");
    ck_assert(rc.duration_s == 0.0); /* orbits without an orbit period: not converted */
}
END_TEST

START_TEST(test_error_paths)
{
    expect_fail("orbit.altitude = 550 km\nfoo.bar = 1 m\n", "t.scn:2: foo.bar: unknown key");
    expect_fail("\n\norbit.altitude =   \n", "t.scn:3: orbit.altitude: missing value");
    expect_fail("orbit.altitude = 550\n", "t.scn:1: orbit.altitude: missing unit");
    expect_fail("orbit.altitude = 550 deg\n", "t.scn:1: orbit.altitude: unit 'deg' not allowed");
    expect_fail("orbit.altitude = 550 KM\n", "unit 'KM' not allowed");
    expect_fail("orbit.altitude = 5 km\n", "t.scn:1: orbit.altitude: 5 km (= 5000 m) out of range");
    expect_fail("orbit.inclination = 190 deg\n", "orbit.inclination: 190 deg");
    expect_fail("orbit.altitude = nan km\n", "orbit.altitude: non-finite number 'nan'");
    expect_fail("orbit.altitude = 550 nan\n", "orbit.altitude: missing unit");
    expect_fail("init.omega_BN = 1 nan 1 deg/s\n", "init.omega_BN: non-finite number 'nan'");
    expect_fail("init.omega_BN = 1 -inf 1 deg/s\n", "non-finite number '-inf'");
    expect_fail("orbit.altitude = 1e999 km\n", "non-finite number '1e999' (overflow)");
    expect_fail("orbit.altitude = 5.5.0 km\n", "orbit.altitude: malformed number '5.5.0'");
    expect_fail("orbit.altitude = 0x10 km\n", "malformed number '0x10'");
    expect_fail("orbit.altitude = 55O km\n", "malformed number '55O'");
    expect_fail("init.omega_BN = 1 2 deg/s\n", "init.omega_BN: expected 3 numbers before the unit, got 2");
    expect_fail("init.omega_BN = 1 2 3 4 deg/s\n", "expected 3 numbers before the unit, got 4");
    expect_fail("orbit.altitude = 550 km\norbit.altitude = 600 km\n",
                "t.scn:2: orbit.altitude: orbit.altitude set twice (first at t.scn:1)");
    expect_fail("init.euler_yzx = 0 0 0 rad\ninit.q_BO = 1 0 0 0 -\n",
                "t.scn:2: init.q_BO: init.attitude set twice");
    expect_fail("orbit.altitude 550 km\n", "t.scn:1: expected 'key = value unit'");
    expect_fail("orbit altitude = 550 km\n", "malformed key");
    expect_fail("orbit.j2 = yes\n", "orbit.j2: expected true or false, got 'yes'");
    expect_fail("orbit.j2 = true -\n", "orbit.j2: expected one word (no unit)");
    expect_fail("field.model = wmm\n", "field.model: 'wmm' is not one of: paper_dipole, tilted_dipole, igrf");
    expect_fail("init.q_BO = 1 1 0 0 -\n", "init.q_BO: quaternion norm");
    expect_fail("run.seed = 12.5 -\n", "run.seed: malformed integer '12.5'");
    expect_fail("run.seed = 12\n", "run.seed: missing unit");
    expect_fail("run.seed = 12 s\n", "run.seed: unit 's' not allowed");
    expect_fail("field.igrf_degree = 14 -\n", "field.igrf_degree: 14 out of range");
    expect_fail("run.plant_dt = 0.03 s\nrun.fw_cycle = 0.1 s\n", "integer multiple");
    expect_fail("fault.mag.1.kind = stuck\n", "fault.mag.0: no kind given");
    expect_fail("fault.baro.0.kind = stuck\n", "unknown sensor 'baro'");
    expect_fail("fault.mag.7.kind = stuck\n", "fault index 7 outside");
    expect_fail("fault.mag.0.kind = melt\n", "'melt' is not one of: stuck, dropout, nan, spike, bias_jump");
    expect_fail("fault.mag.0.kind = spike\nfault.mag.0.value = 1 2 3 rad/s\n",
                "fault.mag.0.value: unit 'rad/s' not allowed");
    expect_fail("fault.mag.0.colour = 1 s\n", "unknown fault field 'colour'");
    expect_fail("fw.magctrl.k_s = 1 N*m\nfw.magctrl.k_s = 2 N*m\n", "fw.magctrl.k_s set twice");
    expect_fail("fw. = 1\n", "firmware parameter name empty");
    expect_fail("include = /nonexistent/dir/x.scn\n", "t.scn:1: include: cannot open included file");
    /* consistent key by key, inconsistent as a whole: inertia violating the triangle rule */
    expect_fail("body.inertia = 1 1 5 kg*m^2\n", "t.scn: inconsistent configuration: physics:");
    expect_fail("wheel.present = false\ninit.wheel_momentum = 1 0 0 N*m*s\n", "no wheels");
}
END_TEST

START_TEST(test_list_keys)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ck_assert_ptr_nonnull(f);
    scenario_list_keys(f);
    fclose(f);
    ck_assert_ptr_nonnull(strstr(buf, "orbit.altitude"));
    ck_assert_ptr_nonnull(strstr(buf, "m, km"));
    ck_assert_ptr_nonnull(strstr(buf, "paper_dipole, tilted_dipole, igrf"));
    free(buf);
}
END_TEST

START_TEST(test_missing_file)
{
    memset(&pc, 0xAB, sizeof pc);
    ck_assert_int_eq(scenario_load("/nonexistent/none.scn", &pc, &rc, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "/nonexistent/none.scn: cannot open scenario file"));
    ck_assert_int_eq(((unsigned char *)&pc)[0], 0xAB);
}
END_TEST

START_TEST(test_units_and_values)
{
    expect_ok("# comment line\n"
              "orbit.altitude = 600 km   # trailing comment\n"
              "orbit.inclination = 97.5 deg\n"
              "init.omega_BN = 2 -2 0.5 deg/s\n"
              "field.b0 = 0.3 G\n"
              "mag.noise = 50 nT\n"
              "gyro.arw = 0.3 deg/sqrt(h)\n"
              "gyro.bias_rw = 60 deg/h/sqrt(h)\n"
              "coil.ambient_temp = 300 300 273.15 K\n"
              "wheel.max_speed = 6000 6000 6000 rpm\n"
              "run.duration = 2.5 orbit\n"
              "run.seed = 18446744073709551 -\n"
              "orbit.j2 = true\n"
              "field.model = tilted_dipole\n");
    ck_near(pc.orbit.a_m, EARTH_R_MEAN_M + 600e3, 1e-6);
    ck_near(pc.orbit.i_rad, 97.5 * PI / 180.0, 1e-15);
    ck_near(pc.omega0_B[1], -2.0 * PI / 180.0, 1e-15);
    ck_assert_int_eq(pc.rate_frame, PLANT_RATE_INERTIAL);
    ck_near(pc.field_b0_T, 3e-5, 1e-18);
    ck_near(pc.mag.noise_T, 50e-9, 1e-21);
    ck_near(pc.gyro.arw_rad_sqrt_s, 0.3 * PI / 180.0 / 60.0, 1e-18);
    ck_near(pc.gyro.bias_rw_rad_s_sqrt_s, PI / 180.0 / 3600.0, 1e-18);
    ck_near(pc.physics.coils[0].t_amb_C, 26.85, 1e-9);
    ck_near(pc.physics.coils[2].t_amb_C, 0.0, 1e-12);
    ck_near(pc.physics.wheels[1].omega_max_rad_s, 200.0 * PI, 1e-9);
    double period = 2.0 * PI * sqrt(pow(EARTH_R_MEAN_M + 600e3, 3) / EARTH_MU_M3_S2);
    ck_near(rc.duration_s, 2.5 * period, 1e-6);
    ck_assert_uint_eq(rc.seed, 18446744073709551ull);
    ck_assert_uint_eq(pc.seed, rc.seed);
    ck_assert_int_eq(pc.orbit.model, ORBIT_MODEL_MEAN_J2);
    ck_assert_int_eq(pc.field_model, GEOMAG_TILTED_DIPOLE);
    ck_assert_str_eq(rc.name, "t");
    /* defaults where nothing was said */
    ck_near(rc.plant_dt_s, 0.01, 0.0);
    ck_near(rc.fw_cycle_s, 0.1, 0.0);
    ck_near(pc.dt_s, 0.01, 0.0);
    /* products of inertia: the tensor holds minus them */
    expect_ok("body.inertia = 10 12 14 kg*m^2\nbody.products_of_inertia = 0.5 -0.2 0.1 kg*m^2\n");
    ck_near(pc.physics.inertia_B[0][1], -0.5, 0.0);
    ck_near(pc.physics.inertia_B[2][0], 0.2, 0.0);
    ck_near(pc.physics.inertia_B[2][1], -0.1, 0.0);
    ck_near(pc.physics.inertia_B[1][1], 12.0, 0.0);
    /* faults */
    expect_ok("fault.gyro.0.kind = bias_jump\nfault.gyro.0.start = 2 min\n"
              "fault.gyro.0.duration = 30 s\nfault.gyro.0.value = 0 1 0 deg/s\n"
              "fault.mag.0.kind = dropout\nfault.mag.0.start = 100 s\n");
    ck_assert_int_eq(pc.gyro.faults.n, 1);
    ck_assert_int_eq(pc.gyro.faults.f[0].kind, SENSOR_FAULT_BIAS_JUMP);
    ck_near(pc.gyro.faults.f[0].t_start_s, 120.0, 0.0);
    ck_near(pc.gyro.faults.f[0].duration_s, 30.0, 0.0);
    ck_near(pc.gyro.faults.f[0].value[1], PI / 180.0, 1e-15);
    ck_assert_int_eq(pc.mag.faults.n, 1);
    ck_assert(pc.mag.faults.f[0].duration_s > 1e9); /* no duration: to the end */
}
END_TEST

START_TEST(test_fw_passthrough)
{
    expect_ok("fw.magctrl.k_s = 0.004 N*m   # gain\n\nfw.slew_axis = -0.8 0.33 0.47 -\n");
    ck_assert_int_eq(rc.n_fw, 2);
    const ScnFwParam *p = scenario_fw_find(&rc, "magctrl.k_s");
    ck_assert_ptr_nonnull(p);
    ck_assert_str_eq(p->value, "0.004 N*m");
    ck_assert_str_eq(p->file, "t.scn");
    ck_assert_int_eq(p->line, 1);
    p = scenario_fw_find(&rc, "slew_axis");
    ck_assert_ptr_nonnull(p);
    ck_assert_str_eq(p->value, "-0.8 0.33 0.47 -");
    ck_assert_int_eq(p->line, 3);
    ck_assert_ptr_null(scenario_fw_find(&rc, "nope"));
}
END_TEST

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
}

START_TEST(test_include_and_override)
{
    char dir[] = "/tmp/scn_test_XXXXXX";
    ck_assert_ptr_nonnull(mkdtemp(dir));
    char base[128], top[128], loop[128], dup[128];
    snprintf(base, sizeof base, "%s/base.scn", dir);
    snprintf(top, sizeof top, "%s/top.scn", dir);
    snprintf(loop, sizeof loop, "%s/loop.scn", dir);
    snprintf(dup, sizeof dup, "%s/dup.scn", dir);
    write_file(base, "orbit.altitude = 500 km\nbody.inertia = 5 6 7 kg*m^2\nfw.a = 1 -\n");
    write_file(top, "include = base.scn\norbit.altitude = 700 km\nfw.a = 2 -\n");
    write_file(loop, "include = loop.scn\n");
    write_file(dup, "include = base.scn\norbit.altitude = 700 km\norbit.altitude = 710 km\n");
    ck_assert_int_eq(scenario_load(top, &pc, &rc, err, sizeof err), 0);
    ck_near(pc.orbit.a_m, EARTH_R_MEAN_M + 700e3, 1e-6); /* the including file wins */
    ck_near(pc.physics.inertia_B[2][2], 7.0, 0.0);
    ck_assert_int_eq(rc.n_fw, 1);
    ck_assert_str_eq(rc.fw[0].value, "2 -");
    ck_assert_str_eq(rc.name, "top");
    ck_assert_int_eq(scenario_load(loop, &pc, &rc, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "nested deeper"));
    ck_assert_int_eq(scenario_load(dup, &pc, &rc, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "dup.scn:3: orbit.altitude: orbit.altitude set twice"));
    unlink(base);
    unlink(top);
    unlink(loop);
    unlink(dup);
    rmdir(dir);
}
END_TEST

/* ---------------------------------------------------------------- shipped scenarios */
static const char *const SHIPPED[] = {"default", "paper000_fig2", "stand", "paper001_slew",
                                      "tle_sso", "default_cowell"};
#define N_SHIPPED ((int)(sizeof SHIPPED / sizeof SHIPPED[0]))

static void load_shipped(const char *name)
{
    char path[256];
    snprintf(path, sizeof path, "sim/scenarios/%s.scn", name);
    int r = scenario_load(path, &pc, &rc, err, sizeof err);
    ck_assert_msg(r == 0, "%s: %s", path, err);
    ck_assert_str_eq(rc.name, name);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    ck_assert_ptr_nonnull(f);
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return strdup(buf);
}

START_TEST(test_shipped_round_trip)
{
    for (int i = 0; i < N_SHIPPED; i++) {
        load_shipped(SHIPPED[i]);
        static PlantConfig pc1, pc2;
        static RunConfig rc1, rc2;
        memcpy(&pc1, &pc, sizeof pc);
        memcpy(&rc1, &rc, sizeof rc);
        char p1[] = "/tmp/scn_rt1_XXXXXX", p2[] = "/tmp/scn_rt2_XXXXXX";
        int f1 = mkstemp(p1), f2 = mkstemp(p2);
        ck_assert(f1 >= 0 && f2 >= 0);
        close(f1);
        close(f2);
        ck_assert_int_eq(scenario_write(p1, &pc1, &rc1), 0);
        ck_assert_msg(scenario_load(p1, &pc2, &rc2, err, sizeof err) == 0, "%s re-read: %s",
                      SHIPPED[i], err);
        ck_assert_int_eq(scenario_write(p2, &pc2, &rc2), 0);
        /* Same configuration, bit for bit, and the same text. */
        ck_assert_msg(memcmp(&pc1, &pc2, sizeof pc1) == 0, "%s: PlantConfig differs", SHIPPED[i]);
        ck_near(rc2.duration_s, rc1.duration_s, 0.0);
        ck_near(rc2.plant_dt_s, rc1.plant_dt_s, 0.0);
        ck_near(rc2.fw_cycle_s, rc1.fw_cycle_s, 0.0);
        ck_assert_uint_eq(rc2.seed, rc1.seed);
        ck_assert_int_eq(rc2.n_fw, rc1.n_fw);
        for (int k = 0; k < rc1.n_fw; k++) {
            ck_assert_str_eq(rc2.fw[k].name, rc1.fw[k].name);
            ck_assert_str_eq(rc2.fw[k].value, rc1.fw[k].value);
        }
        char *t1 = slurp(p1), *t2 = slurp(p2);
        /* the first line names the scenario (which differs: the temp file's name) */
        ck_assert_str_eq(strchr(t1, '\n'), strchr(t2, '\n'));
        free(t1);
        free(t2);
        unlink(p1);
        unlink(p2);
    }
}
END_TEST

/* scenario_write, line by line: each value as the text gave it (in SI, %.17g), of the
 * init.attitude and init.rate groups only the form given, words and integers as words and
 * integers, a fault with its default duration, the fw.* lines last and verbatim. */
static void expect_written(const char *text, const char *const *want, const char *const *absent,
                           const char *last)
{
    expect_ok(text);
    char path[] = "/tmp/scn_w_XXXXXX";
    int fd = mkstemp(path);
    ck_assert(fd >= 0);
    close(fd);
    ck_assert_int_eq(scenario_write(path, &pc, &rc), 0);
    char *t = slurp(path);
    unlink(path);
    for (int i = 0; want[i] != NULL; i++) {
        char line[256];
        snprintf(line, sizeof line, "\n%s\n", want[i]);
        ck_assert_msg(strstr(t, line) != NULL, "'%s' not written", want[i]);
    }
    for (int i = 0; absent[i] != NULL; i++) {
        char start[128];
        snprintf(start, sizeof start, "\n%s =", absent[i]);
        ck_assert_msg(strstr(t, start) == NULL, "'%s' written", absent[i]);
    }
    if (last != NULL) {
        size_t n = strlen(t), m = strlen(last);
        ck_assert_msg(n > m && strcmp(t + n - m, last) == 0, "does not end with '%s'", last);
    }
    free(t);
}

START_TEST(test_write_lines)
{
    static const char *const want1[] = {
        "init.q_BO = 0.5 -0.5 0.5 0.5 -",
        "init.omega_BO = 0 0 0.25 rad/s",
        "body.inertia = 2 3 4 kg*m^2",
        "body.products_of_inertia = 0.5 -0.25 0.125 kg*m^2",
        "run.duration = 7200 s",
        "run.seed = 42 -",
        "field.model = tilted_dipole",
        "field.hold = start",
        "stand.model = paper",
        "mag.enabled = false",
        "coil.resistance = 10 20 40 ohm",
        "fault.gyro.0.kind = spike",
        "fault.gyro.0.start = 2 s",
        "fault.gyro.0.duration = 1000000000000 s",
        "fault.gyro.0.value = 0.5 0 0 rad/s",
        "fw.some_gain = 1.5 2.5",
        NULL};
    static const char *const absent1[] = {"init.euler_yzx", "init.omega_BN", NULL};
    expect_written("init.q_BO = 0.5 -0.5 0.5 0.5 -\n"
                   "init.omega_BO = 0 0 0.25 rad/s\n"
                   "body.inertia = 2 3 4 kg*m^2\n"
                   "body.products_of_inertia = 0.5 -0.25 0.125 kg*m^2\n"
                   "run.duration = 2 h\n"
                   "run.seed = 42 -\n"
                   "field.model = tilted_dipole\n"
                   "field.hold = start\n"
                   "stand.model = paper\n"
                   "mag.enabled = false\n"
                   "coil.resistance = 10 20 40 ohm\n"
                   "fault.gyro.0.kind = spike\n"
                   "fault.gyro.0.start = 2 s\n"
                   "fault.gyro.0.value = 0.5 0 0 rad/s\n"
                   "fw.some_gain = 1.5 2.5\n",
                   want1, absent1, "\nfw.some_gain = 1.5 2.5\n");

    static const char *const want2[] = {"init.euler_yzx = 0.5 0 -0.25 rad",
                                        "init.omega_BN = 0.125 0 0 rad/s",
                                        "field.model = igrf", "field.igrf_degree = 5 -",
                                        "field.hold = midpoint", "stand.model = exact", NULL};
    static const char *const absent2[] = {"init.q_BO", "init.omega_BO", "fault.mag.0.kind",
                                          NULL};
    expect_written("init.euler_yzx = 0.5 0 -0.25 rad\n"
                   "init.omega_BN = 0.125 0 0 rad/s\n"
                   "field.model = igrf\n"
                   "field.igrf_degree = 5 -\n"
                   "field.hold = midpoint\n"
                   "stand.model = exact\n",
                   want2, absent2, NULL);
}
END_TEST

/* orbit.model and its older spelling orbit.j2 are one setting; the Cowell keys. */
START_TEST(test_orbit_model_keys)
{
    expect_ok("orbit.j2 = true\n");
    ck_assert_int_eq(pc.orbit.model, ORBIT_MODEL_MEAN_J2);
    expect_ok("orbit.j2 = false\n");
    ck_assert_int_eq(pc.orbit.model, ORBIT_MODEL_KEPLER);
    expect_ok("orbit.model = mean_j2\n");
    ck_assert_int_eq(pc.orbit.model, ORBIT_MODEL_MEAN_J2);
    expect_ok("orbit.model = cowell\norbit.zonal_degree = 4 -\norbit.step = 2 s\n"
              "orbit.drag = false\norbit.third_body = true\norbit.drag_cd = 2.5 -\n"
              "orbit.drag_area = 500 cm^2\n"
              "body.mass = 4000 g\n");
    ck_assert_int_eq(pc.orbit.model, ORBIT_MODEL_COWELL);
    ck_assert_int_eq(pc.orbit.cowell.zonal_degree, 4);
    ck_near(pc.orbit.cowell.step_s, 2.0, 0.0);
    ck_assert(!pc.orbit.cowell.drag);
    ck_assert(pc.orbit.cowell.third_body);
    ck_near(pc.orbit.cowell.drag_cd, 2.5, 0.0);
    ck_near(pc.orbit.cowell.drag_area_m2, 0.05, 1e-15);
    ck_near(pc.orbit.cowell.mass_kg, 4.0, 1e-15);
    expect_ok("orbit.model = kepler\n"); /* defaults of the Cowell keys */
    ck_assert_int_eq(pc.orbit.cowell.zonal_degree, 6);
    ck_assert(pc.orbit.cowell.drag);
    ck_near(pc.orbit.cowell.step_s, 5.0, 0.0);
    expect_fail("orbit.j2 = true\norbit.model = cowell\n",
                "t.scn:2: orbit.model: orbit.model set twice");
    expect_fail("orbit.model = sgp4\n", "orbit.model: 'sgp4' is not one of: kepler, mean_j2, cowell");
    expect_fail("orbit.zonal_degree = 7 -\n", "orbit.zonal_degree: 7 out of range [2, 6]");
    expect_fail("orbit.step = 0.01 s\n", "orbit.step: 0.01 s");
    expect_fail("body.mass = 10 m\n", "body.mass: unit 'm' not allowed");
    load_shipped("default_cowell");
    ck_assert_int_eq(pc.orbit.model, ORBIT_MODEL_COWELL);
    ck_near(pc.orbit.cowell.mass_kg, 100.0, 0.0);
    ck_assert(pc.orbit.cowell.third_body);
    ck_near(pc.orbit.a_m, EARTH_R_MEAN_M + 550e3, 1e-6);
}
END_TEST

START_TEST(test_shipped_values)
{
    const double w0 = sqrt(EARTH_MU_M3_S2 / pow(EARTH_R_MEAN_M + 550e3, 3));
    load_shipped("default");
    ck_near(rc.duration_s, 4.0 * 2.0 * PI / w0, 1e-6);
    ck_near(pc.orbit.a_m, EARTH_R_MEAN_M + 550e3, 1e-6);
    ck_near(pc.orbit.i_rad, PI / 2, 1e-15);
    ck_assert_int_eq(pc.field_model, GEOMAG_IGRF);
    ck_assert_int_eq(pc.rate_frame, PLANT_RATE_INERTIAL);
    for (int k = 0; k < 3; k++) {
        ck_near(pc.omega0_B[k], 2.0 * PI / 180.0, 1e-15);
    }
    ck_assert(pc.mag.noise_T > 0 && pc.gyro.arw_rad_sqrt_s > 0);
    ck_assert(access(pc.igrf_path, R_OK) == 0);

    load_shipped("paper000_fig2");
    ck_assert_int_eq(pc.field_model, GEOMAG_PAPER_DIPOLE);
    ck_assert_int_eq(pc.att_init, PLANT_ATT_EULER_YZX);
    ck_assert_int_eq(pc.rate_frame, PLANT_RATE_REL_ORBIT);
    for (int k = 0; k < 3; k++) {
        ck_near(pc.euler_yzx0[k], 0.1, 0.0);
        ck_near(pc.omega0_B[k], 0.0017, 0.0);
        ck_near(pc.physics.inertia_B[k][k], 20.0, 0.0);
        ck_near(pc.physics.coils[k].m_max_Am2, 7.0, 0.0);
    }
    ck_assert(!pc.physics.wheels_present);

    load_shipped("stand");
    ck_assert(pc.stand_enabled);
    ck_near(pc.physics.inertia_B[1][1], 0.59, 0.0);
    ck_near(pc.physics.coils[0].m_max_Am2, 1.66, 0.0);

    load_shipped("paper001_slew");
    ck_near(pc.physics.inertia_B[0][0], 50.0, 0.0);
    ck_near(pc.physics.inertia_B[1][1], 70.0, 0.0);
    ck_near(pc.physics.inertia_B[2][2], 90.0, 0.0);
    ck_near(pc.wheel_h0[0], 20.0, 0.0);
    ck_near(pc.physics.wheels[2].i_m_kgm2, 0.15, 0.0);
    ck_near(pc.physics.wheels[1].t_g_s, 3.33, 0.0);
    ck_near(pc.physics.wheels[0].u_max_V, 24.0, 0.0);
    ck_assert_str_eq(scenario_fw_find(&rc, "slew.axis_x")->value, "-0.8 -");
    ck_assert_str_eq(scenario_fw_find(&rc, "slew.angle_deg")->value, "100 deg");
    ck_assert_str_eq(scenario_fw_find(&rc, "mode.tt_mode")->value, "3 -");
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sim_scenario");
    TCase *tc = tcase_create("scenario");
    tcase_add_test(tc, test_error_paths);
    tcase_add_test(tc, test_without_plant);
    tcase_add_test(tc, test_missing_file);
    tcase_add_test(tc, test_list_keys);
    tcase_add_test(tc, test_units_and_values);
    tcase_add_test(tc, test_fw_passthrough);
    tcase_add_test(tc, test_include_and_override);
    tcase_add_test(tc, test_shipped_round_trip);
    tcase_add_test(tc, test_shipped_values);
    tcase_add_test(tc, test_orbit_model_keys);
    tcase_add_test(tc, test_write_lines);
    suite_add_tcase(s, tc);
    return s;
}
