/** @file insn_counter.h  @brief Instruction counting on the QEMU mps2-an386 PIL target.
 *
 *  QEMU runs the PIL image with `-icount shift=0`: virtual time advances exactly 1 ns per
 *  executed instruction, and the CMSDK APB timer counts the 25 MHz system clock in virtual
 *  time, so one timer tick is 40 instructions.  Per-cycle counts therefore have a 40
 *  instruction resolution; averages over many cycles are exact to well under that. */
#ifndef BSP_INSN_COUNTER_H
#define BSP_INSN_COUNTER_H

#include <stdint.h>

#define INSN_PER_TICK 40u

void     insn_counter_init(void);
uint32_t insn_counter_ticks(void);   /**< free-running up-count of timer ticks */

#endif
