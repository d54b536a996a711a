/* Ground segment of a host run; see fw_ground.h. */
#include "ground/fw_ground.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* AdcsMode values 0..4 (ADCS_MODE_SAFE .. ADCS_MODE_POINT); names: the firmware's own */

void fw_ground_init(FwGround *g) { memset(g, 0, sizeof *g); }

int fw_ground_add_command(FwGround *g, const char *spec, char *err, size_t errlen)
{
    const char *colon = spec ? strchr(spec, ':') : NULL;
    if (!colon) {
        snprintf(err, errlen, "--command-mode wants T:MODE (e.g. 0.1:STABILIZE), got '%s'",
                 spec ? spec : "(nothing)");
        return -1;
    }
    char t_txt[64];
    size_t n = (size_t)(colon - spec);
    char *end = NULL;
    double t_s = -1.0;
    if (n > 0 && n < sizeof t_txt) {
        memcpy(t_txt, spec, n);
        t_txt[n] = '\0';
        t_s = strtod(t_txt, &end);
        if (*end != '\0') t_s = -1.0;
    }
    if (!(t_s >= 0.0 && t_s <= 1e9)) { /* also refuses nan */
        snprintf(err, errlen, "--command-mode '%s': the time wants a number in [0, 1e9] s",
                 spec);
        return -1;
    }
    const char *m = colon + 1;
    int mode = -1;
    for (int i = 0; i < (int)ADCS_MODE_COUNT; i++)
        if (strcmp(m, adcs_mode_name((uint8_t)i)) == 0 || (m[0] == (char)('0' + i) && m[1] == '\0'))
            mode = i;
    if (mode < 0) {
        char names[128] = "";
        for (int i = 0; i < (int)ADCS_MODE_COUNT; i++) {
            size_t k = strlen(names);
            snprintf(names + k, sizeof names - k, "%s%s", i ? ", " : "", adcs_mode_name((uint8_t)i));
        }
        snprintf(err, errlen, "--command-mode '%s': the mode wants 0..%d or %s", spec,
                 (int)ADCS_MODE_COUNT - 1, names);
        return -1;
    }
    if (g->n_cmd >= FW_GROUND_MAX_CMDS) {
        snprintf(err, errlen, "--command-mode: at most %d commands", FW_GROUND_MAX_CMDS);
        return -1;
    }
    /* the first cycle at or after t_s: rounded to the microsecond clock of the firmware */
    g->cmd[g->n_cmd].t_us = (uint64_t)llround(t_s * 1e6);
    g->cmd[g->n_cmd].mode = (uint8_t)mode;
    g->n_cmd++;
    return 0;
}

int fw_ground_add_params(FwGround *g, const char *spec, char *err, size_t errlen)
{
    const char *colon = spec ? strchr(spec, ':') : NULL;
    char *end = NULL;
    double t_s = colon && colon != spec ? strtod(spec, &end) : -1.0;
    if (!colon || end != colon || !(t_s >= 0.0 && t_s <= 1e9)) {
        snprintf(err, errlen, "--command-params wants T:NAME=VALUE[,NAME=VALUE...] with T in "
                 "[0, 1e9] s, got '%s'", spec ? spec : "(nothing)");
        return -1;
    }
    if (g->n_pcmd >= FW_GROUND_MAX_PCMDS) {
        snprintf(err, errlen, "--command-params: at most %d commands", FW_GROUND_MAX_PCMDS);
        return -1;
    }
    FwGroundParamCmd *c = &g->pcmd[g->n_pcmd];
    memset(c, 0, sizeof *c);
    const char *p = colon + 1;
    while (1) {
        const char *eq = strchr(p, '='), *comma = strchr(p, ',');
        if (!comma) comma = p + strlen(p);
        size_t nl = eq ? (size_t)(eq - p) : 0;
        if (!eq || eq > comma || nl == 0 || nl >= FW_GROUND_NAME_MAX) {
            snprintf(err, errlen, "--command-params '%s': wants NAME=VALUE pairs", spec);
            return -1;
        }
        if (c->n >= FW_GROUND_MAX_PSET) {
            snprintf(err, errlen, "--command-params '%s': at most %d parameters", spec,
                     FW_GROUND_MAX_PSET);
            return -1;
        }
        char num[64];
        size_t vl = (size_t)(comma - eq - 1);
        double v = 0.0;
        end = NULL;
        if (vl > 0 && vl < sizeof num) {
            memcpy(num, eq + 1, vl);
            num[vl] = '\0';
            v = strtod(num, &end);
        }
        if (end == NULL || *end != '\0' || !isfinite(v)) {
            snprintf(err, errlen, "--command-params '%s': the value of %.*s wants a number", spec,
                     (int)nl, p);
            return -1;
        }
        memcpy(c->name[c->n], p, nl);
        c->name[c->n][nl] = '\0';
        c->value[c->n] = (float)v;
        c->n++;
        if (*comma == '\0') break;
        p = comma + 1;
    }
    c->t_us = (uint64_t)llround(t_s * 1e6);
    g->n_pcmd++;
    return 0;
}

void fw_ground_before(FwGround *g, AdcsApp *app, const AdcsSensorInput *in)
{
    for (int i = 0; i < g->n_pcmd; i++) {
        FwGroundParamCmd *c = &g->pcmd[i];
        if (!c->sent && in->t_us >= c->t_us) {
            const char *names[FW_GROUND_MAX_PSET];
            for (int k = 0; k < c->n; k++) names[k] = c->name[k];
            AdcsParamError e;
            c->status = (int)adcs_app_set_params(app, names, c->value, c->n, &e);
            if (c->status != (int)ADCS_OK)
                snprintf(c->refused, sizeof c->refused, "%s", e.name ? e.name : "");
            c->sent = 1;
        }
    }
    for (int i = 0; i < g->n_cmd; i++) {
        FwGroundCmd *c = &g->cmd[i];
        if (c->tries == 0 && in->t_us >= c->t_us) {
            adcs_app_command_mode(app, c->mode);
            c->tries = 1;
        } else if (c->tries == 1) {
            /* refused on the first cycle (e.g. the sensors were not yet valid): once more */
            if (app->modes.mode != c->mode) adcs_app_command_mode(app, c->mode);
            c->tries = 2;
        }
    }
}

static void v3j(FILE *f, const char *name, const float *v, const char *sep)
{
    fprintf(f, "\"%s\": [%.9g, %.9g, %.9g]%s", name, (double)v[0], (double)v[1], (double)v[2],
            sep);
}

static int write_plan(const char *path, const SlewPlan *pl)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f, "{\"status\": %d, \"flags\": %u, \"phi0\": %.9g, ", (int)pl->status,
            (unsigned)pl->flags, (double)pl->phi0);
    v3j(f, "e_B", pl->e_B.v, ", ");
    v3j(f, "h0_B", pl->h0_B.v, ", ");
    v3j(f, "beta_B", pl->beta_B.v, ", ");
    v3j(f, "ie_B", pl->ie_B.v, ", ");
    v3j(f, "h0_xi", pl->h0_xi.v, ", ");
    fprintf(f, "\"r_xi\": [");
    for (int i = 0; i < 3; i++)
        fprintf(f, "[%.9g, %.9g, %.9g]%s", (double)pl->r_xi.m[i][0], (double)pl->r_xi.m[i][1],
                (double)pl->r_xi.m[i][2], i < 2 ? ", " : "], ");
    fprintf(f,
            "\"major_axis\": %d, \"d_major\": %.9g, \"brake\": %d, \"rotor_coupling\": %d, "
            "\"frac\": %.9g, \"w_inf\": %.9g, \"w_c\": %.9g, \"t1\": %.9g, \"t2\": %.9g, "
            "\"T\": %.9g, \"phi_a\": %.9g, \"tau\": %.9g, \"mu_im\": %.9g, \"u_max_full\": %.9g, "
            "\"u_lim_V\": %.9g, \"u_peak_V\": %.9g, \"speed_peak\": %.9g, \"evals\": %u}\n",
            pl->major_axis, (double)pl->d_major, pl->brake, pl->rotor_coupling,
            (double)pl->frac, (double)pl->w_inf, (double)pl->w_c, (double)pl->t1,
            (double)pl->t2, (double)pl->T, (double)pl->phi_a, (double)pl->tau,
            (double)pl->mu_im, (double)pl->u_max_full, (double)pl->u_lim_V,
            (double)pl->u_peak_V, (double)pl->speed_peak, (unsigned)pl->evals);
    return fclose(f) == 0 ? 0 : -1;
}

void fw_ground_after(FwGround *g, const AdcsApp *app, const AdcsSensorInput *in,
                     uint8_t mode_before, const AdcsCycleOutput *out)
{
    g->cycles++;
    if (out->mode < (int)ADCS_MODE_COUNT) g->mode_cycles[out->mode]++;
    if (out->mode == ADCS_MODE_STABILIZE) {
        const float m_max = app->active.coil_m_max;
        int sat = 0;
        for (int i = 0; i < 3; i++)
            if (fabsf(app->m_law_B.v[i]) >= 0.999f * m_max) sat = 1;
        g->saturated_cycles += (uint64_t)sat;
    }
    if (out->mode != mode_before) {
        if (g->n_events < FW_GROUND_MAX_EVENTS) {
            FwGroundEvent *e = &g->ev[g->n_events];
            e->t_s = 1e-6 * (double)in->t_us;
            e->from = mode_before;
            e->to = out->mode;
            e->reason = out->mode_reason;
            e->faults = out->faults;
        }
        g->n_events++;
    }
    if (g->plan_path && !g->plan_written && !g->plan_failed && out->mode == ADCS_MODE_SLEW &&
        app->slew.started) {
        if (write_plan(g->plan_path, &app->slew.plan) == 0) g->plan_written = 1;
        else g->plan_failed = 1;
    }
}

int fw_ground_write_stats(const FwGround *g, const AdcsApp *app, const char *path, char *err,
                          size_t errlen)
{
    if (g->plan_failed) {
        snprintf(err, errlen, "cannot write the slew plan %s", g->plan_path);
        return -1;
    }
    if (!path) return 0;
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, errlen, "cannot write %s", path);
        return -1;
    }
    fprintf(f, "{\n  \"cycles\": %llu,\n  \"mode_cycles\": {", (unsigned long long)g->cycles);
    for (int i = 0; i < (int)ADCS_MODE_COUNT; i++)
        fprintf(f, "%s\"%s\": %llu", i ? ", " : "", adcs_mode_name((uint8_t)i),
                (unsigned long long)g->mode_cycles[i]);
    fprintf(f,
            "},\n  \"stabilize_cycles\": %llu,\n  \"saturated_cycles\": %llu,\n"
            "  \"law_errors\": %lu,\n  \"att_ext_used\": %lu,\n  \"slew_done\": %lu,\n"
            "  \"cmd_rejects\": %lu,\n  \"mode\": %u,\n  \"plan_written\": %d,\n"
            "  \"n_mode_events\": %d,\n  \"mode_events\": [",
            (unsigned long long)g->mode_cycles[ADCS_MODE_STABILIZE],
            (unsigned long long)g->saturated_cycles, (unsigned long)app->cnt.law_errors,
            (unsigned long)app->cnt.att_ext_used, (unsigned long)app->cnt.slew_done,
            (unsigned long)app->cnt.cmd_rejects, (unsigned)app->modes.mode, g->plan_written,
            g->n_events);
    for (int i = 0; i < g->n_events && i < FW_GROUND_MAX_EVENTS; i++)
        fprintf(f, "%s\n    {\"t_s\": %.6f, \"from\": %u, \"to\": %u, \"reason\": %u, "
                   "\"faults\": %lu}", i ? "," : "", g->ev[i].t_s, (unsigned)g->ev[i].from,
                (unsigned)g->ev[i].to, (unsigned)g->ev[i].reason, (unsigned long)g->ev[i].faults);
    fprintf(f, "%s],\n  \"param_swaps\": %lu,\n  \"param_rejects\": %lu,\n  \"param_commands\": [",
            g->n_events ? "\n  " : "", (unsigned long)app->cnt.param_swaps,
            (unsigned long)app->cnt.param_rejects);
    for (int i = 0; i < g->n_pcmd; i++)
        fprintf(f, "%s\n    {\"t_s\": %.6f, \"sent\": %d, \"status\": %d, \"refused\": \"%s\"}",
                i ? "," : "", (double)g->pcmd[i].t_us * 1e-6, g->pcmd[i].sent, g->pcmd[i].status,
                g->pcmd[i].refused);
    fprintf(f, "%s],\n  \"orbit\": {", g->n_pcmd ? "\n  " : "");
    /* the active set's orbit.* rows, as the table names them */
    int first = 1;
    for (int k = 0; k < adcs_params_count(); k++) {
        const AdcsParamInfo *pi = adcs_params_info(k);
        if (strncmp(pi->name, "orbit.", 6) != 0) continue;
        float v = 0.0f;
        (void)adcs_params_get(&app->active, pi->name, &v);
        fprintf(f, "%s\"%s\": %.9g", first ? "" : ", ", pi->name + 6, (double)v);
        first = 0;
    }
    fprintf(f, "}\n}\n");
    if (fclose(f) != 0) {
        snprintf(err, errlen, "writing %s failed", path);
        return -1;
    }
    return 0;
}
