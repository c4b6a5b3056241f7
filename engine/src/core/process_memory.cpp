#include <tangent/process_memory.hpp>

#include <fstream>
#include <string>

namespace tangent {

std::size_t process_status_bytes(std::string_view key) {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line)) {
        if (line.starts_with(key) && line.size() > key.size() && line[key.size()] == ':') {
            return std::size_t(std::stoull(line.substr(key.size() + 1))) * 1024;
        }
    }
    return 0;
}

}  // namespace tangent
