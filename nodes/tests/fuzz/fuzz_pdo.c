/* Fuzz target: RPDO reception and application, SYNC (TPDO build, synchronous RPDOs), TIME, heartbeats,
 * and the SDO writes that remap PDOs. */
#include "fuzz_node.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const uint16_t ids[] = {0x200u + FUZZ_NODE_ID, 0x300u + FUZZ_NODE_ID, 0x080u, 0x100u,
                                   0x600u + FUZZ_NODE_ID, 0x755u, 0x000u};
    fuzz_run(data, size, ids, sizeof ids / sizeof ids[0]);
    return 0;
}
