#pragma once
// The tools' flag values: a whole decimal integer within bounds, nothing else.
#include <cstdlib>

namespace tools {

// `text` as an int in [lo, hi] into `out`; false (and `out` untouched) for anything else.
inline bool parse_int(const char* text, int lo, int hi, int& out) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || v < lo || v > hi) {
        return false;
    }
    out = int(v);
    return true;
}

}  // namespace tools
