/** @file can_frame.h  @brief One classic CAN frame as every layer sees it (codec, link manager,
 *  host backends, TCU model).  Plain struct, no pointers, so it can be logged and replayed. */
#ifndef CAN_FRAME_H
#define CAN_FRAME_H

#include <stdint.h>

#define CAN_FLAG_EXT 0x01u /**< 29-bit identifier (this protocol uses 11-bit only) */
#define CAN_FLAG_RTR 0x02u /**< remote transmission request */
#define CAN_FLAG_ERR 0x04u /**< error frame reported by the controller */
#define CAN_MAX_DLC  8u
#define CAN_SFF_MASK 0x7FFu

typedef struct {
    uint32_t id;      /**< identifier (11 or 29 bits, see flags) */
    uint8_t  dlc;     /**< data length code as received; classic CAN 0..8 */
    uint8_t  flags;   /**< CAN_FLAG_* */
    uint8_t  data[CAN_MAX_DLC];
} CanFrame;

#endif
