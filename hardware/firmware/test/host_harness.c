/*
 * Host harness for the portable core: reads one command per line on stdin, prints one line.
 *
 *   sample SEQ T_US LEFT RIGHT FLAGS          -> hex of the encoded frame (LEFT/RIGHT signed)
 *   hello SEQ T_US BOOT RESET MAJ MIN PAT CPR WHEEL ENC PERIOD -> hex of the encoded frame
 *   decode HEX                                -> "sample ..." / "hello ..." / "error CODE"
 *   init BOOT PERIOD MAX_STEP                 -> "ok"  (starts a sampler boot)
 *   latch T_US LEFT RIGHT                     -> hex of the sampler's output
 *   dropped                                   -> "ok"
 *   cobs HEX / uncobs HEX                     -> hex of the COBS encoding / decoding, or "error"
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wc_protocol.h"
#include "wc_sampler.h"

static void print_hex(const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        printf("%02x", p[i]);
    }
    printf("\n");
}

static uint32_t to_u32(long long v)
{
    /* Reduce modulo 2^32 without signed overflow: convert through unsigned long long. */
    return (uint32_t)((unsigned long long)v & 0xFFFFFFFFull);
}

static long long as_i32(uint32_t v)
{
    return v <= 0x7FFFFFFFu ? (long long)v : (long long)v - 4294967296LL;
}

static int from_hex(const char *hex, uint8_t *out, size_t cap)
{
    size_t n = strlen(hex);
    if (n % 2 != 0 || n / 2 > cap) {
        return -1;
    }
    for (size_t i = 0; i < n / 2; i++) {
        unsigned int b;
        if (sscanf(hex + 2 * i, "%2x", &b) != 1) {
            return -1;
        }
        out[i] = (uint8_t)b;
    }
    return (int)(n / 2);
}

static void decode(const char *hex)
{
    uint8_t bytes[256];
    wc_frame_t f;
    int n = from_hex(hex, bytes, sizeof bytes);
    int r;
    size_t a = 0, b;
    if (n < 0) {
        printf("error hex\n");
        return;
    }
    /* Strip the delimiters: decode the first non-empty body. */
    while (a < (size_t)n && bytes[a] == 0) {
        a++;
    }
    b = a;
    while (b < (size_t)n && bytes[b] != 0) {
        b++;
    }
    r = wc_decode_body(bytes + a, b - a, &f);
    if (r == WC_TYPE_SAMPLE) {
        printf("sample %u %" PRIu32 " %lld %lld %u\n", f.u.sample.seq, f.u.sample.t_us,
               as_i32(f.u.sample.left), as_i32(f.u.sample.right), f.u.sample.flags);
    } else if (r == WC_TYPE_HELLO) {
        const wc_hello_t *h = &f.u.hello;
        printf("hello %u %" PRIu32 " %" PRIu32 " %u %u %u %u %u %u %u %" PRIu32 "\n", h->seq,
               h->t_us, h->boot_id, h->reset_reason, h->fw_major, h->fw_minor, h->fw_patch,
               h->counts_per_rev, h->belt_wheel_teeth, h->belt_encoder_teeth,
               h->sample_period_us);
    } else {
        printf("error %d\n", r);
    }
}

int main(void)
{
    char line[4200];
    wc_sampler_t sampler;
    uint8_t out[WC_SAMPLER_OUT_MAX];
    while (fgets(line, sizeof line, stdin)) {
        char cmd[16], hex[4100];
        uint8_t raw[2100], enc[2100];
        int nraw;
        long long v[12];
        if (sscanf(line, "%15s", cmd) != 1) {
            continue;
        }
        if (strcmp(cmd, "sample") == 0 &&
            sscanf(line, "%*s %lld %lld %lld %lld %lld", &v[0], &v[1], &v[2], &v[3], &v[4]) == 5) {
            wc_sample_t s = {(uint16_t)v[0], to_u32(v[1]), to_u32(v[2]), to_u32(v[3]),
                             (uint16_t)v[4]};
            print_hex(out, wc_encode_sample(&s, out, sizeof out));
        } else if (strcmp(cmd, "hello") == 0 &&
                   sscanf(line, "%*s %lld %lld %lld %lld %lld %lld %lld %lld %lld %lld %lld",
                          &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9],
                          &v[10]) == 11) {
            wc_hello_t h = {(uint16_t)v[0], to_u32(v[1]), to_u32(v[2]), (uint8_t)v[3],
                            (uint8_t)v[4], (uint8_t)v[5], (uint8_t)v[6], (uint16_t)v[7],
                            (uint16_t)v[8], (uint16_t)v[9], to_u32(v[10])};
            print_hex(out, wc_encode_hello(&h, out, sizeof out));
        } else if (strcmp(cmd, "decode") == 0 && sscanf(line, "%*s %4099s", hex) == 1) {
            decode(hex);
        } else if (strcmp(cmd, "cobs") == 0 || strcmp(cmd, "uncobs") == 0) {
            size_t n;
            hex[0] = 0;
            sscanf(line, "%*s %4099s", hex);
            nraw = from_hex(hex, raw, 1050);
            if (nraw < 0) {
                printf("error\n");
            } else if (cmd[0] == 'c') {
                print_hex(enc, wc_cobs_encode(raw, (size_t)nraw, enc, sizeof enc));
            } else {
                n = wc_cobs_decode(raw, (size_t)nraw, enc, sizeof enc);
                if (n == WC_COBS_ERROR) {
                    printf("error\n");
                } else {
                    print_hex(enc, n);
                }
            }
        } else if (strcmp(cmd, "init") == 0 &&
                   sscanf(line, "%*s %lld %lld %lld", &v[0], &v[1], &v[2]) == 3) {
            wc_hello_t id = {0, 0, to_u32(v[0]), 1, 1, 0, 0, 2400, 100, 20, to_u32(v[1])};
            wc_sampler_init(&sampler, &id, to_u32(v[2]));
            printf("ok\n");
        } else if (strcmp(cmd, "latch") == 0 &&
                   sscanf(line, "%*s %lld %lld %lld", &v[0], &v[1], &v[2]) == 3) {
            print_hex(out, wc_sampler_latch(&sampler, to_u32(v[0]), to_u32(v[1]), to_u32(v[2]),
                                            out, sizeof out));
        } else if (strcmp(cmd, "dropped") == 0) {
            wc_sampler_frames_dropped(&sampler);
            printf("ok\n");
        } else {
            printf("error command\n");
        }
        fflush(stdout);
    }
    return 0;
}
