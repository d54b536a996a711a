/* Actuator command conversion; see actuators.h. */
#include "core/control/actuators.h"

AdcsStatus coil_drv_params_check(const CoilDrvParams *p)
{
    for (int i = 0; i < 3; i++) {
        if (!adcs_isfinitef(p->gain_Am2_per_A[i]) || !(p->gain_Am2_per_A[i] > 0.0f) ||
            !adcs_isfinitef(p->res_ohm[i]) || !(p->res_ohm[i] > 0.0f)) {
            return ADCS_E_PARAM;
        }
    }
    if (!adcs_isfinitef(p->v_supply) || !(p->v_supply > 0.0f) || !adcs_isfinitef(p->duty_max) ||
        !(p->duty_max > 0.0f) || p->duty_max > 1.0f || !adcs_isfinitef(p->deadband) || p->deadband < 0.0f ||
        !(p->deadband < p->duty_max)) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

AdcsStatus wheel_drv_params_check(const WheelDrvParams *p)
{
    if (!adcs_isfinitef(p->i_m) || !(p->i_m > 0.0f) || !adcs_isfinitef(p->t_g) || p->t_g < 0.0f ||
        !adcs_isfinitef(p->mu) || !(p->mu > 0.0f) || !adcs_isfinitef(p->u_max) || !(p->u_max > 0.0f)) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void actuators_reset(ActuatorState *s)
{
    *s = (ActuatorState){0};
}

AdcsStatus coil_command(ActuatorState *s, const CoilDrvParams *p, Vec3f m_B, float on_time_s, bool enable,
                        CoilCommand *out)
{
    *out = (CoilCommand){{0.0f, 0.0f, 0.0f}, 0.0f, ++s->coilSeq, 0u, 1u};
    AdcsStatus st = ADCS_OK;
    if (!v3_is_finite(m_B) || !adcs_isfinitef(on_time_s) || on_time_s < 0.0f) {
        out->valid = 0u;
        s->nInvalid++;
        return ADCS_E_NONFINITE;
    }
    if (!enable) {
        return ADCS_OK;
    }
    bool sat = false;
    for (int i = 0; i < 3; i++) {
        float amps = m_B.v[i] / p->gain_Am2_per_A[i];
        float d = amps * p->res_ohm[i] / p->v_supply;
        if (adcs_fabsf(d) > p->duty_max) {
            d = d > 0.0f ? p->duty_max : -p->duty_max;
            sat = true;
        }
        if (adcs_fabsf(d) < p->deadband) {
            d = 0.0f;
        }
        out->duty[i] = d;
    }
    if (sat) {
        s->nCoilSat++;
    }
    out->on_time_s = on_time_s;
    out->enable = 1u;
    return st;
}

Vec3f coil_dipole_from_duty(const CoilDrvParams *p, const float duty[3])
{
    Vec3f m;
    for (int i = 0; i < 3; i++) {
        m.v[i] = duty[i] * p->v_supply / p->res_ohm[i] * p->gain_Am2_per_A[i];
    }
    return m;
}

/* Enabled command: each voltage clamped to +-u_max (bit i of saturated set), counted. */
static void apply_voltage_limit(ActuatorState *s, const WheelDrvParams *p, const float u_V[3],
                                WheelCommand *out)
{
    for (int i = 0; i < 3; i++) {
        float u = u_V[i];
        if (adcs_fabsf(u) > p->u_max) {
            u = u > 0.0f ? p->u_max : -p->u_max;
            out->saturated = (uint8_t)(out->saturated | (1u << i));
        }
        out->voltage[i] = u;
    }
    if (out->saturated != 0u) {
        s->nWheelSat++;
    }
    out->enable = 1u;
}

AdcsStatus wheel_command(ActuatorState *s, const WheelDrvParams *p, Vec3f h_B, Vec3f hdot_B, bool enable,
                         WheelCommand *out)
{
    *out = (WheelCommand){{0.0f, 0.0f, 0.0f}, ++s->wheelSeq, 0u, 1u, 0u};
    if (!v3_is_finite(h_B) || !v3_is_finite(hdot_B)) {
        out->valid = 0u;
        s->nInvalid++;
        return ADCS_E_NONFINITE;
    }
    if (!enable) {
        return ADCS_OK;
    }
    float g = 1.0f / (p->mu * p->i_m);
    float u[3];
    for (int i = 0; i < 3; i++) {
        u[i] = (p->t_g * hdot_B.v[i] + h_B.v[i]) * g;
    }
    apply_voltage_limit(s, p, u, out);
    return ADCS_OK;
}

AdcsStatus wheel_command_voltage(ActuatorState *s, const WheelDrvParams *p, const float u_V[3], bool enable,
                                 WheelCommand *out)
{
    *out = (WheelCommand){{0.0f, 0.0f, 0.0f}, ++s->wheelSeq, 0u, 1u, 0u};
    for (int i = 0; i < 3; i++) {
        if (!adcs_isfinitef(u_V[i])) {
            out->valid = 0u;
            s->nInvalid++;
            return ADCS_E_NONFINITE;
        }
    }
    if (!enable) {
        return ADCS_OK;
    }
    apply_voltage_limit(s, p, u_V, out);
    return ADCS_OK;
}
