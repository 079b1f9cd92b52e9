#include "host_port.h"

static int can_send(void *context, const co_frame *frame)
{
    return host_can_send(&((host_port *)context)->can, frame);
}

static int nv_read(void *context, uint32_t offset, void *buffer, size_t size)
{
    return host_nv_read(&((host_port *)context)->nv, offset, buffer, size);
}

static int nv_write(void *context, uint32_t offset, const void *data, size_t size)
{
    return host_nv_write(&((host_port *)context)->nv, offset, data, size);
}

co_port host_port_interface(host_port *port)
{
    co_port interface = {.context = port, .can_send = can_send, .nv_read = nv_read, .nv_write = nv_write};
    return interface;
}
