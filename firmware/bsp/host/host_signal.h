/** @file host_signal.h  @brief SIGINT/SIGTERM handlers for the host programs (SIL, HIL tools).
 *
 * sigaction, not signal(): under -std=c99 -D_POSIX_C_SOURCE glibc's signal() is the SysV
 * one-shot handler (SA_RESETHAND | SA_NODEFER), so a second Ctrl-C killed the process in the
 * middle of writing its outputs.  These handlers stay installed; no SA_RESTART, so a blocking
 * wait returns (EINTR) and the program looks at its stop flag.  A program stopped by a signal
 * exits with 128 + the signal number (130 SIGINT, 143 SIGTERM), as a shell reports it. */
#ifndef HOST_SIGNAL_H
#define HOST_SIGNAL_H

#include <signal.h>
#include <string.h>

/** Install handler for SIGINT and SIGTERM.  0, or -1 if sigaction refused. */
static inline int host_signal_install(void (*handler)(int))
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0; /* persistent (no SA_RESETHAND), no SA_RESTART */
    if (sigaction(SIGINT, &sa, NULL) != 0) return -1;
    return sigaction(SIGTERM, &sa, NULL);
}

/** The exit status of a run stopped by signal sig. */
static inline int host_signal_exit_status(int sig) { return 128 + sig; }

#endif
