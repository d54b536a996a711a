/** @file can_spi.c  @brief bxCAN1 (torquer control unit link) and the SPI1 sensor bus. */
#include "bsp/stm32f4/drivers.h"
#include "bsp/stm32f4/regs.h"

#define WAIT_LOOPS 100000u

bool can_hw_init(uint32_t bitrate)
{
    RCC_AHB1ENR |= 0x2u;        /* GPIOB */
    RCC_APB1ENR |= (1u << 25);  /* CAN1 */
    /* PB8 = CAN1_RX, PB9 = CAN1_TX, AF9 */
    GPIO_MODER(GPIOB_BASE) = (GPIO_MODER(GPIOB_BASE) & ~(0xFu << 16)) | (0xAu << 16);
    GPIO_AFRH(GPIOB_BASE) = (GPIO_AFRH(GPIOB_BASE) & ~0xFFu) | 0x99u;

    CAN_MCR = 1u; /* INRQ, leave sleep */
    uint32_t i;
    for (i = 0; i < WAIT_LOOPS && (CAN_MSR & 1u) == 0u; i++) {
    }
    if (i == WAIT_LOOPS) {
        return false;
    }
    /* 14 time quanta per bit: sync 1 + BS1 11 + BS2 2 (sample point 85.7 %), SJW 1. */
    uint32_t prescaler = clock_apb1_timer_hz() / 2u / (bitrate * 14u);
    if (prescaler == 0u) {
        prescaler = 1u;
    }
    CAN_BTR = (prescaler - 1u) | (10u << 16) | (1u << 20);
    CAN_MCR = (1u << 6) | (1u << 4) | 1u; /* ABOM: bus-off recovery; NART off; still INRQ */
    /* Filter 0: accept everything into FIFO0; the protocol layer checks IDs. */
    CAN_FMR |= 1u;
    CAN_FA1R &= ~1u;
    CAN_FS1R |= 1u;
    CAN_FM1R &= ~1u;
    CAN_FFA1R &= ~1u;
    CAN_F0R1 = 0u;
    CAN_F0R2 = 0u;
    CAN_FA1R |= 1u;
    CAN_FMR &= ~1u;
    CAN_MCR &= ~1u; /* leave init */
    for (i = 0; i < WAIT_LOOPS && (CAN_MSR & 1u) != 0u; i++) {
    }
    return i < WAIT_LOOPS;
}

bool can_hw_send(uint32_t id, uint8_t dlc, const uint8_t data[8])
{
    for (uint32_t mb = 0; mb < 3u; mb++) {
        if ((CAN_TSR & (1u << (26u + mb))) != 0u) { /* TMEx: mailbox empty */
            CAN_TDTR(mb) = dlc & 0xFu;
            CAN_TDLR(mb) = (uint32_t)data[0] | ((uint32_t)data[1] << 8) |
                           ((uint32_t)data[2] << 16) | ((uint32_t)data[3] << 24);
            CAN_TDHR(mb) = (uint32_t)data[4] | ((uint32_t)data[5] << 8) |
                           ((uint32_t)data[6] << 16) | ((uint32_t)data[7] << 24);
            CAN_TIR(mb) = ((id & 0x7FFu) << 21) | 1u; /* standard ID, TXRQ */
            return true;
        }
    }
    return false;
}

bool can_hw_recv(uint32_t *id, uint8_t *dlc, uint8_t data[8])
{
    if ((CAN_RF0R & 3u) == 0u) {
        return false;
    }
    uint32_t rir = CAN_RI0R, lo = CAN_RDL0R, hi = CAN_RDH0R;
    *id = (rir & 4u) ? (rir >> 3) : (rir >> 21); /* IDE: extended ids pass to the checker */
    *dlc = (uint8_t)(CAN_RDT0R & 0xFu);
    for (uint32_t k = 0; k < 4u; k++) {
        data[k] = (uint8_t)(lo >> (8u * k));
        data[4u + k] = (uint8_t)(hi >> (8u * k));
    }
    CAN_RF0R = (1u << 5); /* release FIFO0 output mailbox */
    return true;
}

uint32_t can_hw_error_status(void) { return CAN_ESR; }

/* ---- SPI1 sensor bus -------------------------------------------------------------- */
#define CS_GYRO (1u << 3)
#define CS_MAG  (1u << 4)

void spi_init(void)
{
    RCC_AHB1ENR |= 0x1u;        /* GPIOA */
    RCC_APB2ENR |= (1u << 12);  /* SPI1 */
    /* PA5 SCK, PA6 MISO, PA7 MOSI (AF5); PA3, PA4 chip selects (outputs, idle high). */
    GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~(0x3FFu << 6)) | (0x2A5u << 6);
    GPIO_AFRL(GPIOA_BASE) = (GPIO_AFRL(GPIOA_BASE) & ~(0xFFFu << 20)) | (0x555u << 20);
    GPIO_BSRR(GPIOA_BASE) = CS_GYRO | CS_MAG;
    /* Master, mode 0, fPCLK/32 (2.6 MHz at 84 MHz), software NSS. */
    SPI_CR1(SPI1_BASE) = (1u << 2) | (4u << 3) | (1u << 8) | (1u << 9) | (1u << 6);
}

static bool spi_xfer(uint8_t out, uint8_t *in)
{
    uint32_t i;
    for (i = 0; i < WAIT_LOOPS && (SPI_SR(SPI1_BASE) & 2u) == 0u; i++) { /* TXE */
    }
    if (i == WAIT_LOOPS) {
        return false;
    }
    SPI_DR(SPI1_BASE) = out;
    for (i = 0; i < WAIT_LOOPS && (SPI_SR(SPI1_BASE) & 1u) == 0u; i++) { /* RXNE */
    }
    if (i == WAIT_LOOPS) {
        return false;
    }
    *in = (uint8_t)SPI_DR(SPI1_BASE);
    return true;
}

static bool spi_read_regs(uint32_t cs, uint8_t first_reg, uint8_t *buf, uint32_t n)
{
    uint8_t dummy;
    GPIO_BSRR(GPIOA_BASE) = cs << 16;
    bool ok = spi_xfer(first_reg, &dummy);
    for (uint32_t k = 0; ok && k < n; k++) {
        ok = spi_xfer(0u, &buf[k]);
    }
    GPIO_BSRR(GPIOA_BASE) = cs;
    return ok;
}

bool mag_read_T(float b_T[3])
{
    /* RM3100 at cycle count 200: 75 LSB/uT.  STATUS (0xB4) bit 7 = data ready; the
     * continuous measurement mode is started at boot (CMM register) by the HAL init. */
    uint8_t st = 0u, raw[9];
    if (!spi_read_regs(CS_MAG, 0x80u | 0x34u, &st, 1u) || (st & 0x80u) == 0u) {
        return false;
    }
    if (!spi_read_regs(CS_MAG, 0x80u | 0x24u, raw, 9u)) {
        return false;
    }
    for (uint32_t k = 0; k < 3u; k++) {
        uint32_t u = ((uint32_t)raw[3u * k] << 16) | ((uint32_t)raw[3u * k + 1u] << 8) |
                     raw[3u * k + 2u];
        int32_t c = (u & 0x800000u) ? (int32_t)(u | 0xFF000000u) : (int32_t)u;
        b_T[k] = (float)c * (1.0e-6f / 75.0f);
    }
    return true;
}

bool gyro_read_rad_s(float w[3])
{
    /* L3GD20H-class gyro at +-2000 dps: 70 mdps/LSB; OUT_X_L = 0x28, read + auto-increment. */
    uint8_t raw[6];
    if (!spi_read_regs(CS_GYRO, 0xC0u | 0x28u, raw, 6u)) {
        return false;
    }
    for (uint32_t k = 0; k < 3u; k++) {
        int16_t c = (int16_t)(uint16_t)((uint32_t)raw[2u * k] | ((uint32_t)raw[2u * k + 1u] << 8));
        w[k] = (float)c * (0.070f * 3.14159265f / 180.0f);
    }
    return true;
}
