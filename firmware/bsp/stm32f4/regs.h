/** @file regs.h  @brief The STM32F405 registers this board layer touches (RM0090).  Written
 *  out here rather than pulling a vendor header so the board layer builds from Debian's
 *  toolchain alone. */
#ifndef STM32F4_REGS_H
#define STM32F4_REGS_H

#include <stdint.h>

#define REG32(addr) (*(volatile uint32_t *)(addr))

/* RCC */
#define RCC_BASE      0x40023800u
#define RCC_CR        REG32(RCC_BASE + 0x00u)
#define RCC_PLLCFGR   REG32(RCC_BASE + 0x04u)
#define RCC_CFGR      REG32(RCC_BASE + 0x08u)
#define RCC_AHB1ENR   REG32(RCC_BASE + 0x30u)
#define RCC_APB1ENR   REG32(RCC_BASE + 0x40u)
#define RCC_APB2ENR   REG32(RCC_BASE + 0x44u)
#define RCC_CSR       REG32(RCC_BASE + 0x74u)
#define RCC_CSR_RMVF    (1u << 24)
#define RCC_CSR_PINRSTF (1u << 26)
#define RCC_CSR_PORRSTF (1u << 27)
#define RCC_CSR_SFTRSTF (1u << 28)
#define RCC_CSR_IWDGRSTF (1u << 29)
#define RCC_CSR_WWDGRSTF (1u << 30)
#define RCC_CSR_LPWRRSTF (1u << 31)
#define FLASH_ACR     REG32(0x40023C00u)

/* GPIO */
#define GPIOA_BASE 0x40020000u
#define GPIOB_BASE 0x40020400u
#define GPIOC_BASE 0x40020800u
#define GPIO_MODER(b)   REG32((b) + 0x00u)
#define GPIO_OSPEEDR(b) REG32((b) + 0x08u)
#define GPIO_PUPDR(b)   REG32((b) + 0x0Cu)
#define GPIO_IDR(b)     REG32((b) + 0x10u)
#define GPIO_BSRR(b)    REG32((b) + 0x18u)
#define GPIO_AFRL(b)    REG32((b) + 0x20u)
#define GPIO_AFRH(b)    REG32((b) + 0x24u)

/* General-purpose / advanced timers */
#define TIM1_BASE 0x40010000u
#define TIM2_BASE 0x40000000u
#define TIM3_BASE 0x40000400u
#define TIM4_BASE 0x40000800u
#define TIM5_BASE 0x40000C00u
#define TIM_CR1(b)   REG32((b) + 0x00u)
#define TIM_DIER(b)  REG32((b) + 0x0Cu)
#define TIM_SR(b)    REG32((b) + 0x10u)
#define TIM_EGR(b)   REG32((b) + 0x14u)
#define TIM_CCMR1(b) REG32((b) + 0x18u)
#define TIM_CCMR2(b) REG32((b) + 0x1Cu)
#define TIM_CCER(b)  REG32((b) + 0x20u)
#define TIM_CNT(b)   REG32((b) + 0x24u)
#define TIM_PSC(b)   REG32((b) + 0x28u)
#define TIM_ARR(b)   REG32((b) + 0x2Cu)
#define TIM_CCR(b, n) REG32((b) + 0x34u + 4u * ((n) - 1u))
#define TIM_BDTR(b)  REG32((b) + 0x44u)

/* Independent watchdog */
#define IWDG_KR  REG32(0x40003000u)
#define IWDG_PR  REG32(0x40003004u)
#define IWDG_RLR REG32(0x40003008u)
#define IWDG_SR  REG32(0x4000300Cu)

/* bxCAN1 */
#define CAN1_BASE 0x40006400u
#define CAN_MCR   REG32(CAN1_BASE + 0x000u)
#define CAN_MSR   REG32(CAN1_BASE + 0x004u)
#define CAN_TSR   REG32(CAN1_BASE + 0x008u)
#define CAN_RF0R  REG32(CAN1_BASE + 0x00Cu)
#define CAN_ESR   REG32(CAN1_BASE + 0x018u)
#define CAN_BTR   REG32(CAN1_BASE + 0x01Cu)
#define CAN_TIR(n)  REG32(CAN1_BASE + 0x180u + 0x10u * (n))
#define CAN_TDTR(n) REG32(CAN1_BASE + 0x184u + 0x10u * (n))
#define CAN_TDLR(n) REG32(CAN1_BASE + 0x188u + 0x10u * (n))
#define CAN_TDHR(n) REG32(CAN1_BASE + 0x18Cu + 0x10u * (n))
#define CAN_RI0R  REG32(CAN1_BASE + 0x1B0u)
#define CAN_RDT0R REG32(CAN1_BASE + 0x1B4u)
#define CAN_RDL0R REG32(CAN1_BASE + 0x1B8u)
#define CAN_RDH0R REG32(CAN1_BASE + 0x1BCu)
#define CAN_FMR   REG32(CAN1_BASE + 0x200u)
#define CAN_FM1R  REG32(CAN1_BASE + 0x204u)
#define CAN_FS1R  REG32(CAN1_BASE + 0x20Cu)
#define CAN_FFA1R REG32(CAN1_BASE + 0x214u)
#define CAN_FA1R  REG32(CAN1_BASE + 0x21Cu)
#define CAN_F0R1  REG32(CAN1_BASE + 0x240u)
#define CAN_F0R2  REG32(CAN1_BASE + 0x244u)

/* SPI1 (sensor bus) */
#define SPI1_BASE 0x40013000u
#define SPI_CR1(b) REG32((b) + 0x00u)
#define SPI_SR(b)  REG32((b) + 0x08u)
#define SPI_DR(b)  REG32((b) + 0x0Cu)

/* USART1 (APB2) and USART2 (APB1) */
#define USART1_BASE 0x40011000u
#define USART2_BASE 0x40004400u
#define USART_SR(b)  REG32((b) + 0x00u)
#define USART_DR(b)  REG32((b) + 0x04u)
#define USART_BRR(b) REG32((b) + 0x08u)
#define USART_CR1(b) REG32((b) + 0x0Cu)
#define USART_CR2(b) REG32((b) + 0x10u)
#define USART_CR3(b) REG32((b) + 0x14u)
#define USART_SR_ORE  (1u << 3)
#define USART_SR_RXNE (1u << 5)
#define USART_SR_TXE  (1u << 7)
#define USART_CR1_RE     (1u << 2)
#define USART_CR1_TE     (1u << 3)
#define USART_CR1_RXNEIE (1u << 5)
#define USART_CR1_UE     (1u << 13)

/* IRQ numbers */
#define IRQ_TIM2 28u
#define IRQ_TIM3 29u
#define IRQ_USART1 37u
#define IRQ_USART2 38u
#define IRQ_TIM5 50u

#endif
