/* Helper processes sharing a mapping with the runner; see sil_helper.h. */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS */
#include "sil/sil_helper.h"

#include <errno.h>
#include <signal.h>
#include <string.h>
#include <stdio.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

void *sil_helper_map(size_t bytes, const char *who, char *err, size_t errlen)
{
    void *m = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (m == MAP_FAILED) {
        snprintf(err, errlen, "%s: cannot map %zu bytes of shared memory", who, bytes);
        return NULL;
    }
    return m;
}

int sil_helper_fork(void *shared, size_t bytes, SilHelperDeath death,
                    int (*helper_main)(void *, pid_t), pid_t *pid, const char *who, char *err,
                    size_t errlen)
{
    fflush(NULL); /* the helper must not inherit (and later write) half-full buffers */
    pid_t parent = getpid();
    pid_t p = fork();
    if (p < 0) {
        munmap(shared, bytes);
        snprintf(err, errlen, "%s: cannot start the helper process", who);
        return -1;
    }
    if (p == 0) {
        /* The parent stops the run on SIGINT/SIGTERM at a cycle boundary and then ends its
         * helpers itself: a Ctrl-C to the process group must not take the writer first. */
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sigemptyset(&sa.sa_mask);
        sa.sa_handler = SIG_IGN;
        sigaction(SIGINT, &sa, NULL);
        sa.sa_handler = death == SIL_HELPER_DIES_WITH_PARENT ? SIG_DFL : SIG_IGN;
        sigaction(SIGTERM, &sa, NULL);
#ifdef __linux__
        if (death == SIL_HELPER_DIES_WITH_PARENT) prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
        /* Died before the prctl: then there is nobody to help. */
        int dead = death == SIL_HELPER_DIES_WITH_PARENT && getppid() != parent;
        _exit(dead ? 0 : helper_main(shared, parent));
    }
    *pid = p;
    return 0;
}

int sil_helper_wait(pid_t pid)
{
    int st = 0;
    while (waitpid(pid, &st, 0) < 0) {
        if (errno != EINTR) return 0;
    }
    return WIFEXITED(st) && WEXITSTATUS(st) == 0;
}

int sil_helper_gone(pid_t pid)
{
    int st;
    return waitpid(pid, &st, WNOHANG) == pid;
}

void sil_helper_unmap(void *shared, size_t bytes)
{
    if (shared) munmap(shared, bytes);
}

void sil_pause_us(long us)
{
    struct timespec ts = {us / 1000000L, (us % 1000000L) * 1000L};
    nanosleep(&ts, NULL);
}
