/** @file sil_proto.h  @brief SIL lockstep protocol: channel names and exit codes shared by the
 *  plant process, the single-process runner and the tools.
 *
 *  Per firmware cycle k (plant owns time):
 *    plant  -> ADCS_SENSORS  adcs_sensor_sample_t {seq = k, t_us}
 *    plant  -> CAN_TCU       TCU telemetry frames (with --can), before the sample
 *    fw     -> CAN_TCU       0..n adcs_can_frame_t coil/wheel commands (with --can)
 *    fw     -> ADCS_EVENT / ADCS_TLM  (optional, before the answer)
 *    fw     -> ADCS_CYCLE    adcs_cycle_output_t {seq = k, n_can_frames = n}   ("cycle done")
 *  The plant integrates on only after it holds the answer for k (and n frames for k).
 *  No answer within retry_ms: the plant re-publishes the same bytes; the firmware answers a
 *  repeated seq from its cache without running the cycle again.  No answer within timeout_s
 *  (wall clock): the run fails with SIL_EXIT_TIMEOUT.  After the last cycle the plant sends a
 *  sample with FLAG_END and the firmware exits.
 *  The same names are in firmware/bsp/host/host_link.h (the firmware does not include sim/);
 *  the single-process runner checks at start that both agree.
 */
#ifndef SIL_PROTO_H
#define SIL_PROTO_H

#define SIL_CH_SENSORS "ADCS_SENSORS"
#define SIL_CH_CYCLE   "ADCS_CYCLE"
#define SIL_CH_TRUTH   "ADCS_TRUTH"
#define SIL_CH_EVENT   "ADCS_EVENT"
#define SIL_CH_TLM     "ADCS_TLM"
#define SIL_CH_CAN     "CAN_TCU"       /**< adcs_can_frame_t both ways (sender field) */
/** Channels the plant records (besides its own) into the sim-time log. */
#define SIL_CH_RECORD_RE "ADCS_(EVENT|TLM)|CAN_TCU"

/* Process exit codes (the runner maps them to messages). */
#define SIL_EXIT_OK       0
#define SIL_EXIT_FAIL     1  /**< internal error */
#define SIL_EXIT_USAGE    2  /**< bad option, bad scenario file or key */
#define SIL_EXIT_TIMEOUT  3  /**< the other side stopped answering */
#define SIL_EXIT_IO       4  /**< output file could not be written */
#define SIL_EXIT_SIGNAL   5  /**< stopped by SIGINT/SIGTERM */
#define SIL_EXIT_PROTOCOL 6  /**< message from the future / undecodable / another run's */

#endif
