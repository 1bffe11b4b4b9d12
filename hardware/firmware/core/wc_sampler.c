/* Sampling logic; see wc_sampler.h. Portable C99. */
#include "wc_sampler.h"

void wc_sampler_init(wc_sampler_t *s, const wc_hello_t *identity, uint32_t max_step_counts)
{
    s->identity = *identity;
    s->max_step_counts = max_step_counts;
    s->seq = 0;
    s->first = true;
    s->hello_sent = false;
    s->dropped = false;
    s->last_t_us = 0;
    s->last_left = 0;
    s->last_right = 0;
    s->last_hello_us = 0;
}

uint32_t wc_count_step(uint32_t a, uint32_t b)
{
    uint32_t d = a - b;
    return (d & 0x80000000u) ? (0u - d) : d;
}

void wc_sampler_frames_dropped(wc_sampler_t *s)
{
    s->dropped = true;
}

size_t wc_sampler_latch(wc_sampler_t *s, uint32_t t_us, uint32_t left, uint32_t right,
                        uint8_t *out, size_t cap)
{
    size_t n = 0;
    wc_sample_t smp;
    uint32_t period = s->identity.sample_period_us ? s->identity.sample_period_us : 1u;

    if (cap < WC_SAMPLER_OUT_MAX) {
        return 0;
    }
    if (!s->hello_sent || (uint32_t)(t_us - s->last_hello_us) >= WC_HELLO_INTERVAL_US) {
        wc_hello_t h = s->identity;
        h.seq = s->seq++;
        h.t_us = t_us;
        n = wc_encode_hello(&h, out, cap);
        s->hello_sent = true;
        s->last_hello_us = t_us;
    }
    smp.seq = s->seq++;
    smp.t_us = t_us;
    smp.left = left;
    smp.right = right;
    smp.flags = 0;
    if (s->first) {
        smp.flags |= WC_FLAG_FIRST_AFTER_BOOT;
    } else {
        uint32_t dt = t_us - s->last_t_us; /* wraps by definition */
        /* The wheels turn further while a sample is late: the limit scales with the time since
         * the last one, never below one period (64-bit: a long stall overflows 32 bits). */
        uint64_t limit = (uint64_t)s->max_step_counts * (dt > period ? dt : period) / period;
        if (dt > period + period / 2u) {
            smp.flags |= WC_FLAG_SAMPLER_LATE;
        }
        if (wc_count_step(left, s->last_left) > limit ||
            wc_count_step(right, s->last_right) > limit) {
            smp.flags |= WC_FLAG_COUNTER_FAULT;
        }
    }
    if (s->dropped) {
        smp.flags |= WC_FLAG_FRAMES_DROPPED;
        s->dropped = false;
    }
    s->first = false;
    s->last_t_us = t_us;
    s->last_left = left;
    s->last_right = right;
    return n + wc_encode_sample(&smp, out + n, cap - n);
}
