/** @file main.c  @brief Flight application for the STM32F405 ADCS board: each cycle (when the
 *  board says one is due: the TIM2 period, or in the PIL configuration a SAMPLE frame) reads
 *  the sensors, runs the firmware, writes the actuators and kicks the watchdogs once
 *  (adcs_app_step_hal).  The same file for both configurations of board.c (board.h). */
#include "app/adcs_app.h"
#include "bsp/cortexm/cortexm.h"
#include "bsp/stm32f4/board.h"
#include "bsp/stm32f4/drivers.h"

#define CYCLE_HZ 10u
#define WATCHDOG_MS 300u /* three missed cycles reset the board */

/* Board-level singletons: static storage, no heap. */
static AdcsApp app;
static AdcsParams params;
static AdcsHal hal;

/* The refused boot set's parameter as the BOOT frame carries it: its table index, 0xFFFF if
 * none (adcs_app_refused_param: -1 accepted, -2 no set given). */
static uint16_t refused_param_index(const AdcsApp *a)
{
    int k = adcs_app_refused_param(a);
    return k >= 0 ? (uint16_t)k : 0xFFFFu;
}

int main(void)
{
    BoardBootInfo boot;
    boot.reset_cause = reset_cause_read();
    boot.core_hz = clock_init();
    boot.pll_locked = clock_pll_locked();
    timebase_init();
    cycle_counter_init();
    board_init(&hal);
    adcs_params_default(&params);
    boot.init_status = adcs_app_init(&app, &params);
    boot.param_index = refused_param_index(&app);
    iwdg_init(WATCHDOG_MS);
    supervisor_init(WATCHDOG_MS);
    cycle_timer_init(CYCLE_HZ);
    cortexm_irq_enable();
    board_started(&boot);
    for (;;) {
        while (!board_cycle_due()) {
            if (board_take_stored_params(&params)) {
                boot.init_status = adcs_app_init(&app, &params);
                boot.param_index = refused_param_index(&app);
                board_started(&boot);
            }
            board_idle();
        }
        (void)adcs_app_step_hal(&app, &hal);
    }
}
