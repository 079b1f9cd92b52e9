/*
 * ORAC host port: the co_port of a host-built node (SocketCAN + file NV).
 */
#ifndef ORAC_HOST_PORT_H
#define ORAC_HOST_PORT_H

#include "host_can.h"
#include "host_nv.h"
#include "port.h"

typedef struct host_port {
    host_can can;
    host_nv nv;
} host_port;

/* The co_port whose hooks all take `port` as context. */
co_port host_port_interface(host_port *port);

#endif /* ORAC_HOST_PORT_H */
