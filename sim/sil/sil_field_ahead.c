/* Orbit and field knots computed ahead by a helper process; see sil_field_ahead.h.
 * A forked process rather than a thread: a second thread makes glibc's malloc and stdio take
 * their multi-threaded (locked) paths for good, and LCM's memq allocates three blocks per
 * message; that cost the main loop back most of what the knots saved.  The ring lives in a
 * shared anonymous mapping; its two indices are the only words both sides write, with GCC's
 * __atomic builtins (release on publish, acquire on read); the slots are plain data handed
 * over by them. */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS */
#include "sil/sil_field_ahead.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

typedef struct {
    double t, b_N[3], r_N[3];
} Knot;

/* Each index on its own cache line: the two sides write one each, every knot. */
typedef struct {
    long v;
    char pad[64 - sizeof(long)];
} Line;

typedef struct {
    Line produced; /* knots [0, produced) were written (those still in the ring) */
    Line wanted;   /* the highest knot index the plant asked for */
    Line stop;
    Knot ring[SIL_FIELD_AHEAD_RING];
} Shared;

static struct {
    Shared       *sh;       /* shared with the helper */
    Plant        *plant;
    double        h;
    pid_t         helper;
    int           running;
    unsigned long ahead, own;
} g;

static void helper_loop(pid_t parent)
{
    Shared *sh = g.sh;
    long j = 0;
    while (!__atomic_load_n(&sh->stop.v, __ATOMIC_ACQUIRE)) {
        long w = __atomic_load_n(&sh->wanted.v, __ATOMIC_ACQUIRE);
        if (j <= w) j = w + 1; /* fell behind: the plant computed those itself */
        if (j - w >= SIL_FIELD_AHEAD_RING - 2) {
            if (getppid() != parent) return; /* orphaned (no prctl): nobody reads the ring */
            struct timespec ts = {0, 1000000}; /* full: 1 ms is a fifth of the ring at 20,000x */
            nanosleep(&ts, NULL);
            continue;
        }
        Knot *k = &sh->ring[j % SIL_FIELD_AHEAD_RING];
        k->t = (double)j * g.h; /* the plant's own knot times: k * field_knot_s */
        plant_field_at(g.plant, k->t, k->b_N, k->r_N);
        __atomic_store_n(&sh->produced.v, j + 1, __ATOMIC_RELEASE);
        j++;
    }
}

/* PlantFieldSource: the plant's knot requests are in increasing order, so once it asked for
 * index j it never needs a slot the worker may reuse (those are below j - RING + 2). */
static int lookup(void *ctx, double t, double b_N[3], double r_N[3])
{
    (void)ctx;
    double x = t / g.h;
    long j = x >= 0.0 && x < 9e15 ? (long)floor(x + 0.5) : -1;
    if (j < 0 || (double)j * g.h != t) {
        g.own++;
        return 0;
    }
    Shared *sh = g.sh;
    if (j > __atomic_load_n(&sh->wanted.v, __ATOMIC_RELAXED))
        __atomic_store_n(&sh->wanted.v, j, __ATOMIC_RELEASE);
    long prod = __atomic_load_n(&sh->produced.v, __ATOMIC_ACQUIRE);
    const Knot *k = &sh->ring[j % SIL_FIELD_AHEAD_RING];
    if (j >= prod || j < prod - (SIL_FIELD_AHEAD_RING - 2) || k->t != t) {
        g.own++;
        return 0;
    }
    memcpy(b_N, k->b_N, sizeof k->b_N);
    memcpy(r_N, k->r_N, sizeof k->r_N);
    g.ahead++;
    return 1;
}

int sil_field_ahead_start(Plant *p, double h, char *err, size_t errlen)
{
    if (g.running) {
        snprintf(err, errlen, "field ahead: already running");
        return -1;
    }
    if (!(h > 0.0) || !isfinite(h)) {
        snprintf(err, errlen, "field ahead: knot spacing %g s is not > 0", h);
        return -1;
    }
    memset(&g, 0, sizeof g);
    g.plant = p;
    g.h = h;
    void *m = mmap(NULL, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS,
                   -1, 0);
    if (m == MAP_FAILED) {
        snprintf(err, errlen, "field ahead: cannot map %zu bytes of shared memory",
                 sizeof(Shared));
        return -1;
    }
    g.sh = m;
    g.sh->wanted.v = -1;
    for (int i = 0; i < SIL_FIELD_AHEAD_RING; i++) g.sh->ring[i].t = -1.0;
    fflush(NULL); /* the helper never writes, but must not inherit half-full buffers */
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid < 0) {
        munmap(m, sizeof(Shared));
        g.sh = NULL;
        snprintf(err, errlen, "field ahead: cannot start the helper process");
        return -1;
    }
    if (pid == 0) { /* helper: only the plant's orbit and field models are used here */
        signal(SIGINT, SIG_IGN); /* the parent handles ^C and stops us */
        signal(SIGTERM, SIG_DFL);
#ifdef __linux__
        prctl(PR_SET_PDEATHSIG, SIGKILL); /* the parent died: so do we */
#endif
        if (getppid() == parent) helper_loop(parent);
        _exit(0);
    }
    g.helper = pid;
    g.running = 1;
    plant_set_field_source(p, lookup, NULL);
    return 0;
}

void sil_field_ahead_stop(void)
{
    if (!g.running) return;
    plant_set_field_source(g.plant, NULL, NULL);
    __atomic_store_n(&g.sh->stop.v, 1, __ATOMIC_RELEASE);
    int st;
    while (waitpid(g.helper, &st, 0) < 0 && errno == EINTR) {
    }
    munmap(g.sh, sizeof(Shared));
    g.sh = NULL;
    g.running = 0;
}

void sil_field_ahead_stats(unsigned long *ahead, unsigned long *own)
{
    *ahead = g.ahead;
    *own = g.own;
}
