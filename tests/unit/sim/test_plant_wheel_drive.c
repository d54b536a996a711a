/* Wheel drive off versus 0 V: an open H-bridge keeps the wheel's momentum (friction only);
 * 0 V with the drive on short-circuits the motor, which brakes the wheel with time constant
 * T_g and hands its momentum to the body (paper 001's motor model, eq. 2.3 with U = 0). */
#include <check.h>
#include <math.h>
#include <stdbool.h>

#include "plant/plant.h"
#include "plant/plant_config.h"
#include "test_util.h"

static Plant plant;

static void start(double h0_x)
{
    PlantConfig c;
    plant_config_defaults(&c);
    c.physics.wheels_present = true;
    c.physics.gravity_gradient = false;
    c.wheel_h0[0] = h0_x;
    c.wheel_h0[1] = c.wheel_h0[2] = 0.0;
    c.rate_frame = PLANT_RATE_INERTIAL;
    for (int k = 0; k < 3; k++) {
        c.omega0_B[k] = 0.0;
    }
    char err[256];
    ck_assert_msg(plant_init(&plant, &c, err, (int)sizeof err) == 0, "plant_init: %s", err);
}

static void run(double t_s)
{
    int n = (int)lround(t_s / plant.cfg.dt_s);
    for (int i = 0; i < n; i++) {
        plant_step(&plant);
    }
}

START_TEST(test_drive_off_keeps_wheel_momentum)
{
    start(20.0);
    bool off[3] = {true, true, true};
    plant_set_wheel_drive_off(&plant, off);
    run(30.0);
    PlantTruth t;
    plant_truth(&plant, &t);
    /* friction alone: a small loss over 30 s, nothing like the T_g = 3.33 s braking */
    ck_assert_msg(t.h_wheel_B[0] > 19.0, "h_x = %g after 30 s coasting", t.h_wheel_B[0]);
}
END_TEST

START_TEST(test_zero_volts_brakes_with_tg)
{
    start(20.0);
    double v[3] = {0.0, 0.0, 0.0};
    plant_set_wheel_voltage(&plant, v);
    double tg = plant.cfg.physics.wheels[0].t_g_s;
    run(tg);
    PlantTruth t;
    plant_truth(&plant, &t);
    /* relative to the body the wheel decays as exp(-t/T_g'): far below its start after T_g */
    ck_assert_msg(t.h_wheel_B[0] < 20.0 * 0.5, "h_x = %g after T_g at 0 V", t.h_wheel_B[0]);
    /* and the body has taken the momentum (total conserved) */
    double h = 0.0;
    for (int k = 0; k < 3; k++) {
        h += t.h_total_N[k] * t.h_total_N[k];
    }
    ck_near(sqrt(h), 20.0, 1e-6);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("plant_wheel_drive");
    TCase *tc = tcase_create("drive");
    tcase_add_test(tc, test_drive_off_keeps_wheel_momentum);
    tcase_add_test(tc, test_zero_volts_brakes_with_tg);
    suite_add_tcase(s, tc);
    return s;
}
