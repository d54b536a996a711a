/** @file rng.h  @brief Small deterministic PRNG for the plant's noise streams.
 *
 *  xoshiro256** (Blackman & Vigna 2018) seeded through SplitMix64 from the pair
 *  (scenario seed, stream id), so every sensor has its own stream: adding a sensor or
 *  sampling one more often never changes the numbers another sensor draws.  Gaussian
 *  deviates by the Box-Muller transform (both outputs used, the second cached), which is
 *  exact (no table approximation) and deterministic across platforms with IEEE double.
 */
#ifndef SIM_RNG_H
#define SIM_RNG_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint64_t s[4];   /**< xoshiro256** state (never all zero) */
    bool     has_spare;
    double   spare;  /**< second Box-Muller deviate */
} Rng;

/** Seeds the stream `stream_id` of scenario seed `seed`. */
void     rng_seed(Rng *r, uint64_t seed, uint64_t stream_id);
uint64_t rng_next_u64(Rng *r);
/** Uniform on [0, 1) with 53 random bits. */
double   rng_uniform(Rng *r);
/** Standard normal N(0, 1). */
double   rng_gauss(Rng *r);
/** Three independent N(0, sigma^2) deviates. */
void     rng_gauss3(Rng *r, double sigma, double out[3]);

#endif
