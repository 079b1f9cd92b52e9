/* Fuzz target: the SDO server (requests on 0x620, with NMT and time steps in between). */
#include "fuzz_node.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const uint16_t ids[] = {0x600u + FUZZ_NODE_ID, 0x600u + FUZZ_NODE_ID, 0x600u + FUZZ_NODE_ID, 0x000u};
    fuzz_run(data, size, ids, sizeof ids / sizeof ids[0]);
    return 0;
}
