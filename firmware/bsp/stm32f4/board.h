/** @file board.h  @brief The STM32F405 board's implementation of the HAL (firmware/hal/adcs_hal.h). */
#ifndef STM32F4_BOARD_H
#define STM32F4_BOARD_H

#include "hal/adcs_hal.h"

/** Initializes the devices and fills *hal with this board's operations. */
void board_init(AdcsHal *hal);

#endif
