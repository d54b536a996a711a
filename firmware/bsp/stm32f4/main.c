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

/* The refused parameter's index in the table (adcs_params_info order), 0xFFFF if none. */
static uint16_t refused_param_index(AdcsStatus st, const AdcsParamError *err)
{
    const AdcsParamInfo *bad = st != ADCS_OK ? adcs_params_find(err->name) : NULL;
    const AdcsParamInfo *first = adcs_params_info(0);
    if (bad == NULL || first == NULL) {
        return 0xFFFFu;
    }
    return (uint16_t)(bad - first);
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
    boot.param_index = refused_param_index(boot.init_status, &app.last_param_error);
    iwdg_init(WATCHDOG_MS);
    supervisor_init(WATCHDOG_MS);
    cycle_timer_init(CYCLE_HZ);
    cortexm_irq_enable();
    board_started(&boot);
    for (;;) {
        while (!board_cycle_due()) {
            if (board_take_stored_params(&params)) {
                boot.init_status = adcs_app_init(&app, &params);
                boot.param_index = refused_param_index(boot.init_status, &app.last_param_error);
                board_started(&boot);
            }
            board_idle();
        }
        (void)adcs_app_step_hal(&app, &hal);
    }
}
