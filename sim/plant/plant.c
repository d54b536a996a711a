/* The plant aggregate: orbit, field, coupled physics (body + wheels + coils + disturbances),
 * sensors.  See plant.h and plant_config.h.
 *
 * Field and position are evaluated once per step and held over the RK4 stages (physics.h
 * rotates the held b_N into body axes at every stage with the stage attitude, so the
 * attitude coupling stays inside the step).  Holding them at the step MIDPOINT makes the
 * hold error second order in dt (the error of a start-of-step hold is first order); at
 * 550 km the field direction turns ~2 omega0 = 2.2e-3 rad/s, i.e. 1e-5 rad over a 10 ms
 * step.  Measured cost in accuracy: tests/unit/sim/test_plant.c and tools/c/bench/bench_plant.c.
 */
#include "plant/plant_config.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plant/atmosphere.h"
#include "plant/orbit_cowell.h"
#include "plant/sun.h"

#define PLANT_PI 3.14159265358979323846
/* C99 will not pass double[3][3] to a const double[3][3] parameter without a cast. */
#define CM(x) ((const double(*)[3])(x))

/* ---------------------------------------------------------------- small helpers */
static void m3_mul(const double a[3][3], const double b[3][3], double out[3][3])
{
    double r[3][3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    memcpy(out, r, sizeof r);
}

static void m3_mul_bt(const double a[3][3], const double b[3][3], double out[3][3])
{
    double r[3][3]; /* a b^T */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r[i][j] = a[i][0] * b[j][0] + a[i][1] * b[j][1] + a[i][2] * b[j][2];
        }
    }
    memcpy(out, r, sizeof r);
}

/* Passive DCM -> scalar-first quaternion (Shepperd: pick the largest pivot), the inverse of
 * dq_to_dcm in dynamics.h. */
static void dcm_to_quat(const double d[3][3], double q[4])
{
    double tr = d[0][0] + d[1][1] + d[2][2];
    double c[4] = {1.0 + tr, 1.0 + 2.0 * d[0][0] - tr, 1.0 + 2.0 * d[1][1] - tr,
                   1.0 + 2.0 * d[2][2] - tr};
    int k = 0;
    for (int i = 1; i < 4; i++) {
        if (c[i] > c[k]) {
            k = i;
        }
    }
    double s = 2.0 * sqrt(c[k]);
    /* passive: d = R^T of the active rotation, so off-diagonal differences swap sign */
    double w_x = d[1][2] - d[2][1], w_y = d[2][0] - d[0][2], w_z = d[0][1] - d[1][0];
    double xy = d[0][1] + d[1][0], xz = d[0][2] + d[2][0], yz = d[1][2] + d[2][1];
    switch (k) {
    case 0: q[0] = 0.25 * s; q[1] = w_x / s; q[2] = w_y / s; q[3] = w_z / s; break;
    case 1: q[0] = w_x / s; q[1] = 0.25 * s; q[2] = xy / s; q[3] = xz / s; break;
    case 2: q[0] = w_y / s; q[1] = xy / s; q[2] = 0.25 * s; q[3] = yz / s; break;
    default: q[0] = w_z / s; q[1] = xz / s; q[2] = yz / s; q[3] = 0.25 * s; break;
    }
    if (q[0] < 0.0) {
        for (int i = 0; i < 4; i++) {
            q[i] = -q[i];
        }
    }
    dq_normalize(q);
}

/* dcm_BO = R1(gamma) R3(beta) R2(alpha) (the papers' y-z-x sequence). */
static void euler_yzx_to_dcm(const double e[3], double d[3][3])
{
    double ca = cos(e[0]), sa = sin(e[0]), cb = cos(e[1]), sb = sin(e[1]);
    double cg = cos(e[2]), sg = sin(e[2]);
    double r[3][3] = {{cb * ca, sb, -cb * sa},
                      {-cg * sb * ca + sg * sa, cg * cb, cg * sb * sa + sg * ca},
                      {sg * sb * ca + cg * sa, -sg * cb, -sg * sb * sa + cg * ca}};
    memcpy(d, r, sizeof r);
}

static void dcm_to_euler_yzx(const double d[3][3], double e[3])
{
    double s = d[0][1] > 1.0 ? 1.0 : (d[0][1] < -1.0 ? -1.0 : d[0][1]);
    e[1] = asin(s);
    e[0] = atan2(-d[0][2], d[0][0]);
    e[2] = atan2(-d[2][1], d[1][1]);
}

static bool finite_n(const double *v, int n)
{
    for (int k = 0; k < n; k++) {
        if (!isfinite(v[k])) {
            return false;
        }
    }
    return true;
}

/* ---------------------------------------------------------------- config */
void plant_config_defaults(PlantConfig *c)
{
    memset(c, 0, sizeof *c);
    c->orbit.a_m = EARTH_R_MEAN_M + 550.0e3;
    c->orbit.e = 0.0;
    c->orbit.i_rad = 0.5 * PLANT_PI;
    c->orbit.model = ORBIT_MODEL_KEPLER;
    orbit_cowell_params_default(&c->orbit.cowell);
    c->orbit.epoch_jd = 2461041.5; /* 2026-01-01 00:00 UTC */
    c->field_model = GEOMAG_IGRF;
    snprintf(c->igrf_path, sizeof c->igrf_path, "%s", "sim/data/igrf14coeffs.txt");
    c->igrf_nmax = GEOMAG_NMAX;
    c->field_b0_T = 3.0e-5; /* textbook 30 uT: |B| = 47 uT over the pole at 550 km */
    c->field_hold = PLANT_HOLD_MIDPOINT;
    c->field_knot_s = 0.1;

    physics_params_default(&c->physics);
    c->supply_V = 12.0;
    c->sun_min_lit = 0.5;
    c->disturb_cd = 2.2; /* free-molecular flat plate, the usual LEO value */
    /* a 1 m cube: 120 kg of uniform density would have the default J = 20 kg m^2 */
    c->body_size_m[0] = c->body_size_m[1] = c->body_size_m[2] = 1.0;
    c->body_c_spec = 0.1;
    c->body_c_diff = 0.2;

    mag_params_defaults(&c->mag);
    /* Field of the three rods at the magnetometer: rods co-located at the centre of mass,
     * sensor 0.7 m away in direction (0.6, 0.64, 0.48); point-dipole field
     * B = mu0/(4 pi r^3) (3 (m.e) e - m), m_j = k_j i_j.  At full current (~0.44 A, 7 A m^2)
     * that is ~4 uT: why the firmware samples in a coils-off window. */
    {
        const double r = 0.7, e[3] = {0.6, 0.64, 0.48};
        double f = 1.0e-7 / (r * r * r);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                c->mag.coil_coupling_T_A[i][j] =
                    f * c->physics.coils[j].k_Am2_per_A * (3.0 * e[i] * e[j] - (i == j ? 1.0 : 0.0));
            }
        }
    }
    gyro_params_defaults(&c->gyro);
    sun_params_defaults(&c->sun);
    tach_params_defaults(&c->tach);
    coil_sense_params_defaults(&c->coil_sense);

    c->stand_enabled = false;
    stand_params_default(&c->stand);
    c->stand_lat_rad = STAND_MOSCOW_LAT_DEG * PLANT_PI / 180.0;
    c->stand_lon_rad = STAND_MOSCOW_LON_DEG * PLANT_PI / 180.0;
    c->stand_alt_m = 150.0;
    c->stand_b_T = STAND_FIELD_T;
    c->stand_decl_rad = STAND_DECLINATION_DEG * PLANT_PI / 180.0;
    c->att_init = PLANT_ATT_EULER_YZX;
    c->q_BO0[0] = 1.0;
    c->rate_frame = PLANT_RATE_REL_ORBIT;
    c->seed = 1;
    c->dt_s = 0.01;
}

#define CFG_FAIL(...)                                  \
    do {                                               \
        snprintf(err, (size_t)err_len, __VA_ARGS__);   \
        return -1;                                     \
    } while (0)

int plant_config_check(const PlantConfig *c, char *err, int err_len)
{
    if (orbit_elements_check(&c->orbit) != 0) {
        CFG_FAIL("orbit: invalid elements (a = %g m, e = %g, i = %g rad, epoch %g JD)",
                 c->orbit.a_m, c->orbit.e, c->orbit.i_rad, c->orbit.epoch_jd);
    }
    if (c->field_model != GEOMAG_PAPER_DIPOLE && c->field_model != GEOMAG_TILTED_DIPOLE &&
        c->field_model != GEOMAG_IGRF) {
        CFG_FAIL("field: unknown model %d", (int)c->field_model);
    }
    if (c->igrf_nmax < 1 || c->igrf_nmax > GEOMAG_NMAX) {
        CFG_FAIL("field: IGRF degree %d outside 1..%d", c->igrf_nmax, GEOMAG_NMAX);
    }
    if (!(isfinite(c->field_b0_T) && c->field_b0_T > 0.0 && c->field_b0_T < 1e-3)) {
        CFG_FAIL("field: paper dipole B0 = %g T outside (0, 1e-3)", c->field_b0_T);
    }
    if (c->field_hold != PLANT_HOLD_MIDPOINT && c->field_hold != PLANT_HOLD_START) {
        CFG_FAIL("field: unknown hold %d", (int)c->field_hold);
    }
    if (!(isfinite(c->field_knot_s) && c->field_knot_s >= 0.0 && c->field_knot_s <= 10.0)) {
        CFG_FAIL("field: interpolation knot spacing %g s outside [0, 10]", c->field_knot_s);
    }
    PhysStatus ps = physics_params_check(&c->physics);
    if (ps != PHYS_OK) {
        CFG_FAIL("physics: %s", phys_status_str(ps));
    }
    if (!(isfinite(c->supply_V) && c->supply_V >= 0.0 && c->supply_V <= 100.0)) {
        CFG_FAIL("coils: supply %g V outside [0, 100]", c->supply_V);
    }
    if (mag_params_check(&c->mag, err, err_len) != 0 ||
        gyro_params_check(&c->gyro, err, err_len) != 0 ||
        sun_params_check(&c->sun, err, err_len) != 0 ||
        tach_params_check(&c->tach, err, err_len) != 0 ||
        fault_list_check_kinds(&c->coil_faults, "coil", SENSOR_FAULT_OPEN, SENSOR_FAULT_OPEN, err,
                               err_len) != 0 ||
        fault_list_check_kinds(&c->wheel_faults, "wheel", SENSOR_FAULT_DEAD, SENSOR_FAULT_DEAD, err,
                               err_len) != 0 ||
        fault_list_check_kinds(&c->tcu_faults, "tcu", SENSOR_FAULT_SILENT, SENSOR_FAULT_RESET, err,
                               err_len) != 0) {
        return -1;
    }
    if (!(isfinite(c->coil_sense.noise_A) && c->coil_sense.noise_A >= 0.0 &&
          isfinite(c->coil_sense.lsb_A) && c->coil_sense.lsb_A >= 0.0)) {
        CFG_FAIL("coil sense: noise and lsb must be finite and >= 0");
    }
    if (!(c->sun_min_lit > 0.0 && c->sun_min_lit <= 1.0)) {
        CFG_FAIL("sun: minimum lit fraction %g outside (0, 1]", c->sun_min_lit);
    }
    if (!(isfinite(c->disturb_cd) && c->disturb_cd >= 0.0 && c->disturb_cd <= 10.0)) {
        CFG_FAIL("disturb: drag coefficient %g outside [0, 10]", c->disturb_cd);
    }
    if (!finite_n(c->body_size_m, 3) || !finite_n(c->body_box_centre_m, 3) ||
        !(c->body_size_m[0] >= 0.0 && c->body_size_m[1] >= 0.0 && c->body_size_m[2] >= 0.0)) {
        CFG_FAIL("body: box size must be finite and >= 0, its centre finite");
    }
    if (!(c->body_c_spec >= 0.0 && c->body_c_diff >= 0.0 && c->body_c_spec + c->body_c_diff <= 1.0)) {
        CFG_FAIL("body: reflectivities specular %g + diffuse %g must be >= 0 and sum to <= 1",
                 c->body_c_spec, c->body_c_diff);
    }
    if (c->att_init != PLANT_ATT_EULER_YZX && c->att_init != PLANT_ATT_QUAT_BO) {
        CFG_FAIL("init: unknown attitude form %d", (int)c->att_init);
    }
    if (!finite_n(c->q_BO0, 4) || !finite_n(c->euler_yzx0, 3)) {
        CFG_FAIL("init: non-finite initial attitude");
    }
    if (c->att_init == PLANT_ATT_QUAT_BO) {
        double n = sqrt(c->q_BO0[0] * c->q_BO0[0] + c->q_BO0[1] * c->q_BO0[1] +
                        c->q_BO0[2] * c->q_BO0[2] + c->q_BO0[3] * c->q_BO0[3]);
        if (fabs(n - 1.0) > 1e-6) {
            CFG_FAIL("init: q_BO has norm %.9g (must be 1 within 1e-6)", n);
        }
    }
    if (c->rate_frame != PLANT_RATE_REL_ORBIT && c->rate_frame != PLANT_RATE_INERTIAL) {
        CFG_FAIL("init: unknown rate frame %d", (int)c->rate_frame);
    }
    if (!finite_n(c->omega0_B, 3) || !finite_n(c->wheel_h0, 3)) {
        CFG_FAIL("init: non-finite initial rate or wheel momentum");
    }
    if (!c->physics.wheels_present &&
        (c->wheel_h0[0] != 0.0 || c->wheel_h0[1] != 0.0 || c->wheel_h0[2] != 0.0)) {
        CFG_FAIL("init: wheel momentum given but the spacecraft has no wheels");
    }
    if (c->stand_enabled) {
        const double v[] = {c->stand_lat_rad, c->stand_lon_rad, c->stand_alt_m, c->stand_b_T,
                            c->stand_decl_rad, c->stand_phi0_rad, c->stand_phidot0_rad_s};
        if (!finite_n(v, 7) || fabs(c->stand_lat_rad) > 0.5 * PLANT_PI || !(c->stand_b_T > 0.0)) {
            CFG_FAIL("stand: site, field or initial state out of range");
        }
        if (c->physics.inertia_B[1][2] != 0.0) {
            CFG_FAIL("stand: the stand model has no J_yz product of inertia (set it to 0)");
        }
        double n = sqrt(c->stand.n_B[0] * c->stand.n_B[0] + c->stand.n_B[1] * c->stand.n_B[1] +
                        c->stand.n_B[2] * c->stand.n_B[2]);
        if (!(fabs(n - 1.0) <= 1e-6)) {
            CFG_FAIL("stand: suspension axis must be a unit vector (norm %g)", n);
        }
    }
    if (!(isfinite(c->dt_s) && c->dt_s > 0.0 && c->dt_s <= 1.0)) {
        CFG_FAIL("run: plant step %g s outside (0, 1]", c->dt_s);
    }
    return 0;
}

/* ---------------------------------------------------------------- init */
static void field_at(const Plant *p, double t_s, OrbitSample *os, double b_N[3])
{
    /* The propagator's only mutable part is the Cowell grid cache, whose sample at t is a
     * function of t alone: the plant stays logically const (p is never a const object). */
    orbit_propagate((OrbitPropagator *)&p->orb, t_s, os);
    geomag_field_N(&p->field, &p->cfg.orbit, os, b_N);
}

static void dcm_BN_of(const Plant *p, double d[3][3])
{
    dq_to_dcm(p->st.q_BN, d);
}

/* The precise Sun (246 VSOP87 terms) is evaluated exactly on knots PLANT_SUN_KNOT_S apart and
 * interpolated linearly in between: the Earth-Sun vector bends by r w^2 = 6e-3 m/s^2, so the
 * chord's error is h^2/8 6e-3 = 3 m in 1.5e11 m (2e-11 rad), and the plant step no longer pays
 * for the series (test_plant.c compares with the exact value). */
#define PLANT_SUN_KNOT_S 60.0

static void sun_position_exact(const Plant *p, double t, double r_sun_N[3])
{
    sun_position_precise_N(p->cfg.orbit.epoch_jd + t / 86400.0, r_sun_N);
}

/* Makes the precise Sun's knots bracket t (non-const callers: the step and the sensors). */
static void sun_knots_refresh(Plant *p, double t)
{
    if (!p->cfg.sun_precise) {
        return;
    }
    double ta = floor(t / PLANT_SUN_KNOT_S) * PLANT_SUN_KNOT_S;
    if (p->sun_knots_valid && ta == p->sun_knot_t[0]) {
        return;
    }
    if (p->sun_knots_valid && ta == p->sun_knot_t[1]) {
        p->sun_knot_t[0] = p->sun_knot_t[1];
        memcpy(p->sun_knot_r[0], p->sun_knot_r[1], sizeof p->sun_knot_r[0]);
    } else {
        p->sun_knot_t[0] = ta;
        sun_position_exact(p, ta, p->sun_knot_r[0]);
    }
    p->sun_knot_t[1] = ta + PLANT_SUN_KNOT_S;
    sun_position_exact(p, p->sun_knot_t[1], p->sun_knot_r[1]);
    p->sun_knots_valid = true;
}

/* The Sun seen from r_N at t: unit direction s_N, Earth-to-Sun vector r_sun_N [m], and the lit
 * fraction (cylinder: 0 or 1).  The default (Almanac, cylinder) takes the same calls in the
 * same order as before the precise Sun existed, so its outputs are unchanged. */
static double sun_seen(const Plant *p, double t, const double r_N[3], double s_N[3],
                       double r_sun_N[3])
{
    double jd = p->cfg.orbit.epoch_jd + t / 86400.0;
    if (p->cfg.sun_precise) {
        if (p->sun_knots_valid && t >= p->sun_knot_t[0] && t <= p->sun_knot_t[1]) {
            double w = (t - p->sun_knot_t[0]) / PLANT_SUN_KNOT_S;
            for (int k = 0; k < 3; k++) {
                r_sun_N[k] = p->sun_knot_r[0][k] + w * (p->sun_knot_r[1][k] - p->sun_knot_r[0][k]);
            }
        } else {
            sun_position_precise_N(jd, r_sun_N);
        }
        double d[3] = {r_sun_N[0] - r_N[0], r_sun_N[1] - r_N[1], r_sun_N[2] - r_N[2]};
        double n = dv3_norm(d);
        for (int k = 0; k < 3; k++) {
            s_N[k] = d[k] / n;
        }
    } else {
        sun_direction_N(jd, s_N);
        sun_position_N(jd, r_sun_N);
    }
    if (p->cfg.shadow_conical) {
        return sun_lit_fraction(r_N, r_sun_N);
    }
    return sun_in_eclipse(r_N, s_N) ? 0.0 : 1.0;
}

/* SRP and drag torques [N m] in body axes at t for the orbit sample os and the body attitude
 * dcm_BN; lit gets the lit fraction (1 when SRP is off). */
static void env_torques(const Plant *p, double t, const OrbitSample *os,
                        const double dcm_BN[3][3], double tau_srp[3], double tau_aero[3],
                        double *lit)
{
    const PlantConfig *c = &p->cfg;
    tau_srp[0] = tau_srp[1] = tau_srp[2] = 0.0;
    tau_aero[0] = tau_aero[1] = tau_aero[2] = 0.0;
    *lit = 1.0;
    if (c->disturb_srp) {
        double s_N[3], r_sun[3], s_B[3];
        *lit = sun_seen(p, t, os->r_N, s_N, r_sun);
        double d[3] = {r_sun[0] - os->r_N[0], r_sun[1] - os->r_N[1], r_sun[2] - os->r_N[2]};
        double au = SUN_AU_M / dv3_norm(d);
        dm3_mulv(dcm_BN, s_N, s_B);
        disturb_srp(p->plates, DISTURB_MAX_PLATES, s_B, DISTURB_SRP_P_1AU * au * au * *lit, NULL,
                    tau_srp);
    }
    if (c->disturb_aero) {
        /* the atmosphere turns with the Earth: v_rel = v - omega_E x r (N's z is the pole) */
        double v_rel[3] = {os->v_N[0] + EARTH_OMEGA_RAD_S * os->r_N[1],
                           os->v_N[1] - EARTH_OMEGA_RAD_S * os->r_N[0], os->v_N[2]};
        double v_B[3];
        dm3_mulv(dcm_BN, v_rel, v_B);
        double rho = atmos_density_exponential(orbit_cowell_altitude(os->r_N));
        disturb_aero(p->plates, DISTURB_MAX_PLATES, rho, c->disturb_cd, v_B, NULL, tau_aero);
    }
}

/* ---------------------------------------------------------------- test stand */
static int stand_init(Plant *p, char *err, int err_len)
{
    const PlantConfig *c = &p->cfg;
    StandParams *sp = &p->cfg.stand;
    sp->j_x = c->physics.inertia_B[0][0];
    sp->j_y = c->physics.inertia_B[1][1];
    sp->j_z = c->physics.inertia_B[2][2];
    sp->j_xy = -c->physics.inertia_B[0][1];
    sp->j_xz = -c->physics.inertia_B[0][2];
    sp->coil = c->physics.coils[0];
    sp->l_max_Am2 = c->physics.coils[0].m_max_Am2;
    sp->coil_dynamics = true;
    if (c->field_model == GEOMAG_IGRF) { /* loaded by plant_init */
        stand_site_field(&p->field, c->stand_lat_rad, c->stand_lon_rad, c->stand_alt_m,
                         c->stand_b_T, c->stand_decl_rad, sp->b_L_T, NULL);
    }
    PhysStatus ps = stand_params_check(sp);
    if (ps != PHYS_OK) {
        snprintf(err, (size_t)err_len, "stand: %s", phys_status_str(ps));
        return -1;
    }
    stand_state_init(&p->stand_st, sp, c->stand_phi0_rad, c->stand_phidot0_rad_s);
    p->in.supply_V = c->supply_V;
    mag_reset(&p->mag, c->seed);
    gyro_reset(&p->gyro, c->seed);
    sun_reset(&p->sun, c->seed);
    tach_reset(&p->tach, c->seed);
    coil_sense_reset(&p->coil_sense, c->seed);
    return 0;
}

static void stand_inputs(const Plant *p, StandInputs *in)
{
    memset(in, 0, sizeof *in);
    in->coil_duty = p->in.coil_duty[0];
    in->supply_V = p->in.supply_V;
}

/* Body rate in body axes: the turn plus the Earth's rotation (the lab is not inertial; a
 * gyro sees 15 deg/h). */
static void stand_omega_B(const Plant *p, double phidot, double phi, double w_B[3],
                          bool with_earth)
{
    for (int i = 0; i < 3; i++) {
        w_B[i] = phidot * p->cfg.stand.n_B[i];
    }
    if (with_earth) {
        double d[3][3], we_L[3] = {EARTH_OMEGA_RAD_S * cos(p->cfg.stand_lat_rad), 0.0,
                                   -EARTH_OMEGA_RAD_S * sin(p->cfg.stand_lat_rad)}, we_B[3];
        stand_dcm_bl(&p->cfg.stand, phi, d);
        dm3_mulv(CM(d), we_L, we_B);
        for (int i = 0; i < 3; i++) {
            w_B[i] += we_B[i];
        }
    }
}

static int stand_plant_step(Plant *p)
{
    StandInputs in;
    stand_inputs(p, &in);
    double w0[3], w1[3];
    stand_omega_B(p, p->stand_st.phidot_rad_s, p->stand_st.phi_rad, w0, true);
    PhysStatus s = stand_step(&p->stand_st, &p->cfg.stand, &in, p->cfg.dt_s);
    if (s != PHYS_OK) {
        p->step_errors++;
        return -1;
    }
    stand_omega_B(p, p->stand_st.phidot_rad_s, p->stand_st.phi_rad, w1, true);
    for (int k = 0; k < 3; k++) {
        p->gyro_angle_B[k] += 0.5 * (w0[k] + w1[k]) * p->cfg.dt_s;
    }
    p->gyro_since_s += p->cfg.dt_s;
    p->step_count++;
    return 0;
}

static void stand_sample_sensors(Plant *p, PlantSensors *o)
{
    const double t = plant_time(p);
    double b_B[3], i_A[3] = {p->stand_st.coil_current_A, 0.0, 0.0};
    stand_field_B(&p->cfg.stand, p->stand_st.phi_rad, b_B);
    mag_sample(&p->cfg.mag, &p->mag, t, b_B, i_A, o->mag_B, &o->mag_valid);
    double w[3], dt_g = p->cfg.dt_s;
    if (p->gyro_since_s > 0.0) {
        dt_g = p->gyro_since_s;
        for (int k = 0; k < 3; k++) {
            w[k] = p->gyro_angle_B[k] / dt_g;
        }
    } else {
        stand_omega_B(p, p->stand_st.phidot_rad_s, p->stand_st.phi_rad, w, true);
    }
    gyro_sample(&p->cfg.gyro, &p->gyro, t, dt_g, w, o->gyro_B, &o->gyro_valid);
    memset(p->gyro_angle_B, 0, sizeof p->gyro_angle_B);
    p->gyro_since_s = 0.0;
    double s_B[3] = {1.0, 0.0, 0.0};
    sun_sample(&p->cfg.sun, &p->sun, t, s_B, true, o->sun_B, &o->sun_valid); /* indoors */
    /* The suspension's angle encoder: phi to its resolution, as the attitude from the
     * reference (the firmware's external attitude on a stand). */
    const double lsb = p->cfg.stand_encoder_lsb_rad;
    o->att_valid = lsb > 0.0;
    if (o->att_valid) {
        double r[3][3];
        stand_dcm_br(&p->cfg.stand, lsb * floor(p->stand_st.phi_rad / lsb + 0.5), r);
        dcm_to_quat(CM(r), o->att_q_BO);
    }
    double zero[3] = {0.0, 0.0, 0.0};
    tach_sample(&p->cfg.tach, &p->tach, t, zero, o->wheel_speed, &o->wheel_valid);
    coil_sense_sample(&p->cfg.coil_sense, &p->coil_sense, i_A, o->coil_current);
    o->coil_temp_C[0] = p->stand_st.coil_temp_C;
    o->coil_temp_C[1] = o->coil_temp_C[2] = p->cfg.stand.coil.t_amb_C;
    o->supply_V = p->in.supply_V;
}

static void stand_truth(const Plant *p, PlantTruth *o)
{
    const StandParams *sp = &p->cfg.stand;
    double d[3][3];
    double r[3][3];
    stand_dcm_bl(&p->cfg.stand, p->stand_st.phi_rad, d);
    dcm_to_quat(CM(d), o->q_BN);
    /* The "orbital" frame of a stand is its reference attitude (the body at phi = 0): the
     * attitude error is the turn from it, as the firmware's target. */
    stand_dcm_br(&p->cfg.stand, p->stand_st.phi_rad, r);
    dcm_to_quat(CM(r), o->q_BO);
    dcm_to_euler_yzx(CM(r), o->euler_yzx);
    stand_omega_B(p, p->stand_st.phidot_rad_s, p->stand_st.phi_rad, o->omega_BO_B, false);
    memcpy(o->omega_BN_B, o->omega_BO_B, sizeof o->omega_BN_B);
    stand_field_B(sp, p->stand_st.phi_rad, o->b_B);
    StandInputs in;
    stand_inputs(p, &in);
    o->dipole_B[0] = stand_coil_dipole(sp, &in, &p->stand_st);
    o->coil_current[0] = p->stand_st.coil_current_A;
    dv3_cross(o->dipole_B, o->b_B, o->torque_mag_B);
    /* momentum J omega (relative to the lab), in lab axes */
    double J[3][3] = {{sp->j_x, -sp->j_xy, -sp->j_xz}, {-sp->j_xy, sp->j_y, 0.0},
                      {-sp->j_xz, 0.0, sp->j_z}}, h_B[3];
    dm3_mulv(CM(J), o->omega_BO_B, h_B);
    dm3_tmulv(CM(d), h_B, o->h_total_N);
    o->energy_J = stand_energy(sp, &p->stand_st);
    o->eclipse = true; /* no sun indoors */
}

int plant_init(Plant *p, const PlantConfig *c, char *err, int err_len)
{
    if (p == NULL || c == NULL) {
        snprintf(err, (size_t)err_len, "plant_init: NULL argument");
        return -1;
    }
    if (plant_config_check(c, err, err_len) != 0) {
        return -1;
    }
    memset(p, 0, sizeof *p);
    p->cfg = *c;
    if (orbit_prepare(&c->orbit, &p->orb) != 0) {
        snprintf(err, (size_t)err_len, "orbit: invalid elements");
        return -1;
    }
    if (c->field_model == GEOMAG_PAPER_DIPOLE) {
        geomag_init_paper_dipole(&p->field, c->field_b0_T);
    } else {
        int nmax = c->field_model == GEOMAG_TILTED_DIPOLE ? 1 : c->igrf_nmax;
        char e2[256];
        if (geomag_load_igrf(&p->field, c->igrf_path, jd_to_decimal_year(c->orbit.epoch_jd), nmax,
                             e2, (int)sizeof e2) != 0) {
            snprintf(err, (size_t)err_len, "field: %s", e2);
            return -1;
        }
        p->field.kind = c->field_model;
    }

    disturb_box_plates(c->body_size_m, c->body_box_centre_m, c->body_c_spec, c->body_c_diff,
                       p->plates);
    p->env.srp_on = c->disturb_srp && !c->stand_enabled;
    p->env.aero_on = c->disturb_aero && !c->stand_enabled;
    p->env.min_lit = 1.0;
    if (c->stand_enabled) {
        return stand_init(p, err, err_len);
    }
    OrbitSample os;
    double b_N[3];
    field_at(p, 0.0, &os, b_N);

    double dcm_BO[3][3], dcm_BN[3][3], q_BN[4];
    if (c->att_init == PLANT_ATT_QUAT_BO) {
        dq_to_dcm(c->q_BO0, dcm_BO);
    } else {
        euler_yzx_to_dcm(c->euler_yzx0, dcm_BO);
    }
    m3_mul(CM(dcm_BO), CM(os.dcm_ON), dcm_BN);
    dcm_to_quat(CM(dcm_BN), q_BN);

    double omega_BN_B[3];
    if (c->rate_frame == PLANT_RATE_REL_ORBIT) {
        double w_ON_B[3];
        dm3_mulv(CM(dcm_BO), os.omega_ON_O, w_ON_B);
        for (int k = 0; k < 3; k++) {
            omega_BN_B[k] = c->omega0_B[k] + w_ON_B[k];
        }
    } else {
        memcpy(omega_BN_B, c->omega0_B, sizeof omega_BN_B);
    }
    double w_rel[3] = {0.0, 0.0, 0.0};
    if (c->physics.wheels_present) {
        for (int k = 0; k < 3; k++) {
            w_rel[k] = c->wheel_h0[k] / c->physics.wheels[k].i_m_kgm2;
        }
    }
    physics_state_init(&p->st, &c->physics, q_BN, omega_BN_B, w_rel);

    p->in.supply_V = c->supply_V;
    memcpy(p->in.b_N, b_N, sizeof b_N);
    memcpy(p->in.r_N, os.r_N, sizeof os.r_N);
    physics_outputs(&p->st, &c->physics, &p->in, &p->out);

    mag_reset(&p->mag, c->seed);
    gyro_reset(&p->gyro, c->seed);
    sun_reset(&p->sun, c->seed);
    tach_reset(&p->tach, c->seed);
    coil_sense_reset(&p->coil_sense, c->seed);
    return 0;
}

/* ---------------------------------------------------------------- commands */
void plant_set_coil_duty(Plant *p, const double duty[3])
{
    for (int k = 0; k < 3; k++) {
        double d = duty[k];
        if (!isfinite(d)) {
            d = 0.0;
            p->input_rejects++;
        }
        p->in.coil_duty[k] = d > 1.0 ? 1.0 : (d < -1.0 ? -1.0 : d);
    }
}

void plant_set_wheel_voltage(Plant *p, const double v[3])
{
    for (int k = 0; k < 3; k++) {
        double u = v[k];
        if (!isfinite(u)) {
            u = 0.0;
            p->input_rejects++;
        }
        p->in.wheel_voltage[k] = u;
        p->in.wheel_coast[k] = false;
    }
}

void plant_set_wheel_drive_off(Plant *p, const bool off[3])
{
    for (int k = 0; k < 3; k++) {
        p->in.wheel_coast[k] = off[k];
        if (off[k]) {
            p->in.wheel_voltage[k] = 0.0;
        }
    }
}

double plant_time(const Plant *p)
{
    return (double)p->step_count * p->cfg.dt_s;
}

/* ---------------------------------------------------------------- step */
void plant_field_at(const Plant *p, double t_s, double b_N[3], double r_N[3])
{
    OrbitSample os;
    field_at(p, t_s, &os, b_N);
    memcpy(r_N, os.r_N, sizeof os.r_N);
}

void plant_set_field_source(Plant *p, PlantFieldSource src, void *ctx)
{
    p->field_src = src;
    p->field_src_ctx = ctx;
}

static void knot_eval(Plant *p, int i, double t)
{
    p->knot_t[i] = t;
    if (p->field_src && p->field_src(p->field_src_ctx, t, p->knot_b_N[i], p->knot_r_N[i]))
        return;
    plant_field_at(p, t, p->knot_b_N[i], p->knot_r_N[i]);
}

/* Field and position at t_hold: exact, or linear between exact knots field_knot_s apart.
 * The field turns at ~2 omega0 (plus IGRF's higher harmonics, ~13 omega0 at most), so over a
 * 0.1 s knot the chord error is ~(h^2/8) |b''| ~ 1e-13 T; measured in test_plant.c. */
static void held_field(Plant *p, double t_hold, double b_N[3], double r_N[3])
{
    const double h = p->cfg.field_knot_s;
    if (h <= 0.0) {
        OrbitSample os;
        field_at(p, t_hold, &os, b_N);
        memcpy(r_N, os.r_N, sizeof os.r_N);
        return;
    }
    double k = floor(t_hold / h);
    double ta = k * h;
    if (!p->knots_valid || ta != p->knot_t[0]) {
        if (p->knots_valid && ta == p->knot_t[1]) {
            p->knot_t[0] = p->knot_t[1]; /* slide: one exact evaluation per knot */
            memcpy(p->knot_b_N[0], p->knot_b_N[1], sizeof p->knot_b_N[0]);
            memcpy(p->knot_r_N[0], p->knot_r_N[1], sizeof p->knot_r_N[0]);
        } else {
            knot_eval(p, 0, ta);
        }
        knot_eval(p, 1, (k + 1.0) * h);
        p->knots_valid = true;
    }
    double w = (t_hold - p->knot_t[0]) / h;
    for (int i = 0; i < 3; i++) {
        b_N[i] = p->knot_b_N[0][i] + w * (p->knot_b_N[1][i] - p->knot_b_N[0][i]);
        r_N[i] = p->knot_r_N[0][i] + w * (p->knot_r_N[1][i] - p->knot_r_N[0][i]);
    }
}

/* The exact field and position at t.  A sample time falls on a knot (the 10 Hz samples on the
 * 0.1 s knots): the knot holds the same field_at() result, so it is reused instead of
 * evaluating the orbit and the field model again. */
static void exact_field_at(const Plant *p, double t, double b_N[3], double r_N[3])
{
    if (p->knots_valid) {
        for (int i = 0; i < 2; i++) {
            if (p->knot_t[i] == t) {
                memcpy(b_N, p->knot_b_N[i], sizeof p->knot_b_N[i]);
                memcpy(r_N, p->knot_r_N[i], sizeof p->knot_r_N[i]);
                return;
            }
        }
    }
    OrbitSample os;
    field_at(p, t, &os, b_N);
    memcpy(r_N, os.r_N, sizeof os.r_N);
}

int plant_step(Plant *p)
{
    if (p->cfg.stand_enabled) {
        return stand_plant_step(p);
    }
    const double dt = p->cfg.dt_s;
    const double t0 = plant_time(p);
    double t_hold = p->cfg.field_hold == PLANT_HOLD_MIDPOINT ? t0 + 0.5 * dt : t0;
    held_field(p, t_hold, p->in.b_N, p->in.r_N);

    double w0[3];
    memcpy(w0, p->st.omega_BN_B, sizeof w0);
    /* No per-step PhysicsOutputs: nothing reads them between steps, and filling them costs a
     * fifth RK4-stage evaluation (13 % of the step); plant_truth() computes the observables
     * of the current state when asked.  p->out keeps those of plant_init. */
    /* Actuator faults act on this step's inputs only (the held commands are unchanged). */
    PhysicsInputs in = p->in;
    if (p->env.srp_on || p->env.aero_on) {
        OrbitSample os;
        double dcm_BN[3][3], t_srp[3], t_aero[3], lit;
        orbit_propagate(&p->orb, t_hold, &os);
        sun_knots_refresh(p, t_hold);
        dcm_BN_of(p, dcm_BN);
        env_torques(p, t_hold, &os, CM(dcm_BN), t_srp, t_aero, &lit);
        for (int k = 0; k < 3; k++) {
            in.tau_ext_B[k] += t_srp[k] + t_aero[k];
        }
        double ms = dv3_norm(t_srp), ma = dv3_norm(t_aero);
        p->env.max_srp_Nm = ms > p->env.max_srp_Nm ? ms : p->env.max_srp_Nm;
        p->env.max_aero_Nm = ma > p->env.max_aero_Nm ? ma : p->env.max_aero_Nm;
        if (p->env.srp_on && lit < p->env.min_lit) {
            p->env.min_lit = lit;
        }
        p->env.steps++;
    }
    for (int k = 0; k < 3; k++) {
        if (actuator_fault_on(&p->cfg.coil_faults, SENSOR_FAULT_OPEN, k, t0)) {
            in.coil_duty[k] = 0.0; /* open circuit: no current flows */
            p->st.coil_current[k] = 0.0;
        }
        if (actuator_fault_on(&p->cfg.wheel_faults, SENSOR_FAULT_DEAD, k, t0)) {
            in.wheel_coast[k] = true; /* the motor does not respond: the wheel coasts */
            in.wheel_voltage[k] = 0.0;
        }
    }
    PhysStatus s = physics_step(&p->st, &p->cfg.physics, &in, dt, NULL);
    if (s != PHYS_OK) {
        p->step_errors++;
        return -1;
    }
    /* Integrating gyro: trapezoidal angle increment (coning is far below the noise at
     * these rates). */
    for (int k = 0; k < 3; k++) {
        p->gyro_angle_B[k] += 0.5 * (w0[k] + p->st.omega_BN_B[k]) * dt;
    }
    p->gyro_since_s += dt;
    p->step_count++;
    return 0;
}

/* ---------------------------------------------------------------- sensors */
void plant_sample_sensors(Plant *p, PlantSensors *o)
{
    const double t = plant_time(p);
    memset(o, 0, sizeof *o);
    o->t_s = t;
    if (p->cfg.stand_enabled) {
        stand_sample_sensors(p, o);
        return;
    }

    double b_N[3], b_B[3], dcm_BN[3][3], r_N[3];
    exact_field_at(p, t, b_N, r_N);
    dcm_BN_of(p, dcm_BN);
    dm3_mulv(CM(dcm_BN), b_N, b_B);
    mag_sample(&p->cfg.mag, &p->mag, t, b_B, p->st.coil_current, o->mag_B, &o->mag_valid);

    double w_mean[3], dt_g;
    if (p->gyro_since_s > 0.0) {
        dt_g = p->gyro_since_s;
        for (int k = 0; k < 3; k++) {
            w_mean[k] = p->gyro_angle_B[k] / dt_g;
        }
    } else {
        dt_g = p->cfg.dt_s; /* first sample (or two samples at one time): instantaneous */
        memcpy(w_mean, p->st.omega_BN_B, sizeof w_mean);
    }
    gyro_sample(&p->cfg.gyro, &p->gyro, t, dt_g, w_mean, o->gyro_B, &o->gyro_valid);
    memset(p->gyro_angle_B, 0, sizeof p->gyro_angle_B);
    p->gyro_since_s = 0.0;

    double s_N[3], s_B[3], r_sun[3];
    sun_knots_refresh(p, t);
    double lit = sun_seen(p, t, r_N, s_N, r_sun);
    dm3_mulv(CM(dcm_BN), s_N, s_B);
    bool ecl = lit < (p->cfg.shadow_conical ? p->cfg.sun_min_lit : 0.5);
    sun_sample(&p->cfg.sun, &p->sun, t, s_B, ecl, o->sun_B, &o->sun_valid);

    double w_rel[3];
    physics_wheel_speed(&p->st, &p->cfg.physics, w_rel);
    tach_sample(&p->cfg.tach, &p->tach, t, w_rel, o->wheel_speed, &o->wheel_valid);

    coil_sense_sample(&p->cfg.coil_sense, &p->coil_sense, p->st.coil_current, o->coil_current);
    memcpy(o->coil_temp_C, p->st.coil_temp_C, sizeof o->coil_temp_C);
    o->supply_V = p->in.supply_V;
    p->last_sample_t_s = t;
    p->sampled_once = true;
}

/* ---------------------------------------------------------------- truth */
void plant_truth(const Plant *p, PlantTruth *o)
{
    const double t = plant_time(p);
    memset(o, 0, sizeof *o);
    o->t_s = t;
    if (p->cfg.stand_enabled) {
        stand_truth(p, o);
        return;
    }
    OrbitSample os;
    PhysicsInputs in = p->in;
    field_at(p, t, &os, in.b_N);
    memcpy(in.r_N, os.r_N, sizeof os.r_N);
    PhysicsOutputs po;
    physics_outputs(&p->st, &p->cfg.physics, &in, &po);

    double dcm_BN[3][3], dcm_BO[3][3], w_ON_B[3];
    dcm_BN_of(p, dcm_BN);
    m3_mul_bt(CM(dcm_BN), CM(os.dcm_ON), dcm_BO); /* dcm_BO = dcm_BN dcm_NO = dcm_BN dcm_ON^T */
    memcpy(o->q_BN, p->st.q_BN, sizeof o->q_BN);
    dcm_to_quat(CM(dcm_BO), o->q_BO);
    memcpy(o->omega_BN_B, p->st.omega_BN_B, sizeof o->omega_BN_B);
    dm3_mulv(CM(dcm_BO), os.omega_ON_O, w_ON_B);
    for (int k = 0; k < 3; k++) {
        o->omega_BO_B[k] = p->st.omega_BN_B[k] - w_ON_B[k];
    }
    dcm_to_euler_yzx(CM(dcm_BO), o->euler_yzx);
    memcpy(o->h_wheel_B, po.wheel_h_rel, sizeof o->h_wheel_B);
    memcpy(o->wheel_speed, po.wheel_speed, sizeof o->wheel_speed);
    memcpy(o->wheel_voltage, po.wheel_voltage, sizeof o->wheel_voltage);
    memcpy(o->b_B, po.b_B, sizeof o->b_B);
    memcpy(o->dipole_B, po.dipole_coil_B, sizeof o->dipole_B);
    memcpy(o->coil_current, p->st.coil_current, sizeof o->coil_current);
    memcpy(o->torque_mag_B, po.torque_mag_B, sizeof o->torque_mag_B);
    memcpy(o->torque_dist_B, po.torque_dist_B, sizeof o->torque_dist_B);
    o->u_rad = os.u_rad;
    memcpy(o->h_total_N, po.h_total_N, sizeof o->h_total_N);
    o->energy_J = po.energy_J;
    double s_N[3], r_sun[3];
    o->lit_fraction = sun_seen(p, t, os.r_N, s_N, r_sun);
    o->eclipse = o->lit_fraction < 0.5;
    if (p->env.srp_on || p->env.aero_on) {
        double lit;
        env_torques(p, t, &os, CM(dcm_BN), o->torque_srp_B, o->torque_aero_B, &lit);
        for (int k = 0; k < 3; k++) {
            o->torque_dist_B[k] += o->torque_srp_B[k] + o->torque_aero_B[k];
        }
    }
}

void plant_env_stats(const Plant *p, PlantEnvStats *out)
{
    *out = p->env;
}
