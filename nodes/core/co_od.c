#include "co_od.h"

#include <string.h>

/* Binary search of one sorted table. */
static int find_in(const co_od_entry *entries, size_t count, uint16_t index, uint8_t sub, const co_od_entry **entry)
{
    uint32_t key = ((uint32_t)index << 8) | sub;
    size_t low = 0;
    size_t high = count;
    while (low < high) {
        size_t middle = low + ((high - low) / 2u);
        const co_od_entry *candidate = &entries[middle];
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
    if (((low < count) && (entries[low].index == index)) || ((low > 0u) && (entries[low - 1u].index == index))) {
        return CO_ERR_OD_NO_SUB;
    }
    return CO_ERR_OD_NO_OBJECT;
}

int co_od_find(const co_od *od, uint16_t index, uint8_t sub, const co_od_entry **entry)
{
    if ((od == NULL) || (entry == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    int result = find_in(od->entries, od->entry_count, index, sub, entry);
    if ((result == CO_ERR_OD_NO_OBJECT) && (index < 0x2000u)) { /* an object is in one table, never both */
        result = find_in(od->comm_entries, od->comm_entry_count, index, sub, entry);
    }
    return result;
}

void *co_od_data(const co_od *od, const co_od_entry *entry)
{
    if ((entry->attributes & CO_OD_IN_COMM) != 0u) {
        return (uint8_t *)od->comm + (uintptr_t)entry->location;
    }
    return entry->location;
}

uint16_t co_od_count(const co_od *od)
{
    return (uint16_t)(od->comm_entry_count + od->entry_count);
}

const co_od_entry *co_od_entry_at(const co_od *od, uint16_t position)
{
    return (position < od->comm_entry_count) ? &od->comm_entries[position]
                                             : &od->entries[position - od->comm_entry_count];
}

bool co_od_is_bytes(const co_od_entry *entry)
{
    return (entry->type == CO_OD_VISIBLE_STRING) || (entry->type == CO_OD_OCTET_STRING) ||
           (entry->type == CO_OD_DOMAIN);
}

uint16_t co_od_position(const co_od *od, const co_od_entry *entry)
{
    /* compared as integers: entry is in one of two arrays, and C orders pointers only within one */
    uintptr_t at = (uintptr_t)entry, comm = (uintptr_t)od->comm_entries;
    if ((at >= comm) && (at < comm + (uintptr_t)od->comm_entry_count * sizeof *entry)) {
        return (uint16_t)((at - comm) / sizeof *entry);
    }
    return (uint16_t)(od->comm_entry_count + (at - (uintptr_t)od->entries) / sizeof *entry);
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

int co_od_read(const co_od *od, const co_od_entry *entry, uint8_t *buffer, size_t capacity, size_t *length)
{
    if ((od == NULL) || (entry == NULL) || (buffer == NULL) || (length == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    if (capacity < entry->size) {
        return CO_ERR_OD_LENGTH;
    }
    const void *data = co_od_data(od, entry);
    if (co_od_is_bytes(entry)) {
        memcpy(buffer, data, entry->size);
    } else {
        uint64_t bits = load_native(data, entry->size);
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
        memcpy(co_od_data(od, entry), data, length);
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
    store_native(co_od_data(od, entry), entry->size, bits);
    return CO_OK;
}

void co_od_restore_defaults(const co_od *od, uint16_t first_index, uint16_t last_index, uint8_t node_id)
{
    if ((od == NULL) || (od->defaults == NULL) || (od->comm_defaults == NULL)) {
        return;
    }
    uint16_t count = co_od_count(od);
    for (uint16_t i = 0; i < count; i++) {
        const co_od_entry *entry = co_od_entry_at(od, i);
        if ((entry->index < first_index) || (entry->index > last_index) ||
            ((entry->attributes & CO_OD_CONSTANT) != 0u)) {
            continue;
        }
        /* A communication entry's default sits at its offset in od->comm_defaults; every other
         * non-constant entry points into od->ram, its default at the same offset in od->defaults
         * (both are the same generated struct). */
        void *data = co_od_data(od, entry);
        const uint8_t *from;
        if ((entry->attributes & CO_OD_IN_COMM) != 0u) {
            from = (const uint8_t *)od->comm_defaults + (uintptr_t)entry->location;
        } else {
            from = (const uint8_t *)od->defaults + ((const uint8_t *)data - (const uint8_t *)od->ram);
        }
        memcpy(data, from, entry->size);
        if ((entry->attributes & CO_OD_NODE_ID) != 0u) {
            store_native(data, entry->size, load_native(data, entry->size) + node_id);
        }
    }
}
