// libFuzzer entry point of one fuzz target; LEGWHEEL_FUZZ_FUNCTION names it (fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "targets/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return legwheel::fuzz::LEGWHEEL_FUZZ_FUNCTION(data, size);
}
