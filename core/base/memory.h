// Process-wide allocator setting for code that allocates and frees large buffers in a loop
// (LibTorch's activations: every forward pass and training step).
#pragma once

#include <string>

namespace camloc {

// glibc serves blocks above its mmap threshold (128 KiB at first, then adapting) with a
// fresh mmap and returns them on free, and trims the heap's top above 128 KiB: every
// network call then touches new pages and page-faults them in. This keeps freed memory in
// the process instead (blocks up to 32 MiB come from the heap, the heap is trimmed only
// above 512 MiB free). Measured with camloc-bench-model (README, "The pose network"):
// batch-8 inference 3.3-4.5x and training 2.0-2.2x faster (with OpenBLAS; 3.0-3.8x and
// 1.8-2.0x with the reference BLAS); the cost is that the process keeps its peak working
// set.
//
// Applied once per process; later calls do nothing. Not applied (returns false, with the
// reason in *why) when the environment already sets glibc's malloc tunables
// (GLIBC_TUNABLES, MALLOC_MMAP_THRESHOLD_, MALLOC_TRIM_THRESHOLD_), when the C library is
// not glibc, or under AddressSanitizer (which has its own allocator).
bool RetainFreedMemory(std::string* why = nullptr);

}  // namespace camloc
