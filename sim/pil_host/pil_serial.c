/* Host end of the closed-loop PIL link; see pil_serial.h. */
#define _DEFAULT_SOURCE
#include "pil_host/pil_serial.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bsp/host/can_backend.h"

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int fail(PilSerial *s, const char *fmt, const char *arg)
{
    snprintf(s->err, sizeof s->err, fmt, arg ? arg : "", errno ? strerror(errno) : "");
    return -1;
}

static int listen_unix(PilSerial *s, const char *name, char *path, size_t pathlen)
{
    struct sockaddr_un a;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    snprintf(path, pathlen, "%s/%s", s->dir, name);
    if (strlen(path) >= sizeof a.sun_path) {
        errno = ENAMETOOLONG;
        return -1;
    }
    memcpy(a.sun_path, path, strlen(path) + 1u);
    int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return -1;
    if (bind(fd, (struct sockaddr *)&a, sizeof a) != 0 || listen(fd, 1) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

/* Accepts QEMU's connection on a listening socket, bounded. */
static int accept_bounded(int lfd, double timeout_s)
{
    struct pollfd p = {lfd, POLLIN, 0};
    int r = poll(&p, 1, (int)(timeout_s * 1000.0));
    if (r <= 0) {
        errno = r == 0 ? ETIMEDOUT : errno;
        return -1;
    }
    int fd = accept(lfd, NULL, NULL);
    if (fd >= 0) (void)fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
    return fd;
}

static void kill_emulator(PilSerial *s)
{
    if (s->pid > 0) {
        kill(s->pid, SIGKILL);
        (void)waitpid(s->pid, NULL, 0);
        s->pid = 0;
    }
    if (s->fd_link >= 0) close(s->fd_link);
    if (s->fd_can >= 0) close(s->fd_can);
    s->fd_link = s->fd_can = -1;
}

static int write_all(PilSerial *s, int fd, const uint8_t *b, size_t n)
{
    double t_end = wall_s() + s->p.timeout_s;
    while (n > 0) {
        ssize_t w = write(fd, b, n);
        if (w > 0) {
            b += w;
            n -= (size_t)w;
            continue;
        }
        if (w < 0 && errno != EAGAIN && errno != EINTR) return -1;
        if (wall_s() > t_end) {
            errno = ETIMEDOUT;
            return -1;
        }
        struct pollfd p = {fd, POLLOUT, 0};
        (void)poll(&p, 1, 10);
    }
    return 0;
}

/* One SLCAN byte from the board: complete lines become queued frames. */
static void can_byte(PilSerial *s, char c)
{
    if (c == '\r' || c == '\n') {
        CanFrame f;
        int r = slcan_parse(s->line, s->line_len, &f);
        s->line_len = 0;
        if (r == 1) {
            if (s->rxq_len < PIL_SERIAL_CAN_QUEUE) {
                s->rxq[(s->rxq_head + s->rxq_len) % PIL_SERIAL_CAN_QUEUE] = f;
                s->rxq_len++;
                s->cnt.can_rx++;
            } else {
                s->cnt.can_overflow++;
            }
        } else if (r < 0) {
            s->cnt.slcan_errors++;
        }
        return;
    }
    if (s->line_len < sizeof s->line) {
        s->line[s->line_len++] = c;
    } else {
        s->cnt.slcan_errors++; /* over-long line: dropped whole at its end */
        s->line_len = 0;
    }
}

typedef struct {
    uint32_t seq;
    int      want_answer; /**< 1 while waiting for the exchange's ANSWER and STATS */
    int      got_answer, got_stats, got_boot;
    uint16_t can_announced;
    size_t   can_at_start;
    AdcsCycleOutput *out;
    uint32_t *insns;
} Wait;

static void on_frame(PilSerial *s, const PilFrame *f, Wait *w)
{
    if (f->type == PIL_FRAME_BOOT) {
        pil_link_unpack_boot(f->payload, &s->boot);
        s->have_boot = 1;
        s->cnt.boots++;
        w->got_boot = 1;
        return;
    }
    if (!w->want_answer || f->seq != w->seq) {
        s->cnt.stale_answers++;
        return;
    }
    if (f->type == PIL_FRAME_ANSWER) {
        pil_link_unpack_answer(f->payload, w->out, w->insns, &w->can_announced);
        w->got_answer = 1;
    } else if (f->type == PIL_FRAME_STATS) {
        pil_link_unpack_stats(f->payload, &s->stats);
        w->got_stats = 1;
    }
}

/* Reads what is there on both streams, waiting at most until t_end.  Returns 1 when done(w)
 * holds, 0 on timeout, -1 when the emulator closed a stream. */
static int pump(PilSerial *s, Wait *w, double t_end, int (*done)(const PilSerial *, const Wait *))
{
    uint8_t buf[512];
    while (!done(s, w)) {
        double left = t_end - wall_s();
        if (left <= 0.0) return 0;
        struct pollfd p[2] = {{s->fd_link, POLLIN, 0}, {s->fd_can, POLLIN, 0}};
        int r = poll(p, 2, (int)(left * 1000.0) + 1);
        if (r < 0 && errno != EINTR) return -1;
        for (int k = 0; k < 2; k++) {
            if ((p[k].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
            ssize_t n = read(p[k].fd, buf, sizeof buf);
            if (n == 0) return -1;
            if (n < 0) {
                if (errno == EAGAIN || errno == EINTR) continue;
                return -1;
            }
            if (k == 0) s->cnt.link_rx_bytes += (uint64_t)n;
            else s->cnt.can_rx_bytes += (uint64_t)n;
            for (ssize_t i = 0; i < n; i++) {
                if (k == 0) {
                    PilFrame f;
                    if (pil_frame_feed(&s->dec, buf[i], &f)) on_frame(s, &f, w);
                } else {
                    can_byte(s, (char)buf[i]);
                }
            }
        }
    }
    return 1;
}

static int boot_done(const PilSerial *s, const Wait *w)
{
    (void)s;
    return w->got_boot;
}

static int launch(PilSerial *s)
{
    char p1[300], p2[300];
    s->lfd_link = listen_unix(s, "usart1.sock", p1, sizeof p1);
    s->lfd_can = listen_unix(s, "usart2.sock", p2, sizeof p2);
    if (s->lfd_link < 0 || s->lfd_can < 0) return fail(s, "pil: cannot listen in %.200s: %s", s->dir);
    char c1[340], c2[340];
    snprintf(c1, sizeof c1, "socket,id=u1,path=%s", p1);
    snprintf(c2, sizeof c2, "socket,id=u2,path=%s", p2);
    /* -icount shift=0: one instruction is 1 ns of virtual time, the count is exact and the
     * run does not depend on the host's speed; sleep=off: an idle CPU does not wait for the
     * host clock. */
    const char *args[] = {s->p.qemu, "-M", "netduinoplus2", "-display", "none", "-monitor", "none",
                          "-icount", "shift=0,sleep=off", "-kernel", s->p.elf, "-chardev", c1,
                          "-serial", "chardev:u1", "-chardev", c2, "-serial", "chardev:u2"};
    enum { NARG = sizeof args / sizeof args[0] };
    static char pool[4096];
    char *argv[NARG + 1];
    size_t used = 0;
    for (size_t i = 0; i < NARG; i++) { /* execvp wants writable strings */
        size_t n = strlen(args[i]) + 1u;
        if (used + n > sizeof pool) {
            errno = E2BIG;
            return fail(s, "pil: emulator command line too long%s: %s", "");
        }
        memcpy(pool + used, args[i], n);
        argv[i] = pool + used;
        used += n;
    }
    argv[NARG] = NULL;
    pid_t pid = fork();
    if (pid < 0) return fail(s, "pil: cannot fork for %s: %s", s->p.qemu);
    if (pid == 0) {
        sigset_t none; /* a restart in mid-run forks under the run's blocked SIGINT/SIGTERM */
        sigemptyset(&none);
        sigprocmask(SIG_SETMASK, &none, NULL);
        int fd = open(s->p.log_path ? s->p.log_path : "/dev/null", O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
        }
        execvp(argv[0], argv);
        _exit(127);
    }
    s->pid = pid;
    errno = 0;
    s->fd_link = accept_bounded(s->lfd_link, s->p.boot_timeout_s);
    s->fd_can = s->fd_link >= 0 ? accept_bounded(s->lfd_can, s->p.boot_timeout_s) : -1;
    close(s->lfd_link);
    close(s->lfd_can);
    unlink(p1);
    unlink(p2);
    if (s->fd_link < 0 || s->fd_can < 0) {
        int st = 0;
        if (waitpid(pid, &st, WNOHANG) == pid) {
            s->pid = 0;
            snprintf(s->err, sizeof s->err, "pil: %s exited before connecting its serial ports (status %d; "
                     "see %s)", s->p.qemu, WIFEXITED(st) ? WEXITSTATUS(st) : -1,
                     s->p.log_path ? s->p.log_path : "its log");
            return -1;
        }
        kill_emulator(s);
        return fail(s, "pil: %s did not connect its serial ports: %s", s->p.qemu);
    }
    pil_frame_decoder_init(&s->dec, pil_link_len_host_rx);
    s->line_len = 0;
    Wait w;
    memset(&w, 0, sizeof w);
    int r = pump(s, &w, wall_s() + s->p.boot_timeout_s, boot_done);
    if (r != 1) {
        kill_emulator(s);
        snprintf(s->err, sizeof s->err, "pil: no BOOT frame from %s within %.0f s", s->p.elf, s->p.boot_timeout_s);
        return -1;
    }
    return 0;
}

int pil_serial_start(PilSerial *s, const PilSerialParams *p)
{
    memset(s, 0, sizeof *s);
    s->p = *p;
    s->fd_link = s->fd_can = s->lfd_link = s->lfd_can = -1;
    snprintf(s->dir, sizeof s->dir, "/tmp/adcs-pil-XXXXXX");
    if (mkdtemp(s->dir) == NULL) return fail(s, "pil: cannot create a socket directory%s: %s", "");
    int r = launch(s);
    if (r != 0) rmdir(s->dir);
    return r;
}

int pil_serial_restart(PilSerial *s)
{
    kill_emulator(s);
    s->cnt.resets_requested++;
    s->rxq_len = 0;
    s->tx_since_sample = 0;
    return launch(s);
}

static int send_frame(PilSerial *s, uint8_t type, uint32_t seq, const uint8_t *payload, uint16_t len)
{
    uint8_t buf[PIL_FRAME_MAX];
    size_t n = pil_frame_encode(type, seq, payload, len, buf, sizeof buf);
    if (n == 0 || write_all(s, s->fd_link, buf, n) != 0) return fail(s, "pil: cannot write to the board%s: %s", "");
    s->cnt.link_tx_bytes += n;
    return 0;
}

int pil_serial_param(PilSerial *s, uint16_t index, float value)
{
    uint8_t p[PIL_LINK_PARAM_BYTES];
    pil_link_pack_param(index, value, p);
    return send_frame(s, PIL_FRAME_PARAM, 0u, p, PIL_LINK_PARAM_BYTES);
}

int pil_serial_param_commit(PilSerial *s)
{
    uint8_t p[PIL_LINK_PARAM_BYTES];
    pil_link_pack_param(PIL_LINK_PARAM_COMMIT, 0.0f, p);
    if (send_frame(s, PIL_FRAME_PARAM, 0u, p, PIL_LINK_PARAM_BYTES) != 0) return -1;
    Wait w;
    memset(&w, 0, sizeof w);
    if (pump(s, &w, wall_s() + s->p.boot_timeout_s, boot_done) != 1) {
        snprintf(s->err, sizeof s->err, "pil: the board did not confirm its parameter set (no BOOT frame)");
        return -1;
    }
    return 0;
}

static int exchange_done(const PilSerial *s, const Wait *w)
{
    return w->got_boot || (w->got_answer && w->got_stats && s->rxq_len >= w->can_at_start + w->can_announced);
}

int pil_serial_exchange(PilSerial *s, const AdcsSensorInput *in, AdcsCycleOutput *out, uint32_t *insns)
{
    uint8_t p[PIL_LINK_SAMPLE_BYTES];
    pil_link_pack_sample(in, s->tx_since_sample, p);
    s->tx_since_sample = 0;
    if (send_frame(s, PIL_FRAME_SAMPLE, in->seq, p, PIL_LINK_SAMPLE_BYTES) != 0) return -1;
    Wait w;
    memset(&w, 0, sizeof w);
    w.seq = in->seq;
    w.want_answer = 1;
    w.out = out;
    w.insns = insns;
    w.can_at_start = s->rxq_len;
    int r = pump(s, &w, wall_s() + s->p.timeout_s, exchange_done);
    s->cnt.frames = s->dec.cnt;
    if (r == 1 && w.got_boot && !w.got_answer) {
        s->rxq_len = 0; /* what it sent before the reset belongs to no cycle */
        return 1;       /* the board reset itself: the sample was lost with it */
    }
    if (r == 1) {
        s->cnt.exchanges++;
        return 0;
    }
    if (w.got_answer && w.got_stats) { /* the announced CAN frames did not all come */
        s->cnt.can_short++;
        s->cnt.exchanges++;
        return 0;
    }

    s->cnt.timeouts++;
    snprintf(s->err, sizeof s->err, "pil: the board %s at cycle %u (t = %.1f s)",
             r < 0 ? "closed its serial link" : "stopped answering", (unsigned)in->seq, 1e-6 * (double)in->t_us);
    return -1;
}

int pil_serial_can_send(PilSerial *s, const CanFrame *f)
{
    char line[SLCAN_MAX_LINE];
    int n = slcan_format(f, line, sizeof line);
    if (n <= 0) return -1;
    if (write_all(s, s->fd_can, (const uint8_t *)line, (size_t)n) != 0) return fail(s, "pil: cannot write CAN to the board%s: %s", "");
    s->tx_since_sample++;
    s->cnt.can_tx++;
    s->cnt.can_tx_bytes += (uint64_t)n;
    return 0;
}

int pil_serial_can_recv(PilSerial *s, CanFrame *f)
{
    if (s->rxq_len == 0) return 0;
    *f = s->rxq[s->rxq_head];
    s->rxq_head = (s->rxq_head + 1u) % PIL_SERIAL_CAN_QUEUE;
    s->rxq_len--;
    return 1;
}

void pil_serial_stop(PilSerial *s)
{
    kill_emulator(s);
    if (s->dir[0] != '\0') rmdir(s->dir);
    s->dir[0] = '\0';
}
