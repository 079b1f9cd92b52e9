/*
 * ORAC CANopen core: SDO server, expedited transfers (CiA 301 §7.2.4).
 *
 * Requests arrive on 0x600 + node id, responses leave on 0x580 + node id.
 * This milestone serves expedited upload (read, <= 4 bytes) and expedited
 * download (write, <= 4 bytes). Everything else is answered with an abort
 * frame carrying the CiA 301 abort code (table below); segmented and block
 * transfers come with the next milestone and will reuse this object's state.
 *
 *   0x05040001  command specifier not valid or unknown (incl. block transfer)
 *   0x06010000  unsupported access (object > 4 bytes needs segmented transfer)
 *   0x06010001  attempt to read a write-only object
 *   0x06010002  attempt to write a read-only object
 *   0x06020000  object does not exist in the object dictionary
 *   0x06040043  general parameter incompatibility (e.g. PDO mapping rejected)
 *   0x06070010  data type does not match, length of service parameter does not match
 *   0x06090011  subindex does not exist
 *   0x06090030  invalid value for parameter
 *   0x06090031  value of parameter written too high
 *   0x06090032  value of parameter written too low
 *   0x08000000  general error
 */
#ifndef ORAC_CO_SDO_SERVER_H
#define ORAC_CO_SDO_SERVER_H

#include "co_od.h"

#define CO_SDO_RX_COB_BASE 0x600u
#define CO_SDO_TX_COB_BASE 0x580u

#define CO_SDO_ABORT_COMMAND 0x05040001u
#define CO_SDO_ABORT_UNSUPPORTED_ACCESS 0x06010000u
#define CO_SDO_ABORT_WRITE_ONLY 0x06010001u
#define CO_SDO_ABORT_READ_ONLY 0x06010002u
#define CO_SDO_ABORT_NO_OBJECT 0x06020000u
#define CO_SDO_ABORT_PARAMETER_INCOMPATIBLE 0x06040043u
#define CO_SDO_ABORT_LENGTH 0x06070010u
#define CO_SDO_ABORT_NO_SUB 0x06090011u
#define CO_SDO_ABORT_VALUE_INVALID 0x06090030u
#define CO_SDO_ABORT_VALUE_HIGH 0x06090031u
#define CO_SDO_ABORT_VALUE_LOW 0x06090032u
#define CO_SDO_ABORT_GENERAL 0x08000000u

/*
 * Hooks into the rest of the node (set by co_node). `validate` may refuse a
 * write that passes the dictionary's own checks (e.g. a PDO COB-ID change
 * while the PDO is valid) by returning a negative co_result; `written` is
 * told after a value was stored. Either may be NULL.
 */
typedef struct co_sdo_server_hooks {
    void *context;
    int (*validate)(void *context, const co_od_entry *entry, const uint8_t *data, size_t length);
    void (*written)(void *context, const co_od_entry *entry);
} co_sdo_server_hooks;

typedef struct co_sdo_server {
    const co_od *od;
    co_sdo_server_hooks hooks;
    uint16_t rx_cob_id;
    uint16_t tx_cob_id;
} co_sdo_server;

/* Bind to a dictionary and node id (1..127). Cost: O(1). */
void co_sdo_server_init(co_sdo_server *sdo, const co_od *od, uint8_t node_id, co_sdo_server_hooks hooks);

/*
 * Serve one request frame (the caller has matched rx_cob_id). On return 1,
 * *response holds the 8-byte response or abort to send. Returns 0 when no
 * response is due (a client's abort), CO_ERR_FRAME when the request is not
 * 8 bytes long (CiA 301 requires 8; the frame is ignored and counted).
 * Cost: one co_od_find plus O(4). Memory: none.
 */
int co_sdo_server_receive(co_sdo_server *sdo, const co_frame *request, co_frame *response);

/* The abort code for a negative co_result (CO_SDO_ABORT_GENERAL if none fits). */
uint32_t co_sdo_abort_code(int result);

#endif /* ORAC_CO_SDO_SERVER_H */
