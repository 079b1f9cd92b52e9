#include "host_loop.h"

#include <errno.h>
#include <poll.h>
#include <stdint.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static volatile sig_atomic_t stop_requested = 0;

static void on_signal(int number)
{
    (void)number;
    stop_requested = 1;
}

co_time_us host_monotonic_us(void)
{
    struct timespec now;
    (void)clock_gettime(CLOCK_MONOTONIC, &now);
    return ((co_time_us)now.tv_sec * 1000000u) + ((co_time_us)now.tv_nsec / 1000u);
}

static const char *state_name(co_nmt_state state)
{
    switch (state) {
    case CO_NMT_INITIALISING: return "INITIALISING";
    case CO_NMT_STOPPED: return "STOPPED";
    case CO_NMT_OPERATIONAL: return "OPERATIONAL";
    case CO_NMT_PRE_OPERATIONAL: return "PRE-OPERATIONAL";
    }
    return "?";
}

/* Keep the kernel filter to what the node listens to (co_node_rx_ids); update when that changes. */
static void update_filter(co_node *node, host_can *can, uint16_t *current, size_t *current_count)
{
    uint16_t ids[CO_NODE_MAX_RX_IDS];
    size_t count = co_node_rx_ids(node, ids, CO_NODE_MAX_RX_IDS);
    if ((count == *current_count) && (memcmp(ids, current, count * sizeof ids[0]) == 0)) {
        return;
    }
    if (host_can_set_filter(can, ids, count) == CO_OK) {
        memcpy(current, ids, count * sizeof ids[0]);
        *current_count = count;
    }
}

typedef struct loop_node {
    co_node *node;
    host_can *can;
    const char *name;
    uint16_t filtered[CO_NODE_MAX_RX_IDS];
    size_t filtered_count;
    co_nmt_state reported;
} loop_node;

static uint32_t clamp_elapsed(uint64_t elapsed) { return (elapsed > UINT32_MAX) ? UINT32_MAX : (uint32_t)elapsed; }

/* Drain node's socket into it (up to a burst, one recvmmsg per HOST_CAN_BATCH frames, so a node woken for
 * one SYNC costs one system call); 1 on a receive error (message on stderr), else 0. */
static int drain(loop_node *entry)
{
    for (int burst = 0; burst < 4; burst++) {
        co_frame frames[HOST_CAN_BATCH];
        co_time_us rx_times_us[HOST_CAN_BATCH];
        int got = host_can_receive_many(entry->can, frames, rx_times_us, HOST_CAN_BATCH);
        if (got < 0) {
            fprintf(stderr, "%s: CAN receive: %s\n", entry->name, strerror(errno));
            return 1;
        }
        for (int i = 0; i < got; i++) {
            (void)co_node_receive(entry->node, &frames[i], rx_times_us[i]);
        }
        if (got < HOST_CAN_BATCH) {
            break; /* the queue is empty (or held only skipped frames) */
        }
    }
    return 0;
}

int host_loop_run(co_node *node, host_can *can, const char *name, bool verbose)
{
    co_node *const nodes[1] = {node};
    host_can *const cans[1] = {can};
    const char *const names[1] = {name};
    return host_loop_run_many(nodes, cans, names, 1, verbose);
}

int host_loop_run_many(co_node *const nodes[], host_can *const cans[], const char *const names[], size_t count,
                       bool verbose)
{
    static loop_node entries[HOST_LOOP_MAX_NODES]; /* static: off the stack (one loop per process) */
    static struct pollfd watched[HOST_LOOP_MAX_NODES];
    if ((count == 0u) || (count > HOST_LOOP_MAX_NODES)) {
        fprintf(stderr, "host loop: %zu nodes (1..%d)\n", count, HOST_LOOP_MAX_NODES);
        return 1;
    }
    struct sigaction action;
    memset(&action, 0, sizeof action);
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0; /* no SA_RESTART: poll() returns EINTR at once */
    (void)sigaction(SIGINT, &action, NULL);
    (void)sigaction(SIGTERM, &action, NULL);

    for (size_t i = 0; i < count; i++) {
        entries[i] = (loop_node){.node = nodes[i], .can = cans[i], .name = names[i], .filtered_count = SIZE_MAX,
                                 .reported = co_node_state(nodes[i])};
        if (verbose) {
            fprintf(stderr, "%s: node %u %s\n", names[i], nodes[i]->nmt.node_id, state_name(entries[i].reported));
        }
    }
    co_time_us last_us = host_monotonic_us();
    int status = 0;
    while (!stop_requested && (status == 0)) {
        co_time_us now_us = host_monotonic_us();
        uint32_t elapsed = clamp_elapsed(now_us - last_us);
        last_us = now_us;
        uint32_t next_us = UINT32_MAX;
        for (size_t i = 0; i < count; i++) {
            update_filter(entries[i].node, entries[i].can, entries[i].filtered, &entries[i].filtered_count);
            uint32_t node_next = UINT32_MAX;
            co_node_process(entries[i].node, elapsed, &node_next);
            next_us = (node_next < next_us) ? node_next : next_us;
            watched[i] = (struct pollfd){.fd = entries[i].can->socket_fd, .events = POLLIN, .revents = 0};
        }
        /* round up so we never wake just before the deadline; wake at least once a second */
        int timeout_ms = (next_us >= 1000000u) ? 1000 : (int)((next_us + 999u) / 1000u);
        int ready = poll(watched, (nfds_t)count, timeout_ms);
        if (ready < 0) {
            if (errno == EINTR) {
                continue;
            }
            fprintf(stderr, "%s: poll: %s\n", names[0], strerror(errno));
            status = 1;
            break;
        }
        /* bring the nodes' timers up to now before they see the frames (deadlines, SYNC window) */
        now_us = host_monotonic_us();
        elapsed = clamp_elapsed(now_us - last_us);
        last_us = now_us;
        for (size_t i = 0; (i < count) && (status == 0); i++) {
            loop_node *entry = &entries[i];
            uint32_t ignored = UINT32_MAX;
            co_node_process(entry->node, elapsed, &ignored);
            short revents = watched[i].revents;
            if ((ready > 0) && ((revents & (POLLERR | POLLHUP | POLLNVAL)) != 0)) {
                fprintf(stderr, "%s: CAN socket error (interface down?)\n", entry->name);
                status = 1;
            } else if ((ready > 0) && ((revents & POLLIN) != 0)) {
                status = drain(entry);
            }
            if (verbose && (co_node_state(entry->node) != entry->reported)) {
                entry->reported = co_node_state(entry->node);
                fprintf(stderr, "%s: %s\n", entry->name, state_name(entry->reported));
            }
        }
    }
    if (verbose) {
        for (size_t i = 0; i < count; i++) {
            const co_node *node = entries[i].node;
            fprintf(stderr, "%s: exiting; tx_overflow=%u rx_malformed=%u pdo_mapping=%u emcy_lost=%u\n",
                    entries[i].name, (unsigned)node->err.tx_overflow, (unsigned)node->err.rx_malformed,
                    (unsigned)node->err.pdo_mapping, (unsigned)node->emcy.lost);
        }
    }
    return status;
}
