#pragma once
/// @file
/// @brief Allocator settings for training and inference.
///
/// A training step allocates and frees tensors of a few MB (activations, im2col columns,
/// gradients) thousands of times. glibc serves blocks above its mmap threshold with fresh
/// `mmap`s and returns freed heap tops to the kernel, so every step page-faults its working set
/// in again — on these virtual machines that cost ~3/4 of training time (perf: page faults under
/// Tensor construction). Keeping freed memory in the heap makes training 4–5× faster without
/// changing a bit of its results (docs/benchmarks.md, "Allocator").
namespace toponav::models {

/// @brief Raises glibc's mmap threshold to its maximum (32 MB) and its trim threshold to 1 GB, so
/// freed blocks are reused rather than unmapped. Call once at program start, before threads.
/// A no-op on other C libraries.
void keep_freed_memory();

}  // namespace toponav::models
