/* TLE parsing and SGP4 near-Earth propagation (see sgp4.h).  The equations follow Vallado
 * et al. 2006 (AIAA 2006-6753), sections "initl", "sgp4init" and "sgp4", in the same order
 * so that a reader can check them against the paper; variable names are the paper's. */
#include "plant/sgp4.h"

#include <ctype.h>
#include <math.h>
#include <string.h>

#include "plant/orbit.h"

#define PI_D 3.14159265358979323846
#define TWO_PI (2.0 * PI_D)
#define DEG2RAD (PI_D / 180.0)
#define TLE_COLS 69
#define TLE_MAX 80

const char *sgp4_strerror(Sgp4Status s)
{
    switch (s) {
    case SGP4_OK: return "ok";
    case SGP4_E_LENGTH: return "bad length (a TLE line has 69 columns)";
    case SGP4_E_LINE_NUMBER: return "bad line number (lines start with '1 ' and '2 ')";
    case SGP4_E_CHECKSUM: return "bad checksum (column 69)";
    case SGP4_E_FIELD: return "bad field (not a number of the TLE format)";
    case SGP4_E_SATNUM: return "the two lines are of different satellites";
    case SGP4_E_RANGE: return "element out of range (e in [0,1), n > 0, i in [0,180] deg)";
    case SGP4_E_DEEP_SPACE: return "period >= 225 min: deep-space SDP4 is not implemented";
    case SGP4_E_ECC: return "propagated eccentricity outside [0, 1)";
    case SGP4_E_MEAN_MOTION: return "propagated mean motion not positive";
    case SGP4_E_SEMILATUS: return "semi-latus rectum negative";
    case SGP4_E_DECAYED: return "satellite decayed (below the Earth's surface)";
    }
    return "unknown error";
}

/* ---------------------------------------------------------------- parsing */
/* Length without the trailing blanks/CR/LF; -1 if longer than a TLE line may be. */
static int line_len(const char *s)
{
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ' || s[n - 1] == '\t')) {
        n--;
    }
    return n > TLE_MAX ? -1 : (int)n;
}

static bool checksum_ok(const char *s)
{
    int sum = 0;
    for (int i = 0; i < TLE_COLS - 1; i++) {
        if (isdigit((unsigned char)s[i])) {
            sum += s[i] - '0';
        } else if (s[i] == '-') {
            sum += 1;
        }
    }
    return isdigit((unsigned char)s[TLE_COLS - 1]) && (sum % 10) == s[TLE_COLS - 1] - '0';
}

/* Columns c0..c1 (1-based, inclusive) into buf without the surrounding blanks. */
static void field(const char *s, int c0, int c1, char *buf)
{
    int a = c0 - 1, b = c1 - 1;
    while (a <= b && s[a] == ' ') {
        a++;
    }
    while (b >= a && s[b] == ' ') {
        b--;
    }
    int n = b >= a ? b - a + 1 : 0;
    memcpy(buf, s + a, (size_t)n);
    buf[n] = '\0';
}

/* [+-] digits [. digits] or [+-] . digits: a TLE decimal (no exponent, no blanks inside). */
static bool decimal(const char *s, double *out)
{
    const char *p = s;
    double sign = 1.0;
    if (*p == '+' || *p == '-') {
        sign = *p == '-' ? -1.0 : 1.0;
        p++;
    }
    double v = 0.0, scale = 1.0;
    int digits = 0;
    while (isdigit((unsigned char)*p)) {
        v = v * 10.0 + (*p++ - '0');
        digits++;
    }
    if (*p == '.') {
        p++;
        while (isdigit((unsigned char)*p)) {
            scale *= 0.1;
            v += (*p++ - '0') * scale;
            digits++;
        }
    }
    if (digits == 0 || *p != '\0') {
        return false;
    }
    *out = sign * v;
    return true;
}

static bool integer(const char *s, int *out)
{
    if (*s == '\0' || strlen(s) > 9) {
        return false;
    }
    int v = 0;
    for (const char *p = s; *p; p++) {
        if (!isdigit((unsigned char)*p)) {
            return false;
        }
        v = v * 10 + (*p - '0');
    }
    *out = v;
    return true;
}

/* The assumed-decimal exponent form of nddot and bstar: [+- ]ddddd[+-]d = 0.ddddd x 10^d. */
static bool exp_field(const char *s, int c0, double *out)
{
    const char *p = s + c0 - 1;
    double sign = 1.0;
    if (p[0] == '-') {
        sign = -1.0;
    } else if (p[0] != ' ' && p[0] != '+') {
        return false;
    }
    double m = 0.0, scale = 1.0;
    for (int i = 1; i <= 5; i++) {
        if (!isdigit((unsigned char)p[i])) {
            return false;
        }
        scale *= 0.1;
        m += (p[i] - '0') * scale;
    }
    if ((p[6] != '-' && p[6] != '+') || !isdigit((unsigned char)p[7])) {
        return false;
    }
    int e = p[7] - '0';
    *out = sign * m * pow(10.0, p[6] == '-' ? -e : e);
    return true;
}

static Sgp4Status parse_line1(const char *s, TleFields *t)
{
    char b[16];
    int yy = 0;
    field(s, 3, 7, b);
    if (!integer(b, &t->satnum)) {
        return SGP4_E_FIELD;
    }
    field(s, 19, 20, b);
    if (strlen(b) != 2 || !integer(b, &yy)) {
        return SGP4_E_FIELD;
    }
    field(s, 21, 32, b);
    if (!decimal(b, &t->epoch_day) || b[0] == '-' || b[0] == '+') {
        return SGP4_E_FIELD;
    }
    field(s, 34, 43, b);
    if (!decimal(b, &t->ndot_2)) {
        return SGP4_E_FIELD;
    }
    if (!exp_field(s, 45, &t->nddot_6) || !exp_field(s, 54, &t->bstar)) {
        return SGP4_E_FIELD;
    }
    t->epoch_year = yy < 57 ? 2000 + yy : 1900 + yy; /* the TLE convention */
    if (t->epoch_day < 1.0 || t->epoch_day >= 367.0) {
        return SGP4_E_RANGE;
    }
    t->epoch_jd = jd_from_calendar(t->epoch_year, 1, 1, 0.0) + (t->epoch_day - 1.0);
    return SGP4_OK;
}

static Sgp4Status parse_line2(const char *s, TleFields *t)
{
    char b[16];
    int satnum = 0;
    field(s, 3, 7, b);
    if (!integer(b, &satnum)) {
        return SGP4_E_FIELD;
    }
    if (satnum != t->satnum) {
        return SGP4_E_SATNUM;
    }
    static const int cols[5][2] = {{9, 16}, {18, 25}, {35, 42}, {44, 51}, {53, 63}};
    double *dst[5] = {&t->inc_deg, &t->raan_deg, &t->argp_deg, &t->ma_deg, &t->n_rev_day};
    for (int k = 0; k < 5; k++) {
        field(s, cols[k][0], cols[k][1], b);
        if (!decimal(b, dst[k]) || b[0] == '-' || b[0] == '+') {
            return SGP4_E_FIELD;
        }
    }
    /* eccentricity: seven digits with an assumed leading decimal point */
    double e = 0.0, scale = 1.0;
    for (int c = 27; c <= 33; c++) {
        if (!isdigit((unsigned char)s[c - 1])) {
            return SGP4_E_FIELD;
        }
        scale *= 0.1;
        e += (s[c - 1] - '0') * scale;
    }
    t->ecc = e;
    if (t->inc_deg > 180.0 || t->raan_deg >= 360.0 || t->argp_deg >= 360.0 ||
        t->ma_deg >= 360.0 || !(t->n_rev_day > 0.0)) {
        return SGP4_E_RANGE;
    }
    return SGP4_OK;
}

Sgp4Status tle_parse(const char *line1, const char *line2, TleFields *out, int *bad_line)
{
    const char *ln[2] = {line1, line2};
    int dummy = 0;
    int *bad = bad_line != NULL ? bad_line : &dummy;
    *bad = 0;
    for (int k = 0; k < 2; k++) {
        int n = ln[k] != NULL ? line_len(ln[k]) : -1;
        *bad = k + 1;
        if (n != TLE_COLS) {
            return SGP4_E_LENGTH;
        }
        if (ln[k][0] != (char)('1' + k) || ln[k][1] != ' ') {
            return SGP4_E_LINE_NUMBER;
        }
        if (!checksum_ok(ln[k])) {
            return SGP4_E_CHECKSUM;
        }
    }
    TleFields t;
    memset(&t, 0, sizeof t);
    *bad = 1;
    Sgp4Status s = parse_line1(line1, &t);
    if (s == SGP4_OK) {
        *bad = 2;
        s = parse_line2(line2, &t);
    }
    if (s != SGP4_OK) {
        return s;
    }
    *bad = 0;
    *out = t;
    return SGP4_OK;
}

/* ---------------------------------------------------------------- initialization */
/* Derived WGS-72 constants in SGP4's canonical units (earth radii, minutes). */
static double xke(void)
{
    return 60.0 / sqrt(SGP4_RE_KM * SGP4_RE_KM * SGP4_RE_KM / SGP4_MU_KM3_S2);
}

Sgp4Status sgp4_init(const TleFields *tle, Sgp4Sat *sat)
{
    const double x2o3 = 2.0 / 3.0, j2 = SGP4_J2, j4 = SGP4_J4, j3oj2 = SGP4_J3 / SGP4_J2;
    const double re = SGP4_RE_KM, ke = xke();
    if (!(tle->ecc >= 0.0 && tle->ecc < 1.0) || !(tle->n_rev_day > 0.0) ||
        !(tle->inc_deg >= 0.0 && tle->inc_deg <= 180.0)) {
        return SGP4_E_RANGE;
    }
    Sgp4Sat s;
    memset(&s, 0, sizeof s);
    s.tle = *tle;
    s.epoch_jd = tle->epoch_jd;
    s.ecco = tle->ecc;
    s.inclo = tle->inc_deg * DEG2RAD;
    s.nodeo = tle->raan_deg * DEG2RAD;
    s.argpo = tle->argp_deg * DEG2RAD;
    s.mo = tle->ma_deg * DEG2RAD;
    s.bstar = tle->bstar;
    const double no_kozai = tle->n_rev_day * TWO_PI / 1440.0; /* rad/min */

    /* initl: un-Kozai the mean motion (Brouwer's n from the TLE's Kozai n) */
    const double eccsq = s.ecco * s.ecco, omeosq = 1.0 - eccsq, rteosq = sqrt(omeosq);
    const double cosio = cos(s.inclo), cosio2 = cosio * cosio, sinio = sin(s.inclo);
    const double ak = pow(ke / no_kozai, x2o3);
    const double d1 = 0.75 * j2 * (3.0 * cosio2 - 1.0) / (rteosq * omeosq);
    double del = d1 / (ak * ak);
    const double adel = ak * (1.0 - del * del - del * (1.0 / 3.0 + 134.0 * del * del / 81.0));
    del = d1 / (adel * adel);
    s.no_unkozai = no_kozai / (1.0 + del);
    const double ao = pow(ke / s.no_unkozai, x2o3);
    s.a_er = ao;
    const double po = ao * omeosq, con42 = 1.0 - 5.0 * cosio2;
    s.con41 = -con42 - cosio2 - cosio2;
    const double posq = po * po, rp = ao * (1.0 - s.ecco);
    if (TWO_PI / s.no_unkozai >= 225.0) {
        return SGP4_E_DEEP_SPACE;
    }

    /* sgp4init */
    const double ss = 78.0 / re + 1.0;
    const double qzms2t = pow((120.0 - 78.0) / re, 4.0);
    s.isimp = rp < 220.0 / re + 1.0;
    double sfour = ss, qzms24 = qzms2t;
    const double perige = (rp - 1.0) * re;
    if (perige < 156.0) { /* low perigee: the density-function parameter s moves down */
        sfour = perige - 78.0;
        if (perige < 98.0) {
            sfour = 20.0;
        }
        qzms24 = pow((120.0 - sfour) / re, 4.0);
        sfour = sfour / re + 1.0;
    }
    const double pinvsq = 1.0 / posq;
    const double tsi = 1.0 / (ao - sfour);
    s.eta = ao * s.ecco * tsi;
    const double etasq = s.eta * s.eta, eeta = s.ecco * s.eta;
    const double psisq = fabs(1.0 - etasq);
    const double coef = qzms24 * pow(tsi, 4.0);
    const double coef1 = coef / pow(psisq, 3.5);
    const double cc2 = coef1 * s.no_unkozai *
                       (ao * (1.0 + 1.5 * etasq + eeta * (4.0 + etasq)) +
                        0.375 * j2 * tsi / psisq * s.con41 * (8.0 + 3.0 * etasq * (8.0 + etasq)));
    s.cc1 = s.bstar * cc2;
    double cc3 = 0.0;
    if (s.ecco > 1.0e-4) {
        cc3 = -2.0 * coef * tsi * j3oj2 * s.no_unkozai * sinio / s.ecco;
    }
    s.x1mth2 = 1.0 - cosio2;
    s.cc4 = 2.0 * s.no_unkozai * coef1 * ao * omeosq *
            (s.eta * (2.0 + 0.5 * etasq) + s.ecco * (0.5 + 2.0 * etasq) -
             j2 * tsi / (ao * psisq) *
                 (-3.0 * s.con41 * (1.0 - 2.0 * eeta + etasq * (1.5 - 0.5 * eeta)) +
                  0.75 * s.x1mth2 * (2.0 * etasq - eeta * (1.0 + etasq)) * cos(2.0 * s.argpo)));
    s.cc5 = 2.0 * coef1 * ao * omeosq * (1.0 + 2.75 * (etasq + eeta) + eeta * etasq);
    const double cosio4 = cosio2 * cosio2;
    const double temp1 = 1.5 * j2 * pinvsq * s.no_unkozai;
    const double temp2 = 0.5 * temp1 * j2 * pinvsq;
    const double temp3 = -0.46875 * j4 * pinvsq * pinvsq * s.no_unkozai;
    s.mdot = s.no_unkozai + 0.5 * temp1 * rteosq * s.con41 +
             0.0625 * temp2 * rteosq * (13.0 - 78.0 * cosio2 + 137.0 * cosio4);
    s.argpdot = -0.5 * temp1 * con42 + 0.0625 * temp2 * (7.0 - 114.0 * cosio2 + 395.0 * cosio4) +
                temp3 * (3.0 - 36.0 * cosio2 + 49.0 * cosio4);
    const double xhdot1 = -temp1 * cosio;
    s.nodedot = xhdot1 + (0.5 * temp2 * (4.0 - 19.0 * cosio2) + 2.0 * temp3 * (3.0 - 7.0 * cosio2)) *
                             cosio;
    s.omgcof = s.bstar * cc3 * cos(s.argpo);
    s.xmcof = 0.0;
    if (s.ecco > 1.0e-4) {
        s.xmcof = -x2o3 * coef * s.bstar / eeta;
    }
    s.nodecf = 3.5 * omeosq * xhdot1 * s.cc1;
    s.t2cof = 1.5 * s.cc1;
    /* the (1 + cos i) divisor is kept off zero for i = 180 deg, as the paper does */
    const double den = fabs(cosio + 1.0) > 1.5e-12 ? 1.0 + cosio : 1.5e-12;
    s.xlcof = -0.25 * j3oj2 * sinio * (3.0 + 5.0 * cosio) / den;
    s.aycof = -0.5 * j3oj2 * sinio;
    s.delmo = pow(1.0 + s.eta * cos(s.mo), 3.0);
    s.sinmao = sin(s.mo);
    s.x7thm1 = 7.0 * cosio2 - 1.0;
    if (!s.isimp) {
        const double cc1sq = s.cc1 * s.cc1;
        s.d2 = 4.0 * ao * tsi * cc1sq;
        const double temp = s.d2 * tsi * s.cc1 / 3.0;
        s.d3 = (17.0 * ao + sfour) * temp;
        s.d4 = 0.5 * temp * ao * tsi * (221.0 * ao + 31.0 * sfour) * s.cc1;
        s.t3cof = s.d2 + 2.0 * cc1sq;
        s.t4cof = 0.25 * (3.0 * s.d3 + s.cc1 * (12.0 * s.d2 + 10.0 * cc1sq));
        s.t5cof = 0.2 * (3.0 * s.d4 + 12.0 * s.cc1 * s.d3 + 6.0 * s.d2 * s.d2 +
                         15.0 * cc1sq * (2.0 * s.d2 + cc1sq));
    }
    *sat = s;
    return SGP4_OK;
}

/* ---------------------------------------------------------------- propagation */
Sgp4Status sgp4_propagate(const Sgp4Sat *s, double t, double r_m[3], double v_m_s[3])
{
    const double x2o3 = 2.0 / 3.0, j2 = SGP4_J2, ke = xke();
    /* secular gravity and atmospheric drag */
    const double xmdf = s->mo + s->mdot * t;
    const double argpdf = s->argpo + s->argpdot * t;
    const double nodedf = s->nodeo + s->nodedot * t;
    double argpm = argpdf, mm = xmdf;
    const double t2 = t * t;
    double nodem = nodedf + s->nodecf * t2;
    double tempa = 1.0 - s->cc1 * t;
    double tempe = s->bstar * s->cc4 * t;
    double templ = s->t2cof * t2;
    if (!s->isimp) {
        const double delomg = s->omgcof * t;
        const double delmtemp = 1.0 + s->eta * cos(xmdf);
        const double delm = s->xmcof * (delmtemp * delmtemp * delmtemp - s->delmo);
        const double temp = delomg + delm;
        mm = xmdf + temp;
        argpm = argpdf - temp;
        const double t3 = t2 * t, t4 = t3 * t;
        tempa = tempa - s->d2 * t2 - s->d3 * t3 - s->d4 * t4;
        tempe = tempe + s->bstar * s->cc5 * (sin(mm) - s->sinmao);
        templ = templ + s->t3cof * t3 + t4 * (s->t4cof + t * s->t5cof);
    }
    double nm = s->no_unkozai, em = s->ecco;
    const double inclm = s->inclo;
    if (nm <= 0.0) {
        return SGP4_E_MEAN_MOTION;
    }
    const double am = pow(ke / nm, x2o3) * tempa * tempa;
    nm = ke / pow(am, 1.5);
    em = em - tempe;
    if (em >= 1.0 || em < -0.001) {
        return SGP4_E_ECC;
    }
    if (em < 1.0e-6) {
        em = 1.0e-6;
    }
    mm = mm + s->no_unkozai * templ;
    double xlm = mm + argpm + nodem;
    nodem = fmod(nodem, TWO_PI);
    argpm = fmod(argpm, TWO_PI);
    xlm = fmod(xlm, TWO_PI);
    mm = fmod(xlm - argpm - nodem, TWO_PI);
    const double sinim = sin(inclm), cosim = cos(inclm);

    /* long-period periodics */
    const double ep = em, argpp = argpm, nodep = nodem, mp = mm;
    const double axnl = ep * cos(argpp);
    double temp = 1.0 / (am * (1.0 - ep * ep));
    const double aynl = ep * sin(argpp) + temp * s->aycof;
    const double xl = mp + argpp + nodep + temp * s->xlcof * axnl;

    /* Kepler's equation in the equinoctial form */
    const double u = fmod(xl - nodep, TWO_PI);
    double eo1 = u, tem5 = 9999.9, sineo1 = 0.0, coseo1 = 0.0;
    for (int ktr = 1; fabs(tem5) >= 1.0e-12 && ktr <= 10; ktr++) {
        sineo1 = sin(eo1);
        coseo1 = cos(eo1);
        tem5 = 1.0 - coseo1 * axnl - sineo1 * aynl;
        tem5 = (u - aynl * coseo1 + axnl * sineo1 - eo1) / tem5;
        if (fabs(tem5) >= 0.95) {
            tem5 = tem5 > 0.0 ? 0.95 : -0.95;
        }
        eo1 = eo1 + tem5;
    }

    /* short-period preliminary quantities */
    const double ecose = axnl * coseo1 + aynl * sineo1;
    const double esine = axnl * sineo1 - aynl * coseo1;
    const double el2 = axnl * axnl + aynl * aynl;
    const double pl = am * (1.0 - el2);
    if (pl < 0.0) {
        return SGP4_E_SEMILATUS;
    }
    const double rl = am * (1.0 - ecose);
    const double rdotl = sqrt(am) * esine / rl;
    const double rvdotl = sqrt(pl) / rl;
    const double betal = sqrt(1.0 - el2);
    temp = esine / (1.0 + betal);
    const double sinu = am / rl * (sineo1 - aynl - axnl * temp);
    const double cosu = am / rl * (coseo1 - axnl + aynl * temp);
    double su = atan2(sinu, cosu);
    const double sin2u = (cosu + cosu) * sinu;
    const double cos2u = 1.0 - 2.0 * sinu * sinu;
    temp = 1.0 / pl;
    const double temp1 = 0.5 * j2 * temp;
    const double temp2 = temp1 * temp;

    /* short-period periodics */
    const double mrt = rl * (1.0 - 1.5 * temp2 * betal * s->con41) + 0.5 * temp1 * s->x1mth2 * cos2u;
    su = su - 0.25 * temp2 * s->x7thm1 * sin2u;
    const double xnode = nodep + 1.5 * temp2 * cosim * sin2u;
    const double xinc = inclm + 1.5 * temp2 * cosim * sinim * cos2u;
    const double mvt = rdotl - nm * temp1 * s->x1mth2 * sin2u / ke;
    const double rvdot = rvdotl + nm * temp1 * (s->x1mth2 * cos2u + 1.5 * s->con41) / ke;

    /* orientation vectors */
    const double sinsu = sin(su), cossu = cos(su), snod = sin(xnode), cnod = cos(xnode);
    const double sini = sin(xinc), cosi = cos(xinc);
    const double xmx = -snod * cosi, xmy = cnod * cosi;
    const double ux = xmx * sinsu + cnod * cossu, uy = xmy * sinsu + snod * cossu, uz = sini * sinsu;
    const double vx = xmx * cossu - cnod * sinsu, vy = xmy * cossu - snod * sinsu, vz = sini * cossu;
    const double rkm = SGP4_RE_KM * 1.0e3, vkm = SGP4_RE_KM * ke / 60.0 * 1.0e3;
    r_m[0] = mrt * ux * rkm;
    r_m[1] = mrt * uy * rkm;
    r_m[2] = mrt * uz * rkm;
    v_m_s[0] = (mvt * ux + rvdot * vx) * vkm;
    v_m_s[1] = (mvt * uy + rvdot * vy) * vkm;
    v_m_s[2] = (mvt * uz + rvdot * vz) * vkm;
    return mrt < 1.0 ? SGP4_E_DECAYED : SGP4_OK;
}

/* ---------------------------------------------------------------- frames */
double sgp4_gmst82(double jd_ut1)
{
    const double tut1 = (jd_ut1 - 2451545.0) / 36525.0;
    double sec = -6.2e-6 * tut1 * tut1 * tut1 + 0.093104 * tut1 * tut1 +
                 (876600.0 * 3600.0 + 8640184.812866) * tut1 + 67310.54841;
    double g = fmod(sec * DEG2RAD / 240.0, TWO_PI); /* 240 s of time per degree */
    return g < 0.0 ? g + TWO_PI : g;
}

double sgp4_teme_n_angle(double jd_ut1)
{
    double d = fmod(sgp4_gmst82(jd_ut1) - earth_rotation_angle(jd_ut1), TWO_PI);
    if (d > PI_D) {
        d -= TWO_PI;
    } else if (d <= -PI_D) {
        d += TWO_PI;
    }
    return d;
}

void sgp4_teme_to_N(double jd_ut1, const double r_teme[3], const double v_teme[3], double r_N[3],
                    double v_N[3])
{
    /* E = R3(ERA) N and PEF = R3(GMST) TEME with E = PEF: N = R3(GMST - ERA) TEME (passive
     * R3: the axes turn by the angle, a vector's right ascension drops by it). */
    const double a = sgp4_teme_n_angle(jd_ut1);
    const double c = cos(a), s = sin(a);
    const double r0 = r_teme[0], r1 = r_teme[1], v0 = v_teme[0], v1 = v_teme[1];
    r_N[0] = c * r0 + s * r1;
    r_N[1] = -s * r0 + c * r1;
    r_N[2] = r_teme[2];
    v_N[0] = c * v0 + s * v1;
    v_N[1] = -s * v0 + c * v1;
    v_N[2] = v_teme[2];
}

Sgp4Status sgp4_epoch_state_N(const char *line1, const char *line2, double *epoch_jd,
                              double r_N[3], double v_N[3], int *bad_line)
{
    TleFields tle;
    Sgp4Sat sat;
    double r[3], v[3];
    Sgp4Status s = tle_parse(line1, line2, &tle, bad_line);
    if (s == SGP4_OK) {
        s = sgp4_init(&tle, &sat);
    }
    if (s == SGP4_OK) {
        s = sgp4_propagate(&sat, 0.0, r, v);
    }
    if (s != SGP4_OK) {
        return s;
    }
    *epoch_jd = sat.epoch_jd;
    sgp4_teme_to_N(sat.epoch_jd, r, v, r_N, v_N);
    return SGP4_OK;
}
