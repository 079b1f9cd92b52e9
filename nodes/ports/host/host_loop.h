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

#define HOST_LOOP_MAX_NODES 64

/*
 * host_loop_run for `count` nodes (1..HOST_LOOP_MAX_NODES) in one process, node i on its own socket
 * cans[i] with its own kernel filter: one poll() over every socket, each node advanced by the same
 * monotonic time. `names[i]` prefixes node i's messages. A socket error on any node ends the loop (1).
 */
int host_loop_run_many(co_node *const nodes[], host_can *const cans[], const char *const names[], size_t count,
                       bool verbose);

#endif /* ORAC_HOST_LOOP_H */
