/** @file cortexm.h  @brief The few ARMv7-M system registers the board layers use. */
#ifndef BSP_CORTEXM_H
#define BSP_CORTEXM_H

#include <stdint.h>

#define CORTEXM_REG(addr) (*(volatile uint32_t *)(addr))
#define SCB_CPACR   CORTEXM_REG(0xE000ED88u)
#define SCB_AIRCR   CORTEXM_REG(0xE000ED0Cu)
#define SYST_CSR    CORTEXM_REG(0xE000E010u)
#define SYST_RVR    CORTEXM_REG(0xE000E014u)
#define SYST_CVR    CORTEXM_REG(0xE000E018u)
#define NVIC_ISER(n) CORTEXM_REG(0xE000E100u + 4u * (n))

void cortexm_reset(void);
void cortexm_default_handler(void);
/** [B] stack high-water mark: the stack is painted at reset (crt.c) and scanned from its
 *  bottom for the first overwritten word.  A frame that skipped words (a large local never
 *  written) can hide below it: a lower bound of the true peak, exact in practice. */
uint32_t cortexm_stack_used(void);

static inline void cortexm_wfi(void) { __asm volatile("wfi"); }
static inline void cortexm_irq_enable(void) { __asm volatile("cpsie i" ::: "memory"); }
static inline void cortexm_irq_disable(void) { __asm volatile("cpsid i" ::: "memory"); }

#endif
