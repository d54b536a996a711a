/* adcs_sil1: plant and firmware in one process, lockstep over LCM's memq:// provider.
 * Same plant loop (sil_plant_run.c) and same firmware link (firmware/bsp/host/host_link.c)
 * as the two-process run: the firmware's handler runs inside the plant's lcm_handle call.
 * --transport direct: no bus at all; the lockstep hands each encoded sample to the link
 * (host_link_deliver) and the link's messages go straight to the plant's receiver, in the
 * order memq would dispatch them: the same sil.csv and sil_sim.lcmlog. */
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "bsp/host/fw_backend.h"
#include "ground/fw_ground.h"
#include "bsp/host/host_can.h"
#include "bsp/host/host_link.h"
#include "bsp/host/host_signal.h"
#include "sil/sil_args.h"
#include "sil/sil_plant_run.h"
#include "sil/sil_proto.h"

static volatile int g_stop;

/* The direct transport's two ends. */
static void direct_to_fw(void *ctx, const void *data, int len)
{
    host_link_deliver(ctx, data, len);
}

static void direct_to_plant(void *ctx, const char *channel, const void *data, unsigned len)
{
    (void)ctx;
    sil_plant_run_receive(channel, data, len);
}
static void on_signal(int sig) { g_stop = sig; }

int main(int argc, char **argv)
{
    SilArgs a;
    int rc = sil_args_parse(&a, argc, argv, "adcs_sil1", 1);
    if (rc >= 0) return rc;
    if (strcmp(SIL_CH_SENSORS, HOST_CH_SENSORS) || strcmp(SIL_CH_CYCLE, HOST_CH_CYCLE) ||
        strcmp(SIL_CH_EVENT, HOST_CH_EVENT) || strcmp(SIL_CH_TLM, HOST_CH_TLM) ||
        strcmp(SIL_CH_CAN, HOST_CH_CAN)) {
        fprintf(stderr, "adcs_sil1: channel names of sim/sil and firmware/bsp/host differ\n");
        return SIL_EXIT_FAIL;
    }
    SilRunParams run;
    char err[1024];
    if (silp_open(a.scenario_path, &a.ov, &run, err, sizeof err) != 0) {
        fprintf(stderr, "adcs_sil1: %s\n", err);
        return SIL_EXIT_USAGE;
    }
    if (a.through_end) run.duration_s += run.fw_period_s; /* one more cycle: t = duration */
    if (fwb_open(a.scenario_path, err, sizeof err) != 0) {
        fprintf(stderr, "adcs_sil1: %s\n", err);
        silp_close();
        return SIL_EXIT_USAGE;
    }
    /* Ground segment: mode commands, slew plan, firmware accounting (fw_ground.h). */
    static FwGround ground;
    fw_ground_init(&ground);
    ground.plan_path = a.plan_path;
    for (int i = 0; i < a.n_ground_cmd; i++) {
        if (fw_ground_add_command(&ground, a.ground_cmd[i], err, sizeof err) != 0) {
            fprintf(stderr, "adcs_sil1: %s\n", err);
            fwb_close();
            silp_close();
            return SIL_EXIT_USAGE;
        }
    }
    for (int i = 0; i < a.n_ground_params; i++) {
        if (fw_ground_add_params(&ground, a.ground_params[i], err, sizeof err) != 0) {
            fprintf(stderr, "adcs_sil1: %s\n", err);
            fwb_close();
            silp_close();
            return SIL_EXIT_USAGE;
        }
    }
    if ((a.n_ground_cmd || a.n_ground_params || a.plan_path || a.fw_stats_path) &&
        fwb_set_ground(&ground) != 0) {
        fprintf(stderr, "adcs_sil1: --command-mode, --command-params, --plan and --fw-stats "
                        "need the firmware app (this is the %s backend)\n", fwb_name());
        fwb_close();
        silp_close();
        return SIL_EXIT_USAGE;
    }
    if (a.check) {
        fwb_close();
        silp_close();
        return SIL_EXIT_OK;
    }
    /* Before LCM exists: the helper is forked. Without it the plant computes every knot
     * itself, with the same results, so a failure costs speed only. */
    if (a.helpers && silp_field_ahead(err, sizeof err) != 0)
        fprintf(stderr, "adcs_sil1: warning: %s (continuing without it)\n", err);
    const int direct = strcmp(a.opt.transport, "direct") == 0;
    if (direct && a.opt.can) {
        fprintf(stderr, "adcs_sil1: --can needs the memq transport (the TCU model's frames "
                        "travel on the bus)\n");
        fwb_close();
        silp_close();
        return SIL_EXIT_USAGE;
    }
    lcm_t *lcm = direct ? NULL : lcm_create("memq://");
    static HostLink hl;
    if ((!direct && !lcm) || host_link_init(&hl, lcm, a.tlm_every) != 0) {
        fprintf(stderr, "adcs_sil1: cannot create the memq:// LCM instance\n");
        return SIL_EXIT_FAIL;
    }
    hl.run_id = a.lp.run_id; /* both sides of the lockstep: one run, one id */
    if (direct) {
        hl.publish = direct_to_plant;
        a.lp.direct = direct_to_fw;
        a.lp.direct_ctx = &hl;
    }
    if (a.opt.can && host_can_attach(&hl, err, sizeof err) != 0) {
        fprintf(stderr, "adcs_sil1: CAN: %s\n", err);
        return SIL_EXIT_FAIL;
    }
    host_signal_install(on_signal);
    SilRunStats st;
    a.opt.fw_wall_s = &hl.fw_wall_s;
    a.lp.answers_published = &hl.n_answers_published;
    rc = sil_plant_run(lcm, &run, &a.lp, &a.opt, &g_stop, &st, err, sizeof err);
    fprintf(stderr,
            "adcs_sil1[%s+%s]: %s: %.1f s simulated in %.2f s (%.0fx real time), %llu cycles\n",
            silp_name(), fwb_name(), rc == SIL_EXIT_OK ? "done" : rc == SIL_EXIT_SIGNAL ? "interrupted" : "FAILED", st.sim_time_s,
            st.wall_time_s, st.real_time_factor, (unsigned long long)st.cycles);
    if (rc != SIL_EXIT_OK) fprintf(stderr, "adcs_sil1: %s\n", err);
    if (fwb_ground_stats(a.fw_stats_path, err, sizeof err) != 0) {
        fprintf(stderr, "adcs_sil1: %s\n", err);
        if (rc == SIL_EXIT_OK) rc = SIL_EXIT_IO;
    }
    if (a.opt.progress && !a.helpers) {
        fprintf(stderr, "adcs_sil1: no helper processes (--no-helpers)\n");
    } else if (a.opt.progress) {
        unsigned long ahead, own;
        silp_field_ahead_stats(&ahead, &own);
        fprintf(stderr, "adcs_sil1: field knots computed ahead by the helper process: %lu, by "
                "the plant itself: %lu\n", ahead, own);
    }
    host_can_detach(&hl);
    host_link_fini(&hl);
    silp_close(); /* before lcm_destroy: the TCU endpoint unsubscribes */
    if (lcm) lcm_destroy(lcm);
    fwb_close();
    if (rc == SIL_EXIT_SIGNAL && g_stop) rc = host_signal_exit_status(g_stop);
    return rc;
}
