#include "host_can.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

int host_can_open(host_can *can, const char *interface, char *message, size_t message_size)
{
    can->socket_fd = -1;
    can->tx_dropped = 0;
    if (strlen(interface) >= IFNAMSIZ) {
        snprintf(message, message_size, "CAN interface name '%s' is too long", interface);
        return CO_ERR_ARGUMENT;
    }
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        snprintf(message, message_size, "cannot open a SocketCAN socket (%s); is the 'can' module loaded?",
                 strerror(errno));
        return CO_ERR_ARGUMENT;
    }
    unsigned int index = if_nametoindex(interface);
    if (index == 0u) {
        snprintf(message, message_size, "CAN interface '%s' does not exist (try: ip link add dev %s type vcan)",
                 interface, interface);
        close(fd);
        return CO_ERR_ARGUMENT;
    }
    int on = 1;
    if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
        snprintf(message, message_size, "SO_TIMESTAMPNS on '%s': %s", interface, strerror(errno));
        close(fd);
        return CO_ERR_ARGUMENT;
    }
    struct sockaddr_can address;
    memset(&address, 0, sizeof address);
    address.can_family = AF_CAN;
    address.can_ifindex = (int)index;
    if (bind(fd, (struct sockaddr *)&address, sizeof address) != 0) {
        snprintf(message, message_size, "cannot bind to CAN interface '%s': %s", interface, strerror(errno));
        close(fd);
        return CO_ERR_ARGUMENT;
    }
    can->socket_fd = fd;
    return CO_OK;
}

void host_can_close(host_can *can)
{
    if (can->socket_fd >= 0) {
        close(can->socket_fd);
        can->socket_fd = -1;
    }
}

int host_can_send(void *context, const co_frame *frame)
{
    host_can *can = context;
    struct can_frame raw;
    memset(&raw, 0, sizeof raw);
    raw.can_id = frame->id & CAN_SFF_MASK;
    raw.can_dlc = (frame->length <= 8u) ? frame->length : 8u;
    memcpy(raw.data, frame->data, raw.can_dlc);
    ssize_t written = write(can->socket_fd, &raw, sizeof raw);
    if (written != (ssize_t)sizeof raw) {
        can->tx_dropped++;
        return CO_ERR_TX_FULL;
    }
    return CO_OK;
}

int host_can_receive(host_can *can, co_frame *frame, co_time_us *rx_time_us)
{
    struct can_frame raw;
    char control[CMSG_SPACE(sizeof(struct timespec))];
    struct iovec vector = {.iov_base = &raw, .iov_len = sizeof raw};
    struct msghdr header;
    memset(&header, 0, sizeof header);
    header.msg_iov = &vector;
    header.msg_iovlen = 1;
    header.msg_control = control;
    header.msg_controllen = sizeof control;
    ssize_t received = recvmsg(can->socket_fd, &header, 0);
    if (received < 0) {
        return ((errno == EAGAIN) || (errno == EWOULDBLOCK) || (errno == EINTR)) ? 0 : CO_ERR_FRAME;
    }
    if ((size_t)received < sizeof raw) {
        return 0;
    }
    struct timespec stamp = {0, 0};
    bool stamped = false;
    for (struct cmsghdr *message = CMSG_FIRSTHDR(&header); message != NULL; message = CMSG_NXTHDR(&header, message)) {
        if ((message->cmsg_level == SOL_SOCKET) && (message->cmsg_type == SCM_TIMESTAMPNS)) {
            memcpy(&stamp, CMSG_DATA(message), sizeof stamp);
            stamped = true;
        }
    }
    if (!stamped) {
        (void)clock_gettime(CLOCK_REALTIME, &stamp);
    }
    *rx_time_us = ((co_time_us)stamp.tv_sec * 1000000u) + ((co_time_us)stamp.tv_nsec / 1000u);
    if ((raw.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0u) {
        return 0;
    }
    frame->id = (uint16_t)(raw.can_id & CAN_SFF_MASK);
    frame->length = (raw.can_dlc <= 8u) ? raw.can_dlc : 8u;
    memset(frame->data, 0, sizeof frame->data);
    memcpy(frame->data, raw.data, frame->length);
    return 1;
}

int host_can_receive_many(host_can *can, co_frame frames[], co_time_us rx_times_us[], size_t capacity)
{
    struct can_frame raw[HOST_CAN_BATCH];
    char control[HOST_CAN_BATCH][CMSG_SPACE(sizeof(struct timespec))];
    struct iovec vectors[HOST_CAN_BATCH];
    struct mmsghdr headers[HOST_CAN_BATCH];
    size_t wanted = (capacity < HOST_CAN_BATCH) ? capacity : HOST_CAN_BATCH;
    memset(headers, 0, sizeof headers);
    for (size_t i = 0; i < wanted; i++) {
        vectors[i] = (struct iovec){.iov_base = &raw[i], .iov_len = sizeof raw[i]};
        headers[i].msg_hdr.msg_iov = &vectors[i];
        headers[i].msg_hdr.msg_iovlen = 1;
        headers[i].msg_hdr.msg_control = control[i];
        headers[i].msg_hdr.msg_controllen = sizeof control[i];
    }
    int received = recvmmsg(can->socket_fd, headers, (unsigned)wanted, MSG_DONTWAIT, NULL);
    if (received < 0) {
        return ((errno == EAGAIN) || (errno == EWOULDBLOCK) || (errno == EINTR)) ? 0 : CO_ERR_FRAME;
    }
    int kept = 0;
    for (int i = 0; i < received; i++) {
        if ((headers[i].msg_len < sizeof raw[i]) ||
            ((raw[i].can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0u)) {
            continue; /* not a classic 11-bit data frame: skipped */
        }
        struct timespec stamp = {0, 0};
        bool stamped = false;
        struct msghdr *header = &headers[i].msg_hdr;
        for (struct cmsghdr *message = CMSG_FIRSTHDR(header); message != NULL;
             message = CMSG_NXTHDR(header, message)) {
            if ((message->cmsg_level == SOL_SOCKET) && (message->cmsg_type == SCM_TIMESTAMPNS)) {
                memcpy(&stamp, CMSG_DATA(message), sizeof stamp);
                stamped = true;
            }
        }
        if (!stamped) {
            (void)clock_gettime(CLOCK_REALTIME, &stamp);
        }
        rx_times_us[kept] = ((co_time_us)stamp.tv_sec * 1000000u) + ((co_time_us)stamp.tv_nsec / 1000u);
        co_frame *frame = &frames[kept];
        frame->id = (uint16_t)(raw[i].can_id & CAN_SFF_MASK);
        frame->length = (raw[i].can_dlc <= 8u) ? raw[i].can_dlc : 8u;
        memset(frame->data, 0, sizeof frame->data);
        memcpy(frame->data, raw[i].data, frame->length);
        kept++;
    }
    return kept;
}

int host_can_set_filter(host_can *can, const uint16_t *ids, size_t count)
{
    struct can_filter filters[HOST_CAN_MAX_FILTERS];
    if (count > HOST_CAN_MAX_FILTERS) {
        return CO_ERR_ARGUMENT;
    }
    for (size_t i = 0; i < count; i++) {
        filters[i].can_id = ids[i];
        filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (setsockopt(can->socket_fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                   (socklen_t)(count * sizeof filters[0])) != 0) {
        return CO_ERR_ARGUMENT;
    }
    return CO_OK;
}
