/** @file fw_host_opts.h  @brief adcs_fw's command line, parsed into one struct.
 *
 * A file of its own so that the Check suite tests/unit/fw/test_fw_host_opts.c links the
 * parser without the program's main (and without LCM). */
#ifndef FW_HOST_OPTS_H
#define FW_HOST_OPTS_H

#include <stddef.h>

typedef struct {
    const char *lcm_url;     /**< --lcm-url URL (NULL: LCM's default) */
    const char *scenario;    /**< --scenario FILE (NULL: none) */
    const char *print_param; /**< --print-param NAME (NULL: none) */
    int check;               /**< --check */
    int can;                 /**< --can */
    long tlm_every;          /**< --tlm-every N, 0..1000000 (10) */
    long drop_every;         /**< --drop-every N, 0..1e9 (0 = off) */
    long dup_every;          /**< --dup-every N, 0..1e9 (0 = off) */
    double silence_s;        /**< [s] --silence-s S, > 0 (10) */
    long long run_id;        /**< --run-id N, 0..2^63-1: the run's identifier (0); every
                                  sample must carry it, every message sent carries it */
} FwHostOpts;

typedef enum {
    FW_HOST_OPTS_RUN = 0,  /**< options valid: run */
    FW_HOST_OPTS_HELP,     /**< -h/--help: print the usage on stdout, exit 0 */
    FW_HOST_OPTS_BAD,      /**< err holds the message; exit 2 */
    FW_HOST_OPTS_BAD_USAGE /**< err holds the message, the usage follows it; exit 2 */
} FwHostOptsStatus;

/** Sets the defaults, then reads argv[1..argc-1] in order (the first -h/--help or error
 * ends it).  On FW_HOST_OPTS_BAD*, err holds "adcs_fw: <what>" (no newline). */
FwHostOptsStatus fw_host_opts_parse(FwHostOpts *o, int argc, char **argv, char *err,
                                    size_t err_len);

#endif
