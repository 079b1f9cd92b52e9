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

int host_loop_run(co_node *node, host_can *can, const char *name, bool verbose)
{
    struct sigaction action;
    memset(&action, 0, sizeof action);
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0; /* no SA_RESTART: poll() returns EINTR at once */
    (void)sigaction(SIGINT, &action, NULL);
    (void)sigaction(SIGTERM, &action, NULL);

    uint16_t filtered[CO_NODE_MAX_RX_IDS];
    size_t filtered_count = SIZE_MAX;
    co_nmt_state reported = co_node_state(node);
    if (verbose) {
        fprintf(stderr, "%s: node %u %s\n", name, node->nmt.node_id, state_name(reported));
    }
    co_time_us last_us = host_monotonic_us();
    int status = 0;
    while (!stop_requested) {
        update_filter(node, can, filtered, &filtered_count);
        co_time_us now_us = host_monotonic_us();
        uint64_t elapsed = now_us - last_us;
        last_us = now_us;
        uint32_t next_us = UINT32_MAX;
        co_node_process(node, (elapsed > UINT32_MAX) ? UINT32_MAX : (uint32_t)elapsed, &next_us);
        /* round up so we never wake just before the deadline; wake at least once a second */
        int timeout_ms = (next_us >= 1000000u) ? 1000 : (int)((next_us + 999u) / 1000u);
        struct pollfd watched = {.fd = can->socket_fd, .events = POLLIN, .revents = 0};
        int ready = poll(&watched, 1, timeout_ms);
        if (ready < 0) {
            if (errno == EINTR) {
                continue;
            }
            fprintf(stderr, "%s: poll: %s\n", name, strerror(errno));
            status = 1;
            break;
        }
        if ((ready > 0) && ((watched.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0)) {
            fprintf(stderr, "%s: CAN socket error (interface down?)\n", name);
            status = 1;
            break;
        }
        /* bring the node's timers up to now before it sees the frames (deadlines, SYNC window) */
        now_us = host_monotonic_us();
        elapsed = now_us - last_us;
        last_us = now_us;
        co_node_process(node, (elapsed > UINT32_MAX) ? UINT32_MAX : (uint32_t)elapsed, &next_us);
        if ((ready > 0) && ((watched.revents & POLLIN) != 0)) {
            /* drain what is queued, so a burst does not wait a poll() round each */
            for (int burst = 0; burst < 64; burst++) {
                co_frame frame;
                co_time_us rx_time_us = 0;
                int got = host_can_receive(can, &frame, &rx_time_us);
                if (got < 0) {
                    fprintf(stderr, "%s: CAN receive: %s\n", name, strerror(errno));
                    status = 1;
                    break;
                }
                if (got == 0) {
                    break;
                }
                (void)co_node_receive(node, &frame, rx_time_us);
            }
            if (status != 0) {
                break;
            }
        }
        if (verbose && (co_node_state(node) != reported)) {
            reported = co_node_state(node);
            fprintf(stderr, "%s: %s\n", name, state_name(reported));
        }
    }
    if (verbose) {
        fprintf(stderr, "%s: exiting; tx_overflow=%u rx_malformed=%u pdo_mapping=%u emcy_lost=%u\n", name,
                (unsigned)node->err.tx_overflow, (unsigned)node->err.rx_malformed, (unsigned)node->err.pdo_mapping,
                (unsigned)node->emcy.lost);
    }
    return status;
}
