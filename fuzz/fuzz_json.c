/* libFuzzer target: arbitrary bytes through the JSON readers (scene, hand model, arm
 * parameters, goals; the first byte picks one). hands__json_probe aborts when a result breaks
 * an invariant. Build: cmake -DHANDS_FUZZ=ON -DCMAKE_C_COMPILER=clang; run: fuzz_json fuzz/json. */
#include <stddef.h>
#include <stdint.h>

#include "grasp/json_probe.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    hands__json_probe(data, size);
    return 0;
}
