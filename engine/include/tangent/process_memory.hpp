#pragma once
// What this process holds in memory, as Linux reports it (/proc/self/status), for hosts' reports
// and benchmarks: the demo's report, tangent-lean-host.
#include <cstddef>
#include <string_view>

namespace tangent {

// The "Key:   N kB" line of /proc/self/status in bytes (VmRSS, VmHWM, RssAnon, RssFile, ...); 0
// where there is none (another OS, an unknown key).
std::size_t process_status_bytes(std::string_view key);

}  // namespace tangent
