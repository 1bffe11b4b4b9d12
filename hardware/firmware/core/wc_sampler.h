/*
 * The sampling logic of the firmware, free of ESP headers so the host tests run it.
 *
 * The ESP-IDF layer latches the device clock and both cumulative counters back to back on
 * every timer tick and hands them to wc_sampler_latch(), which returns the bytes to send: a
 * HELLO when one is due (at boot and every second of device time), then the SAMPLE. Counters
 * and time are uint32_t: their differences wrap by definition, as the host expects.
 */
#ifndef WC_SAMPLER_H
#define WC_SAMPLER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "wc_protocol.h"

/* Room wc_sampler_latch() needs: a HELLO and a SAMPLE. */
#define WC_SAMPLER_OUT_MAX (2u * WC_MAX_FRAME_LEN)
#define WC_HELLO_INTERVAL_US 1000000u

typedef struct {
    wc_hello_t identity;      /* boot id, versions, geometry, period; seq and t_us unused */
    uint32_t max_step_counts; /* most counts per sample period; more is a counter fault */
    uint16_t seq;
    bool first;
    bool hello_sent;
    bool dropped;             /* a frame could not be queued since the last SAMPLE */
    uint32_t last_t_us;
    uint32_t last_left, last_right;
    uint32_t last_hello_us;
} wc_sampler_t;

/* Start a boot: seq 0, the next latch sends HELLO first and flags its SAMPLE first-after-boot. */
void wc_sampler_init(wc_sampler_t *s, const wc_hello_t *identity, uint32_t max_step_counts);

/* Latch one reading; writes the frames to out (cap >= WC_SAMPLER_OUT_MAX) and returns their
 * length in bytes (0 only if cap is too small). */
size_t wc_sampler_latch(wc_sampler_t *s, uint32_t t_us, uint32_t left, uint32_t right,
                        uint8_t *out, size_t cap);

/* The transmit queue refused the last frames: the next SAMPLE carries WC_FLAG_FRAMES_DROPPED. */
void wc_sampler_frames_dropped(wc_sampler_t *s);

/* |a - b| of two wrapping counters, as the shorter way round [counts]. */
uint32_t wc_count_step(uint32_t a, uint32_t b);

#endif /* WC_SAMPLER_H */
