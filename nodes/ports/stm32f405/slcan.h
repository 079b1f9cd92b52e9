/*
 * SLCAN (Lawicel ASCII) framing for the emulator port, portable and
 * host-tested: "tIIILDD..\r" carries a standard data frame; commands the
 * python-can slcan interface sends (S<n>, O, C, L, V, N, F, Z) are answered.
 * The parser takes one character at a time (from the USART receive
 * interrupt) and keeps at most one line (SLCAN_LINE_MAX).
 *
 * Two lines of ORAC's own go from the emulator image to its bridge
 * (main_qemu.c, orac/slcan_bridge.py): "A" and three hex digits per COB-ID,
 * the node's acceptance filter; "K" and four hex digits, the count (modulo
 * 0x10000) of lines the image has taken from the line since it started (sent every 8 lines), by
 * which the bridge bounds the frames in flight.
 */
#ifndef ORAC_SLCAN_H
#define ORAC_SLCAN_H

#include <stdbool.h>
#include <stddef.h>

#include "co_types.h"

#define SLCAN_LINE_MAX 32u      /* 'T' + 8 id + 1 dlc + 16 data + '\r' = 27 */
#define SLCAN_FRAME_TEXT_MAX 24 /* 't' + 3 + 1 + 16 + '\r' + NUL */

typedef enum slcan_event {
    SLCAN_NONE = 0,    /* line not complete */
    SLCAN_FRAME,       /* a standard data frame: *frame */
    SLCAN_REPLY,       /* a command: send reply[] */
    SLCAN_REJECTED     /* malformed line, or a frame this node cannot take (extended, remote): BEL replied */
} slcan_event;

typedef struct slcan_parser {
    char line[SLCAN_LINE_MAX];
    size_t length;
    bool overlong;
    bool open; /* 'O' (or 'L') received, 'C' not since */
} slcan_parser;

void slcan_init(slcan_parser *parser);
/* Feed one character; on SLCAN_REPLY/SLCAN_REJECTED `reply` holds a NUL-terminated answer (<= 8 chars). */
slcan_event slcan_feed(slcan_parser *parser, char c, co_frame *frame, char reply[8]);
/* "tIIIL<data>\r" for `frame`, NUL-terminated; returns its length (without NUL). */
size_t slcan_format(const co_frame *frame, char text[SLCAN_FRAME_TEXT_MAX]);

#endif /* ORAC_SLCAN_H */
