/** @file board.c  @brief HAL operations of the STM32F405 board: SPI magnetometer and gyro,
 *  TIM1 PWM coil drive with a timed off (the measurement window), bxCAN, TIM5 time base,
 *  independent watchdog. */
#include "bsp/stm32f4/board.h"

#include <stddef.h>

#include "bsp/stm32f4/drivers.h"

typedef struct {
    uint32_t seq;
    bool     can_ok;
    uint32_t can_tx_full;
} BoardCtx;

static BoardCtx board;

static uint64_t board_time_us(void *ctx)
{
    (void)ctx;
    return timebase_us();
}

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
}

void board_init(AdcsHal *hal)
{
    spi_init();
    pwm_init();
    board.seq = 0u;
    board.can_ok = can_hw_init(500000u);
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
