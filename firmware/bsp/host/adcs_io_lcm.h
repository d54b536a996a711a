/** @file adcs_io_lcm.h  @brief The cycle's I/O records <-> their LCM messages
 *  (sim/lcmtypes/adcs_sensor_sample_t.lcm, adcs_cycle_output_t.lcm), derived from the tables
 *  in hal/adcs_io.h: one memcpy per field, by name.  A field of the table that the LCM type
 *  lacks, or has with another size, is a compile error; fields only the transport has
 *  (flags, coil temperatures, n_can_frames, ...) are the caller's.  Same-size integers keep
 *  their bit pattern (uint32_t <-> int32_t), as the explicit casts this replaces did. */
#ifndef ADCS_IO_LCM_H
#define ADCS_IO_LCM_H

#include <string.h>

#include "adcs_cycle_output_t.h"
#include "adcs_sensor_sample_t.h"
#include "hal/adcs_io.h"

#define ADCS_IO_LCM_COPY(dst, src) \
    ((void)sizeof(char[(sizeof(dst) == sizeof(src)) ? 1 : -1]), memcpy(&(dst), &(src), sizeof(dst)))

static inline void adcs_io_input_from_lcm(AdcsSensorInput *in, const adcs_sensor_sample_t *s)
{
#define ADCS_IO_FROM(name, kind, units, doc) ADCS_IO_LCM_COPY(in->name, s->name);
    ADCS_SENSOR_INPUT_FIELDS(ADCS_IO_FROM)
#undef ADCS_IO_FROM
}

static inline void adcs_io_input_to_lcm(const AdcsSensorInput *in, adcs_sensor_sample_t *s)
{
#define ADCS_IO_TO(name, kind, units, doc) ADCS_IO_LCM_COPY(s->name, in->name);
    ADCS_SENSOR_INPUT_FIELDS(ADCS_IO_TO)
#undef ADCS_IO_TO
}

static inline void adcs_io_output_to_lcm(const AdcsCycleOutput *out, adcs_cycle_output_t *m)
{
#define ADCS_IO_TO(name, kind, units, doc) ADCS_IO_LCM_COPY(m->name, out->name);
    ADCS_CYCLE_OUTPUT_FIELDS(ADCS_IO_TO)
#undef ADCS_IO_TO
}

static inline void adcs_io_output_from_lcm(AdcsCycleOutput *out, const adcs_cycle_output_t *m)
{
#define ADCS_IO_FROM(name, kind, units, doc) ADCS_IO_LCM_COPY(out->name, m->name);
    ADCS_CYCLE_OUTPUT_FIELDS(ADCS_IO_FROM)
#undef ADCS_IO_FROM
}

#endif
