/** @file can_tcu_opts.h  @brief can_tcu_driver's command line, parsed into one struct.
 *
 * A file of its own so that the Check suite tests/unit/fw/test_can_tcu_opts.c links the
 * parser without the program's main. */
#ifndef CAN_TCU_OPTS_H
#define CAN_TCU_OPTS_H

#include <stddef.h>

typedef struct {
    const char *spec;    /**< --can SPEC (NULL: not given) */
    long cycles;         /**< --cycles N (50) */
    long min_healthy;    /**< --min-healthy H (0) */
    long max_cycles;     /**< --max-cycles M (0 = N) */
    long period_ms;      /**< [ms] --period-ms P (20) */
    long tlm_timeout_ms; /**< [ms] --tlm-timeout-ms T (100) */
    float on_time_s;     /**< [s] --on-time S (0.01) */
    float duty[3];       /**< [-] --duty X,Y,Z (0,0,0) */
    float wheel_volt[3]; /**< [V] --wheel-volt X,Y,Z (0,0,0) */
    int req_cmd;         /**< --request CMD@K: TCU_CTL_* (0 = none) */
    long req_at;         /**< ... at cycle K (-1 = none) */
} CanTcuOpts;

typedef enum {
    CAN_TCU_OPTS_RUN = 0,     /**< options valid: run */
    CAN_TCU_OPTS_HELP,        /**< -h/--help: print the usage on stdout, exit 0 */
    CAN_TCU_OPTS_BAD,         /**< err holds the message; exit 2 */
    CAN_TCU_OPTS_BAD_USAGE    /**< err holds the message, the usage follows it; exit 2 */
} CanTcuOptsStatus;

/** Sets the defaults, then reads argv[1..argc-1] in order (the first -h/--help or error
 * ends it).  On CAN_TCU_OPTS_BAD*, err holds "can_tcu_driver: <what>" (no newline). */
CanTcuOptsStatus can_tcu_opts_parse(CanTcuOpts *o, int argc, char **argv, char *err,
                                    size_t err_len);

#endif
