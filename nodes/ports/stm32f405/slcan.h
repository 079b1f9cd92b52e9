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
 *
 * And two from the bridge to the image, the receive time stamp (ORAC's extension; line_clock.h turns it
 * into the image's time): a frame line may carry, after its data, 8 hex digits more, the time the bridge's
 * SocketCAN socket received the frame (python-can's msg.timestamp) in microseconds modulo 2^32
 * ("t0801" "01" "0012D687": a SYNC with counter 1 received at 1234567 us); the DLC says where the data
 * ends, so the stamp is unambiguous, and a line without it (python-can's own slcan interface, any
 * other SLCAN tool) is taken as before. A line of any other length is rejected, as is a non-hex
 * stamp. "z" and 8 hex digits is the bridge's clock at the moment it wrote the line: no frame, no
 * reply, only a sample for the image's estimate of the bridge's clock.
 */
#ifndef ORAC_SLCAN_H
#define ORAC_SLCAN_H

#include <stdbool.h>
#include <stddef.h>

#include "co_types.h"

#define SLCAN_LINE_MAX 40u      /* 'T' + 8 id + 1 dlc + 16 data + 8 stamp + '\r' = 35 */
#define SLCAN_STAMP_DIGITS 8u
#define SLCAN_FRAME_TEXT_MAX 24 /* 't' + 3 + 1 + 16 + '\r' + NUL */

typedef enum slcan_event {
    SLCAN_NONE = 0,    /* line not complete */
    SLCAN_FRAME,       /* a standard data frame: *frame (and parser->stamped, parser->stamp_us) */
    SLCAN_CLOCK,       /* a "z" line: the bridge's clock in parser->stamp_us, nothing to reply */
    SLCAN_REPLY,       /* a command: send reply[] */
    SLCAN_REJECTED     /* malformed line, or a frame this node cannot take (extended, remote): BEL replied */
} slcan_event;

typedef struct slcan_parser {
    char line[SLCAN_LINE_MAX];
    size_t length;
    bool overlong;
    bool open; /* 'O' (or 'L') received, 'C' not since */
    bool stamped;      /* after SLCAN_FRAME: the line carried the bridge's receive time */
    uint32_t stamp_us; /* after SLCAN_FRAME (if stamped) or SLCAN_CLOCK: the bridge's time, us modulo 2^32 */
} slcan_parser;

void slcan_init(slcan_parser *parser);
/* Feed one character; on SLCAN_REPLY/SLCAN_REJECTED `reply` holds a NUL-terminated answer (<= 8 chars). */
slcan_event slcan_feed(slcan_parser *parser, char c, co_frame *frame, char reply[8]);
/* Whether `c`, fed next, is the first character of a line (the instant line_clock.h samples). */
bool slcan_line_starts(const slcan_parser *parser, char c);
/* "tIIIL<data>\r" for `frame`, NUL-terminated; returns its length (without NUL). */
size_t slcan_format(const co_frame *frame, char text[SLCAN_FRAME_TEXT_MAX]);

#endif /* ORAC_SLCAN_H */
