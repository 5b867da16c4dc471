#pragma once
// The allocator's freed memory, handed back to the system.

namespace hgi {

/// glibc keeps freed heap pages mapped and counted in the resident set; after a global bundle
/// adjustment of a long sequence (about 1.5 GB of Ceres problem on KITTI 00) that is memory no
/// one uses until the next one. malloc_trim(0) returns it. Does nothing with other C libraries.
void ReturnFreedMemory();

}  // namespace hgi
