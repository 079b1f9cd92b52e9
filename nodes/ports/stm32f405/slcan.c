/* SLCAN framing: see slcan.h. */
#include "slcan.h"

#include <string.h>

static int hex_value(char c)
{
    if ((c >= '0') && (c <= '9')) return c - '0';
    if ((c >= 'A') && (c <= 'F')) return c - 'A' + 10;
    if ((c >= 'a') && (c <= 'f')) return c - 'a' + 10;
    return -1;
}

static bool hex_field(const char *text, size_t digits, uint32_t *value)
{
    *value = 0;
    for (size_t i = 0; i < digits; i++) {
        int v = hex_value(text[i]);
        if (v < 0) {
            return false;
        }
        *value = (*value << 4) | (uint32_t)v;
    }
    return true;
}

void slcan_init(slcan_parser *parser) { memset(parser, 0, sizeof *parser); }

static slcan_event reply_with(char reply[8], const char *text, slcan_event event)
{
    size_t n = strlen(text);
    memcpy(reply, text, n + 1u);
    return event;
}

static slcan_event line_done(slcan_parser *parser, co_frame *frame, char reply[8])
{
    const char *line = parser->line;
    size_t length = parser->length;
    if (length == 0u) {
        return reply_with(reply, "\r", SLCAN_REPLY); /* an empty line: python-can's flush */
    }
    switch (line[0]) {
    case 't': {
        uint32_t id = 0;
        uint32_t dlc = 0;
        if ((length < 5u) || !hex_field(&line[1], 3, &id) || (id > 0x7FFu) || !hex_field(&line[4], 1, &dlc) ||
            (dlc > 8u) || ((length != 5u + 2u * dlc) && (length != 5u + 2u * dlc + SLCAN_STAMP_DIGITS))) {
            return reply_with(reply, "\a", SLCAN_REJECTED);
        }
        bool stamped = (length == 5u + 2u * dlc + SLCAN_STAMP_DIGITS);
        uint32_t stamp = 0;
        if (stamped && !hex_field(&line[5u + 2u * dlc], SLCAN_STAMP_DIGITS, &stamp)) {
            return reply_with(reply, "\a", SLCAN_REJECTED);
        }
        frame->id = (uint16_t)id;
        frame->length = (uint8_t)dlc;
        memset(frame->data, 0, sizeof frame->data);
        for (uint32_t i = 0; i < dlc; i++) {
            uint32_t byte = 0;
            if (!hex_field(&line[5u + 2u * i], 2, &byte)) {
                return reply_with(reply, "\a", SLCAN_REJECTED);
            }
            frame->data[i] = (uint8_t)byte;
        }
        parser->stamped = stamped;
        parser->stamp_us = stamp;
        return SLCAN_FRAME;
    }
    case 'z': {
        uint32_t clock = 0;
        if ((length != 1u + SLCAN_STAMP_DIGITS) || !hex_field(&line[1], SLCAN_STAMP_DIGITS, &clock)) {
            return reply_with(reply, "\a", SLCAN_REJECTED);
        }
        parser->stamp_us = clock;
        return SLCAN_CLOCK;
    }
    case 'O':
    case 'L':
        parser->open = true;
        return reply_with(reply, "\r", SLCAN_REPLY);
    case 'C':
        parser->open = false;
        return reply_with(reply, "\r", SLCAN_REPLY);
    case 'S':
    case 's':
    case 'Z':
    case 'M':
    case 'm':
    case 'X':
        return reply_with(reply, "\r", SLCAN_REPLY); /* bit rate, time stamps, acceptance: the bridge's */
    case 'V':
        return reply_with(reply, "V0101\r", SLCAN_REPLY);
    case 'N':
        return reply_with(reply, "NORAC\r", SLCAN_REPLY);
    case 'F':
        return reply_with(reply, "F00\r", SLCAN_REPLY);
    default:
        return reply_with(reply, "\a", SLCAN_REJECTED); /* extended/remote/FD frames, unknown commands */
    }
}

slcan_event slcan_feed(slcan_parser *parser, char c, co_frame *frame, char reply[8])
{
    if ((c == '\r') || (c == '\n')) {
        if ((c == '\n') && (parser->length == 0u) && !parser->overlong) {
            return SLCAN_NONE; /* the \n of a \r\n pair */
        }
        slcan_event event = parser->overlong ? reply_with(reply, "\a", SLCAN_REJECTED)
                                             : line_done(parser, frame, reply);
        parser->length = 0;
        parser->overlong = false;
        return event;
    }
    if (parser->length >= SLCAN_LINE_MAX) {
        parser->overlong = true;
        return SLCAN_NONE;
    }
    parser->line[parser->length++] = c;
    return SLCAN_NONE;
}

bool slcan_line_starts(const slcan_parser *parser, char c)
{
    return (parser->length == 0u) && !parser->overlong && (c != '\r') && (c != '\n');
}

size_t slcan_format(const co_frame *frame, char text[SLCAN_FRAME_TEXT_MAX])
{
    static const char digits[] = "0123456789ABCDEF";
    uint8_t length = (frame->length > 8u) ? 8u : frame->length;
    size_t n = 0;
    text[n++] = 't';
    text[n++] = digits[(frame->id >> 8) & 0x7u];
    text[n++] = digits[(frame->id >> 4) & 0xFu];
    text[n++] = digits[frame->id & 0xFu];
    text[n++] = digits[length];
    for (uint8_t i = 0; i < length; i++) {
        text[n++] = digits[frame->data[i] >> 4];
        text[n++] = digits[frame->data[i] & 0xFu];
    }
    text[n++] = '\r';
    text[n] = '\0';
    return n;
}
