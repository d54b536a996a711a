/** @file adcs_status.h  @brief Status codes returned by every firmware function that can fail.
 *  Flight code never aborts: it returns a status, latches a fault bit, commands a safe output. */
#ifndef ADCS_STATUS_H
#define ADCS_STATUS_H

typedef enum {
    ADCS_OK          = 0,
    ADCS_E_NONFINITE = -1, /**< NaN or Inf in an input */
    ADCS_E_ZERO      = -2, /**< zero (or too small) norm / divisor */
    ADCS_E_RANGE     = -3, /**< value outside its physical range */
    ADCS_E_PARAM     = -4, /**< invalid parameter */
    ADCS_E_STALE     = -5, /**< time stamp did not advance / too old */
    ADCS_E_INVALID   = -6, /**< validity flag not set by the source */
    ADCS_E_STATE     = -7, /**< called in a state that does not allow it */
    ADCS_E_SINGULAR  = -8, /**< singular matrix or gimbal lock */
    ADCS_E_FRAME     = -9  /**< malformed frame / message */
} AdcsStatus;

#endif
