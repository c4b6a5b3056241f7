#pragma once
// Comma-separated values as users write them (environment variables, flags): the one splitter
// the mask's extension lists and the workaround switch share.
#include <string_view>
#include <vector>

namespace tangent::detail {

inline std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
        s.remove_prefix(1);
    }
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) {
        s.remove_suffix(1);
    }
    return s;
}

// The items between commas, trimmed; empty items are kept so the caller can name them.
inline std::vector<std::string_view> split_list(std::string_view value) {
    std::vector<std::string_view> items;
    for (std::size_t start = 0;;) {
        const std::size_t comma = value.find(',', start);
        const std::size_t end = comma == std::string_view::npos ? value.size() : comma;
        items.push_back(trim(value.substr(start, end - start)));
        if (comma == std::string_view::npos) {
            return items;
        }
        start = comma + 1;
    }
}

}  // namespace tangent::detail
