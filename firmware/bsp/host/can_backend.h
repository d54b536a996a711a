/** @file can_backend.h  @brief Host CAN backends behind one small, non-blocking interface.
 *
 *  (firmware/hal/ has no CAN HAL yet; when it lands these implement it.)  Three backends:
 *    "slcan:<device>[@<bitrate>]"      Lawicel ASCII over a serial device or pty
 *                                      (USB-CAN adapters; python-can's `slcan` interface)
 *    "socketcan:<ifname>"              Linux SocketCAN (can0, vcan0)
 *    "lcm:<channel>[@<lcm url>]"       frames as adcs_can_frame_t LCM messages (SIL lockstep)
 *  send() and recv() never block.  Every malformed thing a device hands back is counted in
 *  rx_errors and dropped, never passed up. */
#ifndef CAN_BACKEND_H
#define CAN_BACKEND_H

#include <stddef.h>
#include <stdint.h>

#include "proto/can_frame.h"
#include "proto/slcan.h"

#define CAN_BE_OK      0
#define CAN_BE_NONE    0  /**< recv: no frame pending */
#define CAN_BE_FRAME   1  /**< recv: one frame written */
#define CAN_BE_EAGAIN  (-1) /**< send: device busy, frame not sent */
#define CAN_BE_EIO     (-2) /**< device error (closed, unplugged) */
#define CAN_BE_EINVAL  (-3) /**< frame not representable (dlc > 8, id too wide) */

typedef struct CanBackend CanBackend;
struct CanBackend {
    const char *kind;                                      /**< "slcan", "socketcan", "lcm" */
    int  (*send)(CanBackend *self, const CanFrame *f);     /**< CAN_BE_OK or negative */
    int  (*recv)(CanBackend *self, CanFrame *f);           /**< CAN_BE_FRAME, CAN_BE_NONE, <0 */
    int  (*fd)(CanBackend *self);                          /**< pollable fd, -1 if none */
    void (*set_time)(CanBackend *self, uint64_t t_us);     /**< stamp for sent frames (LCM) */
    void (*close)(CanBackend *self);                       /**< frees self */
    uint32_t rx_frames, tx_frames;
    uint32_t rx_errors;   /**< malformed lines / messages from the device, dropped */
    uint32_t tx_errors;
    /* LCM backend only (lockstep runs): frames that carry another run's identifier, or that
     * do not decode as adcs_can_frame_t; dropped, also counted in rx_errors. */
    uint32_t rx_foreign, rx_undecodable;
    int64_t  run_id;      /**< LCM: stamped on sent frames, required on received ones */
};

/** Opens a backend from a spec string (see above); NULL and a message in err on failure. */
CanBackend *can_backend_open(const char *spec, char *err, size_t errlen);

CanBackend *can_slcan_open(const char *device, uint32_t bitrate, char *err, size_t errlen);
CanBackend *can_socketcan_open(const char *ifname, char *err, size_t errlen);
/** sender: adcs_can_frame_t SENDER_* of this node; frames from the same sender are dropped. */
CanBackend *can_lcm_open(const char *channel, const char *url, int sender, char *err,
                         size_t errlen);

/** Same over an LCM instance the caller owns and pumps (lcm_t *, e.g. the single-process
 *  SIL's memq:// instance): recv() then only returns frames already dispatched to it. */
CanBackend *can_lcm_attach(void *lcm, const char *channel, int sender, char *err,
                           size_t errlen);

/* SLCAN line codec (slcan_format, slcan_parse, slcan_bitrate_code, SLCAN_MAX_LINE): the
 * portable proto/slcan.h, shared with the flight board. */

#endif
