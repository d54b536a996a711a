/* Fuzz target for everything that reads bytes from the bus: the firmware codec and link
 * manager (firmware/proto), the TCU model's decoder (sim/tcu) and the SLCAN line parser
 * (firmware/proto/slcan.c).  libFuzzer (clang -fsanitize=fuzzer,address,undefined).
 *
 * Input = records of [id_hi, id_lo, dlc, data...]: id_hi bit 7 = extended, bit 6 = remote;
 * dlc 0..255 taken as is (wrong DLCs are the point), then min(dlc, 8) data bytes.  The same
 * bytes are also fed to the SLCAN parser as a character stream.  Invariants checked (abort
 * on violation): every frame lands in exactly one link counter; an unhealthy link sends the
 * all-off command; decoded values are finite and within the DBC ranges; a parsed SLCAN frame
 * formats and re-parses to itself. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "bsp/host/can_backend.h"
#include "proto/tcu_link.h"
#include "tcu/tcu_model.h"

#define CHECK(c) do { if (!(c)) abort(); } while (0)

static void check_slcan(const uint8_t *data, size_t size)
{
    char line[64];
    size_t n = 0;
    for (size_t i = 0; i < size; i++) {
        char c = (char)data[i];
        if (c == '\r' || n == sizeof(line)) {
            CanFrame f;
            int r = slcan_parse(line, n, &f);
            CHECK(r == 1 || r == 0 || r == CAN_BE_EINVAL);
            if (r == 1) {
                char buf[SLCAN_MAX_LINE];
                int m = slcan_format(&f, buf, sizeof(buf));
                CHECK(m > 0 && buf[m - 1] == '\r');
                CanFrame g;
                CHECK(slcan_parse(buf, (size_t)m - 1u, &g) == 1);
                CHECK(g.id == f.id && g.dlc == f.dlc && g.flags == f.flags);
                CHECK((f.flags & CAN_FLAG_RTR) || memcmp(g.data, f.data, f.dlc) == 0);
            }
            n = 0;
            continue;
        }
        line[n++] = c;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    check_slcan(data, size);

    TcuLinkParams lp;
    tcu_link_params_default(&lp);
    TcuLinkState ls;
    tcu_link_reset(&ls);
    TcuModelParams mp;
    tcu_model_params_default(&mp);
    TcuModel tm;
    memset(&tm, 0, sizeof(tm));
    tcu_model_init(&tm, &mp, 0.0);
    const TcuCoilCmdMsg cmd = {{0.5f, -0.5f, 1.0f}, {true, true, true}, 0.05f};

    uint32_t frames = 0;
    uint64_t t_us = 0;
    size_t i = 0;
    while (i + 3 <= size) {
        CanFrame f;
        memset(&f, 0, sizeof(f));
        f.flags = (uint8_t)(((data[i] & 0x80u) ? CAN_FLAG_EXT : 0u) |
                            ((data[i] & 0x40u) ? CAN_FLAG_RTR : 0u));
        f.id = ((uint32_t)(data[i] & 0x3Fu) << 8) | data[i + 1];
        f.dlc = data[i + 2];
        i += 3;
        size_t nd = f.dlc < 8u ? f.dlc : 8u;
        for (size_t k = 0; k < nd && i < size; k++) {
            f.data[k] = data[i++];
        }
        t_us += 10000u;

        /* firmware side */
        TcuFrameCheck r = tcu_link_rx(&ls, &lp, &f, t_us);
        frames++;
        CHECK(r >= TCU_FRAME_OK && r <= TCU_FRAME_STALE);

        /* every decoder on every frame: outputs finite and in range */
        uint8_t ctr;
        TcuCoilCmdMsg cc;
        if (tcu_unpack_coil_cmd(&f, &cc, &ctr) == TCU_FRAME_OK) {
            for (int k = 0; k < 3; k++) CHECK(isfinite(cc.duty[k]) && fabsf(cc.duty[k]) <= 1.0f);
            CHECK(cc.on_time_s >= 0.0f && cc.on_time_s <= TCU_ON_TIME_MAX_S + 1e-6f);
        }
        CHECK(ctr <= 15u);
        TcuWheelCmdMsg wc;
        if (tcu_unpack_wheel_cmd(&f, &wc, &ctr) == TCU_FRAME_OK) {
            for (int k = 0; k < 3; k++) CHECK(fabsf(wc.voltage_V[k]) <= TCU_WHEEL_V_MAX + 1e-3f);
        }
        TcuSyncMsg sy;
        (void)tcu_unpack_sync(&f, &sy, &ctr);
        TcuControlMsg ct;
        if (tcu_unpack_control(&f, &ct, &ctr) == TCU_FRAME_OK) CHECK(ct.command <= 3u);
        TcuAdcsHeartbeatMsg ah;
        (void)tcu_unpack_adcs_heartbeat(&f, &ah, &ctr);
        TcuThermalMsg th;
        if (tcu_unpack_thermal(&f, &th, &ctr) == TCU_FRAME_OK) CHECK(isfinite(th.supply_V));

        /* unit model side */
        TcuSimFrame s;
        s.id = f.id;
        s.dlc = f.dlc;
        s.flags = f.flags;
        memcpy(s.data, f.data, 8u);
        double tsec = (double)t_us * 1e-6;
        TcuSimRx sr = tcu_model_rx(&tm, &s, tsec);
        CHECK(sr >= TCU_SIM_OK && sr <= TCU_SIM_STALE);
        double d[3];
        tcu_model_coil_duty(&tm, tsec, d);
        for (int k = 0; k < 3; k++) CHECK(isfinite(d[k]) && fabs(d[k]) <= 1.0 + 1e-9);

        if (frames % 4u == 0u) {
            CanFrame out[TCU_LINK_MAX_TX];
            size_t n = tcu_link_cycle(&ls, &lp, t_us, &cmd, NULL, 1u, out, TCU_LINK_MAX_TX);
            CHECK(n >= 2u && n <= TCU_LINK_MAX_TX);
            bool healthy = (ls.faults & (TCU_LINK_F_NOT_ALIVE | TCU_LINK_F_TLM_TIMEOUT |
                                         TCU_LINK_F_UNIT_FAULT)) == 0u;
            if (!healthy) {
                for (int k = 0; k < 3; k++) CHECK(!ls.last_sent.enable[k] && ls.last_sent.duty[k] == 0.0f);
                CHECK(ls.last_sent.on_time_s == 0.0f);
            }
            TcuModelMeas meas = {{0.1, 0.1, 0.1}, {20, 20, 20}, 28.0, {0, 0, 0}};
            TcuSimFrame tx[8];
            size_t m = tcu_model_step(&tm, tsec, &meas, tx, 8u);
            CHECK(m <= 8u);
        }
    }
    const TcuLinkCounters *c = &ls.cnt;
    CHECK(c->rx_ok + c->rx_bad_id + c->rx_bad_flags + c->rx_bad_dlc + c->rx_bad_crc +
              c->rx_bad_range + c->rx_repeated + c->rx_stale == frames);
    return 0;
}
