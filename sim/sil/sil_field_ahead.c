/* Orbit and field knots computed ahead by a helper process; see sil_field_ahead.h and, for
 * why a process and how the two sides share words, sil_helper.h.  The ring's two indices are
 * the only words both sides write; the slots are plain data handed over by them. */
#include "sil/sil_field_ahead.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "sil/sil_helper.h"

typedef struct {
    double t, b_N[3], r_N[3];
} Knot;

typedef struct {
    SilSharedWord produced; /* knots [0, produced) were written (those still in the ring) */
    SilSharedWord wanted;   /* the highest knot index the plant asked for */
    SilSharedWord stop;
    Knot          ring[SIL_FIELD_AHEAD_RING];
} Shared;

static struct {
    Shared       *sh;       /* shared with the helper; NULL: not running */
    Plant        *plant;
    double        h;
    pid_t         helper;
    unsigned long ahead, own;
} g;

static int helper_main(void *shared, pid_t parent)
{
    Shared *sh = shared;
    int64_t j = 0;
    while (!sil_word_get(&sh->stop)) {
        int64_t w = sil_word_get(&sh->wanted);
        if (j <= w) j = w + 1; /* fell behind: the plant computed those itself */
        if (j - w >= SIL_FIELD_AHEAD_RING - 2) {
            if (getppid() != parent) break; /* orphaned (no prctl): nobody reads the ring */
            sil_pause_us(1000); /* full: 1 ms is a fifth of the ring at 20,000x */
            continue;
        }
        Knot *k = &sh->ring[j % SIL_FIELD_AHEAD_RING];
        k->t = (double)j * g.h; /* the plant's own knot times: k * field_knot_s */
        plant_field_at(g.plant, k->t, k->b_N, k->r_N);
        sil_word_set(&sh->produced, j + 1);
        j++;
    }
    return 0;
}

/* PlantFieldSource: the plant's knot requests are in increasing order, so once it asked for
 * index j it never needs a slot the worker may reuse (those are below j - RING + 2). */
static int lookup(void *ctx, double t, double b_N[3], double r_N[3])
{
    (void)ctx;
    double x = t / g.h;
    int64_t j = x >= 0.0 && x < 9e15 ? (int64_t)floor(x + 0.5) : -1;
    if (j < 0 || (double)j * g.h != t) {
        g.own++;
        return 0;
    }
    Shared *sh = g.sh;
    if (j > sh->wanted.v) sil_word_set(&sh->wanted, j); /* only this side writes it */
    int64_t prod = sil_word_get(&sh->produced);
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
    if (g.sh) {
        snprintf(err, errlen, "field ahead: already running");
        return -1;
    }
    if (!(h > 0.0) || !isfinite(h)) {
        snprintf(err, errlen, "field ahead: knot spacing %g s is not > 0", h);
        return -1;
    }
    memset(&g, 0, sizeof g);
    g.plant = p; /* the helper reads its fork-time copy: the orbit and field models only */
    g.h = h;
    Shared *sh = sil_helper_map(sizeof(Shared), "field ahead", err, errlen);
    if (!sh) return -1;
    sh->wanted.v = -1;
    for (int i = 0; i < SIL_FIELD_AHEAD_RING; i++) sh->ring[i].t = -1.0; /* no knot */
    if (sil_helper_fork(sh, sizeof(Shared), SIL_HELPER_DIES_WITH_PARENT, helper_main,
                        &g.helper, "field ahead", err, errlen) != 0)
        return -1;
    g.sh = sh;
    plant_set_field_source(p, lookup, NULL);
    return 0;
}

void sil_field_ahead_stop(void)
{
    if (!g.sh) return;
    plant_set_field_source(g.plant, NULL, NULL);
    sil_word_set(&g.sh->stop, 1);
    (void)sil_helper_wait(g.helper);
    sil_helper_unmap(g.sh, sizeof(Shared));
    g.sh = NULL;
}

void sil_field_ahead_stats(unsigned long *ahead, unsigned long *own)
{
    *ahead = g.ahead;
    *own = g.own;
}
