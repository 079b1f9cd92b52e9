#include "co_emcy.h"

#include <string.h>

void co_emcy_init(co_emcy *emcy, co_communication *communication)
{
    memset(emcy, 0, sizeof *emcy);
    emcy->communication = communication;
}

static uint8_t class_bit(uint16_t code)
{
    switch (code >> 12) {
    case 0x2u: return 0x02u;
    case 0x3u: return 0x04u;
    case 0x4u: return 0x08u;
    case 0x8u: return 0x10u;
    case 0xFu: return 0x80u;
    default: return 0x00u;
    }
}

static uint8_t error_register(const co_emcy *emcy)
{
    uint8_t value = 0;
    for (uint8_t i = 0; i < CO_EMCY_CONDITIONS; i++) {
        if ((emcy->active & (1u << i)) != 0u) {
            value = (uint8_t)(value | 0x01u | class_bit(emcy->code[i]));
        }
    }
    return value;
}

static void enqueue(co_emcy *emcy, uint16_t code, uint32_t info)
{
    if (emcy->count >= CO_EMCY_QUEUE) {
        emcy->lost++;
        return;
    }
    co_frame *frame = &emcy->queue[(emcy->head + emcy->count) % CO_EMCY_QUEUE];
    frame->length = 8;
    frame->data[0] = (uint8_t)code;
    frame->data[1] = (uint8_t)(code >> 8);
    frame->data[2] = emcy->communication->error_register;
    frame->data[3] = (uint8_t)info;
    frame->data[4] = (uint8_t)(info >> 8);
    frame->data[5] = (uint8_t)(info >> 16);
    frame->data[6] = (uint8_t)(info >> 24);
    frame->data[7] = 0;
    emcy->count++;
}

int co_emcy_raise(co_emcy *emcy, uint8_t condition, uint16_t code, uint32_t info)
{
    if (condition >= CO_EMCY_CONDITIONS) {
        return CO_ERR_ARGUMENT;
    }
    uint16_t bit = (uint16_t)(1u << condition);
    if ((emcy->active & bit) != 0u) {
        return 0;
    }
    emcy->active |= bit;
    emcy->code[condition] = code;
    co_communication *c = emcy->communication;
    c->error_register = error_register(emcy);
    memmove(&c->error_field[1], &c->error_field[0], (CO_ERROR_HISTORY - 1u) * sizeof c->error_field[0]);
    c->error_field[0] = (uint32_t)code | ((info & 0xFFFFu) << 16);
    if (c->error_count < CO_ERROR_HISTORY) {
        c->error_count++;
    }
    enqueue(emcy, code, info);
    return 1;
}

int co_emcy_clear(co_emcy *emcy, uint8_t condition)
{
    if (condition >= CO_EMCY_CONDITIONS) {
        return CO_ERR_ARGUMENT;
    }
    uint16_t bit = (uint16_t)(1u << condition);
    if ((emcy->active & bit) == 0u) {
        return 0;
    }
    emcy->active &= (uint16_t)~bit;
    emcy->communication->error_register = error_register(emcy);
    if (emcy->active == 0u) {
        enqueue(emcy, CO_EMCY_CODE_RESET, 0);
    }
    return 1;
}

bool co_emcy_active(const co_emcy *emcy, uint8_t condition)
{
    return (condition < CO_EMCY_CONDITIONS) && ((emcy->active & (1u << condition)) != 0u);
}

bool co_emcy_process(co_emcy *emcy, bool may_send, uint32_t elapsed_us, uint32_t *next_us, co_frame *frame)
{
    emcy->inhibit_us = (elapsed_us >= emcy->inhibit_us) ? 0u : (emcy->inhibit_us - elapsed_us);
    if ((emcy->count == 0u) || !may_send) {
        return false;
    }
    if (emcy->inhibit_us > 0u) {
        if ((next_us != NULL) && (emcy->inhibit_us < *next_us)) {
            *next_us = emcy->inhibit_us;
        }
        return false;
    }
    *frame = emcy->queue[emcy->head];
    frame->id = (uint16_t)(emcy->communication->emcy_cob_id & 0x7FFu);
    emcy->head = (uint8_t)((emcy->head + 1u) % CO_EMCY_QUEUE);
    emcy->count--;
    emcy->inhibit_us = (uint32_t)emcy->communication->emcy_inhibit_time_100us * 100u;
    if ((emcy->count > 0u) && (next_us != NULL)) {
        *next_us = (emcy->inhibit_us < *next_us) ? emcy->inhibit_us : *next_us;
    }
    return true;
}

int co_emcy_check_write(co_emcy *emcy, uint16_t index, uint32_t value)
{
    co_communication *comm = emcy->communication;
    if (index == 0x1003u) {
        if (value != 0u) {
            return CO_ERR_OD_VALUE_INVALID;
        }
        memset(comm->error_field, 0, sizeof comm->error_field);
        comm->error_count = 0;
        return CO_WRITE_HANDLED;
    }
    if (index == 0x1014u) {
        return ((value & 0x7FFFF800u) != 0u) ? CO_ERR_OD_VALUE_INVALID : CO_OK;
    }
    return CO_OK;
}

int co_emcy_check_read(const co_emcy *emcy, uint16_t index, uint8_t sub)
{
    return ((index == 0x1003u) && (sub > emcy->communication->error_count)) ? CO_ERR_NO_DATA : CO_OK;
}
