/* adcs_fw's command line: one table row per option. */
#include "bsp/host/fw_host_opts.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum {
    OPT_FLAG,  /* no value: the int field is set to 1 */
    OPT_STR,   /* the value itself */
    OPT_TLM,   /* integer 0..1000000 */
    OPT_COUNT, /* integer 0..1e9 */
    OPT_POS,   /* number > 0 */
    OPT_RUN_ID /* integer 0..2^63-1 (long long) */
} OptKind;

typedef struct {
    const char *name;
    OptKind kind;
    size_t off; /* of the field in FwHostOpts */
} OptDef;

static const OptDef OPTS[] = {
    {"--lcm-url", OPT_STR, offsetof(FwHostOpts, lcm_url)},
    {"--can", OPT_FLAG, offsetof(FwHostOpts, can)},
    {"--check", OPT_FLAG, offsetof(FwHostOpts, check)},
    {"--print-param", OPT_STR, offsetof(FwHostOpts, print_param)},
    {"--scenario", OPT_STR, offsetof(FwHostOpts, scenario)},
    {"--tlm-every", OPT_TLM, offsetof(FwHostOpts, tlm_every)},
    {"--drop-every", OPT_COUNT, offsetof(FwHostOpts, drop_every)},
    {"--dup-every", OPT_COUNT, offsetof(FwHostOpts, dup_every)},
    {"--silence-s", OPT_POS, offsetof(FwHostOpts, silence_s)},
    {"--run-id", OPT_RUN_ID, offsetof(FwHostOpts, run_id)},
};
#define N_OPTS (sizeof OPTS / sizeof OPTS[0])

static void set_defaults(FwHostOpts *o)
{
    memset(o, 0, sizeof *o);
    o->tlm_every = 10;
    o->silence_s = 10.0;
}

static const OptDef *find_opt(const char *name)
{
    for (size_t i = 0; i < N_OPTS; i++) {
        if (strcmp(OPTS[i].name, name) == 0) return &OPTS[i];
    }
    return NULL;
}

/* An integer that uses the whole value and lies in [0, hi]. */
static int whole_long(const char *v, long hi, long *out)
{
    char *end = NULL;
    long n = strtol(v, &end, 10);
    if (*end || n < 0 || n > hi) return -1;
    *out = n;
    return 0;
}

/* One option (and its value, v, unless it is a flag) into its field. */
static FwHostOptsStatus parse_value(FwHostOpts *o, const OptDef *d, const char *v, char *err,
                                    size_t err_len)
{
    char *field = (char *)o + d->off;
    long n = 0;
    switch (d->kind) {
    case OPT_FLAG: {
        const int one = 1;
        memcpy(field, &one, sizeof one);
        return FW_HOST_OPTS_RUN;
    }
    case OPT_STR:
        memcpy(field, &v, sizeof v);
        return FW_HOST_OPTS_RUN;
    case OPT_TLM:
        if (whole_long(v, 1000000, &n) != 0) {
            snprintf(err, err_len, "adcs_fw: --tlm-every wants an integer 0..1000000, got '%s'",
                     v);
            return FW_HOST_OPTS_BAD;
        }
        break;
    case OPT_COUNT:
        if (whole_long(v, 1000000000L, &n) != 0) {
            snprintf(err, err_len, "adcs_fw: %s wants an integer >= 0, got '%s'", d->name, v);
            return FW_HOST_OPTS_BAD;
        }
        break;
    case OPT_POS: {
        char *end = NULL;
        double x = strtod(v, &end);
        if (*end || !(x > 0.0)) {
            snprintf(err, err_len, "adcs_fw: --silence-s wants a positive number, got '%s'", v);
            return FW_HOST_OPTS_BAD;
        }
        memcpy(field, &x, sizeof x);
        return FW_HOST_OPTS_RUN;
    }
    case OPT_RUN_ID: {
        char *end = NULL;
        long long id = strtoll(v, &end, 10);
        if (!v[0] || *end || id < 0 || id == LLONG_MAX) {
            snprintf(err, err_len, "adcs_fw: --run-id wants an integer 0..2^63-2, got '%s'", v);
            return FW_HOST_OPTS_BAD;
        }
        memcpy(field, &id, sizeof id);
        return FW_HOST_OPTS_RUN;
    }
    }
    memcpy(field, &n, sizeof n);
    return FW_HOST_OPTS_RUN;
}

FwHostOptsStatus fw_host_opts_parse(FwHostOpts *o, int argc, char **argv, char *err,
                                    size_t err_len)
{
    set_defaults(o);
    err[0] = '\0';
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) return FW_HOST_OPTS_HELP;
        const OptDef *d = find_opt(a);
        int takes_value = d != NULL && d->kind != OPT_FLAG;
        if (d == NULL || (takes_value && v == NULL)) {
            snprintf(err, err_len, "adcs_fw: unknown or incomplete option '%s'", a);
            return FW_HOST_OPTS_BAD_USAGE;
        }
        FwHostOptsStatus st = parse_value(o, d, v, err, err_len);
        if (st != FW_HOST_OPTS_RUN) return st;
        if (takes_value) i++;
    }
    return FW_HOST_OPTS_RUN;
}
