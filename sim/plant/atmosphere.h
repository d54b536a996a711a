/** @file atmosphere.h  @brief Static exponential atmosphere (Vallado, Fundamentals of
 *  Astrodynamics and Applications, 4th ed., table 8-4: 0..1000 km, per band a base altitude
 *  h0, density rho0 and scale height H; rho = rho0 exp(-(h - h0) / H)).  No solar or
 *  geomagnetic activity, no day/night bulge: the density at 550 km is a mean, the real one
 *  varies by ~10x over the solar cycle. */
#ifndef SIM_ATMOSPHERE_H
#define SIM_ATMOSPHERE_H

/** Density [kg/m^3] at the height alt_m [m] above the reference sphere; below 0 the sea-level
 *  band, above 1000 km the last band's exponential continued; NaN gives NaN. */
double atmos_density_exponential(double alt_m);

#endif
