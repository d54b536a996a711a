/** @file pil_record.c  @brief PIL record packing (little-endian, IEEE-754 binary32). */
#include "pil/pil_record.h"

#include <string.h>

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static void put_f32(uint8_t *p, float f)
{
    uint32_t v;
    memcpy(&v, &f, sizeof v);
    put_u32(p, v);
}

static float get_f32(const uint8_t *p)
{
    uint32_t v = get_u32(p);
    float f;
    memcpy(&f, &v, sizeof f);
    return f;
}

static size_t put_vec(uint8_t *p, Vec3f v)
{
    for (int k = 0; k < 3; k++) {
        put_f32(p + 4 * k, v.v[k]);
    }
    return 12u;
}

static size_t get_vec(const uint8_t *p, Vec3f *v)
{
    for (int k = 0; k < 3; k++) {
        v->v[k] = get_f32(p + 4 * k);
    }
    return 12u;
}

void pil_pack_input(const AdcsSensorInput *in, uint8_t rec[PIL_IN_RECORD_BYTES])
{
    size_t o = 0;
    put_u32(rec + o, in->seq);                          o += 4;
    put_u32(rec + o, (uint32_t)in->t_us);               o += 4;
    put_u32(rec + o, (uint32_t)(in->t_us >> 32));       o += 4;
    o += put_vec(rec + o, in->mag_B);
    o += put_vec(rec + o, in->gyro_B);
    o += put_vec(rec + o, in->sun_B);
    o += put_vec(rec + o, in->wheel_speed);
    o += put_vec(rec + o, in->coil_current);
    put_u32(rec + o, in->valid);                        o += 4;
    for (int k = 0; k < 4; k++) { put_f32(rec + o, in->att_q_BO.q[k]); o += 4; }
}

void pil_unpack_input(const uint8_t rec[PIL_IN_RECORD_BYTES], AdcsSensorInput *in)
{
    size_t o = 0;
    memset(in, 0, sizeof *in);
    in->seq = get_u32(rec + o);                                         o += 4;
    in->t_us = (uint64_t)get_u32(rec + o);                              o += 4;
    in->t_us |= (uint64_t)get_u32(rec + o) << 32;                       o += 4;
    o += get_vec(rec + o, &in->mag_B);
    o += get_vec(rec + o, &in->gyro_B);
    o += get_vec(rec + o, &in->sun_B);
    o += get_vec(rec + o, &in->wheel_speed);
    o += get_vec(rec + o, &in->coil_current);
    in->valid = get_u32(rec + o);                                       o += 4;
    for (int k = 0; k < 4; k++) { in->att_q_BO.q[k] = get_f32(rec + o); o += 4; }
}

void pil_pack_output(const AdcsCycleOutput *out, uint32_t cycle_insns,
                     uint8_t rec[PIL_OUT_RECORD_BYTES])
{
    size_t o = 0;
    memset(rec, 0, PIL_OUT_RECORD_BYTES);
    put_u32(rec + o, out->seq);                                                  o += 4;
    rec[o] = out->mode;
    rec[o + 1] = out->valid;
    rec[o + 2] = (uint8_t)out->cmd_counter;
    rec[o + 3] = (uint8_t)(out->cmd_counter >> 8);                               o += 4;
    o += put_vec(rec + o, out->dipole_B);
    for (int k = 0; k < 3; k++) { put_f32(rec + o, out->pwm_duty[k]); o += 4; }
    put_f32(rec + o, out->coil_on_time_s);                                       o += 4;
    for (int k = 0; k < 3; k++) { put_f32(rec + o, out->wheel_voltage[k]); o += 4; }
    for (int k = 0; k < 4; k++) { put_f32(rec + o, out->q_BO_est.q[k]); o += 4; }
    o += put_vec(rec + o, out->omega_BO_est);
    o += put_vec(rec + o, out->gyro_bias_est);
    put_u32(rec + o, out->faults);                                               o += 4;
    rec[o] = out->att_valid;
    rec[o + 1] = out->coil_enable;
    rec[o + 2] = out->wheel_enable;
    rec[o + 3] = out->mode_reason;                                               o += 4;
    rec[o] = (uint8_t)out->coil_seq;
    rec[o + 1] = (uint8_t)(out->coil_seq >> 8);
    rec[o + 2] = (uint8_t)out->wheel_seq;
    rec[o + 3] = (uint8_t)(out->wheel_seq >> 8);                                 o += 4;
    put_u32(rec + o, out->mode_events);                                          o += 4;
    put_u32(rec + o, cycle_insns);
}
