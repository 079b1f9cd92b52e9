#include "port_m4f.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

#define TICKS_PER_MS (PORT_M4F_CORE_CLOCK_HZ / 1000u)

static volatile uint32_t milliseconds;
static uint32_t frames_dropped;

void SysTick_Handler(void);
void SysTick_Handler(void)
{
    milliseconds++;
}

void port_m4f_init(void)
{
    SYST_RVR = TICKS_PER_MS - 1u;
    SYST_CVR = 0u;
    SYST_CSR = 0x7u; /* core clock, interrupt, enable */
}

co_time_us port_m4f_now_us(void)
{
    uint32_t ms;
    uint32_t counter;
    do { /* re-read if a tick happened in between */
        ms = milliseconds;
        counter = SYST_CVR;
    } while (ms != milliseconds);
    return ((co_time_us)ms * 1000u) + ((TICKS_PER_MS - 1u - counter) / (TICKS_PER_MS / 1000u));
}

/* STUB: no CAN peripheral is driven yet; the frame is dropped and counted. */
static int can_send(void *context, const co_frame *frame)
{
    (void)context;
    (void)frame;
    frames_dropped++;
    return CO_OK;
}

co_port port_m4f_interface(void)
{
    co_port interface = {.context = NULL, .can_send = can_send, .nv_read = NULL, .nv_write = NULL};
    return interface;
}

int port_m4f_receive(co_frame *frame)
{
    (void)frame;
    return 0; /* STUB: no CAN peripheral; volatile read keeps the receive path linked */
}
