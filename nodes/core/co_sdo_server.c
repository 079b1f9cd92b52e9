#include "co_sdo_server.h"

/* Client command specifiers (bits 7..5 of byte 0). */
#define CCS_DOWNLOAD_SEGMENT 0u
#define CCS_DOWNLOAD_INITIATE 1u
#define CCS_UPLOAD_INITIATE 2u
#define CCS_UPLOAD_SEGMENT 3u
#define CCS_ABORT 4u

#define SCS_UPLOAD_INITIATE 0x40u
#define SCS_DOWNLOAD_INITIATE 0x60u
#define SCS_ABORT 0x80u

#define FLAG_EXPEDITED 0x02u
#define FLAG_SIZE_INDICATED 0x01u

void co_sdo_server_init(co_sdo_server *sdo, const co_od *od, uint8_t node_id, co_sdo_server_hooks hooks)
{
    sdo->od = od;
    sdo->hooks = hooks;
    sdo->rx_cob_id = (uint16_t)(CO_SDO_RX_COB_BASE + node_id);
    sdo->tx_cob_id = (uint16_t)(CO_SDO_TX_COB_BASE + node_id);
}

uint32_t co_sdo_abort_code(int result)
{
    switch (result) {
    case CO_ERR_OD_NO_OBJECT: return CO_SDO_ABORT_NO_OBJECT;
    case CO_ERR_OD_NO_SUB: return CO_SDO_ABORT_NO_SUB;
    case CO_ERR_OD_READ_ONLY: return CO_SDO_ABORT_READ_ONLY;
    case CO_ERR_OD_WRITE_ONLY: return CO_SDO_ABORT_WRITE_ONLY;
    case CO_ERR_OD_LENGTH: return CO_SDO_ABORT_LENGTH;
    case CO_ERR_OD_VALUE_HIGH: return CO_SDO_ABORT_VALUE_HIGH;
    case CO_ERR_OD_VALUE_LOW: return CO_SDO_ABORT_VALUE_LOW;
    case CO_ERR_OD_VALUE_INVALID: return CO_SDO_ABORT_VALUE_INVALID;
    case CO_ERR_UNSUPPORTED: return CO_SDO_ABORT_UNSUPPORTED_ACCESS;
    case CO_ERR_PDO_MAPPING: return CO_SDO_ABORT_PARAMETER_INCOMPATIBLE;
    default: return CO_SDO_ABORT_GENERAL;
    }
}

static void respond_abort(co_frame *response, const co_frame *request, uint32_t code)
{
    response->data[0] = SCS_ABORT;
    response->data[1] = request->data[1];
    response->data[2] = request->data[2];
    response->data[3] = request->data[3];
    for (unsigned i = 0; i < 4u; i++) {
        response->data[4u + i] = (uint8_t)(code >> (8u * i));
    }
}

static int upload(co_sdo_server *sdo, const co_od_entry *entry, co_frame *response)
{
    if ((entry->attributes & CO_OD_READABLE) == 0u) {
        return CO_ERR_OD_WRITE_ONLY;
    }
    if (entry->size > 4u) {
        return CO_ERR_UNSUPPORTED; /* needs segmented transfer: next milestone */
    }
    size_t length = 0;
    int result = co_od_read(entry, &response->data[4], 4u, &length);
    if (result != CO_OK) {
        return result;
    }
    (void)sdo;
    response->data[0] = (uint8_t)(SCS_UPLOAD_INITIATE | ((4u - length) << 2) | FLAG_EXPEDITED |
                                  FLAG_SIZE_INDICATED);
    return CO_OK;
}

static int download(co_sdo_server *sdo, const co_od_entry *entry, const co_frame *request, co_frame *response)
{
    uint8_t command = request->data[0];
    if ((entry->attributes & CO_OD_WRITABLE) == 0u) {
        return CO_ERR_OD_READ_ONLY;
    }
    size_t length;
    if ((command & FLAG_EXPEDITED) == 0u) {
        /* segmented download initiate: refuse with a precise reason */
        if ((command & FLAG_SIZE_INDICATED) != 0u) {
            uint32_t size = (uint32_t)request->data[4] | ((uint32_t)request->data[5] << 8) |
                            ((uint32_t)request->data[6] << 16) | ((uint32_t)request->data[7] << 24);
            if (size != entry->size) {
                return CO_ERR_OD_LENGTH;
            }
        }
        return CO_ERR_UNSUPPORTED;
    }
    if ((command & FLAG_SIZE_INDICATED) != 0u) {
        length = 4u - ((command >> 2) & 0x03u);
    } else {
        /* size not indicated: the data is the entry's own size (<= 4 bytes) */
        length = (entry->size <= 4u) ? entry->size : 4u;
    }
    if (length != entry->size) {
        return CO_ERR_OD_LENGTH;
    }
    if (sdo->hooks.validate != NULL) {
        int verdict = sdo->hooks.validate(sdo->hooks.context, entry, &request->data[4], length);
        if (verdict != CO_OK) {
            return verdict;
        }
    }
    int result = co_od_write(entry, &request->data[4], length);
    if (result != CO_OK) {
        return result;
    }
    if (sdo->hooks.written != NULL) {
        sdo->hooks.written(sdo->hooks.context, entry);
    }
    response->data[0] = SCS_DOWNLOAD_INITIATE;
    return CO_OK;
}

int co_sdo_server_receive(co_sdo_server *sdo, const co_frame *request, co_frame *response)
{
    if (request->length != 8u) {
        return CO_ERR_FRAME;
    }
    unsigned ccs = (unsigned)request->data[0] >> 5;
    if (ccs == CCS_ABORT) {
        return 0; /* the client gave up; an expedited server holds no state */
    }
    response->id = sdo->tx_cob_id;
    response->length = 8;
    for (unsigned i = 0; i < 8u; i++) {
        response->data[i] = 0;
    }
    response->data[1] = request->data[1];
    response->data[2] = request->data[2];
    response->data[3] = request->data[3];

    int result;
    if ((ccs == CCS_UPLOAD_INITIATE) || (ccs == CCS_DOWNLOAD_INITIATE)) {
        uint16_t index = (uint16_t)(request->data[1] | ((uint16_t)request->data[2] << 8));
        const co_od_entry *entry = NULL;
        result = co_od_find(sdo->od, index, request->data[3], &entry);
        if (result == CO_OK) {
            result = (ccs == CCS_UPLOAD_INITIATE) ? upload(sdo, entry, response)
                                                  : download(sdo, entry, request, response);
        }
        if (result != CO_OK) {
            respond_abort(response, request, co_sdo_abort_code(result));
        }
    } else {
        /* segments without an initiated segmented transfer, block transfer (5, 6), 7 */
        (void)CCS_DOWNLOAD_SEGMENT;
        (void)CCS_UPLOAD_SEGMENT;
        respond_abort(response, request, CO_SDO_ABORT_COMMAND);
    }
    return 1;
}
