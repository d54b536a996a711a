/* can_tcu_driver's command line: one table row per option that takes a value. */
#include "tcu_driver/can_tcu_opts.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "proto/tcu_link.h"

typedef enum { OPT_STR, OPT_LONG, OPT_FLOAT, OPT_VEC3, OPT_REQUEST } OptKind;

typedef struct {
    const char *name;
    OptKind kind;
    size_t off; /* of the field in CanTcuOpts */
} OptDef;

static const OptDef OPTS[] = {
    {"--can", OPT_STR, offsetof(CanTcuOpts, spec)},
    {"--cycles", OPT_LONG, offsetof(CanTcuOpts, cycles)},
    {"--min-healthy", OPT_LONG, offsetof(CanTcuOpts, min_healthy)},
    {"--max-cycles", OPT_LONG, offsetof(CanTcuOpts, max_cycles)},
    {"--period-ms", OPT_LONG, offsetof(CanTcuOpts, period_ms)},
    {"--tlm-timeout-ms", OPT_LONG, offsetof(CanTcuOpts, tlm_timeout_ms)},
    {"--on-time", OPT_FLOAT, offsetof(CanTcuOpts, on_time_s)},
    {"--duty", OPT_VEC3, offsetof(CanTcuOpts, duty)},
    {"--wheel-volt", OPT_VEC3, offsetof(CanTcuOpts, wheel_volt)},
    {"--request", OPT_REQUEST, 0},
};
#define N_OPTS (sizeof OPTS / sizeof OPTS[0])

static void set_defaults(CanTcuOpts *o)
{
    memset(o, 0, sizeof *o);
    o->cycles = 50;
    o->period_ms = 20;
    o->tlm_timeout_ms = 100;
    o->on_time_s = 0.01f;
    o->req_at = -1;
}

static const OptDef *find_opt(const char *name)
{
    for (size_t i = 0; i < N_OPTS; i++) {
        if (strcmp(OPTS[i].name, name) == 0) return &OPTS[i];
    }
    return NULL;
}

/* "X,Y,Z": exactly three numbers, nothing after the third. */
static int parse3(const char *s, float v[3])
{
    char *end;
    for (int k = 0; k < 3; k++) {
        v[k] = strtof(s, &end);
        if (end == s) return -1;
        if (k < 2) {
            if (*end != ',') return -1;
            s = end + 1;
        } else if (*end != '\0') {
            return -1;
        }
    }
    return 0;
}

static int request_cmd(const char *name, size_t n)
{
    if (n == 9 && strncmp(name, "self-test", 9) == 0) return TCU_CTL_SELF_TEST;
    if (n == 5 && strncmp(name, "reset", 5) == 0) return TCU_CTL_RESET;
    if (n == 5 && strncmp(name, "clear", 5) == 0) return TCU_CTL_CLEAR_FAULTS;
    return 0;
}

/* "CMD@CYCLE".  The cycle is read before the command is checked (an unknown command is
 * reported before a bad cycle number), as the program always did. */
static CanTcuOptsStatus parse_request(CanTcuOpts *o, const char *v, char **end, char *err,
                                      size_t err_len)
{
    const char *at = strchr(v, '@');
    if (at == NULL) {
        snprintf(err, err_len, "can_tcu_driver: --request wants CMD@CYCLE");
        return CAN_TCU_OPTS_BAD;
    }
    size_t n = (size_t)(at - v);
    o->req_cmd = request_cmd(v, n);
    o->req_at = strtol(at + 1, end, 10);
    if (o->req_cmd == 0) {
        snprintf(err, err_len, "can_tcu_driver: unknown request '%.*s'", (int)n, v);
        return CAN_TCU_OPTS_BAD;
    }
    return CAN_TCU_OPTS_RUN;
}

/* One option's value into its field; numbers must use the whole value. */
static CanTcuOptsStatus parse_value(CanTcuOpts *o, const OptDef *d, const char *v, char *err,
                                    size_t err_len)
{
    char *field = (char *)o + d->off;
    char *end = NULL;
    switch (d->kind) {
    case OPT_STR:
        memcpy(field, &v, sizeof v);
        return CAN_TCU_OPTS_RUN;
    case OPT_LONG: {
        long x = strtol(v, &end, 10);
        memcpy(field, &x, sizeof x);
        break;
    }
    case OPT_FLOAT: {
        float x = strtof(v, &end);
        memcpy(field, &x, sizeof x);
        break;
    }
    case OPT_VEC3: {
        float x[3];
        if (parse3(v, x) != 0) {
            snprintf(err, err_len, "can_tcu_driver: %s wants X,Y,Z, got '%s'", d->name, v);
            return CAN_TCU_OPTS_BAD;
        }
        memcpy(field, x, sizeof x);
        return CAN_TCU_OPTS_RUN;
    }
    case OPT_REQUEST: {
        CanTcuOptsStatus st = parse_request(o, v, &end, err, err_len);
        if (st != CAN_TCU_OPTS_RUN) return st;
        break;
    }
    }
    if (end != NULL && *end != '\0') {
        snprintf(err, err_len, "can_tcu_driver: bad number '%s' for %s", v, d->name);
        return CAN_TCU_OPTS_BAD;
    }
    return CAN_TCU_OPTS_RUN;
}

/* What has to hold of the whole set once every option is read. */
static CanTcuOptsStatus check_opts(const CanTcuOpts *o, char *err, size_t err_len)
{
    if (o->spec == NULL || o->cycles <= 0 || o->period_ms <= 0 || o->tlm_timeout_ms <= 0 ||
        o->min_healthy < 0 || o->max_cycles < 0) {
        snprintf(err, err_len,
                 "can_tcu_driver: need --can SPEC and positive --cycles/--period-ms");
        return CAN_TCU_OPTS_BAD_USAGE;
    }
    return CAN_TCU_OPTS_RUN;
}

CanTcuOptsStatus can_tcu_opts_parse(CanTcuOpts *o, int argc, char **argv, char *err,
                                    size_t err_len)
{
    set_defaults(o);
    err[0] = '\0';
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) return CAN_TCU_OPTS_HELP;
        /* every other option takes a value: a last word without one is an error even when
         * it is no option at all */
        if (v == NULL) {
            snprintf(err, err_len, "can_tcu_driver: %s needs a value (or unknown option)", a);
            return CAN_TCU_OPTS_BAD_USAGE;
        }
        const OptDef *d = find_opt(a);
        if (d == NULL) {
            snprintf(err, err_len, "can_tcu_driver: unknown option %s", a);
            return CAN_TCU_OPTS_BAD_USAGE;
        }
        CanTcuOptsStatus st = parse_value(o, d, v, err, err_len);
        if (st != CAN_TCU_OPTS_RUN) return st;
        i++;
    }
    return check_opts(o, err, err_len);
}
