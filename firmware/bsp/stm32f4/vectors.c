/** @file vectors.c  @brief STM32F405 vector table: core exceptions and 82 peripheral IRQs.
 *  Used: TIM2 (the fixed-rate cycle), TIM3 (watchdog supervisor), TIM5 (coils-off window),
 *  USART1 and USART2 (PIL link receive); every other vector traps to the default handler,
 *  which stops kicking the watchdog. */
#include "bsp/cortexm/cortexm.h"
#include "bsp/stm32f4/drivers.h"

#define STM32F4_IRQS 82

extern uint32_t _estack;

typedef struct {
    void *initial_sp;
    void (*core[15])(void);
    void (*irq[STM32F4_IRQS])(void);
} VectorTable;

void Reset_Handler(void);
void Reset_Handler(void) { cortexm_reset(); }

#define D cortexm_default_handler
__attribute__((section(".isr_vector"), used)) static const VectorTable vector_table = {
    &_estack,
    {Reset_Handler, D, D, D, D, D, 0, 0, 0, 0, D, D, 0, D, D},
    {D, D, D, D, D, D, D, D, D, D, D, D, D, D, D, D, D, D, D, D, /* 0..19 */
     D, D, D, D, D, D, D, D, TIM2_IRQHandler, TIM3_IRQHandler,   /* 20..29 */
     D, D, D, D, D, D, D, USART1_IRQHandler, USART2_IRQHandler, D, /* 30..39 */
     D, D, D, D, D, D, D, D, D, D,                               /* 40..49 */
     TIM5_IRQHandler, D, D, D, D, D, D, D, D, D, D, D, D, D, D, D, D, D, D, D, /* 50..69 */
     D, D, D, D, D, D, D, D, D, D, D, D}};                       /* 70..81 */
#undef D
