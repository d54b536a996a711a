/* Scenario file parser: table-driven, units on every number, all-or-nothing.  See scenario.h.
 * It knows the plant only through ScnPlantOps (scenario_plant.c binds the real one). */
#include "scenario/scenario.h"

#include "plant/orbit_cowell.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define SCN_PI 3.14159265358979323846
#define SCN_DEG (SCN_PI / 180.0)
#define SCN_LINE_MAX 1024
#define SCN_TOK_MAX 16
#define SCN_SEEN_MAX 512
#define SCN_INCLUDE_DEPTH 8
#define SCN_FILE_MAX (1 << 20)

/* ---------------------------------------------------------------- units */
typedef struct {
    const char *name;
    double f;   /* SI = value * f + off */
    double off;
} Unit;

typedef enum {
    U_NONE, U_DIMLESS, U_LENGTH, U_ANGLE, U_RATE, U_TIME, U_DURATION, U_INERTIA, U_DIPOLE,
    U_FIELD, U_FIELD_PER_A, U_CURRENT, U_VOLTAGE, U_MOMENTUM, U_TORQUE, U_ARW, U_RRW, U_JD,
    U_RES, U_IND, U_TEMP, U_HEATCAP, U_THCOND, U_COILGAIN, U_SPEEDGAIN, U_VISC, U_MASS, U_AREA,
    U_COUNT
} UClass;

static const Unit UN_DIMLESS[] = {{"-", 1, 0}, {NULL, 0, 0}};
static const Unit UN_LENGTH[] = {{"m", 1, 0}, {"km", 1e3, 0}, {"cm", 1e-2, 0}, {"mm", 1e-3, 0},
                                 {NULL, 0, 0}};
static const Unit UN_ANGLE[] = {{"rad", 1, 0}, {"deg", SCN_DEG, 0}, {NULL, 0, 0}};
static const Unit UN_RATE[] = {{"rad/s", 1, 0}, {"1/s", 1, 0}, {"deg/s", SCN_DEG, 0},
                               {"deg/h", SCN_DEG / 3600.0, 0}, {"rpm", 2.0 * SCN_PI / 60.0, 0},
                               {NULL, 0, 0}};
static const Unit UN_TIME[] = {{"s", 1, 0}, {"ms", 1e-3, 0}, {"min", 60, 0}, {"h", 3600, 0},
                               {NULL, 0, 0}};
/* 'orbit' is resolved after parsing with the orbit's period (see SP_DURATION). */
static const Unit UN_DURATION[] = {{"s", 1, 0}, {"min", 60, 0}, {"h", 3600, 0},
                                   {"orbit", 1, 0}, {NULL, 0, 0}};
static const Unit UN_INERTIA[] = {{"kg*m^2", 1, 0}, {NULL, 0, 0}};
static const Unit UN_DIPOLE[] = {{"A*m^2", 1, 0}, {NULL, 0, 0}};
static const Unit UN_FIELD[] = {{"T", 1, 0}, {"mT", 1e-3, 0}, {"uT", 1e-6, 0}, {"nT", 1e-9, 0},
                                {"G", 1e-4, 0}, {"mG", 1e-7, 0}, {NULL, 0, 0}};
static const Unit UN_FIELD_PER_A[] = {{"T/A", 1, 0}, {"uT/A", 1e-6, 0}, {"nT/A", 1e-9, 0},
                                      {NULL, 0, 0}};
static const Unit UN_CURRENT[] = {{"A", 1, 0}, {"mA", 1e-3, 0}, {NULL, 0, 0}};
static const Unit UN_VOLTAGE[] = {{"V", 1, 0}, {"mV", 1e-3, 0}, {NULL, 0, 0}};
static const Unit UN_MOMENTUM[] = {{"N*m*s", 1, 0}, {"mN*m*s", 1e-3, 0}, {NULL, 0, 0}};
static const Unit UN_TORQUE[] = {{"N*m", 1, 0}, {"mN*m", 1e-3, 0}, {NULL, 0, 0}};
static const Unit UN_ARW[] = {{"rad/sqrt(s)", 1, 0}, {"rad/s/sqrt(Hz)", 1, 0},
                              {"deg/sqrt(h)", SCN_DEG / 60.0, 0}, {NULL, 0, 0}};
static const Unit UN_RRW[] = {{"rad/s/sqrt(s)", 1, 0}, {"deg/h/sqrt(h)", SCN_DEG / 3600.0 / 60.0, 0},
                              {NULL, 0, 0}};
static const Unit UN_JD[] = {{"jd", 1, 0}, {NULL, 0, 0}};
static const Unit UN_RES[] = {{"ohm", 1, 0}, {NULL, 0, 0}};
static const Unit UN_IND[] = {{"H", 1, 0}, {"mH", 1e-3, 0}, {NULL, 0, 0}};
static const Unit UN_TEMP[] = {{"degC", 1, 0}, {"K", 1, -273.15}, {NULL, 0, 0}};
static const Unit UN_HEATCAP[] = {{"J/degC", 1, 0}, {"J/K", 1, 0}, {NULL, 0, 0}};
static const Unit UN_THCOND[] = {{"W/degC", 1, 0}, {"W/K", 1, 0}, {NULL, 0, 0}};
static const Unit UN_COILGAIN[] = {{"A*m^2/A", 1, 0}, {NULL, 0, 0}};
static const Unit UN_SPEEDGAIN[] = {{"rad/s/V", 1, 0}, {"rpm/V", 2.0 * SCN_PI / 60.0, 0},
                                    {NULL, 0, 0}};
static const Unit UN_VISC[] = {{"N*m*s/rad", 1, 0}, {NULL, 0, 0}};
static const Unit UN_MASS[] = {{"kg", 1, 0}, {"g", 1e-3, 0}, {NULL, 0, 0}};
static const Unit UN_AREA[] = {{"m^2", 1, 0}, {"cm^2", 1e-4, 0}, {NULL, 0, 0}};

static const Unit *const UNITS[U_COUNT] = {
    NULL, UN_DIMLESS, UN_LENGTH, UN_ANGLE, UN_RATE, UN_TIME, UN_DURATION, UN_INERTIA,
    UN_DIPOLE, UN_FIELD, UN_FIELD_PER_A, UN_CURRENT, UN_VOLTAGE, UN_MOMENTUM, UN_TORQUE, UN_ARW,
    UN_RRW, UN_JD, UN_RES, UN_IND, UN_TEMP, UN_HEATCAP, UN_THCOND, UN_COILGAIN, UN_SPEEDGAIN,
    UN_VISC, UN_MASS, UN_AREA};

/* ---------------------------------------------------------------- key table */
typedef enum { T_NUM, T_INT, T_BOOL, T_WORD, T_PATH, T_TLE } KType;
typedef enum { D_PC, D_RC } KDest;
typedef enum {
    SP_NONE, SP_ALTITUDE, SP_DURATION, SP_EULER, SP_QBO, SP_OMEGA_BO, SP_OMEGA_BN,
    SP_INERTIA_DIAG, SP_INERTIA_PROD, SP_FIELD_MODEL, SP_FIELD_HOLD, SP_SEED, SP_NMAX,
    SP_FAULT_KIND, SP_STAND_MODEL, SP_TLE, SP_TLE_FILE, SP_ORBIT_EL, SP_ORBIT_MODEL, SP_ORBIT_J2,
    SP_ZONAL
} KSpecial;

typedef struct {
    const char *key;
    KType type;
    UClass uc;
    int count;          /* numbers expected (T_NUM) */
    double min, max;    /* SI, per element */
    KDest dest;
    size_t off;         /* of element 0 */
    size_t stride;      /* between elements (0 = sizeof(double)) */
    KSpecial sp;
    const char *group;  /* keys of one group are one setting (duplicates/overrides) */
} KeyDef;

static const char *const W_FIELD[] = {"paper_dipole", "tilted_dipole", "igrf", NULL};
static const char *const W_HOLD[] = {"midpoint", "start", NULL};
/* In OrbitModel's order. */
static const char *const W_ORBIT[] = {"kepler", "mean_j2", "cowell", NULL};
static const char *const W_STAND[] = {"exact", "paper", NULL};
static const char *const W_FAULT[] = {"none", "stuck", "dropout", "nan", "spike", "bias_jump",
                                   "drift", "open", "dead", "silent", "reset",
                                      NULL};

#define PC(f) D_PC, offsetof(PlantConfig, f)
#define RC(f) D_RC, offsetof(RunConfig, f)
#define COILS(f) D_PC, offsetof(PlantConfig, physics.coils[0].f), sizeof(CoilParams)
#define WHEELS(f) D_PC, offsetof(PlantConfig, physics.wheels[0].f), sizeof(WheelParams)
#define BIG 1e30

static const KeyDef KEYS[] = {
    {"run.duration", T_NUM, U_DURATION, 1, 1e-3, 1e9, RC(duration_s), 0, SP_DURATION, NULL},
    {"run.plant_dt", T_NUM, U_TIME, 1, 1e-4, 1.0, RC(plant_dt_s), 0, SP_NONE, NULL},
    {"run.fw_cycle", T_NUM, U_TIME, 1, 1e-3, 10.0, RC(fw_cycle_s), 0, SP_NONE, NULL},
    {"run.seed", T_INT, U_DIMLESS, 1, 0, 18446744073709551615.0, RC(seed), 0, SP_SEED, NULL},

    {"orbit.altitude", T_NUM, U_LENGTH, 1, 100e3, 100000e3, PC(orbit.a_m), 0, SP_ALTITUDE, NULL},
    {"orbit.eccentricity", T_NUM, U_DIMLESS, 1, 0.0, 0.99, PC(orbit.e), 0, SP_ORBIT_EL, NULL},
    {"orbit.inclination", T_NUM, U_ANGLE, 1, 0.0, SCN_PI, PC(orbit.i_rad), 0, SP_ORBIT_EL, NULL},
    {"orbit.raan", T_NUM, U_ANGLE, 1, -2 * SCN_PI, 2 * SCN_PI, PC(orbit.raan_rad), 0, SP_ORBIT_EL,
     NULL},
    {"orbit.arg_perigee", T_NUM, U_ANGLE, 1, -2 * SCN_PI, 2 * SCN_PI, PC(orbit.argp_rad), 0,
     SP_ORBIT_EL, NULL},
    {"orbit.mean_anomaly", T_NUM, U_ANGLE, 1, -2 * SCN_PI, 2 * SCN_PI, PC(orbit.m0_rad), 0,
     SP_ORBIT_EL, NULL},
    /* orbit.j2 (true = mean_j2, false = kepler) is the older spelling of orbit.model: one
     * setting, so a file gives one of them. */
    {"orbit.model", T_WORD, U_NONE, 1, 0, 0, PC(orbit.model), 0, SP_ORBIT_MODEL, "orbit.model"},
    {"orbit.j2", T_BOOL, U_NONE, 1, 0, 0, PC(orbit.model), 0, SP_ORBIT_J2, "orbit.model"},
    {"orbit.zonal_degree", T_INT, U_DIMLESS, 1, 2, ORBIT_ZONAL_MAX, PC(orbit.cowell.zonal_degree), 0,
     SP_ZONAL, NULL},
    {"orbit.step", T_NUM, U_TIME, 1, ORBIT_COWELL_STEP_MIN_S, ORBIT_COWELL_STEP_MAX_S,
     PC(orbit.cowell.step_s), 0, SP_NONE, NULL},
    {"orbit.drag", T_BOOL, U_NONE, 1, 0, 0, PC(orbit.cowell.drag), 0, SP_NONE, NULL},
    {"orbit.third_body", T_BOOL, U_NONE, 1, 0, 0, PC(orbit.cowell.third_body), 0, SP_NONE, NULL},
    {"orbit.drag_cd", T_NUM, U_DIMLESS, 1, 0.1, 10, PC(orbit.cowell.drag_cd), 0, SP_NONE, NULL},
    {"orbit.drag_area", T_NUM, U_AREA, 1, 1e-4, 1e3, PC(orbit.cowell.drag_area_m2), 0, SP_NONE, NULL},
    {"body.mass", T_NUM, U_MASS, 1, 0.01, 1e5, PC(orbit.cowell.mass_kg), 0, SP_NONE, NULL},
    {"orbit.epoch", T_NUM, U_JD, 1, 2415020.5, 2488069.5, PC(orbit.epoch_jd), 0, SP_ORBIT_EL, NULL},
    /* The whole orbit and its epoch from a TLE (SGP4 at the TLE epoch, sgp4.h): either the
     * two lines separated by '|' or a file holding them (an optional name line first). */
    {"orbit.tle", T_TLE, U_NONE, 1, 0, 0, PC(tle_line), 0, SP_TLE, "orbit.tle"},
    {"orbit.tle_file", T_PATH, U_NONE, 1, 0, 0, PC(tle_line), 0, SP_TLE_FILE, "orbit.tle"},

    {"field.model", T_WORD, U_NONE, 1, 0, 0, PC(field_model), 0, SP_FIELD_MODEL, NULL},
    {"field.igrf_file", T_PATH, U_NONE, 1, 0, 0, PC(igrf_path), 0, SP_NONE, NULL},
    {"field.igrf_degree", T_INT, U_DIMLESS, 1, 1, GEOMAG_NMAX, PC(igrf_nmax), 0, SP_NMAX, NULL},
    {"field.b0", T_NUM, U_FIELD, 1, 1e-6, 1e-3, PC(field_b0_T), 0, SP_NONE, NULL},
    {"field.hold", T_WORD, U_NONE, 1, 0, 0, PC(field_hold), 0, SP_FIELD_HOLD, NULL},
    {"field.knot_step", T_NUM, U_TIME, 1, 0, 10, PC(field_knot_s), 0, SP_NONE, NULL},

    {"body.inertia", T_NUM, U_INERTIA, 3, 1e-4, 1e6, PC(physics.inertia_B), 0, SP_INERTIA_DIAG, NULL},
    {"body.products_of_inertia", T_NUM, U_INERTIA, 3, -1e6, 1e6, PC(physics.inertia_B), 0,
     SP_INERTIA_PROD, NULL},
    {"body.residual_dipole", T_NUM, U_DIPOLE, 3, -100, 100, PC(physics.residual_dipole_B), 0, SP_NONE,
     NULL},
    {"body.gravity_gradient", T_BOOL, U_NONE, 1, 0, 0, PC(physics.gravity_gradient), 0, SP_NONE, NULL},
    /* the body as a box for SRP and drag (plant_config.h, disturb.h) */
    {"body.size", T_NUM, U_LENGTH, 3, 0, 100, PC(body_size_m), 0, SP_NONE, NULL},
    {"body.box_centre", T_NUM, U_LENGTH, 3, -100, 100, PC(body_box_centre_m), 0, SP_NONE, NULL},
    {"body.specular", T_NUM, U_DIMLESS, 1, 0, 1, PC(body_c_spec), 0, SP_NONE, NULL},
    {"body.diffuse", T_NUM, U_DIMLESS, 1, 0, 1, PC(body_c_diff), 0, SP_NONE, NULL},
    {"disturb.srp", T_BOOL, U_NONE, 1, 0, 0, PC(disturb_srp), 0, SP_NONE, NULL},
    {"disturb.aero", T_BOOL, U_NONE, 1, 0, 0, PC(disturb_aero), 0, SP_NONE, NULL},
    {"disturb.cd", T_NUM, U_DIMLESS, 1, 0, 10, PC(disturb_cd), 0, SP_NONE, NULL},
    {"env.precise_sun", T_BOOL, U_NONE, 1, 0, 0, PC(sun_precise), 0, SP_NONE, NULL},
    {"env.conical_shadow", T_BOOL, U_NONE, 1, 0, 0, PC(shadow_conical), 0, SP_NONE, NULL},

    {"coil.inductance", T_NUM, U_IND, 3, 1e-6, 100, COILS(l_H), SP_NONE, NULL},
    {"coil.resistance", T_NUM, U_RES, 3, 1e-3, 1e4, COILS(r20_ohm), SP_NONE, NULL},
    {"coil.gain", T_NUM, U_COILGAIN, 3, 1e-3, 1e4, COILS(k_Am2_per_A), SP_NONE, NULL},
    {"coil.max_dipole", T_NUM, U_DIPOLE, 3, 1e-3, 1e3, COILS(m_max_Am2), SP_NONE, NULL},
    {"coil.heat_capacity", T_NUM, U_HEATCAP, 3, 1e-3, 1e6, COILS(c_th_J_per_C), SP_NONE, NULL},
    {"coil.thermal_conductance", T_NUM, U_THCOND, 3, 1e-6, 1e3, COILS(g_th_W_per_C), SP_NONE, NULL},
    {"coil.ambient_temp", T_NUM, U_TEMP, 3, -100, 150, COILS(t_amb_C), SP_NONE, NULL},
    {"coil.supply", T_NUM, U_VOLTAGE, 1, 0, 100, PC(supply_V), 0, SP_NONE, NULL},

    {"wheel.present", T_BOOL, U_NONE, 1, 0, 0, PC(physics.wheels_present), 0, SP_NONE, NULL},
    {"wheel.inertia", T_NUM, U_INERTIA, 3, 1e-6, 10, WHEELS(i_m_kgm2), SP_NONE, NULL},
    {"wheel.time_constant", T_NUM, U_TIME, 3, 1e-3, 1000, WHEELS(t_g_s), SP_NONE, NULL},
    {"wheel.speed_gain", T_NUM, U_SPEEDGAIN, 3, 1e-3, 1e4, WHEELS(mu_rad_s_per_V), SP_NONE, NULL},
    {"wheel.max_voltage", T_NUM, U_VOLTAGE, 3, 0.1, 100, WHEELS(u_max_V), SP_NONE, NULL},
    {"wheel.max_speed", T_NUM, U_RATE, 3, 1, 1e5, WHEELS(omega_max_rad_s), SP_NONE, NULL},
    {"wheel.viscous_friction", T_NUM, U_VISC, 3, 0, 10, WHEELS(c_visc_Nms), SP_NONE, NULL},
    {"wheel.coulomb_friction", T_NUM, U_TORQUE, 3, 0, 10, WHEELS(tau_coulomb_Nm), SP_NONE, NULL},
    {"wheel.coulomb_width", T_NUM, U_RATE, 3, 1e-6, 100, WHEELS(omega_coulomb_rad_s), SP_NONE, NULL},

    {"init.euler_yzx", T_NUM, U_ANGLE, 3, -2 * SCN_PI, 2 * SCN_PI, PC(euler_yzx0), 0, SP_EULER,
     "init.attitude"},
    {"init.q_BO", T_NUM, U_DIMLESS, 4, -1, 1, PC(q_BO0), 0, SP_QBO, "init.attitude"},
    {"init.omega_BO", T_NUM, U_RATE, 3, -10, 10, PC(omega0_B), 0, SP_OMEGA_BO, "init.rate"},
    {"init.omega_BN", T_NUM, U_RATE, 3, -10, 10, PC(omega0_B), 0, SP_OMEGA_BN, "init.rate"},
    {"init.wheel_momentum", T_NUM, U_MOMENTUM, 3, -1000, 1000, PC(wheel_h0), 0, SP_NONE, NULL},

    {"mag.enabled", T_BOOL, U_NONE, 1, 0, 0, PC(mag.enabled), 0, SP_NONE, NULL},
    {"mag.noise", T_NUM, U_FIELD, 1, 0, 1e-3, PC(mag.noise_T), 0, SP_NONE, NULL},
    {"mag.bias", T_NUM, U_FIELD, 3, -1e-3, 1e-3, PC(mag.bias_T), 0, SP_NONE, NULL},
    {"mag.scale_misalign", T_NUM, U_DIMLESS, 9, -2, 2, PC(mag.scale_misalign), 0, SP_NONE, NULL},
    {"mag.lsb", T_NUM, U_FIELD, 1, 0, 1e-4, PC(mag.lsb_T), 0, SP_NONE, NULL},
    {"mag.full_scale", T_NUM, U_FIELD, 1, 1e-6, 1, PC(mag.full_scale_T), 0, SP_NONE, NULL},
    {"mag.coil_coupling", T_NUM, U_FIELD_PER_A, 9, -1e-2, 1e-2, PC(mag.coil_coupling_T_A), 0, SP_NONE,
     NULL},

    {"gyro.enabled", T_BOOL, U_NONE, 1, 0, 0, PC(gyro.enabled), 0, SP_NONE, NULL},
    {"gyro.arw", T_NUM, U_ARW, 1, 0, 0.1, PC(gyro.arw_rad_sqrt_s), 0, SP_NONE, NULL},
    {"gyro.bias", T_NUM, U_RATE, 3, -0.1, 0.1, PC(gyro.bias_rad_s), 0, SP_NONE, NULL},
    {"gyro.bias_rw", T_NUM, U_RRW, 1, 0, 0.01, PC(gyro.bias_rw_rad_s_sqrt_s), 0, SP_NONE, NULL},
    {"gyro.bias_instability", T_NUM, U_RATE, 1, 0, 0.01, PC(gyro.bias_gm_sigma_rad_s), 0, SP_NONE,
     NULL},
    {"gyro.bias_tau", T_NUM, U_TIME, 1, 0, 1e7, PC(gyro.bias_gm_tau_s), 0, SP_NONE, NULL},
    {"gyro.scale_misalign", T_NUM, U_DIMLESS, 9, -2, 2, PC(gyro.scale_misalign), 0, SP_NONE, NULL},
    {"gyro.lsb", T_NUM, U_RATE, 1, 0, 0.1, PC(gyro.lsb_rad_s), 0, SP_NONE, NULL},
    {"gyro.full_scale", T_NUM, U_RATE, 1, 1e-3, 100, PC(gyro.full_scale_rad_s), 0, SP_NONE, NULL},

    {"sun.enabled", T_BOOL, U_NONE, 1, 0, 0, PC(sun.enabled), 0, SP_NONE, NULL},
    {"sun.noise", T_NUM, U_ANGLE, 1, 0, 0.5, PC(sun.noise_rad), 0, SP_NONE, NULL},
    {"sun.boresight", T_NUM, U_DIMLESS, 3, -1, 1, PC(sun.boresight_B), 0, SP_NONE, NULL},
    {"sun.fov_half", T_NUM, U_ANGLE, 1, 1e-3, SCN_PI, PC(sun.fov_half_rad), 0, SP_NONE, NULL},
    {"sun.min_lit_fraction", T_NUM, U_DIMLESS, 1, 1e-6, 1, PC(sun_min_lit), 0, SP_NONE, NULL},

    {"tach.enabled", T_BOOL, U_NONE, 1, 0, 0, PC(tach.enabled), 0, SP_NONE, NULL},
    {"tach.noise", T_NUM, U_RATE, 1, 0, 100, PC(tach.noise_rad_s), 0, SP_NONE, NULL},
    {"tach.lsb", T_NUM, U_RATE, 1, 0, 100, PC(tach.lsb_rad_s), 0, SP_NONE, NULL},
    {"tach.full_scale", T_NUM, U_RATE, 1, 1, 1e5, PC(tach.full_scale_rad_s), 0, SP_NONE, NULL},

    {"coil_sense.noise", T_NUM, U_CURRENT, 1, 0, 10, PC(coil_sense.noise_A), 0, SP_NONE, NULL},
    {"coil_sense.lsb", T_NUM, U_CURRENT, 1, 0, 10, PC(coil_sense.lsb_A), 0, SP_NONE, NULL},

    {"stand.enabled", T_BOOL, U_NONE, 1, 0, 0, PC(stand_enabled), 0, SP_NONE, NULL},
    {"stand.model", T_WORD, U_NONE, 1, 0, 0, PC(stand.model), 0, SP_STAND_MODEL, NULL},
    {"stand.axis", T_NUM, U_DIMLESS, 3, -1, 1, PC(stand.n_B), 0, SP_NONE, NULL},
    {"stand.damping", T_NUM, U_VISC, 1, 0, 10, PC(stand.c_damp_Nms), 0, SP_NONE, NULL},
    {"stand.omega0", T_NUM, U_RATE, 1, 1e-6, 1, PC(stand.omega0_rad_s), 0, SP_NONE, NULL},
    {"stand.latitude", T_NUM, U_ANGLE, 1, -SCN_PI / 2, SCN_PI / 2, PC(stand_lat_rad), 0, SP_NONE,
     NULL},
    {"stand.longitude", T_NUM, U_ANGLE, 1, -2 * SCN_PI, 2 * SCN_PI, PC(stand_lon_rad), 0, SP_NONE,
     NULL},
    {"stand.altitude", T_NUM, U_LENGTH, 1, -500, 1e4, PC(stand_alt_m), 0, SP_NONE, NULL},
    {"stand.field", T_NUM, U_FIELD, 1, 1e-6, 1e-3, PC(stand_b_T), 0, SP_NONE, NULL},
    {"stand.declination", T_NUM, U_ANGLE, 1, -SCN_PI, SCN_PI, PC(stand_decl_rad), 0, SP_NONE, NULL},
    {"stand.phi0", T_NUM, U_ANGLE, 1, -2 * SCN_PI, 2 * SCN_PI, PC(stand_phi0_rad), 0, SP_NONE, NULL},
    {"stand.phidot0", T_NUM, U_RATE, 1, -10, 10, PC(stand_phidot0_rad_s), 0, SP_NONE, NULL},
    {"stand.heading", T_NUM, U_ANGLE, 1, -2 * SCN_PI, 2 * SCN_PI, PC(stand.heading_rad), 0, SP_NONE, NULL},
    {"stand.encoder_lsb", T_NUM, U_ANGLE, 1, 0, 0.1, PC(stand_encoder_lsb_rad), 0, SP_NONE, NULL},
};
#define N_KEYS ((int)(sizeof KEYS / sizeof KEYS[0]))

/* Faults: fault.<sensor>.<k>.<field>, built on the fly from these. */
typedef struct {
    const char *name;
    UClass value_uc;
    size_t off; /* of the SensorFaultList in PlantConfig */
} FaultSensor;

static const FaultSensor FAULT_SENSORS[] = {
    {"mag", U_FIELD, offsetof(PlantConfig, mag.faults)},
    {"gyro", U_RATE, offsetof(PlantConfig, gyro.faults)},
    {"sun", U_DIMLESS, offsetof(PlantConfig, sun.faults)},
    {"tach", U_RATE, offsetof(PlantConfig, tach.faults)},
    {"coil", U_DIMLESS, offsetof(PlantConfig, coil_faults)},
    {"wheel", U_DIMLESS, offsetof(PlantConfig, wheel_faults)},
    {"tcu", U_DIMLESS, offsetof(PlantConfig, tcu_faults)},
};
#define N_FAULT_SENSORS 7

/* ---------------------------------------------------------------- parse context */
typedef struct {
    char key[96];
    char file[PLANT_PATH_MAX];
    int line;
    int depth;
    bool overridden;
} Seen;

typedef struct {
    PlantConfig pc;
    RunConfig rc;
    bool duration_in_orbits;
    double duration_orbits;
    bool fault_kind_set[N_FAULT_SENSORS][SENSOR_MAX_FAULTS];
    int fault_first_line[N_FAULT_SENSORS][SENSOR_MAX_FAULTS];
    char fault_first_file[N_FAULT_SENSORS][SENSOR_MAX_FAULTS][PLANT_PATH_MAX];
    int n_seen;
    Seen seen[SCN_SEEN_MAX];
    const ScnPlantOps *plant; /* NULL: the firmware's view, no plant defaults or check */
    char *err;
    int err_len;
} Ctx;

typedef struct {
    const char *file;
    int line;
    const char *key;
    int depth;
} Where;

#if defined(__GNUC__)
static int fail(Ctx *c, const Where *w, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
#endif
static int fail(Ctx *c, const Where *w, const char *fmt, ...)
{
    char msg[SCN_ERR_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (w->key != NULL && w->key[0] != '\0') {
        snprintf(c->err, (size_t)c->err_len, "%s:%d: %s: %s", w->file, w->line, w->key, msg);
    } else {
        snprintf(c->err, (size_t)c->err_len, "%s:%d: %s", w->file, w->line, msg);
    }
    return -1;
}

static void *dest_ptr(Ctx *c, const KeyDef *k)
{
    char *base = k->dest == D_PC ? (char *)&c->pc : (char *)&c->rc;
    return base + k->off;
}

static void set_double(Ctx *c, const KeyDef *k, int i, double v)
{
    size_t stride = k->stride ? k->stride : sizeof(double);
    char *p = (char *)dest_ptr(c, k) + (size_t)i * stride;
    memcpy(p, &v, sizeof v);
}

/* ---------------------------------------------------------------- lexing */
static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\r') {
        s++;
    }
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n')) {
        s[--n] = '\0';
    }
    return s;
}

static int tokenize(char *s, char *tok[], int max)
{
    int n = 0;
    char *save = NULL;
    for (char *t = strtok_r(s, " \t", &save); t != NULL; t = strtok_r(NULL, " \t", &save)) {
        if (n == max) {
            return max + 1;
        }
        tok[n++] = t;
    }
    return n;
}

/* Strict decimal: [+-] digits [. digits] [(e|E) [+-] digits], at least one mantissa digit. */
static bool is_decimal(const char *s)
{
    const char *p = s;
    if (*p == '+' || *p == '-') {
        p++;
    }
    int digits = 0;
    while (isdigit((unsigned char)*p)) {
        p++;
        digits++;
    }
    if (*p == '.') {
        p++;
        while (isdigit((unsigned char)*p)) {
            p++;
            digits++;
        }
    }
    if (digits == 0) {
        return false;
    }
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') {
            p++;
        }
        if (!isdigit((unsigned char)*p)) {
            return false;
        }
        while (isdigit((unsigned char)*p)) {
            p++;
        }
    }
    return *p == '\0';
}

static bool is_nonfinite_word(const char *s)
{
    if (*s == '+' || *s == '-') {
        s++;
    }
    char low[16];
    size_t n = strlen(s);
    if (n >= sizeof low) {
        return false;
    }
    for (size_t i = 0; i <= n; i++) {
        low[i] = (char)tolower((unsigned char)s[i]);
    }
    return strcmp(low, "nan") == 0 || strcmp(low, "inf") == 0 || strcmp(low, "infinity") == 0;
}

static const Unit *find_unit(UClass uc, const char *name)
{
    for (const Unit *u = UNITS[uc]; u != NULL && u->name != NULL; u++) {
        if (strcmp(u->name, name) == 0) {
            return u;
        }
    }
    return NULL;
}

static void unit_list(UClass uc, char *buf, size_t n)
{
    buf[0] = '\0';
    for (const Unit *u = UNITS[uc]; u != NULL && u->name != NULL; u++) {
        size_t l = strlen(buf);
        snprintf(buf + l, n - l, "%s%s", l ? ", " : "", u->name);
    }
}

static int word_index(const char *const *words, const char *w)
{
    for (int i = 0; words[i] != NULL; i++) {
        if (strcmp(words[i], w) == 0) {
            return i;
        }
    }
    return -1;
}

static void word_list(const char *const *words, char *buf, size_t n)
{
    buf[0] = '\0';
    for (int i = 0; words[i] != NULL; i++) {
        size_t l = strlen(buf);
        snprintf(buf + l, n - l, "%s%s", l ? ", " : "", words[i]);
    }
}

/* Parses `count` numbers and the trailing unit into SI values. */
static int parse_numbers(Ctx *c, const Where *w, const KeyDef *k, char *tok[], int ntok,
                         double si[], const Unit **unit_out)
{
    char ul[160];
    unit_list(k->uc, ul, sizeof ul);
    if (ntok > SCN_TOK_MAX) {
        return fail(c, w, "too many values");
    }
    const char *last = tok[ntok - 1];
    if (is_decimal(last) || is_nonfinite_word(last)) {
        return fail(c, w, "missing unit (expected one of: %s)", ul);
    }
    const Unit *u = find_unit(k->uc, last);
    if (u == NULL) {
        return fail(c, w, "unit '%s' not allowed here (expected one of: %s)", last, ul);
    }
    if (ntok - 1 != k->count) {
        return fail(c, w, "expected %d number%s before the unit, got %d", k->count,
                    k->count == 1 ? "" : "s", ntok - 1);
    }
    for (int i = 0; i < k->count; i++) {
        if (is_nonfinite_word(tok[i])) {
            return fail(c, w, "non-finite number '%s'", tok[i]);
        }
        if (!is_decimal(tok[i])) {
            return fail(c, w, "malformed number '%s'", tok[i]);
        }
        double v = strtod(tok[i], NULL);
        if (!isfinite(v)) {
            return fail(c, w, "non-finite number '%s' (overflow)", tok[i]);
        }
        double s = u->off != 0.0 ? v * u->f + u->off : v * u->f; /* keeps the sign of 0 */
        if (!(s >= k->min && s <= k->max)) {
            const Unit *si_u = &UNITS[k->uc][0];
            if (u == si_u) {
                return fail(c, w, "%s %s out of range [%g, %g] %s", tok[i], u->name, k->min, k->max,
                            si_u->name);
            }
            return fail(c, w, "%s %s (= %g %s) out of range [%g, %g] %s", tok[i], u->name, s,
                        si_u->name, k->min, k->max, si_u->name);
        }
        si[i] = s;
    }
    *unit_out = u;
    return 0;
}

/* Path relative to the directory of `file`, made absolute so that a written scenario reads
 * back the same. */
static int resolve_path(const char *file, const char *rel, char *out, size_t n)
{
    char dir[PLANT_PATH_MAX * 2];
    if (rel[0] == '/') {
        return snprintf(out, n, "%s", rel) < (int)n ? 0 : -1;
    }
    const char *slash = strrchr(file, '/');
    if (file[0] == '/') {
        snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - file) : 0, file);
    } else {
        char cwd[PLANT_PATH_MAX];
        if (getcwd(cwd, sizeof cwd) == NULL) {
            return -1;
        }
        if (slash) {
            snprintf(dir, sizeof dir, "%s/%.*s", cwd, (int)(slash - file), file);
        } else {
            snprintf(dir, sizeof dir, "%s", cwd);
        }
    }
    int r = snprintf(out, n, "%s/%s", dir, rel);
    return (r > 0 && r < (int)n) ? 0 : -1;
}

/* Duplicate / override bookkeeping: the same setting twice in one file is an error; a file
 * may override (once) what one of its includes set. */
static int note_seen(Ctx *c, const Where *w, const char *name)
{
    for (int i = 0; i < c->n_seen; i++) {
        Seen *s = &c->seen[i];
        if (strcmp(s->key, name) != 0) {
            continue;
        }
        if (s->depth > w->depth && !s->overridden) {
            s->overridden = true;
            s->depth = w->depth;
            snprintf(s->file, sizeof s->file, "%s", w->file);
            s->line = w->line;
            return 0;
        }
        return fail(c, w, "%s set twice (first at %s:%d)", name, s->file, s->line);
    }
    if (c->n_seen == SCN_SEEN_MAX) {
        return fail(c, w, "too many keys");
    }
    Seen *s = &c->seen[c->n_seen++];
    snprintf(s->key, sizeof s->key, "%s", name);
    snprintf(s->file, sizeof s->file, "%s", w->file);
    s->line = w->line;
    s->depth = w->depth;
    s->overridden = false;
    return 0;
}

/* ---------------------------------------------------------------- apply one key */
/* The choices of a T_WORD key. */
static const char *const *words_of(const KeyDef *k)
{
    if (k->sp == SP_ORBIT_MODEL) {
        return W_ORBIT;
    }
    return k->sp == SP_FIELD_MODEL ? W_FIELD : (k->sp == SP_STAND_MODEL ? W_STAND : W_HOLD);
}

/* Numbers stored as something derived from them (1), or not (0: stored as given). */
static int store_derived(Ctx *c, const KeyDef *k, const double si[], const Unit *u)
{
    switch (k->sp) {
    case SP_ALTITUDE:
        c->pc.orbit.a_m = EARTH_R_MEAN_M + si[0];
        return 1;
    case SP_DURATION: /* in orbits: resolved with the orbit's period in finish() */
        c->duration_in_orbits = strcmp(u->name, "orbit") == 0;
        c->duration_orbits = si[0];
        c->rc.duration_s = si[0];
        return 1;
    case SP_INERTIA_DIAG:
        for (int i = 0; i < 3; i++) {
            c->pc.physics.inertia_B[i][i] = si[i];
        }
        return 1;
    case SP_INERTIA_PROD: /* J_xy, J_xz, J_yz: the tensor holds minus them */
        c->pc.physics.inertia_B[0][1] = c->pc.physics.inertia_B[1][0] = -si[0];
        c->pc.physics.inertia_B[0][2] = c->pc.physics.inertia_B[2][0] = -si[1];
        c->pc.physics.inertia_B[1][2] = c->pc.physics.inertia_B[2][1] = -si[2];
        return 1;
    default:
        return 0;
    }
}

/* The keys of the init.attitude and init.rate groups also say which form was given. */
static int note_init_form(Ctx *c, const Where *w, const KeyDef *k, const double si[])
{
    switch (k->sp) {
    case SP_EULER:
        c->pc.att_init = PLANT_ATT_EULER_YZX;
        return 0;
    case SP_QBO: {
        double n = sqrt(si[0] * si[0] + si[1] * si[1] + si[2] * si[2] + si[3] * si[3]);
        if (fabs(n - 1.0) > 1e-6) {
            return fail(c, w, "quaternion norm %.9g is not 1 (within 1e-6)", n);
        }
        c->pc.att_init = PLANT_ATT_QUAT_BO;
        return 0;
    }
    case SP_OMEGA_BO:
        c->pc.rate_frame = PLANT_RATE_REL_ORBIT;
        return 0;
    case SP_OMEGA_BN:
        c->pc.rate_frame = PLANT_RATE_INERTIAL;
        return 0;
    default:
        return 0;
    }
}

static int apply_num(Ctx *c, const Where *w, const KeyDef *k, char *tok[], int ntok)
{
    double si[9];
    const Unit *u = NULL;
    if (parse_numbers(c, w, k, tok, ntok, si, &u) != 0) {
        return -1;
    }
    if (store_derived(c, k, si, u)) {
        return 0;
    }
    if (note_init_form(c, w, k, si) != 0) {
        return -1;
    }
    for (int i = 0; i < k->count; i++) {
        set_double(c, k, i, si[i]);
    }
    return 0;
}

/* One non-negative decimal integer and the unit '-', within the key's range. */
static int parse_uint(Ctx *c, const Where *w, const KeyDef *k, char *tok[], int ntok,
                      unsigned long long *out)
{
    if (ntok != 2) {
        return fail(c, w, ntok == 1 ? "missing unit (expected: -)"
                                    : "expected one integer and the unit '-'");
    }
    if (strcmp(tok[1], "-") != 0) {
        return fail(c, w, "unit '%s' not allowed here (expected one of: -)", tok[1]);
    }
    const char *s = tok[0];
    for (const char *p = s; *p; p++) {
        if (!isdigit((unsigned char)*p)) {
            return fail(c, w, "malformed integer '%s'", s);
        }
    }
    errno = 0;
    unsigned long long v = strtoull(s, NULL, 10);
    if (errno != 0 || (double)v < k->min || (double)v > k->max) {
        return fail(c, w, "%s out of range [%.0f, %.0f]", s, k->min, k->max);
    }
    *out = v;
    return 0;
}

static int apply_int(Ctx *c, const Where *w, const KeyDef *k, char *tok[], int ntok)
{
    unsigned long long v = 0;
    if (parse_uint(c, w, k, tok, ntok, &v) != 0) {
        return -1;
    }
    if (k->sp == SP_SEED) {
        c->rc.seed = (uint64_t)v;
    } else if (k->sp == SP_NMAX) {
        c->pc.igrf_nmax = (int)v;
    } else if (k->sp == SP_ZONAL) {
        c->pc.orbit.cowell.zonal_degree = (int)v;
    }
    return 0;
}

static int apply_bool(Ctx *c, const Where *w, const KeyDef *k, const char *word)
{
    bool b;
    if (strcmp(word, "true") == 0) {
        b = true;
    } else if (strcmp(word, "false") == 0) {
        b = false;
    } else {
        return fail(c, w, "expected true or false, got '%s'", word);
    }
    if (k->sp == SP_ORBIT_J2) {
        c->pc.orbit.model = b ? ORBIT_MODEL_MEAN_J2 : ORBIT_MODEL_KEPLER;
        return 0;
    }
    memcpy(dest_ptr(c, k), &b, sizeof b);
    return 0;
}

/* The two lines of a TLE into the configuration (the orbit from them in finish(): it wins
 * over elements an included file set, wherever the include line is). */
static int apply_tle_lines(Ctx *c, const Where *w, char *l1, char *l2)
{
    char *ln[2] = {trim(l1), trim(l2)};
    for (int k = 0; k < 2; k++) {
        if (strlen(ln[k]) >= sizeof c->pc.tle_line[k]) {
            return fail(c, w, "TLE line %d: bad length (a TLE line has 69 columns)", k + 1);
        }
        snprintf(c->pc.tle_line[k], sizeof c->pc.tle_line[k], "%s", ln[k]);
    }
    c->pc.tle_given = true;
    return 0;
}

/* orbit.tle = <line 1> | <line 2> (the value untokenized: the lines hold blanks) */
static int apply_tle_text(Ctx *c, const Where *w, char *val)
{
    char *bar = strchr(val, '|');
    if (bar == NULL || strchr(bar + 1, '|') != NULL) {
        return fail(c, w, "expected '<line 1> | <line 2>'");
    }
    *bar = '\0';
    return apply_tle_lines(c, w, val, bar + 1);
}

/* orbit.tle_file: the lines starting "1 " and "2 ", an optional name line before them. */
static int apply_tle_file(Ctx *c, const Where *w, const char *word)
{
    char path[PLANT_PATH_MAX], buf[3][SCN_LINE_MAX];
    if (resolve_path(w->file, word, path, sizeof path) != 0) {
        return fail(c, w, "path too long");
    }
    FILE *fp = fopen(path, "r");
    if (fp == NULL) {
        return fail(c, w, "cannot open %s: %s", path, strerror(errno));
    }
    int n = 0;
    char line[SCN_LINE_MAX];
    while (fgets(line, sizeof line, fp) != NULL) {
        char *t = trim(line);
        if (*t == '\0') {
            continue;
        }
        if (n == 3) {
            n = 4;
            break;
        }
        snprintf(buf[n++], sizeof buf[0], "%s", t);
    }
    fclose(fp);
    int first = n == 3 ? 1 : 0; /* three lines: the first is the satellite's name */
    if (n != 2 && n != 3) {
        return fail(c, w, "%s: expected a TLE (two lines, or a name line and two lines), got %s",
                    path, n > 3 ? "more than three lines" : "fewer than two lines");
    }
    return apply_tle_lines(c, w, buf[first], buf[first + 1]);
}

static int apply_path(Ctx *c, const Where *w, const KeyDef *k, const char *word)
{
    if (k->sp == SP_TLE_FILE) {
        return apply_tle_file(c, w, word);
    }
    if (resolve_path(w->file, word, (char *)dest_ptr(c, k), PLANT_PATH_MAX) != 0) {
        return fail(c, w, "path too long");
    }
    return 0;
}

static int apply_word(Ctx *c, const Where *w, const KeyDef *k, const char *word)
{
    const char *const *words = words_of(k);
    int idx = word_index(words, word);
    if (idx < 0) {
        char wl[128];
        word_list(words, wl, sizeof wl);
        return fail(c, w, "'%s' is not one of: %s", word, wl);
    }
    if (k->sp == SP_FIELD_MODEL) {
        c->pc.field_model = idx == 0 ? GEOMAG_PAPER_DIPOLE
                                     : (idx == 1 ? GEOMAG_TILTED_DIPOLE : GEOMAG_IGRF);
    } else if (k->sp == SP_STAND_MODEL) {
        c->pc.stand.model = idx == 0 ? STAND_EXACT : STAND_PAPER;
    } else if (k->sp == SP_ORBIT_MODEL) {
        c->pc.orbit.model = (OrbitModel)idx;
    } else {
        c->pc.field_hold = idx == 0 ? PLANT_HOLD_MIDPOINT : PLANT_HOLD_START;
    }
    return 0;
}

/* One line's value into the setting of its key (the duplicate check first). */
static int apply_key(Ctx *c, const Where *w, const KeyDef *k, char *tok[], int ntok)
{
    if (note_seen(c, w, k->group ? k->group : k->key) != 0) {
        return -1;
    }
    if (k->type == T_NUM) {
        return apply_num(c, w, k, tok, ntok);
    }
    if (k->type == T_INT) {
        return apply_int(c, w, k, tok, ntok);
    }
    /* words: exactly one token, no unit */
    if (ntok != 1) {
        return fail(c, w, "expected one word (no unit), got %d tokens", ntok);
    }
    if (k->type == T_BOOL) {
        return apply_bool(c, w, k, tok[0]);
    }
    if (k->type == T_PATH) {
        return apply_path(c, w, k, tok[0]);
    }
    return apply_word(c, w, k, tok[0]);
}

static int apply_fault_key(Ctx *c, const Where *w, const char *key, char *tok[], int ntok)
{
    char sensor[16], field[16];
    int k = -1, used = 0;
    if (sscanf(key, "fault.%15[a-z].%d.%15[a-z_]%n", sensor, &k, field, &used) != 3 ||
        key[used] != '\0') {
        return fail(c, w, "unknown key (faults are fault.<mag|gyro|sun|tach|coil|wheel|tcu>.<0..%d>."
                          "<kind|start|duration|value>)", SENSOR_MAX_FAULTS - 1);
    }
    int si = -1;
    for (int i = 0; i < N_FAULT_SENSORS; i++) {
        if (strcmp(FAULT_SENSORS[i].name, sensor) == 0) {
            si = i;
        }
    }
    if (si < 0) {
        return fail(c, w, "unknown sensor '%s' (mag, gyro, sun, tach, coil, wheel, tcu)", sensor);
    }
    if (k < 0 || k >= SENSOR_MAX_FAULTS) {
        return fail(c, w, "fault index %d outside 0..%d", k, SENSOR_MAX_FAULTS - 1);
    }
    SensorFaultList *fl = (SensorFaultList *)((char *)&c->pc + FAULT_SENSORS[si].off);
    SensorFault *f = &fl->f[k];
    if (note_seen(c, w, key) != 0) {
        return -1;
    }
    if (fl->n < k + 1) {
        fl->n = k + 1;
    }
    if (c->fault_first_line[si][k] == 0) {
        c->fault_first_line[si][k] = w->line;
        snprintf(c->fault_first_file[si][k], PLANT_PATH_MAX, "%s", w->file);
    }
    if (strcmp(field, "kind") == 0) {
        if (ntok != 1) {
            return fail(c, w, "expected one word (no unit), got %d tokens", ntok);
        }
        int idx = word_index(W_FAULT, tok[0]);
        if (idx <= 0) {
            char wl[128];
            word_list(W_FAULT + 1, wl, sizeof wl);
            return fail(c, w, "'%s' is not one of: %s", tok[0], wl);
        }
        f->kind = (SensorFaultKind)idx;
        c->fault_kind_set[si][k] = true;
        return 0;
    }
    KeyDef kd;
    memset(&kd, 0, sizeof kd);
    kd.key = key;
    kd.type = T_NUM;
    double si_v[9];
    const Unit *u;
    if (strcmp(field, "start") == 0 || strcmp(field, "duration") == 0) {
        kd.uc = U_TIME;
        kd.count = 1;
        kd.min = field[0] == 's' ? 0.0 : 1e-6;
        kd.max = field[0] == 's' ? 1e9 : 1e12;
    } else if (strcmp(field, "value") == 0) {
        kd.uc = FAULT_SENSORS[si].value_uc;
        kd.count = 3;
        kd.min = -BIG;
        kd.max = BIG;
    } else {
        return fail(c, w, "unknown fault field '%s' (kind, start, duration, value)", field);
    }
    if (parse_numbers(c, w, &kd, tok, ntok, si_v, &u) != 0) {
        return -1;
    }
    if (field[0] == 's') {
        f->t_start_s = si_v[0];
    } else if (field[0] == 'd') {
        f->duration_s = si_v[0];
    } else {
        memcpy(f->value, si_v, sizeof f->value);
    }
    return 0;
}

static int parse_text(Ctx *c, const char *text, const char *fname, int depth);

static int parse_file(Ctx *c, const char *path, int depth, const Where *from)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        if (from != NULL) {
            return fail(c, from, "cannot open included file %s: %s", path, strerror(errno));
        }
        snprintf(c->err, (size_t)c->err_len, "%s: cannot open scenario file: %s", path,
                 strerror(errno));
        return -1;
    }
    char *buf = malloc(SCN_FILE_MAX + 1);
    if (buf == NULL) {
        fclose(fp);
        snprintf(c->err, (size_t)c->err_len, "%s: out of memory", path);
        return -1;
    }
    size_t n = fread(buf, 1, SCN_FILE_MAX + 1, fp);
    fclose(fp);
    if (n > SCN_FILE_MAX) {
        free(buf);
        snprintf(c->err, (size_t)c->err_len, "%s: file larger than %d bytes", path, SCN_FILE_MAX);
        return -1;
    }
    buf[n] = '\0';
    int r = parse_text(c, buf, path, depth);
    free(buf);
    return r;
}

static bool valid_key_chars(const char *k)
{
    if (*k == '\0') {
        return false;
    }
    for (; *k; k++) {
        if (!(isalnum((unsigned char)*k) || *k == '_' || *k == '.')) {
            return false;
        }
    }
    return true;
}

static int parse_line(Ctx *c, char *line, const char *fname, int lineno, int depth)
{
    Where w = {fname, lineno, "", depth};
    char *hash = strchr(line, '#');
    if (hash) {
        *hash = '\0';
    }
    char *s = trim(line);
    if (*s == '\0') {
        return 0;
    }
    char *eq = strchr(s, '=');
    if (eq == NULL) {
        return fail(c, &w, "expected 'key = value unit', got '%s'", s);
    }
    *eq = '\0';
    char *key = trim(s);
    char *val = trim(eq + 1);
    w.key = key;
    if (!valid_key_chars(key)) {
        return fail(c, &w, "malformed key");
    }
    if (*val == '\0') {
        return fail(c, &w, "missing value");
    }
    if (strncmp(key, "fw.", 3) == 0) {
        const char *name = key + 3;
        if (*name == '\0' || strlen(name) >= SCN_NAME_MAX) {
            return fail(c, &w, "firmware parameter name empty or too long");
        }
        if (strlen(val) >= SCN_VALUE_MAX) {
            return fail(c, &w, "value too long (max %d characters)", SCN_VALUE_MAX - 1);
        }
        if (note_seen(c, &w, key) != 0) {
            return -1;
        }
        ScnFwParam *p = NULL;
        for (int i = 0; i < c->rc.n_fw; i++) {
            if (strcmp(c->rc.fw[i].name, name) == 0) {
                p = &c->rc.fw[i]; /* an override of an included file's value */
            }
        }
        if (p == NULL) {
            if (c->rc.n_fw == SCN_MAX_FW) {
                return fail(c, &w, "more than %d firmware parameters", SCN_MAX_FW);
            }
            p = &c->rc.fw[c->rc.n_fw++];
        }
        snprintf(p->name, sizeof p->name, "%s", name);
        snprintf(p->value, sizeof p->value, "%s", val);
        snprintf(p->file, sizeof p->file, "%s", fname);
        p->line = lineno;
        return 0;
    }
    for (int i = 0; i < N_KEYS; i++) {
        if (KEYS[i].type == T_TLE && strcmp(KEYS[i].key, key) == 0) {
            if (note_seen(c, &w, KEYS[i].group) != 0) {
                return -1;
            }
            return apply_tle_text(c, &w, val);
        }
    }
    char *tok[SCN_TOK_MAX + 1];
    int ntok = tokenize(val, tok, SCN_TOK_MAX);
    if (ntok > SCN_TOK_MAX) {
        return fail(c, &w, "too many values");
    }
    if (strcmp(key, "include") == 0) {
        if (ntok != 1) {
            return fail(c, &w, "expected one file name");
        }
        if (depth + 1 >= SCN_INCLUDE_DEPTH) {
            return fail(c, &w, "includes nested deeper than %d (a cycle?)", SCN_INCLUDE_DEPTH);
        }
        char path[PLANT_PATH_MAX];
        if (resolve_path(fname, tok[0], path, sizeof path) != 0) {
            return fail(c, &w, "path too long");
        }
        return parse_file(c, path, depth + 1, &w);
    }
    if (strncmp(key, "fault.", 6) == 0) {
        return apply_fault_key(c, &w, key, tok, ntok);
    }
    for (int i = 0; i < N_KEYS; i++) {
        if (strcmp(KEYS[i].key, key) == 0) {
            return apply_key(c, &w, &KEYS[i], tok, ntok);
        }
    }
    return fail(c, &w, "unknown key");
}

static int parse_text(Ctx *c, const char *text, const char *fname, int depth)
{
    char line[SCN_LINE_MAX];
    int lineno = 0;
    const char *p = text;
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        lineno++;
        if (len >= sizeof line) {
            Where w = {fname, lineno, "", depth};
            return fail(c, &w, "line longer than %d characters", SCN_LINE_MAX - 1);
        }
        memcpy(line, p, len);
        line[len] = '\0';
        if (parse_line(c, line, fname, lineno, depth) != 0) {
            return -1;
        }
        p += len;
        if (*p == '\n') {
            p++;
        }
    }
    return 0;
}

/* ---------------------------------------------------------------- public */
void run_config_defaults(RunConfig *rc)
{
    memset(rc, 0, sizeof *rc);
    snprintf(rc->name, sizeof rc->name, "%s", "unnamed");
    rc->duration_s = 0.0; /* 0: one orbit of the configured orbit (resolved at load) */
    rc->plant_dt_s = 0.01;
    rc->fw_cycle_s = 0.1;
    rc->seed = 1;
}

static void name_from_path(const char *path, char *out, size_t n)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    size_t len = strlen(b);
    if (len > 4 && strcmp(b + len - 4, ".scn") == 0) {
        len -= 4;
    }
    if (len >= n) {
        len = n - 1;
    }
    memcpy(out, b, len);
    out[len] = '\0';
}

static const Seen *find_seen(const Ctx *c, const char *name)
{
    for (int i = 0; i < c->n_seen; i++) {
        if (strcmp(c->seen[i].key, name) == 0) {
            return &c->seen[i];
        }
    }
    return NULL;
}

/* A TLE sets the whole orbit and its epoch: it overrides the elements of an included file,
 * an element key in the TLE's own file (or one including it) contradicts it.  Then the
 * orbit from the TLE, through the plant. */
static int apply_tle_orbit(Ctx *c)
{
    const Seen *t = find_seen(c, "orbit.tle");
    Where wt = {t ? t->file : "?", t ? t->line : 0, "orbit.tle", 0};
    for (int i = 0; i < N_KEYS; i++) {
        const Seen *s = find_seen(c, KEYS[i].key);
        if (s != NULL && t != NULL && s->depth <= t->depth &&
            (KEYS[i].sp == SP_ORBIT_EL || KEYS[i].sp == SP_ALTITUDE)) {
            Where w = {s->file, s->line, KEYS[i].key, 0};
            return fail(c, &w, "conflicts with the TLE at %s:%d (it sets the whole orbit and "
                               "its epoch)", t->file, t->line);
        }
    }
    char e2[SCN_ERR_MAX];
    if (c->plant != NULL && c->plant->orbit_from_tle(c->pc.tle_line[0], c->pc.tle_line[1], &c->pc,
                                                     e2, (int)sizeof e2) != 0) {
        return fail(c, &wt, "%s", e2);
    }
    return 0;
}

static int finish(Ctx *c, const char *fname, PlantConfig *pc, RunConfig *rc)
{
    Where w = {fname, 0, "", 0};
    for (int s = 0; s < N_FAULT_SENSORS; s++) {
        SensorFaultList *fl = (SensorFaultList *)((char *)&c->pc + FAULT_SENSORS[s].off);
        for (int k = 0; k < fl->n; k++) {
            if (!c->fault_kind_set[s][k]) {
                Where wf = {c->fault_first_line[s][k] ? c->fault_first_file[s][k] : fname,
                            c->fault_first_line[s][k], "", 0};
                return fail(c, &wf, "fault.%s.%d: no kind given (faults are numbered from 0)",
                            FAULT_SENSORS[s].name, k);
            }
            if (fl->f[k].duration_s == 0.0) {
                fl->f[k].duration_s = 1e12; /* not given: to the end of the run */
            }
        }
    }
    if (c->pc.tle_given && apply_tle_orbit(c) != 0) {
        return -1;
    }
    if (c->plant != NULL) {
        double period = 2.0 * SCN_PI / c->plant->mean_motion(c->pc.orbit.a_m);
        if (c->duration_in_orbits) {
            c->rc.duration_s = c->duration_orbits * period;
        } else if (c->rc.duration_s == 0.0) {
            c->rc.duration_s = period;
        }
    } else if (c->duration_in_orbits) {
        c->rc.duration_s = 0.0; /* no orbit period without the plant: unknown */
    }
    double ratio = c->rc.fw_cycle_s / c->rc.plant_dt_s;
    if (ratio < 1.0 - 1e-9 || fabs(ratio - floor(ratio + 0.5)) > 1e-9 * ratio) {
        return fail(c, &w, "run.fw_cycle (%g s) must be an integer multiple of run.plant_dt (%g s)",
                    c->rc.fw_cycle_s, c->rc.plant_dt_s);
    }
    c->pc.seed = c->rc.seed;
    c->pc.dt_s = c->rc.plant_dt_s;
    if (c->pc.igrf_path[0] != '/') {
        /* the default (relative to the working directory): absolute, so that a written
         * scenario reads back the same from anywhere */
        char cwd[PLANT_PATH_MAX], abs_path[PLANT_PATH_MAX * 2];
        if (getcwd(cwd, sizeof cwd) != NULL) {
            snprintf(abs_path, sizeof abs_path, "%s/%s", cwd, c->pc.igrf_path);
            if (strlen(abs_path) < PLANT_PATH_MAX) {
                memcpy(c->pc.igrf_path, abs_path, strlen(abs_path) + 1);
            }
        }
    }
    char e2[SCN_ERR_MAX];
    if (c->plant != NULL && c->plant->check(&c->pc, e2, (int)sizeof e2) != 0) {
        snprintf(c->err, (size_t)c->err_len, "%s: inconsistent configuration: %s", fname, e2);
        return -1;
    }
    name_from_path(fname, c->rc.name, sizeof c->rc.name);
    if (pc != NULL) {
        memcpy(pc, &c->pc, sizeof *pc);
    }
    memcpy(rc, &c->rc, sizeof *rc);
    return 0;
}

static Ctx *ctx_new(const ScnPlantOps *plant, char *err, int err_len)
{
    Ctx *c = calloc(1, sizeof *c);
    if (c == NULL) {
        snprintf(err, (size_t)err_len, "scenario: out of memory");
        return NULL;
    }
    c->plant = plant;
    if (plant != NULL) {
        plant->defaults(&c->pc);
    }
    run_config_defaults(&c->rc);
    c->err = err;
    c->err_len = err_len;
    return c;
}

int scenario_load_with(const ScnPlantOps *plant, const char *path, PlantConfig *pc, RunConfig *rc,
                       char *err, int err_len)
{
    Ctx *c = ctx_new(plant, err, err_len);
    if (c == NULL) {
        return -1;
    }
    int r = parse_file(c, path, 0, NULL);
    if (r == 0) {
        r = finish(c, path, pc, rc);
    }
    free(c);
    return r;
}

int scenario_parse_text_with(const ScnPlantOps *plant, const char *text, const char *fname,
                             PlantConfig *pc, RunConfig *rc, char *err, int err_len)
{
    Ctx *c = ctx_new(plant, err, err_len);
    if (c == NULL) {
        return -1;
    }
    int r = parse_text(c, text, fname, 0);
    if (r == 0) {
        r = finish(c, fname, pc, rc);
    }
    free(c);
    return r;
}

const ScnFwParam *scenario_fw_find(const RunConfig *rc, const char *name)
{
    for (int i = 0; i < rc->n_fw; i++) {
        if (strcmp(rc->fw[i].name, name) == 0) {
            return &rc->fw[i];
        }
    }
    return NULL;
}

void scenario_list_keys(FILE *f)
{
    fprintf(f, "%-28s %-5s %-40s %s\n", "key", "count", "units (first = SI)", "range (SI)");
    for (int i = 0; i < N_KEYS; i++) {
        const KeyDef *k = &KEYS[i];
        char ul[160];
        if (k->type == T_NUM || k->type == T_INT) {
            unit_list(k->uc, ul, sizeof ul);
            fprintf(f, "%-28s %-5d %-40s [%g, %g]\n", k->key, k->count, ul, k->min, k->max);
        } else {
            const char *what = k->type == T_BOOL ? "true | false"
                               : k->type == T_PATH ? "path"
                               : k->type == T_TLE  ? "<TLE line 1> | <TLE line 2>"
                                                   : "";
            if (k->type == T_WORD) {
                word_list(words_of(k), ul, sizeof ul);
                what = ul;
            }
            fprintf(f, "%-28s %-5d %-40s\n", k->key, 1, what);
        }
    }
    fprintf(f, "%-28s %-5s %s\n", "fault.<s>.<0..3>.kind", "1", "stuck | dropout | nan | spike | bias_jump | drift (sensors); open (coil), dead (wheel), silent | reset (tcu)");
    fprintf(f, "%-28s %-5s %s\n", "fault.<s>.<0..3>.start", "1", "s (time units)");
    fprintf(f, "%-28s %-5s %s\n", "fault.<s>.<0..3>.duration", "1", "s (default: to the end)");
    fprintf(f, "%-28s %-5s %s\n", "fault.<s>.<0..3>.value", "3", "mag: T, gyro: rad/s, sun: -, tach: rad/s (drift: per s); coil/wheel: axis mask (nonzero = affected)");
    fprintf(f, "%-28s %-5s %s\n", "fw.<name>", "-", "verbatim text for the firmware's parameter table");
    fprintf(f, "%-28s %-5s %s\n", "include", "1", "path relative to the including file");
}

/* ---------------------------------------------------------------- writer */
static const void *cdest(const PlantConfig *pc, const RunConfig *rc, const KeyDef *k)
{
    const char *base = k->dest == D_PC ? (const char *)pc : (const char *)rc;
    return base + k->off;
}

static void write_nums(FILE *f, const char *key, const double *v, int n, UClass uc)
{
    fprintf(f, "%s =", key);
    for (int i = 0; i < n; i++) {
        fprintf(f, " %.17g", v[i]);
    }
    fprintf(f, " %s\n", UNITS[uc][0].name);
}

/* Of the keys of one group (init.attitude, init.rate), only the form in use is written;
 * the orbit model always as orbit.model. */
static bool not_the_form_in_use(const PlantConfig *pc, const KeyDef *k)
{
    switch (k->sp) {
    case SP_ORBIT_J2:
        return true;
    case SP_EULER:
    case SP_QBO:
        return (k->sp == SP_QBO) != (pc->att_init == PLANT_ATT_QUAT_BO);
    case SP_OMEGA_BO:
    case SP_OMEGA_BN:
        return (k->sp == SP_OMEGA_BN) != (pc->rate_frame == PLANT_RATE_INERTIAL);
    case SP_ALTITUDE: /* a TLE is written as the TLE, not as the elements it gave */
    case SP_ORBIT_EL:
        return pc->tle_given;
    case SP_TLE:
        return !pc->tle_given;
    case SP_TLE_FILE: /* its lines are written as orbit.tle */
        return true;
    default:
        return false;
    }
}

/* The numbers of the keys stored as something derived from them, back as written (1), or
 * 0 for any other key. */
static int write_derived_nums(FILE *f, const PlantConfig *pc, const RunConfig *rc,
                              const KeyDef *k)
{
    double v[3];
    switch (k->sp) {
    case SP_ALTITUDE:
        v[0] = pc->orbit.a_m - EARTH_R_MEAN_M;
        write_nums(f, k->key, v, 1, k->uc);
        return 1;
    case SP_DURATION:
        write_nums(f, k->key, &rc->duration_s, 1, k->uc);
        return 1;
    case SP_INERTIA_DIAG:
        for (int j = 0; j < 3; j++) {
            v[j] = pc->physics.inertia_B[j][j];
        }
        write_nums(f, k->key, v, 3, k->uc);
        return 1;
    case SP_INERTIA_PROD:
        v[0] = -pc->physics.inertia_B[0][1];
        v[1] = -pc->physics.inertia_B[0][2];
        v[2] = -pc->physics.inertia_B[1][2];
        write_nums(f, k->key, v, 3, k->uc);
        return 1;
    default:
        return 0;
    }
}

/* The word choices and the integers (1), or 0 for any other key. */
static int write_words_and_ints(FILE *f, const PlantConfig *pc, const RunConfig *rc,
                                const KeyDef *k)
{
    switch (k->sp) {
    case SP_FIELD_MODEL:
        fprintf(f, "%s = %s\n", k->key,
                W_FIELD[pc->field_model == GEOMAG_PAPER_DIPOLE
                            ? 0
                            : (pc->field_model == GEOMAG_TILTED_DIPOLE ? 1 : 2)]);
        return 1;
    case SP_FIELD_HOLD:
        fprintf(f, "%s = %s\n", k->key, W_HOLD[pc->field_hold == PLANT_HOLD_START ? 1 : 0]);
        return 1;
    case SP_STAND_MODEL:
        fprintf(f, "%s = %s\n", k->key, W_STAND[pc->stand.model == STAND_PAPER ? 1 : 0]);
        return 1;
    case SP_SEED:
        fprintf(f, "%s = %llu -\n", k->key, (unsigned long long)rc->seed);
        return 1;
    case SP_NMAX:
        fprintf(f, "%s = %d -\n", k->key, pc->igrf_nmax);
        return 1;
    case SP_ORBIT_MODEL:
        fprintf(f, "%s = %s\n", k->key, W_ORBIT[pc->orbit.model]);
        return 1;
    case SP_ZONAL:
        fprintf(f, "%s = %d -\n", k->key, pc->orbit.cowell.zonal_degree);
        return 1;
    default:
        return 0;
    }
}

/* A key stored as given: a bool, a path or its numbers. */
static void write_plain(FILE *f, const PlantConfig *pc, const RunConfig *rc, const KeyDef *k)
{
    const void *d = cdest(pc, rc, k);
    if (k->type == T_TLE) {
        fprintf(f, "%s = %s | %s\n", k->key, pc->tle_line[0], pc->tle_line[1]);
    } else if (k->type == T_BOOL) {
        bool b;
        memcpy(&b, d, sizeof b);
        fprintf(f, "%s = %s\n", k->key, b ? "true" : "false");
    } else if (k->type == T_PATH) {
        fprintf(f, "%s = %s\n", k->key, (const char *)d);
    } else if (k->type == T_NUM) {
        double v[9];
        size_t stride = k->stride ? k->stride : sizeof(double);
        for (int j = 0; j < k->count; j++) {
            memcpy(&v[j], (const char *)d + (size_t)j * stride, sizeof(double));
        }
        write_nums(f, k->key, v, k->count, k->uc);
    }
}

static void write_key(FILE *f, const PlantConfig *pc, const RunConfig *rc, const KeyDef *k)
{
    if (not_the_form_in_use(pc, k) || write_derived_nums(f, pc, rc, k) ||
        write_words_and_ints(f, pc, rc, k)) {
        return;
    }
    write_plain(f, pc, rc, k);
}

static void write_faults(FILE *f, const PlantConfig *pc)
{
    for (int s = 0; s < N_FAULT_SENSORS; s++) {
        const SensorFaultList *fl =
            (const SensorFaultList *)((const char *)pc + FAULT_SENSORS[s].off);
        for (int k = 0; k < fl->n; k++) {
            char key[64];
            const SensorFault *x = &fl->f[k];
            fprintf(f, "fault.%s.%d.kind = %s\n", FAULT_SENSORS[s].name, k, W_FAULT[x->kind]);
            snprintf(key, sizeof key, "fault.%s.%d.start", FAULT_SENSORS[s].name, k);
            write_nums(f, key, &x->t_start_s, 1, U_TIME);
            snprintf(key, sizeof key, "fault.%s.%d.duration", FAULT_SENSORS[s].name, k);
            write_nums(f, key, &x->duration_s, 1, U_TIME);
            snprintf(key, sizeof key, "fault.%s.%d.value", FAULT_SENSORS[s].name, k);
            write_nums(f, key, x->value, 3, FAULT_SENSORS[s].value_uc);
        }
    }
}

/* Every key of the table, then the faults, then the firmware parameters verbatim. */
int scenario_write(const char *path, const PlantConfig *pc, const RunConfig *rc)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return -1;
    }
    fprintf(f, "# Written by scenario_write (scenario '%s'); SI units.\n", rc->name);
    for (int i = 0; i < N_KEYS; i++) {
        write_key(f, pc, rc, &KEYS[i]);
    }
    write_faults(f, pc);
    for (int i = 0; i < rc->n_fw; i++) {
        fprintf(f, "fw.%s = %s\n", rc->fw[i].name, rc->fw[i].value);
    }
    return fclose(f) == 0 ? 0 : -1;
}
