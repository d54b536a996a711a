/* xoshiro256** + SplitMix64 seeding + Box-Muller.  See rng.h. */
#include "plant/rng.h"

#include <math.h>

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

void rng_seed(Rng *r, uint64_t seed, uint64_t stream_id)
{
    /* Mix the stream id through its own SplitMix64 step so that neighbouring
     * (seed, id) pairs do not start on overlapping SplitMix64 sequences. */
    uint64_t x = stream_id;
    uint64_t sm = seed ^ splitmix64(&x);
    for (int k = 0; k < 4; k++) {
        r->s[k] = splitmix64(&sm);
    }
    if ((r->s[0] | r->s[1] | r->s[2] | r->s[3]) == 0) {
        r->s[0] = 1; /* all-zero is the one forbidden state */
    }
    r->has_spare = false;
    r->spare = 0.0;
}

uint64_t rng_next_u64(Rng *r)
{
    uint64_t *s = r->s;
    const uint64_t result = rotl(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double rng_uniform(Rng *r)
{
    return (double)(rng_next_u64(r) >> 11) * 0x1.0p-53;
}

double rng_gauss(Rng *r)
{
    if (r->has_spare) {
        r->has_spare = false;
        return r->spare;
    }
    /* u1 in (0, 1] so the log is finite. */
    double u1 = 1.0 - rng_uniform(r);
    double u2 = rng_uniform(r);
    double rad = sqrt(-2.0 * log(u1));
    double th = 2.0 * 3.14159265358979323846 * u2;
    r->spare = rad * sin(th);
    r->has_spare = true;
    return rad * cos(th);
}

void rng_gauss3(Rng *r, double sigma, double out[3])
{
    for (int k = 0; k < 3; k++) {
        out[k] = sigma * rng_gauss(r);
    }
}
