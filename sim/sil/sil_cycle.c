/* The arithmetic of one lockstep cycle; see sil_cycle.h. */
#include "sil/sil_cycle.h"

#include <math.h>

int sil_cycle_plan(double fw_period_s, double plant_dt_s, double duration_s, SilCyclePlan *plan)
{
    const double n_sub_d = fw_period_s / plant_dt_s;
    const long n_sub = lround(n_sub_d);
    const long n_cycles = lround(duration_s / fw_period_s);
    const int64_t period_us = llround(fw_period_s * 1e6);
    if (n_sub < 1 || fabs(n_sub_d - (double)n_sub) > 1e-9 || n_cycles < 1 || period_us < 1) {
        return -1;
    }
    plan->n_sub = n_sub;
    plan->n_cycles = n_cycles;
    plan->period_us = period_us;
    return 0;
}

int sil_coil_step_on(long i, double dt_s, double on_s)
{
    return (double)i * dt_s < on_s - 1e-9;
}

void sil_coil_mean_start(SilCoilMean *cm, const double i0_A[3])
{
    for (int j = 0; j < 3; j++) {
        cm->i_prev_A[j] = i0_A[j];
        cm->sum_A[j] = 0.0;
    }
    cm->n = 0;
}

void sil_coil_mean_add(SilCoilMean *cm, const double i_A[3])
{
    for (int j = 0; j < 3; j++) {
        cm->sum_A[j] += 0.5 * (cm->i_prev_A[j] + i_A[j]);
        cm->i_prev_A[j] = i_A[j];
    }
    cm->n++;
}

double sil_coil_mean_A(const SilCoilMean *cm, int j)
{
    return cm->n > 0 ? cm->sum_A[j] / (double)cm->n : 0.0;
}

void sil_row_add(SilRowMeans *r, const float m[3], const float pwm[3], const float u[3],
                 const double i_A[3])
{
    for (int j = 0; j < 3; j++) {
        r->m[j] += (double)m[j];
        r->pwm[j] += (double)pwm[j];
        r->u[j] += (double)u[j];
        r->i[j] += i_A[j];
    }
    r->n++;
}

void sil_row_take(SilRowMeans *r, float m[3], float pwm[3], float u[3], double i_A[3])
{
    for (int j = 0; j < 3; j++) {
        m[j] = (float)(r->m[j] / r->n);
        pwm[j] = (float)(r->pwm[j] / r->n);
        u[j] = (float)(r->u[j] / r->n);
        i_A[j] = r->i[j] / r->n;
        r->m[j] = r->pwm[j] = r->u[j] = r->i[j] = 0.0;
    }
    r->n = 0;
}
