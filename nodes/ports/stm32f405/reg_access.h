/*
 * Register access for the STM32F405 drivers. On the target a volatile 32-bit
 * load/store; with REG_MODEL defined (host unit tests) every access goes to a
 * register-level model of the peripheral (nodes/tests/bxcan_model.c), which
 * reacts as the hardware does (write-1-to-clear flags, mailbox requests,
 * FIFO release, initialisation handshake).
 */
#ifndef ORAC_REG_ACCESS_H
#define ORAC_REG_ACCESS_H

#include <stdint.h>

#ifdef REG_MODEL
uint32_t reg_model_read(uint32_t address);
void reg_model_write(uint32_t address, uint32_t value);
#define REG_RD(address) reg_model_read(address)
#define REG_WR(address, value) reg_model_write((address), (value))
#define REG_CRITICAL_ENTER() uint32_t reg_critical_state = 0u
#define REG_CRITICAL_EXIT() (void)reg_critical_state
#else
#define REG_RD(address) (*(volatile uint32_t *)(uintptr_t)(address))
#define REG_WR(address, value) (*(volatile uint32_t *)(uintptr_t)(address) = (value))
/* PRIMASK saved and restored: nests, and works from thread or handler mode */
#define REG_CRITICAL_ENTER()                                                        \
    uint32_t reg_critical_state;                                                    \
    __asm volatile("mrs %0, primask\n\tcpsid i" : "=r"(reg_critical_state)::"memory")
#define REG_CRITICAL_EXIT() __asm volatile("msr primask, %0" ::"r"(reg_critical_state) : "memory")
#endif

#define REG_SET(address, bits) REG_WR((address), REG_RD(address) | (bits))
#define REG_CLEAR(address, bits) REG_WR((address), REG_RD(address) & ~(uint32_t)(bits))

#endif /* ORAC_REG_ACCESS_H */
