/** @file vectors.c  @brief Vector table of the mps2-an386 PIL image (core exceptions only:
 *  the PIL cycle is driven by the input sequence, not by a timer interrupt). */
#include "bsp/cortexm/cortexm.h"

extern uint32_t _estack;

typedef struct {
    void *initial_sp;
    void (*handlers[15])(void);
} VectorTable;

void Reset_Handler(void);
void Reset_Handler(void) { cortexm_reset(); }

__attribute__((section(".isr_vector"), used)) static const VectorTable vector_table = {
    &_estack,
    {Reset_Handler, cortexm_default_handler, cortexm_default_handler, cortexm_default_handler,
     cortexm_default_handler, cortexm_default_handler, 0, 0, 0, 0, cortexm_default_handler,
     cortexm_default_handler, 0, cortexm_default_handler, cortexm_default_handler}};
