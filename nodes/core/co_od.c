#include "co_od.h"

#include <string.h>

int co_od_find(const co_od *od, uint16_t index, uint8_t sub, const co_od_entry **entry)
{
    if ((od == NULL) || (entry == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    uint32_t key = ((uint32_t)index << 8) | sub;
    size_t low = 0;
    size_t high = od->entry_count;
    while (low < high) {
        size_t middle = low + ((high - low) / 2u);
        const co_od_entry *candidate = &od->entries[middle];
        uint32_t candidate_key = ((uint32_t)candidate->index << 8) | candidate->sub;
        if (candidate_key == key) {
            *entry = candidate;
            return CO_OK;
        }
        if (candidate_key < key) {
            low = middle + 1u;
        } else {
            high = middle;
        }
    }
    /* `low` is the insertion point: a neighbour with the same index means
     * the object exists and only the subindex is missing. */
    if (((low < od->entry_count) && (od->entries[low].index == index)) ||
        ((low > 0u) && (od->entries[low - 1u].index == index))) {
        return CO_ERR_OD_NO_SUB;
    }
    return CO_ERR_OD_NO_OBJECT;
}

bool co_od_is_bytes(const co_od_entry *entry)
{
    return (entry->type == CO_OD_VISIBLE_STRING) || (entry->type == CO_OD_OCTET_STRING) ||
           (entry->type == CO_OD_DOMAIN);
}

uint16_t co_od_position(const co_od *od, const co_od_entry *entry)
{
    return (uint16_t)(entry - od->entries);
}

/* Native value of a numeric entry as raw bits (integers and reals alike). */
static uint64_t load_native(const void *data, size_t size)
{
    switch (size) {
    case 1: { uint8_t v; memcpy(&v, data, 1); return v; }
    case 2: { uint16_t v; memcpy(&v, data, 2); return v; }
    case 4: { uint32_t v; memcpy(&v, data, 4); return v; }
    default: { uint64_t v; memcpy(&v, data, 8); return v; }
    }
}

static void store_native(void *data, size_t size, uint64_t bits)
{
    switch (size) {
    case 1: { uint8_t v = (uint8_t)bits; memcpy(data, &v, 1); break; }
    case 2: { uint16_t v = (uint16_t)bits; memcpy(data, &v, 2); break; }
    case 4: { uint32_t v = (uint32_t)bits; memcpy(data, &v, 4); break; }
    default: { memcpy(data, &bits, 8); break; }
    }
}

int co_od_read(const co_od_entry *entry, uint8_t *buffer, size_t capacity, size_t *length)
{
    if ((entry == NULL) || (buffer == NULL) || (length == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    if (capacity < entry->size) {
        return CO_ERR_OD_LENGTH;
    }
    if (co_od_is_bytes(entry)) {
        memcpy(buffer, entry->data, entry->size);
    } else {
        uint64_t bits = load_native(entry->data, entry->size);
        for (size_t i = 0; i < entry->size; i++) {
            buffer[i] = (uint8_t)(bits >> (8u * i));
        }
    }
    *length = entry->size;
    return CO_OK;
}

/* Three-way comparison of two native values of the entry's type. */
static int compare(uint8_t type, size_t size, uint64_t a_bits, uint64_t b_bits)
{
    switch (type) {
    case CO_OD_INTEGER8:
    case CO_OD_INTEGER16:
    case CO_OD_INTEGER32:
    case CO_OD_INTEGER64: {
        /* sign-extend from `size` bytes */
        unsigned shift = 64u - (8u * (unsigned)size);
        int64_t a = (int64_t)(a_bits << shift) >> shift;
        int64_t b = (int64_t)(b_bits << shift) >> shift;
        return (a < b) ? -1 : ((a > b) ? 1 : 0);
    }
    case CO_OD_REAL32: {
        float a;
        float b;
        uint32_t a32 = (uint32_t)a_bits;
        uint32_t b32 = (uint32_t)b_bits;
        memcpy(&a, &a32, 4);
        memcpy(&b, &b32, 4);
        return (a < b) ? -1 : ((a > b) ? 1 : 0);
    }
    case CO_OD_REAL64: {
        double a;
        double b;
        memcpy(&a, &a_bits, 8);
        memcpy(&b, &b_bits, 8);
        return (a < b) ? -1 : ((a > b) ? 1 : 0);
    }
    default:
        return (a_bits < b_bits) ? -1 : ((a_bits > b_bits) ? 1 : 0);
    }
}

static bool is_nan(uint8_t type, uint64_t bits)
{
    if (type == CO_OD_REAL32) {
        float v;
        uint32_t b32 = (uint32_t)bits;
        memcpy(&v, &b32, 4);
        return v != v;
    }
    if (type == CO_OD_REAL64) {
        double v;
        memcpy(&v, &bits, 8);
        return v != v;
    }
    return false;
}

int co_od_write(const co_od *od, const co_od_entry *entry, const uint8_t *data, size_t length)
{
    if ((od == NULL) || (entry == NULL) || ((data == NULL) && (length > 0u))) {
        return CO_ERR_ARGUMENT;
    }
    if (co_od_is_bytes(entry)) {
        if (length != entry->size) {
            return (length > entry->size) ? CO_ERR_OD_LENGTH_HIGH : CO_ERR_OD_LENGTH_LOW;
        }
        memcpy(entry->data, data, length);
        return CO_OK;
    }
    if (length != entry->size) {
        return CO_ERR_OD_LENGTH;
    }
    uint64_t bits = 0;
    for (size_t i = 0; i < length; i++) {
        bits |= (uint64_t)data[i] << (8u * i);
    }
    if (is_nan(entry->type, bits) || ((entry->type == CO_OD_BOOLEAN) && (bits > 1u))) {
        return CO_ERR_OD_VALUE_INVALID;
    }
    if ((entry->limits != 0u) && (od->limits != NULL)) {
        const co_od_limits *limits = &od->limits[entry->limits - 1u];
        if ((limits->min != NULL) &&
            (compare(entry->type, entry->size, bits, load_native(limits->min, entry->size)) < 0)) {
            return CO_ERR_OD_VALUE_LOW;
        }
        if ((limits->max != NULL) &&
            (compare(entry->type, entry->size, bits, load_native(limits->max, entry->size)) > 0)) {
            return CO_ERR_OD_VALUE_HIGH;
        }
    }
    store_native(entry->data, entry->size, bits);
    return CO_OK;
}

void co_od_restore_defaults(const co_od *od, uint16_t first_index, uint16_t last_index, uint8_t node_id)
{
    if ((od == NULL) || (od->defaults == NULL)) {
        return;
    }
    for (uint16_t i = 0; i < od->entry_count; i++) {
        const co_od_entry *entry = &od->entries[i];
        if ((entry->index < first_index) || (entry->index > last_index) ||
            ((entry->attributes & CO_OD_CONSTANT) != 0u)) {
            continue;
        }
        /* Every non-constant entry points into od->ram; its default sits at
         * the same offset in od->defaults (both are the same generated struct). */
        size_t offset = (size_t)((const uint8_t *)entry->data - (const uint8_t *)od->ram);
        memcpy(entry->data, (const uint8_t *)od->defaults + offset, entry->size);
        if ((entry->attributes & CO_OD_NODE_ID) != 0u) {
            store_native(entry->data, entry->size, load_native(entry->data, entry->size) + node_id);
        }
    }
}
