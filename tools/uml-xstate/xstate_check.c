/*
 * xstate_check: run inside User-Mode Linux on an AVX-512 host, proves that each thread of one
 * process keeps its own AVX-512 register state (zmm16, in the part of the XSAVE area UML 6.1
 * has no room for and xstate_shim keeps) across thread switches. Exit 0: kept; 1: another
 * thread's value appeared; 77: this CPU has no AVX-512 (nothing to check).
 */
#define _GNU_SOURCE
#include <cpuid.h>
#include <pthread.h>
#include <sched.h>
#include <stdint.h>
#include <stdio.h>

#define THREADS 4
#define ROUNDS 20000

#define AVX512 __attribute__((target("avx512f")))

AVX512 static void set_zmm16(uint64_t v) { __asm__ volatile("vpbroadcastq %0, %%zmm16" ::"r"(v) : "xmm16"); }

AVX512 static uint64_t lane7_zmm16(void)
{
    uint64_t v;
    __asm__ volatile("vextracti64x4 $1, %%zmm16, %%ymm17\n\t"
                     "vextracti64x2 $1, %%ymm17, %%xmm17\n\t"
                     "vpextrq $1, %%xmm17, %0"
                     : "=r"(v)::"xmm17");
    return v;
}

static int bad[THREADS];

AVX512 static void *worker(void *arg)
{
    uint64_t id = (uint64_t)(uintptr_t)arg;
    uint64_t mine = 0x0123456789abcdefull ^ (id * 0x1111111111111111ull);
    set_zmm16(mine);
    for (int i = 0; i < ROUNDS; i++) {
        sched_yield();
        if (lane7_zmm16() != mine) {
            bad[id]++;
            set_zmm16(mine);
        }
    }
    return NULL;
}

int main(void)
{
    unsigned a, b, c, d;
    if (!__get_cpuid_count(7, 0, &a, &b, &c, &d) || !(b & (1u << 16))) {
        puts("xstate_check: no AVX-512 on this CPU: nothing to check");
        return 77;
    }
    pthread_t t[THREADS];
    for (uintptr_t i = 0; i < THREADS; i++) {
        pthread_create(&t[i], NULL, worker, (void *)i);
    }
    int total = 0;
    for (int i = 0; i < THREADS; i++) {
        pthread_join(t[i], NULL);
        total += bad[i];
    }
    printf("xstate_check: %d threads x %d switches, %d times a thread found another's zmm16\n", THREADS, ROUNDS,
           total);
    return total == 0 ? 0 : 1;
}
