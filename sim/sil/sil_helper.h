/** @file sil_helper.h  @brief A helper process on the second core that shares one anonymous
 *  memory mapping with the single-process runner (sil_field_ahead.c, sil_record.c).
 *
 *  Processes rather than threads: a second thread switches glibc's malloc and stdio (and LCM's
 *  memq, three allocations per message) to their locked paths for good, which cost the run
 *  loop back most of what a helper saves.  The two sides talk through words in the mapping,
 *  each on its own cache line and written by one side only, with GCC's __atomic builtins
 *  (release on publish, acquire on read).
 */
#ifndef SIL_HELPER_H
#define SIL_HELPER_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

/** One shared word on its own cache line. */
typedef struct {
    int64_t v;
    char    pad[64 - sizeof(int64_t)];
} SilSharedWord;

static inline int64_t sil_word_get(const SilSharedWord *w)
{
    return __atomic_load_n(&w->v, __ATOMIC_ACQUIRE);
}
static inline void sil_word_set(SilSharedWord *w, int64_t v)
{
    __atomic_store_n(&w->v, v, __ATOMIC_RELEASE);
}

typedef enum {
    SIL_HELPER_DIES_WITH_PARENT = 1, /**< SIGKILL when the runner dies (nothing to save) */
    SIL_HELPER_OUTLIVES_PARENT = 0   /**< keeps running (it finishes what it was handed) */
} SilHelperDeath;

/** `bytes` of zeroed memory to share with a helper (set it up, then sil_helper_fork).
 *  NULL with "<who>: ..." in err. */
void *sil_helper_map(size_t bytes, const char *who, char *err, size_t errlen);
/** Forks the helper.  In it, with SIGINT ignored (the runner handles ^C and then stops its
 *  helpers), helper_main(shared, parent pid) runs and its return value is the exit status;
 *  it never returns there.  In the runner: 0 and the helper's pid in *pid, or -1 with
 *  "<who>: ..." in err and the mapping unmapped. */
int sil_helper_fork(void *shared, size_t bytes, SilHelperDeath death,
                    int (*helper_main)(void *, pid_t), pid_t *pid, const char *who, char *err,
                    size_t errlen);
/** Reaps the helper (retrying on EINTR); 1 if it exited with status 0. */
int  sil_helper_wait(pid_t pid);
/** 1 if the helper has exited (then it is reaped), 0 while it runs. */
int  sil_helper_gone(pid_t pid);
void sil_helper_unmap(void *shared, size_t bytes);
/** Sleeps us microseconds (the waiting side of a full or empty ring). */
void sil_pause_us(long us);

#endif
