/** @file main.c  @brief Flight application for the STM32F405 ADCS board: a fixed-rate cycle
 *  driven by TIM2; each cycle reads the sensors, runs the firmware, writes the actuators and
 *  kicks the watchdog once (adcs_app_step_hal). */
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

int main(void)
{
    (void)clock_init();
    timebase_init();
    board_init(&hal);
    adcs_params_default(&params);
    (void)adcs_app_init(&app, &params);
    iwdg_init(WATCHDOG_MS);
    cycle_timer_init(CYCLE_HZ);
    cortexm_irq_enable();
    for (;;) {
        while (!cycle_timer_take()) {
            cortexm_wfi();
        }
        (void)adcs_app_step_hal(&app, &hal);
    }
}
