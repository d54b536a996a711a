/** @file board.c  @brief HAL operations of the STM32F405 board (board.h), one source for both
 *  link configurations:
 *    default              SPI magnetometer and gyro, TIM1 PWM coil drive with a timed off
 *                         (the measurement window), bxCAN, TIM5 time base; cycle on TIM2.
 *    ADCS_BOARD_LINK_PIL  closed-loop PIL over USART1 (PIL frames) and USART2 (SLCAN), the
 *                         cycle triggered by the SAMPLE's arrival; measurements in STATS.
 *  Both kick the IWDG and its supervisor (supervisor.c) once per cycle. */
#include "bsp/stm32f4/board.h"

#include <stddef.h>

#include "bsp/cortexm/cortexm.h"
#include "bsp/stm32f4/drivers.h"

#if defined(ADCS_BOARD_LINK_PIL)
#include <string.h>

#include "pil/pil_link.h"
#include "proto/slcan.h"
#endif

#define CAN_BITRATE 500000u

static uint64_t board_time_us(void *ctx)
{
    (void)ctx;
    return timebase_us();
}

#if !defined(ADCS_BOARD_LINK_PIL)
/* ---- flight configuration: the board's own devices ------------------------------------ */

typedef struct {
    uint32_t seq;
    bool     can_ok;
    uint32_t can_tx_full;
} BoardCtx;

static BoardCtx board;

static AdcsStatus board_read_sensors(void *ctx, AdcsSensorInput *in)
{
    BoardCtx *b = (BoardCtx *)ctx;
    float m[3] = {0.0f, 0.0f, 0.0f}, w[3] = {0.0f, 0.0f, 0.0f};
    in->seq = b->seq++;
    in->t_us = timebase_us();
    in->valid = 0u;
    if (mag_read_T(m)) {
        in->valid |= ADCS_IN_MAG;
    }
    if (gyro_read_rad_s(w)) {
        in->valid |= ADCS_IN_GYRO;
    }
    in->mag_B = v3_make(m[0], m[1], m[2]);
    in->gyro_B = v3_make(w[0], w[1], w[2]);
    /* No sun-sensor ADC on this board revision; wheel speeds and coil currents arrive over
     * CAN: their bits stay clear rather than report a guess. */
    in->sun_B = v3_zero();
    in->wheel_speed = v3_zero();
    in->coil_current = v3_zero();
    return ADCS_OK;
}

static AdcsStatus board_write_coils(void *ctx, const CoilCommand *cmd)
{
    (void)ctx;
    if (cmd->enable == 0u || cmd->valid == 0u || !(cmd->on_time_s > 0.0f)) {
        pwm_off();
        return ADCS_OK;
    }
    pwm_set(cmd->duty);
    float us = cmd->on_time_s * 1.0e6f;
    coil_off_after_us(us < 1.0e6f ? (uint32_t)us : 1000000u);
    return ADCS_OK;
}

static AdcsStatus board_can_send(void *ctx, const CanFrame *f)
{
    BoardCtx *b = (BoardCtx *)ctx;
    if (!b->can_ok) {
        return ADCS_E_STATE;
    }
    if (!can_hw_send(f->id, f->dlc, f->data)) {
        b->can_tx_full++;
        return ADCS_E_STATE;
    }
    return ADCS_OK;
}

static AdcsStatus board_can_recv(void *ctx, CanFrame *f)
{
    BoardCtx *b = (BoardCtx *)ctx;
    uint32_t id;
    uint8_t dlc;
    if (!b->can_ok || !can_hw_recv(&id, &dlc, f->data)) {
        return ADCS_E_STATE;
    }
    f->id = id;
    f->dlc = dlc;
    f->flags = 0u;
    return ADCS_OK;
}

static void board_watchdog_kick(void *ctx)
{
    (void)ctx;
    iwdg_kick();
    supervisor_kick();
}

void board_init(AdcsHal *hal)
{
    spi_init();
    pwm_init();
    board.seq = 0u;
    board.can_ok = can_hw_init(CAN_BITRATE);
    board.can_tx_full = 0u;
    hal->ctx = &board;
    hal->time_us = board_time_us;
    hal->read_sensors = board_read_sensors;
    hal->write_coils = board_write_coils;
    hal->write_wheels = NULL; /* wheel drive electronics sit on the CAN bus */
    hal->can_send = board_can_send;
    hal->can_recv = board_can_recv;
    hal->watchdog_kick = board_watchdog_kick;
    hal->write_output = NULL;
}

void board_started(const BoardBootInfo *boot) { (void)boot; }

bool board_cycle_due(void) { return cycle_timer_take(); }

bool board_take_stored_params(AdcsParams *params)
{
    (void)params;
    return false;
}

void board_idle(void) { cortexm_wfi(); }

#else
/* ---- closed-loop PIL configuration ------------------------------------------------------
 *
 * Why the cycle is triggered by the SAMPLE and not by TIM2: under QEMU with `-icount
 * shift=0,sleep=off` the emulated time is the instruction count, and whenever the core sleeps
 * it jumps straight to the next timer deadline.  Emulated time therefore runs as fast as the
 * host CPU allows and never waits for the host's plant: a TIM2-triggered cycle would race the
 * plant (run on whatever sample happened to be there, or none) and its interleaving with the
 * link would depend on host load.  With the SAMPLE as the trigger the plant is the time
 * authority (the sample carries t_us), every SAMPLE gets exactly one cycle and one ANSWER, and
 * the cycle's instructions do not depend on when the bytes arrived: deterministic.  TIM2 still
 * runs at the cycle rate; a cycle during which two of its periods began ran past its period
 * and is counted in STATS.overruns (resolution: one period). */

#define PIL_BAUD 115200u
#define CAN_RXQ 16u              /* CAN frames parsed from USART2, waiting for can_recv */
#define CAN_WAIT_POLLS 2000000u  /* bound on the wait for announced CAN frames (a few 10^7
                                  * instructions: tens of ms on silicon or in emulated time) */

typedef struct {
    bool            can_ok;       /* bxCAN left init (never under QEMU; SLCAN is used anyway) */
    PilFrameDecoder rx;           /* USART1 */
    SlcanDecoder    slcan;        /* USART2 */
    /* the SAMPLE that triggers the next cycle */
    bool            sample_ready;
    uint32_t        sample_seq;
    uint8_t         sample[PIL_LINK_SAMPLE_BYTES];
    bool            have_seq;
    uint32_t        last_seq;
    /* CAN frames from the host: parsed minus announced (negative: still owed) */
    int32_t         can_credit;
    CanFrame        rxq[CAN_RXQ];
    uint32_t        rxq_head, rxq_tail;
    uint32_t        rxq_dropped;
    /* the running cycle */
    uint32_t        cycle_seq;
    uint32_t        t0;           /* cycle counter at the cycle's start */
    uint32_t        ticks0;       /* TIM2 periods at the cycle's start */
    uint16_t        can_sent;
    bool            hang;         /* PIL_LINK_VALID_HANG seen: stop kicking after this cycle */
    /* the stored parameter set, as PARAM frames write it (raw values: validated as a whole
     * when the application is initialised with it, like a set read from flash) */
    AdcsParams      stored;
    bool            stored_committed;
    uint32_t        param_rejects; /* PARAM frames with an index outside the table */
    PilStats        st;
} BoardCtx;

static BoardCtx board;

/* BOOT carries the BoardResetCause as a PilResetCause: the same values. */
typedef char reset_causes_match[(BOARD_RESET_POWER == (int)PIL_RESET_POWER && BOARD_RESET_WATCHDOG == (int)PIL_RESET_WATCHDOG &&
                                 BOARD_RESET_SOFTWARE == (int)PIL_RESET_SOFTWARE && BOARD_RESET_OTHER == (int)PIL_RESET_OTHER)
                                    ? 1
                                    : -1];

static bool send_frame(uint8_t type, uint32_t seq, const uint8_t *payload, uint16_t len)
{
    uint8_t buf[PIL_FRAME_MAX];
    size_t n = pil_frame_encode(type, seq, payload, len, buf, sizeof buf);
    return n > 0u && usart_write(USART_PORT1, buf, n) == n;
}

/* USART2: SLCAN lines -> CAN frames for can_recv; counts every frame parsed. */
static void pump_can(BoardCtx *b)
{
    uint8_t c;
    while (usart_getc(USART_PORT2, &c)) {
        CanFrame f;
        int rc = slcan_feed(&b->slcan, (char)c, &f);
        if (rc == 1) {
            b->can_credit++;
            if (b->rxq_head - b->rxq_tail < CAN_RXQ) {
                b->rxq[b->rxq_head % CAN_RXQ] = f;
                b->rxq_head++;
            } else { /* the app is not reading CAN: drop the oldest frame */
                b->rxq_dropped++;
                b->rxq_tail++;
                b->rxq[b->rxq_head % CAN_RXQ] = f;
                b->rxq_head++;
            }
        } else if (rc < 0) {
            b->st.slcan_errors++;
        }
    }
}

/* One PARAM frame: a value into the stored set by table index, or the commit. */
static void store_param(BoardCtx *b, const uint8_t *payload)
{
    uint16_t index = 0u;
    float value = 0.0f;
    pil_link_unpack_param(payload, &index, &value);
    if (index == PIL_LINK_PARAM_COMMIT) {
        b->stored_committed = true;
        return;
    }
    const AdcsParamInfo *in = adcs_params_info((int)index);
    if (in == NULL) {
        b->param_rejects++;
        return;
    }
    memcpy((unsigned char *)&b->stored + in->offset, &value, sizeof value);
}

/* USART1: PIL frames; stops at a complete SAMPLE (kept until the cycle takes it). */
static void pump_link(BoardCtx *b)
{
    uint8_t c;
    while (!b->sample_ready && usart_getc(USART_PORT1, &c)) {
        PilFrame f;
        if (!pil_frame_feed(&b->rx, c, &f)) {
            continue;
        }
        if (f.type == PIL_FRAME_PARAM) {
            store_param(b, f.payload);
        } else if (f.type == PIL_FRAME_SAMPLE) {
            memcpy(b->sample, f.payload, PIL_LINK_SAMPLE_BYTES);
            b->sample_seq = f.seq;
            if (b->have_seq && f.seq != b->last_seq + 1u) {
                b->st.seq_gaps++;
            }
            b->have_seq = true;
            b->last_seq = f.seq;
            b->sample_ready = true;
        }
    }
}

static AdcsStatus pil_read_sensors(void *ctx, AdcsSensorInput *in)
{
    BoardCtx *b = (BoardCtx *)ctx;
    uint16_t can_before = 0u;
    pil_link_unpack_sample(b->sample, in, &can_before);
    b->cycle_seq = b->sample_seq;
    b->sample_ready = false;
    if ((in->valid & PIL_LINK_VALID_HANG) != 0u) {
        b->hang = true;
        in->valid &= ~PIL_LINK_VALID_HANG;
    }
    /* The host wrote can_before frames to USART2 before this SAMPLE; the two streams are not
     * ordered with each other, so wait (bounded) until they have all been parsed. */
    for (uint32_t i = 0; b->can_credit < (int32_t)can_before && i < CAN_WAIT_POLLS; i++) {
        pump_can(b);
        supervisor_kick(); /* a bounded wait: the loop is alive */
    }
    if (b->can_credit < (int32_t)can_before) {
        b->st.can_wait_short++;
    }
    b->can_credit -= (int32_t)can_before; /* a shortfall is owed: late frames pay it back */
    b->can_sent = 0u;
    b->ticks0 = cycle_timer_ticks();
    b->t0 = cycle_counter_now();
    return ADCS_OK;
}

static AdcsStatus pil_can_send(void *ctx, const CanFrame *f)
{
    BoardCtx *b = (BoardCtx *)ctx;
    char line[SLCAN_MAX_LINE];
    int n = slcan_format(f, line, sizeof line);
    if (n < 0) {
        return ADCS_E_FRAME;
    }
    if (usart_write(USART_PORT2, (const uint8_t *)line, (size_t)n) != (size_t)n) {
        return ADCS_E_STATE;
    }
    if (b->can_sent < 0xFFFFu) {
        b->can_sent++;
    }
    return ADCS_OK;
}

static AdcsStatus pil_can_recv(void *ctx, CanFrame *f)
{
    BoardCtx *b = (BoardCtx *)ctx;
    pump_can(b);
    if (b->rxq_head == b->rxq_tail) {
        return ADCS_E_STATE;
    }
    *f = b->rxq[b->rxq_tail % CAN_RXQ];
    b->rxq_tail++;
    return ADCS_OK;
}

/* ANSWER (the cycle output and its instruction count), then STATS, same seq as the SAMPLE. */
static AdcsStatus pil_write_output(void *ctx, const AdcsCycleOutput *out)
{
    BoardCtx *b = (BoardCtx *)ctx;
    uint32_t insns = cycle_counter_now() - b->t0;
    if (cycle_timer_ticks() - b->ticks0 >= 2u) {
        b->st.overruns++;
    }
    uint8_t p[PIL_LINK_ANSWER_BYTES];
    pil_link_pack_answer(out, insns, b->can_sent, p);
    bool ok = send_frame(PIL_FRAME_ANSWER, b->cycle_seq, p, PIL_LINK_ANSWER_BYTES);
    b->st.cycle_insns = insns;
    b->st.stack_used = cortexm_stack_used();
    b->st.frames_bad = b->rx.cnt.bad_crc + b->rx.cnt.bad_len;
    b->st.junk_bytes = b->rx.cnt.junk_bytes;
    uint8_t s[PIL_LINK_STATS_BYTES];
    pil_link_pack_stats(&b->st, s);
    ok = send_frame(PIL_FRAME_STATS, b->cycle_seq, s, PIL_LINK_STATS_BYTES) && ok;
    b->can_sent = 0u;
    return ok ? ADCS_OK : ADCS_E_STATE;
}

static void pil_watchdog_kick(void *ctx)
{
    BoardCtx *b = (BoardCtx *)ctx;
    if (b->hang) {
        /* Test hook (PIL_LINK_VALID_HANG): the main loop stops here without kicking; the
         * supervisor resets the board (and on silicon the IWDG). */
        for (;;) {
            cortexm_wfi();
        }
    }
    iwdg_kick();
    supervisor_kick();
}

void board_init(AdcsHal *hal)
{
    memset(&board, 0, sizeof board);
    board.can_ok = can_hw_init(CAN_BITRATE);
    pil_frame_decoder_init(&board.rx, pil_link_len_board_rx);
    adcs_params_default(&board.stored);
    slcan_decoder_init(&board.slcan);
    usart_init(USART_PORT1, PIL_BAUD);
    usart_init(USART_PORT2, PIL_BAUD);
    hal->ctx = &board;
    hal->time_us = board_time_us;
    hal->read_sensors = pil_read_sensors;
    hal->write_coils = NULL; /* the TCU drives the coils in this configuration */
    hal->write_wheels = NULL;
    hal->can_send = pil_can_send;
    hal->can_recv = pil_can_recv;
    hal->watchdog_kick = pil_watchdog_kick;
    hal->write_output = pil_write_output;
}

void board_started(const BoardBootInfo *boot)
{
    PilBoot pb;
    pb.magic = PIL_LINK_BOOT_MAGIC;
    pb.core_hz = boot->core_hz;
    pb.pll_locked = boot->pll_locked ? 1u : 0u;
    pb.can_hw = board.can_ok ? 1u : 0u;
    pb.init_status = (uint8_t)(int8_t)boot->init_status;
    pb.reset_cause = (uint8_t)boot->reset_cause; /* BoardResetCause = PilResetCause values */
    pb.param_index = boot->param_index;
    pb.reserved = 0u;
    uint8_t p[PIL_LINK_BOOT_BYTES];
    pil_link_pack_boot(&pb, p);
    (void)send_frame(PIL_FRAME_BOOT, 0u, p, PIL_LINK_BOOT_BYTES);
}

bool board_cycle_due(void) { return board.sample_ready; }

bool board_take_stored_params(AdcsParams *params)
{
    if (!board.stored_committed) {
        return false;
    }
    board.stored_committed = false;
    *params = board.stored;
    return true;
}

void board_idle(void)
{
    pump_link(&board);
    pump_can(&board);
    /* Waiting for the host is not a hang: the plant is the time authority here. */
    iwdg_kick();
    supervisor_kick();
    cortexm_irq_disable();
    if (!board.sample_ready && !usart_rx_pending(USART_PORT1) && !usart_rx_pending(USART_PORT2)) {
        cortexm_wfi(); /* wakes on a pending interrupt even with PRIMASK set: no lost wake-up */
    }
    cortexm_irq_enable();
}
#endif
