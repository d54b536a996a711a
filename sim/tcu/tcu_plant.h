/** @file tcu_plant.h  @brief Glue between the TCU model and the plant (sim/plant/plant.h),
 *  for the SIL plant process: the firmware commands the coils only through CAN frames.
 *
 *  Per firmware cycle (plant time t):
 *    for each frame from CAN_TCU:      tcu_model_rx(&tcu, &frame, t)
 *    plant_sample_sensors(plant, &s);  tcu_plant_meas(&s, &meas);
 *    n = tcu_model_step(&tcu, t, &meas, out, max)   -> publish out[0..n) on CAN_TCU
 *  Per plant step (before plant_step):  tcu_plant_apply(&tcu, plant)
 *  so the duty follows OnTime, the measurement window and the command timeout at plant
 *  resolution. */
#ifndef SIM_TCU_PLANT_H
#define SIM_TCU_PLANT_H

#include "plant/plant.h"
#include "tcu/tcu_model.h"

/** The measurements the unit reports, from a plant sensor sample. */
void tcu_plant_meas(const PlantSensors *s, TcuModelMeas *m);
/** Applies the unit's coil duties and wheel voltages at the plant's current time. */
void tcu_plant_apply(const TcuModel *tcu, Plant *p);

#endif
