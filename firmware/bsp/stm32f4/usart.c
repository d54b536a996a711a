/** @file usart.c  @brief USART1 and USART2: 8N1, RXNE interrupt into a ring, polled bounded
 *  transmit (drivers.h).
 *
 *  QEMU's stm32f2xx USART model (hw/char/stm32f2xx_usart.c): BRR is stored but ignored; a byte
 *  is offered to the guest only while RXNE is clear and the USART has UE and RE set (bytes
 *  arriving before usart_init are dropped: the host waits for the BOOT frame); reading DR
 *  clears RXNE and lets the next byte in; a write to DR is sent synchronously and TXE stays
 *  set.  The IRQ is level: RXNE & RXNEIE. */
#include "bsp/cortexm/cortexm.h"
#include "bsp/stm32f4/drivers.h"
#include "bsp/stm32f4/regs.h"

#define USART_RING 256u /* power of two */
#define USART_TX_WAIT 100000u
#define USART_ISR_BYTES 4u /* bytes taken per interrupt at most */

typedef struct {
    uint32_t base;
    uint32_t irq;
    volatile uint16_t head;   /* written by the ISR only */
    volatile uint16_t tail;   /* written by the main loop only */
    volatile bool     paused; /* ring was full: RXNEIE off until a byte is read */
    volatile uint32_t overruns;
    uint32_t tx_timeouts;
    uint8_t  buf[USART_RING];
} Usart;

static Usart ports[USART_NPORTS] = {
    {USART1_BASE, IRQ_USART1, 0u, 0u, false, 0u, 0u, {0}},
    {USART2_BASE, IRQ_USART2, 0u, 0u, false, 0u, 0u, {0}},
};

void usart_init(UsartPort port, uint32_t baud)
{
    Usart *u = &ports[port];
    uint32_t pclk;
    if (port == USART_PORT1) {
        RCC_AHB1ENR |= 0x2u;      /* GPIOB */
        RCC_APB2ENR |= 1u << 4;   /* USART1 */
        /* PB6 = TX, PB7 = RX: alternate function 7 (PA9/PA10 carry the coil PWM). */
        GPIO_MODER(GPIOB_BASE) = (GPIO_MODER(GPIOB_BASE) & ~(0xFu << 12)) | (0xAu << 12);
        GPIO_AFRL(GPIOB_BASE) = (GPIO_AFRL(GPIOB_BASE) & ~(0xFFu << 24)) | (0x77u << 24);
        pclk = clock_apb2_hz();
    } else {
        RCC_AHB1ENR |= 0x1u;      /* GPIOA */
        RCC_APB1ENR |= 1u << 17;  /* USART2 */
        /* PA2 = TX, PA3 = RX: alternate function 7 (PA3 is the gyro's chip select in the
         * sensor configuration; the PIL configuration has no SPI sensors). */
        GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~(0xFu << 4)) | (0xAu << 4);
        GPIO_AFRL(GPIOA_BASE) = (GPIO_AFRL(GPIOA_BASE) & ~(0xFFu << 8)) | (0x77u << 8);
        pclk = clock_apb1_hz();
    }
    u->head = 0u;
    u->tail = 0u;
    u->paused = false;
    USART_CR1(u->base) = 0u;
    /* Oversampling by 16: USARTDIV = pclk / (16 baud); BRR holds it in 12.4 fixed point,
     * i.e. pclk / baud rounded (115200 Bd: 0x2D9 at 84 MHz, 0x16D at 42 MHz, 0x8B at 16 MHz). */
    USART_BRR(u->base) = (pclk + baud / 2u) / baud;
    USART_CR2(u->base) = 0u; /* 1 stop bit */
    USART_CR3(u->base) = 0u; /* no flow control, no DMA */
    USART_CR1(u->base) = USART_CR1_UE | USART_CR1_TE | USART_CR1_RE | USART_CR1_RXNEIE; /* 8N1 */
    NVIC_ISER(u->irq / 32u) = 1u << (u->irq % 32u);
}

static void usart_isr(Usart *u)
{
    for (uint32_t k = 0; k < USART_ISR_BYTES; k++) {
        uint32_t sr = USART_SR(u->base);
        if ((sr & (USART_SR_RXNE | USART_SR_ORE)) == 0u) {
            return;
        }
        uint16_t next = (uint16_t)((u->head + 1u) & (USART_RING - 1u));
        if (next == u->tail) { /* full: leave the byte in DR and stop taking more */
            USART_CR1(u->base) &= ~USART_CR1_RXNEIE;
            u->paused = true;
            return;
        }
        uint8_t c = (uint8_t)(USART_DR(u->base) & 0xFFu); /* SR then DR read clears ORE too */
        if ((sr & USART_SR_ORE) != 0u) {
            u->overruns++;
        }
        u->buf[u->head] = c;
        __asm volatile("" ::: "memory"); /* the byte is in the ring before head moves */
        u->head = next;
    }
}

void USART1_IRQHandler(void) { usart_isr(&ports[USART_PORT1]); }
void USART2_IRQHandler(void) { usart_isr(&ports[USART_PORT2]); }

bool usart_getc(UsartPort port, uint8_t *c)
{
    Usart *u = &ports[port];
    uint16_t t = u->tail;
    if (t == u->head) {
        return false;
    }
    *c = u->buf[t];
    __asm volatile("" ::: "memory");
    u->tail = (uint16_t)((t + 1u) & (USART_RING - 1u));
    if (u->paused) { /* RXNEIE is off, so the ISR cannot race this read-modify-write */
        u->paused = false;
        USART_CR1(u->base) |= USART_CR1_RXNEIE;
    }
    return true;
}

bool usart_rx_pending(UsartPort port) { return ports[port].tail != ports[port].head; }

size_t usart_write(UsartPort port, const uint8_t *p, size_t n)
{
    Usart *u = &ports[port];
    for (size_t i = 0; i < n; i++) {
        uint32_t w = 0;
        while ((USART_SR(u->base) & USART_SR_TXE) == 0u && w < USART_TX_WAIT) {
            w++;
        }
        if (w == USART_TX_WAIT) {
            u->tx_timeouts++;
            return i;
        }
        USART_DR(u->base) = p[i];
    }
    return n;
}

uint32_t usart_rx_overruns(UsartPort port) { return ports[port].overruns; }
uint32_t usart_tx_timeouts(UsartPort port) { return ports[port].tx_timeouts; }
