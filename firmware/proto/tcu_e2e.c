/* E2E protection: CRC-8/SAE-J1850 and the 4-bit rolling counter (see tcu_e2e.h). */
#include "proto/tcu_e2e.h"

uint8_t tcu_crc8_update(uint8_t crc, const uint8_t *data, size_t len)
{
    for (size_t i = 0; i < len; i++) {
        crc = (uint8_t)(crc ^ data[i]);
        for (int b = 0; b < 8; b++) {
            /* MSB-first shift register: no reflection in J1850. */
            uint8_t msb = (uint8_t)(crc & 0x80u);
            crc = (uint8_t)(crc << 1);
            if (msb != 0u) {
                crc = (uint8_t)(crc ^ TCU_E2E_CRC_POLY);
            }
        }
    }
    return crc;
}

uint8_t tcu_crc8(const uint8_t *data, size_t len)
{
    return (uint8_t)(tcu_crc8_update(TCU_E2E_CRC_INIT, data, len) ^ TCU_E2E_CRC_XOROUT);
}

uint8_t tcu_e2e_crc(uint16_t data_id, const uint8_t data[8])
{
    const uint8_t id[2] = {(uint8_t)(data_id & 0xFFu), (uint8_t)(data_id >> 8)};
    uint8_t crc = tcu_crc8_update(TCU_E2E_CRC_INIT, id, 2u);
    crc = tcu_crc8_update(crc, &data[1], 7u);
    return (uint8_t)(crc ^ TCU_E2E_CRC_XOROUT);
}

void tcu_e2e_protect(uint16_t data_id, uint8_t counter, uint8_t data[8])
{
    data[1] = (uint8_t)((data[1] & 0xF0u) | (counter & 0x0Fu));
    data[0] = tcu_e2e_crc(data_id, data);
}

bool tcu_e2e_crc_ok(uint16_t data_id, const uint8_t data[8])
{
    return data[0] == tcu_e2e_crc(data_id, data);
}

uint8_t tcu_e2e_counter(const uint8_t data[8])
{
    return (uint8_t)(data[1] & 0x0Fu);
}

TcuCounterCheck tcu_e2e_counter_check(uint8_t last, uint8_t now, uint8_t max_delta)
{
    uint8_t delta = (uint8_t)((now - last) & 0x0Fu);
    if (delta == 0u) {
        return TCU_CTR_REPEATED;
    }
    return delta <= max_delta ? TCU_CTR_OK : TCU_CTR_STALE;
}
