/*
 * ORAC host port: the main loop shared by every host-built node.
 *
 * poll() on the CAN socket with the timeout the node asks for (next_us from
 * co_node_process), hand each frame to co_node_receive with its kernel
 * timestamp, and advance the node by the monotonic time elapsed. SIGINT and
 * SIGTERM end the loop cleanly (return 0). The kernel CAN filter is kept to
 * the node's own traffic (NMT, SYNC COB-ID from 0x1005, SDO request), so a
 * node on a busy bus wakes only for frames it needs.
 */
#ifndef ORAC_HOST_LOOP_H
#define ORAC_HOST_LOOP_H

#include <stdbool.h>

#include "co_node.h"
#include "host_can.h"

/* Monotonic microseconds (CLOCK_MONOTONIC). */
co_time_us host_monotonic_us(void);

/*
 * Run until SIGINT/SIGTERM. `name` prefixes verbose messages (stderr).
 * Returns 0 on a signal, 1 on a socket error (message on stderr).
 */
int host_loop_run(co_node *node, host_can *can, const char *name, bool verbose);

#endif /* ORAC_HOST_LOOP_H */
