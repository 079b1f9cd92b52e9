/*
 * A driver for the fuzz targets where libFuzzer is not available (gcc): runs every file
 * named on the command line, then N pseudo-random inputs (xorshift, fixed seed, so a
 * failure reproduces). ctest runs it under ASan + UBSan. With clang, build the targets
 * with -fsanitize=fuzzer instead (ORAC_FUZZ=ON) for coverage-guided fuzzing.
 *   fuzz_sdo_random [--runs N] [FILE...]
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static uint32_t state = 0x9E3779B9u;

static uint32_t next_random(void)
{
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return state;
}

int main(int argc, char **argv)
{
    long runs = 20000;
    static uint8_t input[4096];
    for (int i = 1; i < argc; i++) {
        if ((strcmp(argv[i], "--runs") == 0) && (i + 1 < argc)) {
            runs = strtol(argv[++i], NULL, 10);
            continue;
        }
        FILE *file = fopen(argv[i], "rb");
        if (file == NULL) {
            perror(argv[i]);
            return 1;
        }
        size_t size = fread(input, 1, sizeof input, file);
        fclose(file);
        (void)LLVMFuzzerTestOneInput(input, size);
    }
    for (long run = 0; run < runs; run++) {
        size_t size = 10u * (1u + (next_random() % 64u));
        for (size_t k = 0; k < size; k++) {
            uint32_t r = next_random();
            /* bias: valid-looking SDO command bytes and lengths 8 most of the time */
            input[k] = (uint8_t)r;
            if ((k % 10u) == 1u) {
                input[k] = ((r >> 8) % 4u == 0u) ? (uint8_t)(r >> 16) : 8u;
            }
        }
        (void)LLVMFuzzerTestOneInput(input, size);
    }
    printf("fuzz: %ld random inputs, no crash, invariants held\n", runs);
    return 0;
}
