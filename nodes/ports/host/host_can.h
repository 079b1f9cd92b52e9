/*
 * ORAC host port: Linux SocketCAN (raw socket, CAN_RAW).
 *
 * Received frames carry the kernel's reception timestamp (SO_TIMESTAMPNS,
 * CLOCK_REALTIME): that is the host's "latch" of the SYNC instant, taken
 * when the frame arrived, not when this process got round to reading it.
 */
#ifndef ORAC_HOST_CAN_H
#define ORAC_HOST_CAN_H

#include "co_types.h"

#define HOST_CAN_MAX_FILTERS 16

typedef struct host_can {
    int socket_fd;
    uint32_t tx_dropped; /* frames the kernel refused (ENOBUFS ...) */
} host_can;

/*
 * Open a CAN_RAW socket bound to `interface`, with SO_TIMESTAMPNS enabled.
 * On failure returns a negative code and writes a readable reason (naming
 * the interface, e.g. "CAN interface 'vcan0' does not exist") to message.
 */
int host_can_open(host_can *can, const char *interface, char *message, size_t message_size);

void host_can_close(host_can *can);

/* co_port.can_send: non-blocking write; CO_ERR_TX_FULL when the kernel refuses. */
int host_can_send(void *context, const co_frame *frame);

/*
 * Read one frame (the socket must be readable). Returns 1 with *frame and
 * *rx_time_us (kernel timestamp, µs since the Unix epoch) set, 0 when the
 * frame was not a classic 11-bit data frame (skipped), negative on error.
 */
int host_can_receive(host_can *can, co_frame *frame, co_time_us *rx_time_us);

#define HOST_CAN_BATCH 16

/*
 * Read what is queued, up to `capacity` (at most HOST_CAN_BATCH) frames, in one system call (recvmmsg,
 * non-blocking): returns how many classic 11-bit data frames it stored in frames[] with their kernel
 * timestamps (others are skipped), 0 when nothing was queued or only skipped frames, negative on error.
 */
int host_can_receive_many(host_can *can, co_frame frames[], co_time_us rx_times_us[], size_t capacity);

/* Let only these 11-bit identifiers through (kernel filter). Returns 0 or negative. */
int host_can_set_filter(host_can *can, const uint16_t *ids, size_t count);

#endif /* ORAC_HOST_CAN_H */
