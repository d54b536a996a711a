/** @file fw_backend_pil.h  @brief The firmware backend that runs each cycle on the flight
 *  image (fw_backend_pil.c): its link, for the CAN bridge (host_can_pil.c) beside it. */
#ifndef FW_BACKEND_PIL_H
#define FW_BACKEND_PIL_H

#include "pil_host/pil_serial.h"

/** The link to the board, NULL before fwb_open. */
PilSerial *fwb_pil_serial(void);

#endif
