// The CLI's heap (heap.cpp), tuned for short commands on large scans.
#pragma once

namespace itmnav::cli {

/// The heap in one region of 64 MB advised for transparent huge pages, one malloc arena, blocks
/// reused rather than returned to the system (heap.cpp says why). Called first thing in main.
void tuneHeap();

}  // namespace itmnav::cli
