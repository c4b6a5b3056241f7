#pragma once
// Resident memory of this process, for the soak and lifetime tests.
#include <malloc.h>
#include <unistd.h>

#include <cstddef>
#include <fstream>

namespace testutil {

inline std::size_t resident_bytes() {
    std::ifstream statm("/proc/self/statm");
    std::size_t pages = 0, resident = 0;
    statm >> pages >> resident;
    return resident * std::size_t(sysconf(_SC_PAGESIZE));
}

// RSS after glibc has handed its free pages back (malloc_trim): memory the process holds, not the
// allocator's cache. Workaround `glibc-heap-fragmentation`: in about 2 of 5 runs the free-but-kept
// heap (mallinfo2().fordblks) grows ~0.2 MiB per 1,000 frames while the heap in use stays flat, so
// untrimmed RSS drifts +1.5% over 20,000 frames; which runs do varies from run to run with the same
// inputs (thread timing is the likely cause, not verified). The soak prints both figures.
inline std::size_t trimmed_resident_bytes() {
    malloc_trim(0);
    return resident_bytes();
}

}  // namespace testutil
