#include "co_node.h"

#define COMMUNICATION_FIRST 0x1000u
#define COMMUNICATION_LAST 0x1FFFu
#define APPLICATION_FIRST 0x2000u
#define APPLICATION_LAST 0x9FFFu
#define COB_ID_EXTENDED_BITS 0x3FFFF800u /* bit 29 (29-bit frame) and bits 11..28 */

static void send(co_node *node, const co_frame *frame)
{
    if (node->port.can_send(node->port.context, frame) != CO_OK) {
        node->err.tx_overflow++;
    }
}

static void configure_tpdos(co_node *node)
{
    for (uint8_t i = 0; i < node->tpdo_count; i++) {
        if (co_tpdo_configure(&node->tpdo[i], node->od) != CO_OK) {
            node->err.pdo_mapping++;
        }
    }
}

static void set_state(co_node *node, co_nmt_state previous)
{
    co_nmt_state current = node->nmt.state;
    if (current == previous) {
        return;
    }
    if (current == CO_NMT_OPERATIONAL) {
        configure_tpdos(node); /* restarts every TPDO's SYNC count */
    }
    co_frame frame;
    if (co_heartbeat_process(&node->heartbeat, current, 0, NULL, &frame)) {
        send(node, &frame);
    }
    if (node->hooks.on_state != NULL) {
        node->hooks.on_state(node->hooks.context, node, previous, current);
    }
}

/* TPDO number (1..4) of a PDO parameter index, 0 if none. */
static uint8_t tpdo_number(uint16_t index, uint16_t base)
{
    return ((index >= base) && (index < (base + CO_NODE_MAX_TPDO))) ? (uint8_t)(index - base + 1u) : 0u;
}

static uint32_t le32(const uint8_t *data, size_t length)
{
    uint32_t value = 0;
    for (size_t i = 0; i < length; i++) {
        value |= (uint32_t)data[i] << (8u * i);
    }
    return value;
}

/* CiA 301 rules the dictionary's min/max cannot express. */
static int validate_write(void *context, const co_od_entry *entry, const uint8_t *data, size_t length)
{
    co_node *node = context;
    uint32_t value = le32(data, length);
    if ((entry->index == 0x1005u) && (entry->sub == 0u)) {
        /* this node is a SYNC consumer only; 29-bit identifiers are not used */
        return ((value & (CO_SYNC_GENERATE_BIT | COB_ID_EXTENDED_BITS)) != 0u) ? CO_ERR_OD_VALUE_INVALID : CO_OK;
    }
    uint8_t number = tpdo_number(entry->index, 0x1800u);
    if ((number != 0u) && (number <= node->tpdo_count)) {
        const co_tpdo *tpdo = &node->tpdo[number - 1u];
        if (entry->sub == 1u) {
            uint32_t current = *tpdo->cob_id;
            bool current_valid = (current & CO_PDO_COB_ID_INVALID_BIT) == 0u;
            bool next_valid = (value & CO_PDO_COB_ID_INVALID_BIT) == 0u;
            if ((value & COB_ID_EXTENDED_BITS) != 0u) {
                return CO_ERR_OD_VALUE_INVALID;
            }
            /* CiA 301 §7.5.2.35: the identifier may change only while the PDO is invalid */
            if (current_valid && next_valid && ((value & 0x7FFu) != (current & 0x7FFu))) {
                return CO_ERR_OD_VALUE_INVALID;
            }
        }
        if ((entry->sub == 2u) && ((value < 1u) || (value > 240u))) {
            return CO_ERR_OD_VALUE_INVALID; /* only synchronous types 1..240 in this milestone */
        }
        return CO_OK;
    }
    number = tpdo_number(entry->index, 0x1A00u);
    if ((number != 0u) && (number <= node->tpdo_count)) {
        const co_tpdo *tpdo = &node->tpdo[number - 1u];
        uint32_t words[CO_TPDO_MAX_MAPPED];
        uint8_t count = (entry->sub == 0u) ? (uint8_t)value : *tpdo->mapped_count;
        if (count > CO_TPDO_MAX_MAPPED) {
            return CO_ERR_OD_VALUE_HIGH;
        }
        for (uint8_t i = 0; i < count; i++) {
            if (tpdo->mapping[i] == NULL) {
                return CO_ERR_OD_VALUE_HIGH;
            }
            words[i] = ((entry->sub != 0u) && (entry->sub == (uint8_t)(i + 1u))) ? value : *tpdo->mapping[i];
        }
        if ((entry->sub != 0u) && (entry->sub > count) && (co_tpdo_check_mapping(node->od, &value, 1) != CO_OK)) {
            return CO_ERR_PDO_MAPPING;
        }
        return co_tpdo_check_mapping(node->od, words, count);
    }
    return CO_OK;
}

static void written(void *context, const co_od_entry *entry)
{
    co_node *node = context;
    uint8_t number = tpdo_number(entry->index, 0x1800u);
    if (number == 0u) {
        number = tpdo_number(entry->index, 0x1A00u);
    }
    if ((number != 0u) && (number <= node->tpdo_count) &&
        (co_tpdo_configure(&node->tpdo[number - 1u], node->od) != CO_OK)) {
        node->err.pdo_mapping++;
    }
}

static void reset_communication(co_node *node)
{
    const co_od *od = node->od;
    co_od_restore_defaults(od, COMMUNICATION_FIRST, COMMUNICATION_LAST);
    uint8_t node_id = node->nmt.node_id;
    (void)co_nmt_init(&node->nmt, node_id);

    node->tpdo_count = 0;
    for (uint8_t n = 1; n <= CO_NODE_MAX_TPDO; n++) {
        co_tpdo *tpdo = &node->tpdo[n - 1u];
        if (co_tpdo_init(tpdo, od, n) != CO_OK) {
            break;
        }
        /* CiA 301 pre-defined connection set: the dictionary's default is the
         * base (0x180, 0x280, ...); the node id is added here. */
        uint32_t *cob_id = co_od_variable(od, (uint16_t)(0x1800u + n - 1u), 1, CO_OD_UNSIGNED32);
        if ((*cob_id & 0x7Fu) == 0u) {
            *cob_id += node_id;
        }
        node->tpdo_count = n;
    }
    configure_tpdos(node);

    co_sdo_server_hooks sdo_hooks = {node, validate_write, written};
    co_sdo_server_init(&node->sdo, od, node_id, sdo_hooks);
    co_sync_init(&node->sync, co_od_variable(od, 0x1005, 0, CO_OD_UNSIGNED32));
    co_heartbeat_init(&node->heartbeat, co_od_variable(od, 0x1017, 0, CO_OD_UNSIGNED16), node_id,
                      CO_NMT_PRE_OPERATIONAL);

    co_frame bootup = co_nmt_bootup_frame(&node->nmt);
    send(node, &bootup);
    node->nmt.state = CO_NMT_PRE_OPERATIONAL;
    if (node->hooks.on_state != NULL) {
        node->hooks.on_state(node->hooks.context, node, CO_NMT_INITIALISING, CO_NMT_PRE_OPERATIONAL);
    }
}

static void reset_node(co_node *node)
{
    co_od_restore_defaults(node->od, APPLICATION_FIRST, APPLICATION_LAST);
    if (node->hooks.on_reset_application != NULL) {
        node->hooks.on_reset_application(node->hooks.context, node);
    }
    reset_communication(node);
}

int co_node_init(co_node *node, const co_od *od, const co_port *port, const co_node_hooks *hooks,
                 uint8_t node_id)
{
    if ((node == NULL) || (od == NULL) || (port == NULL) || (port->can_send == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    co_nmt nmt;
    if (co_nmt_init(&nmt, node_id) != CO_OK) {
        return CO_ERR_ARGUMENT;
    }
    node->od = od;
    node->port = *port;
    if (hooks != NULL) {
        node->hooks = *hooks;
    } else {
        node->hooks = (co_node_hooks){0};
    }
    node->nmt = nmt;
    node->err = (co_node_errors){0};
    co_od_restore_defaults(od, APPLICATION_FIRST, APPLICATION_LAST);
    reset_communication(node);
    return CO_OK;
}

static void receive_sync(co_node *node, const co_frame *frame, co_time_us rx_time_us)
{
    int result = co_sync_receive(&node->sync, frame, rx_time_us);
    if (result < 0) {
        node->err.rx_malformed++;
        return;
    }
    if (node->nmt.state != CO_NMT_OPERATIONAL) {
        return;
    }
    if (node->hooks.on_sync != NULL) {
        node->hooks.on_sync(node->hooks.context, node, node->sync.counter, node->sync.rx_time_us);
    }
    for (uint8_t i = 0; i < node->tpdo_count; i++) {
        co_frame pdo;
        if (co_tpdo_sync(&node->tpdo[i], &pdo) == 1) {
            send(node, &pdo);
        }
    }
}

int co_node_receive(co_node *node, const co_frame *frame, co_time_us rx_time_us)
{
    if ((node == NULL) || (frame == NULL)) {
        return CO_ERR_ARGUMENT;
    }
    if (frame->id == CO_NMT_COB_ID) {
        co_nmt_event event;
        co_nmt_state previous = node->nmt.state;
        if (co_nmt_receive(&node->nmt, frame, &event) != CO_OK) {
            node->err.rx_malformed++;
            return CO_OK;
        }
        switch (event) {
        case CO_NMT_EVENT_STATE_CHANGED:
            set_state(node, previous);
            break;
        case CO_NMT_EVENT_RESET_NODE:
            reset_node(node);
            break;
        case CO_NMT_EVENT_RESET_COMMUNICATION:
            reset_communication(node);
            break;
        case CO_NMT_EVENT_NONE:
            break;
        }
        return CO_OK;
    }
    if ((node->sync.cob_id != NULL) && (frame->id == (*node->sync.cob_id & CO_SYNC_COB_ID_MASK))) {
        if (node->nmt.state != CO_NMT_STOPPED) {
            receive_sync(node, frame, rx_time_us);
        }
        return CO_OK;
    }
    if ((frame->id == node->sdo.rx_cob_id) && (node->nmt.state != CO_NMT_STOPPED)) {
        co_frame response;
        int result = co_sdo_server_receive(&node->sdo, frame, &response);
        if (result == 1) {
            send(node, &response);
        } else if (result < 0) {
            node->err.rx_malformed++;
        }
    }
    return CO_OK;
}

void co_node_process(co_node *node, uint32_t elapsed_us, uint32_t *next_us)
{
    uint32_t next = UINT32_MAX;
    co_frame frame;
    if (co_heartbeat_process(&node->heartbeat, node->nmt.state, elapsed_us, &next, &frame)) {
        send(node, &frame);
    }
    if (next_us != NULL) {
        *next_us = next;
    }
}

co_nmt_state co_node_state(const co_node *node)
{
    return node->nmt.state;
}
