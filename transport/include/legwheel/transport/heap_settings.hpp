// Process memory settings for long runs with Cyclone DDS (glibc malloc).
//
// Cyclone's receive threads take their receive buffers (Sizing/ReceiveBufferSize in the
// shipped configs) from malloc and replace one whenever it is full, while the next one is
// already in use; inside a thread's malloc arena the freed blocks and the small allocations
// around them fragment the arena, so its resident size creeps up over hours. With
// KeepLargeBlocksOutOfTheHeap() every block of 16 KiB or more is its own mapping, returned to
// the system when freed; ReturnFreeHeap() hands the free pages of every arena back.
#pragma once

namespace legwheel::transport {

/// Call once at the start of main(), before any DDS entity exists: blocks >= 16 KiB are mapped
/// on their own (a fixed mmap threshold; glibc would otherwise raise it after the first free).
void KeepLargeBlocksOutOfTheHeap();

/// Returns the free pages of every malloc arena to the system (malloc_trim). Takes the arena
/// locks for up to a few hundred microseconds: call from a main loop every few seconds, never
/// from the 1 kHz path.
void ReturnFreeHeap();

}  // namespace legwheel::transport
