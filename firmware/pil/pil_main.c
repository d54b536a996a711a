/** @file pil_main.c  @brief Processor-in-the-loop runner: the same firmware cycle, fed a recorded
 *  input sequence, writing every cycle's outputs (plus its instruction count on the target). */
#include "pil/pil_io.h"
#include "pil/pil_record.h"
#include "app/adcs_app.h"

/* Board-level singletons live here, outside the core modules. */
static AdcsApp pil_app;
static AdcsParams pil_params;

int pil_run(void)
{
    if (pil_io_open() != 0) {
        pil_io_log("pil: cannot open pil_in.bin / pil_out.bin\n");
        return 2;
    }
    adcs_params_default(&pil_params);
    if (adcs_app_init(&pil_app, &pil_params) != ADCS_OK) {
        pil_io_log("pil: firmware init failed\n");
        pil_io_close();
        return 3;
    }
    uint8_t in_rec[PIL_IN_RECORD_BYTES], out_rec[PIL_OUT_RECORD_BYTES];
    int rc = 0;
    for (;;) {
        int r = pil_io_read(in_rec, sizeof in_rec);
        if (r == 0) {
            break;
        }
        if (r < 0) {
            pil_io_log("pil: truncated input record\n");
            rc = 4;
            break;
        }
        AdcsSensorInput in;
        AdcsCycleOutput out;
        pil_unpack_input(in_rec, &in);
        uint32_t c0 = pil_io_insns();
        adcs_app_cycle(&pil_app, &in, &out);
        uint32_t c1 = pil_io_insns();
        pil_pack_output(&out, c1 - c0, out_rec);
        if (pil_io_write(out_rec, sizeof out_rec) != 0) {
            pil_io_log("pil: cannot write output record\n");
            rc = 5;
            break;
        }
    }
    pil_io_close();
    return rc;
}
