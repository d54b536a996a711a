/* adcs_plant: the SIL plant process (time authority) talking to adcs_fw over LCM. */
#include <signal.h>
#include <stdio.h>

#include "bsp/host/host_signal.h"
#include "sil/sil_args.h"
#include "sil/sil_proto.h"

static volatile int g_stop;
static void on_signal(int sig) { g_stop = sig; }

int main(int argc, char **argv)
{
    SilArgs a;
    int rc = sil_args_parse(&a, argc, argv, "adcs_plant", 0);
    if (rc >= 0) return rc;
    SilRunParams run;
    char err[1024];
    if (silp_open(a.scenario_path, &a.ov, &run, err, sizeof err) != 0) {
        fprintf(stderr, "adcs_plant: %s\n", err);
        return SIL_EXIT_USAGE;
    }
    if (a.check) {
        silp_close();
        return SIL_EXIT_OK;
    }
    lcm_t *lcm = lcm_create(a.lcm_url);
    if (!lcm) {
        fprintf(stderr, "adcs_plant: cannot create LCM (url %s); is multicast routed on lo?\n",
                a.lcm_url ? a.lcm_url : "default");
        silp_close();
        return SIL_EXIT_FAIL;
    }
    host_signal_install(on_signal);
    SilRunStats st;
    rc = sil_plant_run(lcm, &run, &a.lp, &a.opt, &g_stop, &st, err, sizeof err);
    fprintf(stderr,
            "adcs_plant[%s]: %s: %.1f s simulated in %.2f s (%.0fx real time), %llu cycles, "
            "%llu re-publishes, %llu duplicate answers\n",
            silp_name(), rc == SIL_EXIT_OK ? "done" : rc == SIL_EXIT_SIGNAL ? "interrupted" : "FAILED", st.sim_time_s, st.wall_time_s,
            st.real_time_factor, (unsigned long long)st.cycles,
            (unsigned long long)st.republish, (unsigned long long)st.duplicate);
    if (rc != SIL_EXIT_OK) fprintf(stderr, "adcs_plant: %s\n", err);
    if (rc == SIL_EXIT_SIGNAL && g_stop) rc = host_signal_exit_status(g_stop);
    silp_close(); /* before lcm_destroy: the TCU endpoint unsubscribes */
    lcm_destroy(lcm);
    return rc;
}
