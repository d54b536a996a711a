/* Sim-time LCM log and CSV writers; see sil_record.h. */
#include "sil/sil_record.h"

#include "sil/sil_fmt.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SIL_REC_BUF (1u << 20)
#define SIL_DEG_PER_RAD 57.295779513082320876798

static int open_buffered(FILE **f, char **buf, const char *path)
{
    *f = fopen(path, "wb");
    if (!*f) return -1;
    *buf = malloc(SIL_REC_BUF); /* once per run */
    if (*buf) setvbuf(*f, *buf, _IOFBF, SIL_REC_BUF);
    return 0;
}

static int close_buffered(FILE **f, char **buf, int failed)
{
    int rc = failed ? -1 : 0;
    if (*f) {
        if (fflush(*f) != 0) rc = -1;
        if (fclose(*f) != 0) rc = -1;
    }
    *f = NULL;
    free(*buf);
    *buf = NULL;
    return rc;
}

static void be32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static void be64(uint8_t *p, uint64_t v)
{
    be32(p, (uint32_t)(v >> 32));
    be32(p + 4, (uint32_t)v);
}

int sil_log_open(SilLog *lg, const char *path)
{
    memset(lg, 0, sizeof *lg);
    return open_buffered(&lg->f, &lg->buf, path);
}

/* LCM log event: magic, event number, timestamp [us], channel length, data length (all
 * big-endian), channel (no NUL), data. */
void sil_log_write(SilLog *lg, int64_t t_us, const char *channel, const void *data, int len)
{
    uint8_t hdr[28];
    size_t clen = strlen(channel);
    if (!lg->f || len < 0) return;
    be32(hdr, 0xEDA1DA01u);
    be64(hdr + 4, (uint64_t)lg->eventnum++);
    be64(hdr + 12, (uint64_t)t_us);
    be32(hdr + 20, (uint32_t)clen);
    be32(hdr + 24, (uint32_t)len);
    if (fwrite(hdr, 1, sizeof hdr, lg->f) != sizeof hdr ||
        fwrite(channel, 1, clen, lg->f) != clen ||
        fwrite(data, 1, (size_t)len, lg->f) != (size_t)len)
        lg->failed = 1;
}

int sil_log_close(SilLog *lg) { return close_buffered(&lg->f, &lg->buf, lg->failed); }

static const char k_header[] =
    "t_s,seq,u_rad,alpha_rad,beta_rad,gamma_rad,"
    "omega_BO_x_rad_s,omega_BO_y_rad_s,omega_BO_z_rad_s,"
    "omega_BN_x_rad_s,omega_BN_y_rad_s,omega_BN_z_rad_s,"
    "q_BO_w,q_BO_x,q_BO_y,q_BO_z,att_err_deg,rate_BO_deg_s,"
    "h_wheel_x_Nms,h_wheel_y_Nms,h_wheel_z_Nms,"
    "wheel_speed_x_rad_s,wheel_speed_y_rad_s,wheel_speed_z_rad_s,"
    "wheel_voltage_x_V,wheel_voltage_y_V,wheel_voltage_z_V,"
    "b_x_T,b_y_T,b_z_T,dipole_x_Am2,dipole_y_Am2,dipole_z_Am2,"
    "coil_current_x_A,coil_current_y_A,coil_current_z_A,"
    "torque_mag_x_Nm,torque_mag_y_Nm,torque_mag_z_Nm,"
    "h_total_x_Nms,h_total_y_Nms,h_total_z_Nms,energy_J,eclipse,"
    "fw_mode,fw_valid,fw_att_valid,fw_faults,"
    "fw_dipole_x_Am2,fw_dipole_y_Am2,fw_dipole_z_Am2,fw_pwm_x,fw_pwm_y,fw_pwm_z,"
    "fw_wheel_voltage_x_V,fw_wheel_voltage_y_V,fw_wheel_voltage_z_V,"
    "fw_q_BO_w,fw_q_BO_x,fw_q_BO_y,fw_q_BO_z,"
    "fw_omega_BO_x_rad_s,fw_omega_BO_y_rad_s,fw_omega_BO_z_rad_s,"
    "coil_current_on_x_A,coil_current_on_y_A,coil_current_on_z_A\n";

const char *sil_csv_header(void) { return k_header; }

int sil_csv_open(SilCsv *c, const char *path)
{
    memset(c, 0, sizeof *c);
    if (open_buffered(&c->f, &c->buf, path) != 0) return -1;
    if (fputs(k_header, c->f) < 0) c->failed = 1;
    return 0;
}

/* One row is built in a line buffer with sil_fmt (printf's exact decimal expansion was a
 * tenth of a single-process run) and written with one fwrite. */
typedef struct {
    char b[4096];
    int  n;
} Line;

static void put_g(Line *l, double v, int sig)
{
    l->b[l->n++] = ',';
    l->n += sil_fmt_g(l->b + l->n, v, sig);
}
static void put_i(Line *l, long v)
{
    l->b[l->n++] = ',';
    l->n += sil_fmt_int(l->b + l->n, v);
}
static void put3(Line *l, const double *v)
{
    for (int i = 0; i < 3; i++) put_g(l, v[i], 9);
}
static void put3f(Line *l, const float *v)
{
    for (int i = 0; i < 3; i++) put_g(l, (double)v[i], 7);
}

void sil_csv_row(SilCsv *c, const adcs_truth_t *t, const adcs_cycle_output_t *o,
                 const double i_on_A[3])
{
    static Line l;
    if (!c->f) return;
    double qw = fabs(t->q_BO[0]) > 1.0 ? 1.0 : fabs(t->q_BO[0]);
    double att_err_deg = 2.0 * acos(qw) * SIL_DEG_PER_RAD;
    double rate = sqrt(t->omega_BO_B[0] * t->omega_BO_B[0] + t->omega_BO_B[1] * t->omega_BO_B[1] +
                       t->omega_BO_B[2] * t->omega_BO_B[2]) * SIL_DEG_PER_RAD;
    l.n = sil_fmt_us_as_s(l.b, t->t_us);
    put_i(&l, (long)t->seq);
    put_g(&l, t->u_rad, 9);
    put3(&l, t->euler_yzx);
    put3(&l, t->omega_BO_B);
    put3(&l, t->omega_BN_B);
    for (int i = 0; i < 4; i++) put_g(&l, t->q_BO[i], 9);
    put_g(&l, att_err_deg, 9);
    put_g(&l, rate, 9);
    put3(&l, t->h_wheel_B);
    put3(&l, t->wheel_speed);
    put3(&l, t->wheel_voltage);
    put3(&l, t->b_B);
    put3(&l, t->dipole_B);
    put3(&l, t->coil_current);
    put3(&l, t->torque_mag_B);
    put3(&l, t->h_total_N);
    put_g(&l, t->energy_J, 12);
    put_i(&l, (long)t->eclipse);
    put_i(&l, (long)o->mode);
    put_i(&l, (long)o->valid);
    put_i(&l, (long)o->att_valid);
    put_i(&l, (long)o->faults);
    put3f(&l, o->dipole_B);
    put3f(&l, o->pwm_duty);
    put3f(&l, o->wheel_voltage);
    for (int i = 0; i < 4; i++) put_g(&l, (double)o->q_BO_est[i], 7);
    put3f(&l, o->omega_BO_est);
    put3(&l, i_on_A);
    l.b[l.n++] = '\n';
    if (fwrite(l.b, 1, (size_t)l.n, c->f) != (size_t)l.n) c->failed = 1;
}

int sil_csv_close(SilCsv *c) { return close_buffered(&c->f, &c->buf, c->failed); }
