/** @file plant_config.h  @brief PlantConfig (everything a scenario sets) and the Plant object.
 *
 *  Frames (see orbit.h): N inertial, O the papers' orbital frame (x_O along velocity, y_O
 *  radial up, z_O = x_O x y_O = minus the orbit normal), B body.  dcm_BO is passive
 *  (v_B = dcm_BO v_O); the papers' A is dcm_OB.  Euler angles y-z-x (alpha about y, beta about
 *  z, gamma about x): dcm_BO = R1(gamma) R3(beta) R2(alpha).
 *
 *  Initial state: attitude relative to O (quaternion q_BO or the papers' Euler angles);
 *  initial rate in body axes either relative to O (omega_BO_B, what the papers' Fig. 2 and
 *  law (7) use) or inertial (omega_BN_B, what a gyro measures); initial wheel momentum as the
 *  paper-001 H = I_M Omega (relative to the body) in N m s.
 */
#ifndef SIM_PLANT_CONFIG_H
#define SIM_PLANT_CONFIG_H

#include <stdbool.h>
#include <stdint.h>

#include "plant/geomag.h"
#include "plant/orbit.h"
#include "plant/physics.h"
#include "plant/plant.h"
#include "plant/sensors.h"
#include "plant/stand.h"

#define PLANT_PATH_MAX 256

typedef enum { PLANT_ATT_EULER_YZX = 0, PLANT_ATT_QUAT_BO = 1 } PlantAttInit;
typedef enum { PLANT_RATE_REL_ORBIT = 0, PLANT_RATE_INERTIAL = 1 } PlantRateFrame;
/** When in the step the field and position are evaluated (held over the RK4 step). */
typedef enum { PLANT_HOLD_MIDPOINT = 0, PLANT_HOLD_START = 1 } PlantFieldHold;

struct PlantConfig {
    /* orbit and environment */
    OrbitElements   orbit;
    GeomagModelKind field_model;
    char            igrf_path[PLANT_PATH_MAX]; /**< coefficient file (IGRF and tilted dipole) */
    int             igrf_nmax;                 /**< degree used by GEOMAG_IGRF (1..13) */
    double          field_b0_T;                /**< [T] paper dipole: equatorial field at R_E */
    PlantFieldHold  field_hold;                /**< default midpoint (see plant.c) */
    double          field_knot_s;              /**< [s] orbit and field evaluated exactly every
                                                    field_knot_s and interpolated linearly in
                                                    between (0 = exact at every step); the
                                                    error is measured in test_plant.c */

    /* body, wheels, coils, disturbances (plant/physics.h) */
    PhysicsParams   physics;
    double          supply_V;                  /**< [V] coil H-bridge supply */

    /* The Sun and the environment torques beside gravity gradient and the residual dipole;
     * all off by default (the shipped scenarios' outputs unchanged).  sun_precise: the
     * Sun from sun_position_precise_N, seen from the spacecraft (the 10" parallax of a LEO
     * orbit), instead of the geocentric Almanac direction.  shadow_conical: the lit fraction
     * of the solar disk (sun.h, umbra and penumbra) instead of the cylinder; the sun sensor
     * then sees the Sun while the fraction is >= sun_min_lit, and the truth's eclipse flag
     * is the fraction below 1/2.  SRP and drag act on the six faces of a box (disturb.h),
     * held over the step at the start-of-step attitude (they change over hours of attitude
     * motion, not 10 ms); SRP scales with the lit fraction (1 or 0 with the cylinder). */
    bool            sun_precise;
    bool            shadow_conical;
    double          sun_min_lit;               /**< [-] lit fraction the sun sensor needs */
    bool            disturb_srp;
    bool            disturb_aero;
    double          disturb_cd;                /**< [-] drag coefficient of every face */
    double          body_size_m[3];            /**< [m] box edge lengths along body x, y, z */
    double          body_box_centre_m[3];      /**< [m] box centre from the centre of mass */
    double          body_c_spec;               /**< [-] specular reflectivity of the faces */
    double          body_c_diff;               /**< [-] diffuse reflectivity of the faces */

    /* sensors */
    MagParams       mag;
    GyroParams      gyro;
    SunParams       sun;
    TachParams      tach;
    CoilSenseParams coil_sense;
    /* actuator faults (sensors.h: OPEN coils, DEAD wheels, SILENT/RESET control unit) */
    SensorFaultList coil_faults;
    SensorFaultList wheel_faults;
    SensorFaultList tcu_faults;

    /* Ground test stand (paper 000, eq. 10-12) instead of the orbiting body.  The stand takes
     * its inertia from physics.inertia_B (J_yz must be 0), its coil from physics.coils[0]
     * (body x) and the supply above; the site field is IGRF's inclination at the site with the
     * paper's |B| and declination when field_model is IGRF, else stand_params_default's.
     * In stand mode the "orbital" frame of PlantTruth is the lab frame L (NED), the gyro sees
     * phi' n plus the Earth's rotation, the sun sensor is invalid (indoors) and init.* keys
     * other than the stand's are not used. */
    bool            stand_enabled;
    StandParams     stand;           /**< axis n, model, damping (rest filled by plant_init) */
    double          stand_lat_rad;   /**< [rad] geodetic latitude of the site */
    double          stand_lon_rad;   /**< [rad] east longitude */
    double          stand_alt_m;     /**< [m] height */
    double          stand_b_T;       /**< [T] |B| at the site (paper: 51 uT) */
    double          stand_decl_rad;  /**< [rad] magnetic declination (paper: 7 deg) */
    double          stand_phi0_rad;  /**< [rad] initial turn angle */
    double          stand_phidot0_rad_s; /**< [rad/s] initial turn rate */
    double          stand_encoder_lsb_rad; /**< [rad] resolution of the suspension's angle
                                                encoder, reported as the attitude from the
                                                reference (0: no encoder) */

    /* Orbit from a TLE (scenario orbit.tle / orbit.tle_file): the two lines as given and
     * SGP4's state at the TLE epoch in N (sgp4.h: the TEME -> N treatment and its error).
     * orbit then holds that state's osculating elements (orbit_rv.h) and orbit.epoch_jd the
     * TLE epoch, so the element-based orbit starts from exactly orbit_r0_N, orbit_v0_N (the
     * velocity too when orbit.j2 is false; with J2 its secular rates on osculating elements
     * add 10 m/s).  Two-body from that state leaves SGP4's track by 33 km an orbit for the
     * 550 km tle_sso (J2 on: 88 km): a propagator that integrates the state will not. */
    bool            tle_given;
    char            tle_line[2][72];
    double          orbit_r0_N[3];   /**< [m] position at the epoch (tle_given) */
    double          orbit_v0_N[3];   /**< [m/s] velocity at the epoch (tle_given) */

    /* initial state */
    PlantAttInit    att_init;
    double          q_BO0[4];        /**< scalar-first, used when att_init = QUAT_BO */
    double          euler_yzx0[3];   /**< [rad] alpha, beta, gamma, used when att_init = EULER */
    PlantRateFrame  rate_frame;
    double          omega0_B[3];     /**< [rad/s] initial body rate, frame per rate_frame */
    double          wheel_h0[3];     /**< [N m s] initial wheel momentum H = I_M Omega */

    uint64_t        seed;            /**< noise seed (each sensor its own stream) */
    double          dt_s;            /**< [s] plant step (default 0.01 s, 100 Hz) */
};

struct Plant {
    PlantConfig    cfg;
    OrbitPropagator orb;           /**< cfg.orbit prepared once */
    GeomagModel    field;
    PhysicsState   st;
    PhysicsInputs  in;             /**< inputs of the last step (duty, voltages, field...) */
    PhysicsOutputs out;            /**< observables after the last step */
    StandState     stand_st;
    MagState       mag;
    GyroState      gyro;
    SunState       sun;
    TachState      tach;
    CoilSenseState coil_sense;
    uint64_t       step_count;     /**< time = step_count * dt: no accumulated rounding */
    double         gyro_angle_B[3];/**< [rad] integral of omega_BN_B since the last gyro sample */
    double         gyro_since_s;   /**< [s] time that integral spans */
    double         last_sample_t_s;
    bool           sampled_once;
    double         knot_t[2];      /**< [s] bracketing times of the field/position knots */
    double         knot_b_N[2][3]; /**< [T] exact field at the knots */
    double         knot_r_N[2][3]; /**< [m] exact position at the knots */
    bool           knots_valid;
    int          (*field_src)(void *ctx, double t_s, double b_N[3], double r_N[3]);
    void          *field_src_ctx;  /**< plant_set_field_source() */
    DisturbPlate   plates[DISTURB_MAX_PLATES]; /**< the box's faces (plant_init) */
    PlantEnvStats  env;            /**< SRP and drag accounting over the steps */
    double         sun_knot_t[2];  /**< [s] knots of the precise Sun (plant.c) */
    double         sun_knot_r[2][3]; /**< [m] exact Earth-Sun vectors at the knots */
    bool           sun_knots_valid;
    uint32_t       input_rejects;  /**< non-finite commands replaced by 0 */
    uint32_t       step_errors;    /**< physics_step refusals */
};

#endif
