/* SocketCAN backend (Linux can0 / vcan0).  Always compiled; where the kernel has no CAN
 * (PF_CAN unsupported) open fails with a clear message and tests skip on it. */
#define _DEFAULT_SOURCE
#include "bsp/host/can_backend.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#if defined(__linux__)
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>

typedef struct {
    CanBackend base;
    int        fd;
} SockCan;

static int sc_send(CanBackend *b, const CanFrame *f)
{
    SockCan *s = (SockCan *)b;
    if (f->dlc > 8u) {
        b->tx_errors++;
        return CAN_BE_EINVAL;
    }
    struct can_frame cf;
    memset(&cf, 0, sizeof(cf));
    if ((f->flags & CAN_FLAG_EXT) != 0u) {
        cf.can_id = (f->id & CAN_EFF_MASK) | CAN_EFF_FLAG;
    } else {
        if (f->id > CAN_SFF_MASK) {
            b->tx_errors++;
            return CAN_BE_EINVAL;
        }
        cf.can_id = f->id;
    }
    if ((f->flags & CAN_FLAG_RTR) != 0u) {
        cf.can_id |= CAN_RTR_FLAG;
    }
    cf.can_dlc = f->dlc;
    memcpy(cf.data, f->data, f->dlc);
    ssize_t w = write(s->fd, &cf, sizeof(cf));
    if (w == (ssize_t)sizeof(cf)) {
        b->tx_frames++;
        return CAN_BE_OK;
    }
    b->tx_errors++;
    return (w < 0 && (errno == EAGAIN || errno == ENOBUFS)) ? CAN_BE_EAGAIN : CAN_BE_EIO;
}

static int sc_recv(CanBackend *b, CanFrame *f)
{
    SockCan *s = (SockCan *)b;
    struct can_frame cf;
    ssize_t r = read(s->fd, &cf, sizeof(cf));
    if (r < 0) {
        return (errno == EAGAIN || errno == EINTR) ? CAN_BE_NONE : CAN_BE_EIO;
    }
    if (r != (ssize_t)sizeof(cf) || cf.can_dlc > 8u) {
        b->rx_errors++;
        return CAN_BE_NONE;
    }
    memset(f, 0, sizeof(*f));
    f->flags = (uint8_t)(((cf.can_id & CAN_EFF_FLAG) ? CAN_FLAG_EXT : 0u) |
                         ((cf.can_id & CAN_RTR_FLAG) ? CAN_FLAG_RTR : 0u) |
                         ((cf.can_id & CAN_ERR_FLAG) ? CAN_FLAG_ERR : 0u));
    f->id = (cf.can_id & CAN_EFF_FLAG) ? (cf.can_id & CAN_EFF_MASK) : (cf.can_id & CAN_SFF_MASK);
    f->dlc = cf.can_dlc;
    memcpy(f->data, cf.data, cf.can_dlc);
    b->rx_frames++;
    return CAN_BE_FRAME;
}

static int sc_fd(CanBackend *b)
{
    return ((SockCan *)b)->fd;
}

static void sc_set_time(CanBackend *b, uint64_t t_us)
{
    (void)b;
    (void)t_us;
}

static void sc_close(CanBackend *b)
{
    SockCan *s = (SockCan *)b;
    close(s->fd);
    free(s);
}

CanBackend *can_socketcan_open(const char *ifname, char *err, size_t errlen)
{
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
    if (fd < 0) {
        snprintf(err, errlen, "socketcan: kernel has no CAN support (socket(PF_CAN): %s)",
                 strerror(errno));
        return NULL;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof(ifr));
    if (strlen(ifname) >= sizeof(ifr.ifr_name)) {
        snprintf(err, errlen, "socketcan: interface name '%s' too long", ifname);
        close(fd);
        return NULL;
    }
    strcpy(ifr.ifr_name, ifname);
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
        snprintf(err, errlen, "socketcan: no interface %s: %s", ifname, strerror(errno));
        close(fd);
        return NULL;
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof(addr));
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof(addr)) < 0) {
        snprintf(err, errlen, "socketcan: bind %s: %s", ifname, strerror(errno));
        close(fd);
        return NULL;
    }
    SockCan *s = calloc(1, sizeof(*s));
    if (s == NULL) {
        close(fd);
        snprintf(err, errlen, "socketcan: out of memory");
        return NULL;
    }
    s->fd = fd;
    s->base.kind = "socketcan";
    s->base.send = sc_send;
    s->base.recv = sc_recv;
    s->base.fd = sc_fd;
    s->base.set_time = sc_set_time;
    s->base.close = sc_close;
    return &s->base;
}
#else
CanBackend *can_socketcan_open(const char *ifname, char *err, size_t errlen)
{
    snprintf(err, errlen, "socketcan: %s: not a Linux host", ifname);
    return NULL;
}
#endif
