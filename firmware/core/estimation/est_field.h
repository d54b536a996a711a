/** @file est_field.h
 *  @brief On-board geomagnetic field model in float: low-degree IGRF (nmax <= 8, default 8) or, with
 *  nmax = 1, the tilted (centred) dipole.  Spherical-harmonic synthesis in geocentric
 *  spherical coordinates, Schmidt semi-normalized Gauss coefficients [nT] at an epoch
 *  plus linear secular variation [nT/yr].
 *
 *  Default coefficients: IGRF-14 at 2025.0 and its 2025-2030 secular variation, copied at
 *  code-writing time from IGRF14.shc as shipped with the ppigrf package (columns 2025.0
 *  and 2030.0; SV = (g2030 - g2025) / 5).  Reference radius 6371.2 km.  Upload a new set
 *  as parameters when IGRF-15 comes out.
 */
#ifndef EST_FIELD_H
#define EST_FIELD_H

#include <stdint.h>

#include "core/math/adcs_math.h"

#define EST_FIELD_NMAX   8
#define EST_FIELD_REF_KM 6371.2f /**< [km] IGRF reference radius */

typedef struct {
    uint8_t nmax;                                        /**< 1 (tilted dipole) .. EST_FIELD_NMAX */
    float   epoch_year;                                  /**< [yr] epoch of g, h */
    float   g[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1];   /**< [nT] g[n][m] */
    float   h[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1];   /**< [nT] h[n][m] (h[n][0] = 0) */
    float   gdot[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1]; /**< [nT/yr] */
    float   hdot[EST_FIELD_NMAX + 1][EST_FIELD_NMAX + 1]; /**< [nT/yr] */
} EstFieldParams;

/** IGRF-14 2025.0 with secular variation, nmax = EST_FIELD_NMAX (truncation error at 550 km
 *  vs degree 13: n = 8 RMS 56 nT / 0.09 deg; n = 4 RMS 0.9 uT / 1.3 deg; see test_fieldmodel). */
void est_field_params_default(EstFieldParams *p);
AdcsStatus est_field_params_check(const EstFieldParams *p);

/** Field in local geocentric (r, theta = south, phi = east) components [nT] at radius r_km,
 *  colatitude and east longitude [rad] at decimal year: the quantity ppigrf.igrf_gc gives. */
AdcsStatus est_field_eval_rtp(const EstFieldParams *p, float year, float r_km, float colat_rad,
                              float lon_rad, Vec3f *b_rtp_nT);
/** Field [T] in Earth-fixed axes at r_E [m]. */
AdcsStatus est_field_eval_E(const EstFieldParams *p, float year, Vec3f r_E_m, Vec3f *b_E_T);

#endif
