/* TCU model <-> plant glue (see tcu_plant.h). */
#include "tcu/tcu_plant.h"

void tcu_plant_meas(const PlantSensors *s, TcuModelMeas *m)
{
    for (int k = 0; k < 3; k++) {
        m->coil_current_A[k] = s->coil_current[k];
        m->coil_temp_C[k] = s->coil_temp_C[k];
        m->wheel_speed_rad_s[k] = s->wheel_speed[k];
    }
    m->supply_V = s->supply_V;
}

void tcu_plant_apply(const TcuModel *tcu, Plant *p)
{
    double t = plant_time(p), duty[3], volt[3];
    bool off[3];
    tcu_model_coil_duty(tcu, t, duty);
    tcu_model_wheel_voltage(tcu, t, volt);
    tcu_model_wheel_drive_off(tcu, t, off);
    plant_set_coil_duty(p, duty);
    plant_set_wheel_voltage(p, volt);
    plant_set_wheel_drive_off(p, off);
}
