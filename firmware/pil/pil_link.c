/* The closed-loop PIL link's payloads; see pil_link.h. */
#include "pil/pil_link.h"

#include <string.h>

static void put32(uint8_t *p, uint32_t v)
{
    for (int k = 0; k < 4; k++) {
        p[k] = (uint8_t)(v >> (8 * k));
    }
}

static uint32_t get32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static void put16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static uint16_t get16(const uint8_t *p) { return (uint16_t)(p[0] | (uint16_t)((uint16_t)p[1] << 8)); }

uint16_t pil_link_len_board_rx(uint8_t type)
{
    return type == PIL_FRAME_SAMPLE ? PIL_LINK_SAMPLE_BYTES : type == PIL_FRAME_PARAM ? PIL_LINK_PARAM_BYTES : 0u;
}

uint16_t pil_link_len_host_rx(uint8_t type)
{
    switch (type) {
    case PIL_FRAME_ANSWER: return PIL_LINK_ANSWER_BYTES;
    case PIL_FRAME_STATS: return PIL_LINK_STATS_BYTES;
    case PIL_FRAME_BOOT: return PIL_LINK_BOOT_BYTES;
    default: return 0u;
    }
}

void pil_link_pack_sample(const AdcsSensorInput *in, uint16_t can_before, uint8_t out[PIL_LINK_SAMPLE_BYTES])
{
    pil_pack_input(in, out);
    put16(out + PIL_IN_RECORD_BYTES, can_before);
}

void pil_link_unpack_sample(const uint8_t p[PIL_LINK_SAMPLE_BYTES], AdcsSensorInput *in, uint16_t *can_before)
{
    pil_unpack_input(p, in);
    *can_before = get16(p + PIL_IN_RECORD_BYTES);
}

void pil_link_pack_answer(const AdcsCycleOutput *o, uint32_t insns, uint16_t can_sent,
                          uint8_t out[PIL_LINK_ANSWER_BYTES])
{
    pil_pack_output(o, insns, out);
    put16(out + PIL_OUT_RECORD_BYTES, can_sent);
}

void pil_link_unpack_answer(const uint8_t p[PIL_LINK_ANSWER_BYTES], AdcsCycleOutput *o, uint32_t *insns,
                            uint16_t *can_sent)
{
    pil_unpack_output(p, o, insns);
    *can_sent = get16(p + PIL_OUT_RECORD_BYTES);
}

void pil_link_pack_stats(const PilStats *s, uint8_t out[PIL_LINK_STATS_BYTES])
{
    const uint32_t v[8] = {s->cycle_insns, s->stack_used, s->overruns,     s->frames_bad,
                           s->junk_bytes,  s->seq_gaps,   s->slcan_errors, s->can_wait_short};
    for (int k = 0; k < 8; k++) {
        put32(out + 4 * k, v[k]);
    }
}

void pil_link_unpack_stats(const uint8_t p[PIL_LINK_STATS_BYTES], PilStats *s)
{
    s->cycle_insns = get32(p);
    s->stack_used = get32(p + 4);
    s->overruns = get32(p + 8);
    s->frames_bad = get32(p + 12);
    s->junk_bytes = get32(p + 16);
    s->seq_gaps = get32(p + 20);
    s->slcan_errors = get32(p + 24);
    s->can_wait_short = get32(p + 28);
}

void pil_link_pack_boot(const PilBoot *b, uint8_t out[PIL_LINK_BOOT_BYTES])
{
    put32(out, b->magic);
    put32(out + 4, b->core_hz);
    out[8] = b->pll_locked;
    out[9] = b->can_hw;
    out[10] = b->init_status;
    out[11] = b->reset_cause;
    put16(out + 12, b->param_index);
    put16(out + 14, b->reserved);
}

void pil_link_unpack_boot(const uint8_t p[PIL_LINK_BOOT_BYTES], PilBoot *b)
{
    b->magic = get32(p);
    b->core_hz = get32(p + 4);
    b->pll_locked = p[8];
    b->can_hw = p[9];
    b->init_status = p[10];
    b->reset_cause = p[11];
    b->param_index = get16(p + 12);
    b->reserved = get16(p + 14);
}

void pil_link_pack_param(uint16_t index, float value, uint8_t out[PIL_LINK_PARAM_BYTES])
{
    uint32_t bits;
    memcpy(&bits, &value, sizeof bits);
    put16(out, index);
    put32(out + 2, bits);
}

void pil_link_unpack_param(const uint8_t p[PIL_LINK_PARAM_BYTES], uint16_t *index, float *value)
{
    uint32_t bits = get32(p + 2);
    *index = get16(p);
    memcpy(value, &bits, sizeof bits);
}
