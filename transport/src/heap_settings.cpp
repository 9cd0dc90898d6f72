#include "legwheel/transport/heap_settings.hpp"

#include <malloc.h>

namespace legwheel::transport {

void KeepLargeBlocksOutOfTheHeap() { mallopt(M_MMAP_THRESHOLD, 16 * 1024); }

void ReturnFreeHeap() { malloc_trim(0); }

}  // namespace legwheel::transport
