/** @file adcs_params.h
 *  @brief The firmware's one parameter table: every tunable of every module, with its
 *  name (as used by ground commands and the SIL's `fw.<name> = value` overrides), units,
 *  kind, limits and default.  All values are stored as float; an INT or BOOL kind is
 *  enforced by validation (a module reads such a value with adcs_param_flag/adcs_param_count).
 *
 *  Rules: a set is validated as a whole (each value finite and within [min, max], plus the
 *  cross-checks listed in adcs_params_validate) before it is used; a failed set names the
 *  offending parameter and leaves the active set untouched (adcs_app_set_param stages the
 *  change and the app swaps it in at the next cycle boundary).
 */
#ifndef ADCS_PARAMS_H
#define ADCS_PARAMS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/math/adcs_math.h"
#include "core/math/adcs_status.h"
#include "core/estimation/est_orbit.h"
#include "hal/adcs_io.h"

/* X(field, "name", "units", kind, min, max, default, "what it is").  kind: REAL; INT (a whole
 * number: a count or an enumeration's value); BOOL (0 or 1).  Every value is stored and sent
 * as a float; validation enforces the kind. */
/* The wheel rows are paper 001's example motor: I_M = 0.15 kg m^2, T_g = 3.33 s, U_ms = 24 V,
 * phi'_m = 0.08 1/s.  The paper omits mu.  I_M = 0.15 kg m^2 is a 100 N m s, 6000 rpm-class
 * wheel (Honeywell HR16-100 class: I_M = 0.16 kg m^2); taking its no-load speed at U_ms,
 * mu = 6000 rpm / 24 V = 26.18 rad/s/V, so mu U_ms = 628 rad/s is the speed limit and holding
 * the example's H0 = 20 N m s costs 20 / (mu I_M) = 5.1 V.  The first-order model (2.3) has no
 * torque limit (mu I_M U_ms / T_g = 28 N m at stall, a real wheel gives 0.2-1 N m):
 * slew.hdot_max bounds it (0 keeps the paper's model). */
#define ADCS_PARAM_TABLE(X) \
    X(cycle_period_s,    "cycle.period_s",      "s",           REAL, 0.01f, 60.0f, 0.1f, "control cycle period") \
    X(sens_max_gap_s,    "sens.max_gap_s",      "s",           REAL, 0.01f, 600.0f, 3.0f, "gap between accepted samples that re-primes filters and derivatives") \
    X(sens_loss_s,       "sens.loss_s",         "s",           REAL, 0.05f, 3600.0f, 5.0f, "no valid sample for this long = sensor lost") \
    X(mag_bias_x,        "mag.bias_x",          "T",           REAL, -1e-4f, 1e-4f, 0.0f, "magnetometer offset x") \
    X(mag_bias_y,        "mag.bias_y",          "T",           REAL, -1e-4f, 1e-4f, 0.0f, "magnetometer offset y") \
    X(mag_bias_z,        "mag.bias_z",          "T",           REAL, -1e-4f, 1e-4f, 0.0f, "magnetometer offset z") \
    X(mag_s11,           "mag.s11",             "-",           REAL, -2.0f, 2.0f, 1.0f, "scale/misalignment S row 1 col 1 (b = S (raw - bias))") \
    X(mag_s12,           "mag.s12",             "-",           REAL, -2.0f, 2.0f, 0.0f, "S row 1 col 2") \
    X(mag_s13,           "mag.s13",             "-",           REAL, -2.0f, 2.0f, 0.0f, "S row 1 col 3") \
    X(mag_s21,           "mag.s21",             "-",           REAL, -2.0f, 2.0f, 0.0f, "S row 2 col 1") \
    X(mag_s22,           "mag.s22",             "-",           REAL, -2.0f, 2.0f, 1.0f, "S row 2 col 2") \
    X(mag_s23,           "mag.s23",             "-",           REAL, -2.0f, 2.0f, 0.0f, "S row 2 col 3") \
    X(mag_s31,           "mag.s31",             "-",           REAL, -2.0f, 2.0f, 0.0f, "S row 3 col 1") \
    X(mag_s32,           "mag.s32",             "-",           REAL, -2.0f, 2.0f, 0.0f, "S row 3 col 2") \
    X(mag_s33,           "mag.s33",             "-",           REAL, -2.0f, 2.0f, 1.0f, "S row 3 col 3") \
    X(mag_tau_s,         "mag.tau_s",           "s",           REAL, 0.0f, 100.0f, 0.0f, "magnetometer low-pass time constant (0 = off)") \
    X(mag_range_T,       "mag.range_T",         "T",           REAL, 1e-6f, 1e-3f, 1e-4f, "largest accepted |component|") \
    X(mag_max_repeats,   "mag.max_repeats",     "-",           INT,  0.0f, 1e6f, 20.0f, "bit-identical consecutive magnetometer readings tolerated (stuck sensor; 0 = off)") \
    X(mag_min_norm_T,    "mag.min_norm_T",      "T",           REAL, 0.0f, 1e-4f, 1e-6f, "smallest accepted |B| (a dead sensor reads ~0)") \
    X(mag_jump_T,        "mag.jump_T",          "T",           REAL, 0.0f, 1e-4f, 2e-6f, "spike check: largest change from the last accepted reading carried forward by the gyro rate (0 = off; noise 0.1 uT, a 20 uT spike is refused)") \
    X(mag_jump_rate,     "mag.jump_rate",       "rad/s",       REAL, 0.0f, 1.0f, 0.01f, "... plus |B| dt times this (the field turns 2 w0 = 0.13 deg/s along the orbit; gyro bias 0.1 deg/s)") \
    X(mag_jump_max,      "mag.jump_max",        "-",           INT,  0.0f, 1000.0f, 3.0f, "consecutive spikes after which the new level is taken as real (a step, not a spike)") \
    X(gyro_bias_x,       "gyro.bias_x",         "rad/s",       REAL, -0.1f, 0.1f, 0.0f, "ground-calibrated gyro bias x") \
    X(gyro_bias_y,       "gyro.bias_y",         "rad/s",       REAL, -0.1f, 0.1f, 0.0f, "gyro bias y") \
    X(gyro_bias_z,       "gyro.bias_z",         "rad/s",       REAL, -0.1f, 0.1f, 0.0f, "gyro bias z") \
    X(gyro_tau_s,        "gyro.tau_s",          "s",           REAL, 0.0f, 100.0f, 0.0f, "gyro low-pass time constant (0 = off)") \
    X(gyro_max_repeats,  "gyro.max_repeats",    "-",           INT,  0.0f, 1e6f, 300.0f, "the same for the gyro: 300 cycles = 30 s.  A real gyro at rest repeats all three axes bit for bit with p ~ 1e-4 a cycle (noise 6 LSB); the noise-free paper000_fig2 gyro repeats up to 10-15 s at rest: 2x margin (0 = off)") \
    X(gyro_range_rad_s,  "gyro.range_rad_s",    "rad/s",       REAL, 0.01f, 20.0f, 2.0f, "largest accepted |rate component|") \
    X(mtq_period_s,      "mtq.period_s",        "s",           REAL, 0.01f, 60.0f, 1.0f, "magnetic period: clean magnetometer sample, coils on, coils off (>= cycle.period_s)") \
    X(mtq_settle_s,      "mtq.settle_s",        "s",           REAL, 0.0f, 10.0f, 0.1f, "coils-off time before the magnetometer sample (>= 5 L/R of the rods: 20 ms)") \
    X(mtq_on_frac_max,   "mtq.on_frac_max",     "-",           REAL, 0.0f, 1.0f, 0.9f, "largest fraction of the period the coils are on") \
    X(mtq_avg_comp,      "mtq.avg_comp",        "-",           BOOL, 0.0f, 1.0f, 1.0f, "1: scale the dipole by period/on-time so the period-mean torque is the law's") \
    X(coil_gain_x,       "coil.gain_x",         "A*m^2/A",     REAL, 0.1f, 1e4f, 16.0f, "coil x dipole per ampere (plant sim/plant/coils.h)") \
    X(coil_gain_y,       "coil.gain_y",         "A*m^2/A",     REAL, 0.1f, 1e4f, 16.0f, "coil y dipole per ampere (plant sim/plant/coils.h)") \
    X(coil_gain_z,       "coil.gain_z",         "A*m^2/A",     REAL, 0.1f, 1e4f, 16.0f, "coil z dipole per ampere (plant sim/plant/coils.h)") \
    X(coil_res_x,        "coil.res_x",          "ohm",         REAL, 0.1f, 1e4f, 25.0f, "coil x resistance") \
    X(coil_res_y,        "coil.res_y",          "ohm",         REAL, 0.1f, 1e4f, 25.0f, "coil y resistance") \
    X(coil_res_z,        "coil.res_z",          "ohm",         REAL, 0.1f, 1e4f, 25.0f, "coil z resistance") \
    X(coil_v_supply,     "coil.v_supply",       "V",           REAL, 0.5f, 100.0f, 12.0f, "H-bridge supply voltage") \
    X(coil_duty_max,     "coil.duty_max",       "-",           REAL, 0.01f, 1.0f, 1.0f, "PWM duty limit") \
    X(coil_deadband,     "coil.deadband",       "-",           REAL, 0.0f, 0.5f, 0.0005f, "|duty| below this is commanded 0 (one CAN duty LSB; 0.005 left a 3 deg dead zone in law 7)") \
    X(coil_m_max,        "coil.m_max",          "A*m^2",       REAL, 0.01f, 1000.0f, 7.0f, "per-axis dipole limit used by every law (paper 000: 7)") \
    X(coil_fault_tol_A,  "coil.fault_tol_A",    "A",           REAL, 0.001f, 10.0f, 0.05f, "TCU current vs command mismatch tolerance") \
    X(coil_fault_s,      "coil.fault_s",        "s",           REAL, 0.1f, 3600.0f, 3.0f, "mismatch this long = actuator fault") \
    X(bdot_gain,         "bdot.gain",           "N*m*s",       REAL, 0.0f, 1000.0f, 0.0f, "B-dot k; 0 = Avanzini-Giulietti 2 w0 (1 + sin xi_m) J_min") \
    X(bdot_xi_m_deg,     "bdot.xi_m_deg",       "deg",         REAL, 0.0f, 90.0f, 80.0f, "orbit inclination to the geomagnetic equator (for the gain formula)") \
    X(bdot_tau_s,        "bdot.tau_s",          "s",           REAL, 0.0f, 100.0f, 2.0f, "low-pass on the field-direction derivative") \
    X(bdot_law,          "bdot.law",            "-",           INT,  0.0f, 1.0f, 0.0f, "0 continuous, 1 on/off switching (paper 000)") \
    X(bdot_deadband,     "bdot.deadband",       "1/s",         REAL, 0.0f, 1.0f, 1e-4f, "switching law deadband on |db_i/dt|") \
    X(bdot_sat_mode,     "bdot.sat_mode",       "-",           INT,  0.0f, 1.0f, 0.0f, "0 scale the vector (keeps direction), 1 clip per axis") \
    X(sc_j_xx,           "sc.j_xx",             "kg*m^2",      REAL, 1e-3f, 1e5f, 20.0f, "inertia xx (paper 000: 20)") \
    X(sc_j_yy,           "sc.j_yy",             "kg*m^2",      REAL, 1e-3f, 1e5f, 20.0f, "inertia yy") \
    X(sc_j_zz,           "sc.j_zz",             "kg*m^2",      REAL, 1e-3f, 1e5f, 20.0f, "inertia zz") \
    X(sc_j_xy,           "sc.j_xy",             "kg*m^2",      REAL, -1e4f, 1e4f, 0.0f, "product of inertia xy (J_xy of the tensor)") \
    X(sc_j_xz,           "sc.j_xz",             "kg*m^2",      REAL, -1e4f, 1e4f, 0.0f, "product of inertia xz") \
    X(sc_j_yz,           "sc.j_yz",             "kg*m^2",      REAL, -1e4f, 1e4f, 0.0f, "product of inertia yz") \
    X(magctrl_k_s,       "magctrl.k_s",         "N*m",         REAL, 0.0f, 10.0f, 1.5e-5f, "law (7) attitude gain; paper 000 prints 0.004, which tumbles (test_closed_loop)") \
    X(magctrl_k_w,       "magctrl.k_w",         "N*m*s",       REAL, 0.0f, 100.0f, 0.1f, "law (7) rate gain (paper 000 prints 0.01)") \
    X(point_k_s,         "point.k_s",           "N*m",         REAL, 0.0f, 100.0f, 0.1f, "law (6) attitude gain (wheels; J = 70: w_n = 0.05 rad/s)") \
    X(point_k_w,         "point.k_w",           "N*m*s",       REAL, 0.0f, 1000.0f, 5.0f, "law (6) rate gain (wheels; J = 70: damping 0.7)") \
    X(point_torque_max,  "point.torque_max",    "N*m",         REAL, 1e-4f, 10.0f, 0.05f, "law (6) per-axis torque limit") \
    X(unload_k,          "unload.k",            "1/s",         REAL, 0.0f, 1.0f, 0.002f, "wheel unloading gain") \
    X(unload_h_x,        "unload.h_x",          "N*m*s",       REAL, -100.0f, 100.0f, 0.0f, "target wheel momentum x") \
    X(unload_h_y,        "unload.h_y",          "N*m*s",       REAL, -100.0f, 100.0f, 0.0f, "target wheel momentum y") \
    X(unload_h_z,        "unload.h_z",          "N*m*s",       REAL, -100.0f, 100.0f, 0.0f, "target wheel momentum z") \
    X(unload_deadband,   "unload.deadband",     "N*m*s",       REAL, 0.0f, 100.0f, 0.01f, "|dh| below this: no unloading") \
    X(wheel_i_m,         "wheel.i_m",           "kg*m^2",      REAL, 1e-6f, 10.0f, 0.15f, "wheel axial inertia I_M (paper 001: 0.15)") \
    X(wheel_t_g,         "wheel.t_g",           "s",           REAL, 0.01f, 100.0f, 3.33f, "motor time constant T_g (paper 001: 3.33)") \
    X(wheel_mu,          "wheel.mu",            "rad/s/V",     REAL, 0.01f, 1e4f, 26.17994f, "speed gain mu (6000 rpm no-load at 24 V; paper 001 omits it)") \
    X(wheel_u_max,       "wheel.u_max",         "V",           REAL, 0.1f, 48.0f, 24.0f, "voltage limit U_ms (paper 001: 24)") \
    X(wheel_speed_max,   "wheel.speed_max",     "rad/s",       REAL, 1.0f, 2e4f, 628.3185f, "wheel speed limit (6000 rpm)") \
    X(wheel_k_h,         "wheel.k_h",           "1/s",         REAL, 0.0f, 10.0f, 0.5f, "momentum tracking gain: rejects bearing friction and motor-model error (0 = open loop)") \
    X(wheel_h_err_max,   "wheel.h_err_max",     "N*m*s",       REAL, 0.001f, 100.0f, 0.5f, "momentum tracking error clamp (anti wind-up)") \
    X(slew_rate_max,     "slew.rate_max",       "rad/s",       REAL, 1e-4f, 1.0f, 0.08f, "slew rate limit phi'_m (paper 001: 0.08)") \
    X(slew_axis_x,       "slew.axis_x",         "-",           REAL, -1.0f, 1.0f, 1.0f, "slew/point target: Euler axis x (body rotated about it from O; normalized)") \
    X(slew_axis_y,       "slew.axis_y",         "-",           REAL, -1.0f, 1.0f, 0.0f, "target Euler axis y") \
    X(slew_axis_z,       "slew.axis_z",         "-",           REAL, -1.0f, 1.0f, 0.0f, "target Euler axis z") \
    X(slew_angle_deg,    "slew.angle_deg",      "deg",         REAL, -180.0f, 180.0f, 0.0f, "target rotation angle from O about the axis (paper 001 example: 100)") \
    X(slew_u_margin,     "slew.u_margin",       "-",           REAL, 0.0f, 0.85f, 0.05f, "voltage fraction kept for feedback when planning") \
    X(slew_k_rate,       "slew.k_rate",         "-",           REAL, 0.01f, 1.0f, 0.5f, "fraction of the rate error removed per cycle") \
    X(slew_k_att,        "slew.k_att",          "1/s",         REAL, 0.0f, 10.0f, 1.0f, "attitude error to rate command gain") \
    X(slew_done_deg,     "slew.done_deg",       "deg",         REAL, 0.01f, 30.0f, 0.2f, "slew done when the attitude error is below") \
    X(slew_att_err_max,  "slew.att_err_max",    "rad",         REAL, 0.001f, 3.2f, 0.2f, "attitude error used by the slew feedback is clamped to this") \
    X(slew_hdot_max,     "slew.hdot_max",       "N*m",         REAL, 0.0f, 100.0f, 0.0f, "wheel torque limit for planning (0 = the paper's unlimited model)") \
    X(slew_brake,        "slew.brake",          "-",           INT,  0.0f, 1.0f, 0.0f, "0 mirrored braking (paper 2.5), 1 bang braking") \
    X(slew_accel_min_s,  "slew.accel_min_s",    "s",           REAL, 0.0f, 10.0f, 0.4f, "shortest acceleration segment (4 cycles: the 10 Hz hold overshot phi'_m at t1 = 0.16 s)") \
    X(att_ext_bias,      "att.ext_bias",        "-",           BOOL, 0.0f, 1.0f, 1.0f, "1: with an external attitude, take the gyro bias from the estimator when it agrees within 5 deg; 0: raw gyro (ideal-gyro controller-only runs)") \
    X(slew_done_rate,    "slew.done_rate",      "rad/s",       REAL, 1e-5f, 0.1f, 3.49e-4f, "... and the rate error is below (0.02 deg/s)") \
    X(mode_rate_low_deg_s, "mode.rate_low_deg_s", "deg/s",       REAL, 0.01f, 10.0f, 0.3f, "DETUMBLE -> STABILIZE below this |omega| (paper: 0.1-0.5)") \
    X(mode_rate_high_deg_s, "mode.rate_high_deg_s", "deg/s",       REAL, 0.02f, 20.0f, 0.6f, "STABILIZE/POINT -> DETUMBLE above this (hysteresis)") \
    X(mode_dwell_s,      "mode.dwell_s",        "s",           REAL, 0.0f, 36000.0f, 60.0f, "a rate condition must hold this long") \
    X(mode_auto,         "mode.auto",           "-",           BOOL, 0.0f, 1.0f, 1.0f, "1: autonomous transitions; 0: ground commands only (faults still fall back)") \
    X(mode_safe_hold_s,  "mode.safe_hold_s",    "s",           REAL, 0.0f, 36000.0f, 10.0f, "time in SAFE after boot before DETUMBLE (auto)") \
    X(mode_est_loss_s,   "mode.est_loss_s",     "s",           REAL, 0.0f, 36000.0f, 30.0f, "attitude invalid this long in STABILIZE/SLEW/POINT = divergence") \
    X(mode_tt_mode,      "mode.tt_mode",        "-",           INT,  -1.0f, (float)(ADCS_MODE_COUNT - 1), -1.0f, "time-tagged mode command (an AdcsMode; -1 = none), e.g. a stored SLEW") \
    X(mode_tt_t_s,       "mode.tt_t_s",         "s",           REAL, 0.0f, 1e9f, 0.0f, "on-board time of the time-tagged command; retried every 10 s (10 tries) if refused") \
    X(orbit_sma_m,       "orbit.sma_m",         "m",           REAL, 6.5e6f, 5e7f, 6.921e6f, "semi-major axis (paper 000: 550 km altitude)") \
    X(orbit_ecc,         "orbit.ecc",           "-",           REAL, 0.0f, 0.9f, 0.0f, "eccentricity") \
    X(orbit_inc_deg,     "orbit.inc_deg",       "deg",         REAL, 0.0f, 180.0f, 90.0f, "inclination") \
    X(orbit_raan_deg,    "orbit.raan_deg",      "deg",         REAL, -360.0f, 360.0f, 0.0f, "RAAN at epoch") \
    X(orbit_argp_deg,    "orbit.argp_deg",      "deg",         REAL, -360.0f, 360.0f, 0.0f, "argument of perigee at epoch") \
    X(orbit_ma0_deg,     "orbit.ma0_deg",       "deg",         REAL, -360.0f, 360.0f, 0.0f, "mean anomaly at epoch") \
    X(orbit_j2,          "orbit.j2",            "-",           BOOL, 0.0f, 1.0f, 1.0f, "1: J2 secular rates in the propagator") \
    X(orbit_epoch_jd_day, "orbit.epoch_jd_day",  "day",         INT,  2.4e6f, 2.6e6f, 2461041.0f, "epoch Julian date, whole days (float keeps days exactly)") \
    X(orbit_epoch_jd_frac, "orbit.epoch_jd_frac", "day",         REAL, 0.0f, 1.0f, 0.5f, "epoch Julian date, fraction (2461041.5 = 2026-01-01 0h UTC)") \
    X(orbit_epoch_t_s,   "orbit.epoch_t_s",     "s",           REAL, 0.0f, 1e9f, 0.0f, "on-board clock at the epoch") \
    X(est_sigma_mag_T,   "est.sigma_mag_T",     "T",           REAL, 1e-10f, 1e-4f, 1e-7f, "magnetometer noise 1 sigma (after calibration)") \
    X(est_sigma_model_T, "est.sigma_model_T",   "T",           REAL, 1e-10f, 1e-4f, 1.5e-7f, "on-board field model error 1 sigma") \
    X(est_sigma_sun_rad, "est.sigma_sun_rad",   "rad",         REAL, 1e-5f, 1.0f, 0.0087266f, "sun sensor noise 1 sigma (0.5 deg)") \
    X(est_gyro_arw,      "est.gyro_arw",        "rad/sqrt(s)", REAL, 1e-8f, 1e-1f, 4.4e-5f, "gyro angle random walk") \
    X(est_gyro_rrw,      "est.gyro_rrw",        "rad/s^1.5",   REAL, 1e-12f, 1e-2f, 3e-7f, "gyro rate random walk") \
    X(est_gate_chi2,     "est.gate_chi2",       "-",           REAL, 1.0f, 1000.0f, 16.3f, "innovation gate, chi^2 3 dof (99.9 %)") \
    X(est_tau_model_s,   "est.tau_model_s",     "s",           REAL, 0.0f, 36000.0f, 60.0f, "correlation time of the field-model error along the orbit (first-order Gauss-Markov)") \
    X(est_sigma_att0_rad, "est.sigma_att0_rad",  "rad",         REAL, 1e-4f, 1.0f, (5.0f * ADCS_PI_F / 180.0f), "initial attitude sigma per axis after TRIAD (5 deg)") \
    X(est_sigma_bias0,   "est.sigma_bias0",     "rad/s",       REAL, 1e-7f, 0.1f, (0.2f * ADCS_PI_F / 180.0f), "initial gyro-bias sigma per axis (0.2 deg/s)") \
    X(est_gate_warmup_s, "est.gate_warmup_s",   "s",           REAL, 0.0f, 3600.0f, 30.0f, "after an initialization the gate is not enforced (a large initial error would gate good data)") \
    X(est_mag_min_T,     "est.mag_min_T",       "T",           REAL, 1e-8f, 1e-4f, 5e-6f, "|B| below which the magnetometer is not used") \
    X(est_dt_max_s,      "est.dt_max_s",        "s",           REAL, 0.01f, 60.0f, 5.0f, "a longer gap between cycles re-initializes the filter") \
    X(est_triad_min_sin, "est.triad_min_sin",   "-",           REAL, 0.01f, 0.99f, 0.17f, "TRIAD refuses sun and field closer than asin of this (~10 deg)") \
    X(est_valid_sigma_rad, "est.valid_sigma_rad", "rad",         REAL, 1e-4f, 3.2f, (2.0f * ADCS_PI_F / 180.0f), "attitude valid while every attitude sigma is below (2 deg)") \
    X(est_diverge_sigma_rad, "est.diverge_sigma_rad", "rad",         REAL, 1e-3f, 3.2f, (45.0f * ADCS_PI_F / 180.0f), "an attitude sigma above this is a divergence (45 deg)") \
    X(est_diverge_rejects, "est.diverge_rejects", "-",           INT,  1.0f, 65535.0f, 100.0f, "consecutive gated-out measurements that are a divergence") \
    X(slew_rate_mean,    "slew.rate_mean",      "-",           BOOL, 0.0f, 1.0f, 1.0f, "1: the gyro rate is the mean over the last cycle (integrating gyro, the plant's); the slew loop compares it with the reference's mean") \
    X(slew_rotor_coupling, "slew.rotor_coupling", "-",           BOOL, 0.0f, 1.0f, 1.0f, "1: the motor torque drives the rotor absolute rate (body rate couples into the wheel equation; the plant model); 0: the paper eq. 2.3 relative-speed model") \
    X(wheel_fault_s,     "wheel.fault_s",       "s",           REAL, 0.0f, 600.0f, 2.0f, "wheel response check window: each tachometer against the motor model driven by the commanded voltage (coasting: speed held) over this long (0 = off)") \
    X(wheel_fault_tol,   "wheel.fault_tol",     "rad/s",       REAL, 0.01f, 1e4f, 10.0f, "... a window whose |measured - model| exceeds this plus wheel.fault_frac of the model's own change is a wheel fault (a good window clears it)") \
    X(wheel_fault_frac,  "wheel.fault_frac",    "-",           REAL, 0.0f, 10.0f, 0.5f, "... fraction of the model's speed change tolerated (motor-model error, telemetry latency)") \
    X(tcu_loss_s,        "tcu.loss_s",          "s",           REAL, 0.05f, 3600.0f, 1.0f, "TCU telemetry (ADCS_IN_TCU) absent this long, after it was once present, = TCU lost: SAFE until it is back") \
    X(mag_norm_tol_T,    "mag.norm_tol_T",      "T",           REAL, 0.0f, 1e-4f, 0.0f, "magnetometer norm against the on-board field model: | |B_meas| - |B_model| | above this for mag.norm_s = magnetometer bias (0 = off)") \
    X(mag_norm_s,        "mag.norm_s",          "s",           REAL, 0.0f, 36000.0f, 30.0f, "... persistence of the norm residual to raise, and of its absence to clear") \
    X(frame_lab,         "frame.lab",           "-",           BOOL, 0.0f, 1.0f, 0.0f, "1: on a ground test stand (paper 000): the reference frame is the fixed lab frame (omega0 = 0; the target attitude is the stand's reference heading), the attitude comes only from the external source (the stand's angle encoder, ADCS_IN_ATT_EXT: the estimator's orbit and field model do not apply) and the field-norm check compares with frame.lab_field_T") \
    X(frame_lab_field_T, "frame.lab_field_T",   "T",           REAL, 0.0f, 1e-4f, 0.0f, "frame.lab: |B| of the lab field for the norm check (the site's; 0 = no lab field known: the check is off)") \
    X(coil_axes,         "coil.axes",           "-",           INT,  1.0f, 7.0f, 7.0f, "magnetorquers fitted: bit 0 body x, bit 1 y, bit 2 z (paper 000's stand model: 1, one coil along x); every law's dipole is commanded 0 on an axis not fitted")

typedef struct {
#define ADCS_PARAM_FIELD(f, n, u, k, lo, hi, d, doc) float f;
    ADCS_PARAM_TABLE(ADCS_PARAM_FIELD)
#undef ADCS_PARAM_FIELD
} AdcsParams;

/** One row of the table (for ground tools, the SIL and telemetry dumps). */
/** What a value may be: any real in [min, max]; a whole number; 0 or 1. */
typedef enum { ADCS_PARAM_REAL = 0, ADCS_PARAM_INT, ADCS_PARAM_BOOL } AdcsParamKind;

typedef struct {
    const char *name;
    const char *units;
    AdcsParamKind kind;
    float       min, max, def;
    size_t      offset; /**< of the float in AdcsParams */
    const char *doc;
} AdcsParamInfo;

/** Why a set was refused.  name points into the table (static storage), or for an unknown
 *  name at the caller's string. */
typedef struct {
    AdcsStatus  code;   /**< ADCS_OK, ADCS_E_PARAM (unknown name / cross-check), ADCS_E_RANGE, ADCS_E_NONFINITE */
    const char *name;   /**< offending parameter */
    float       value;  /**< offending value */
    const char *why;    /**< short reason (static string) */
} AdcsParamError;

void  adcs_params_default(AdcsParams *p);
/** Whole-set check: every value finite and in range, then the cross-checks. */
AdcsStatus adcs_params_validate(const AdcsParams *p, AdcsParamError *err);
/** Sets one value by name after its own range check (the whole set is not re-checked:
 *  call adcs_params_validate, or use adcs_app_set_param which does both). */
AdcsStatus adcs_params_set(AdcsParams *p, const char *name, float value, AdcsParamError *err);
AdcsStatus adcs_params_get(const AdcsParams *p, const char *name, float *value);
int                  adcs_params_count(void);
const AdcsParamInfo *adcs_params_info(int index);        /**< NULL out of range */
const AdcsParamInfo *adcs_params_find(const char *name); /**< NULL if unknown */
/** Table index of a parameter (the row adcs_params_info returns; a stable number for
 *  telemetry, e.g. which parameter a refused set named), -1 if unknown. */
int                  adcs_params_index(const char *name);

/** A validated BOOL value as a bool; a validated INT value as an unsigned count. */
static inline bool     adcs_param_flag(float v) { return v > 0.5f; } /* validated: 0 or 1 */
static inline uint32_t adcs_param_count(float v) { return v > 0.0f ? (uint32_t)v : 0u; }

/** Derived values used by several modules. */
float adcs_params_orbit_rate(const AdcsParams *p);   /**< [rad/s] sqrt(mu / a^3) */
float adcs_params_bdot_gain(const AdcsParams *p);    /**< [N*m*s] bdot.gain or the formula */
/** The on-board propagator's elements from the orbit.* parameters (the epoch truncated to
 *  whole seconds of the day, the on-board clock at it to whole seconds). */
void  adcs_params_est_orbit(const AdcsParams *p, EstOrbitParams *o);

#endif
