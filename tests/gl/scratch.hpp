#pragma once
// A folder of this test process's own under the temp directory, removed when the process exits.
// ctest runs each test in a process of its own, and pids are reused: a folder left behind would be
// written into by a later process of the same pid (and they piled up in /tmp).
#include <unistd.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <system_error>

namespace testutil {

class ScratchFolders {
  public:
    static ScratchFolders& get() {
        static ScratchFolders folders;
        return folders;
    }
    // temp/<prefix>-<pid>, emptied on the first call for that prefix in this process.
    std::filesystem::path folder(const std::string& prefix) {
        std::lock_guard lock(mutex_);
        auto [it, made] =
            paths_.try_emplace(prefix, std::filesystem::temp_directory_path() /
                                           (prefix + "-" + std::to_string(::getpid())));
        if (made) {
            std::error_code ec;
            std::filesystem::remove_all(it->second, ec);  // a reused pid's leftovers
        }
        std::filesystem::create_directories(it->second);  // again, should a test remove it
        return it->second;
    }
    ~ScratchFolders() {
        for (const auto& [prefix, path] : paths_) {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    }

  private:
    ScratchFolders() = default;
    std::mutex mutex_;
    std::map<std::string, std::filesystem::path> paths_;
};

inline std::filesystem::path scratch_folder(const std::string& prefix) {
    return ScratchFolders::get().folder(prefix);
}

}  // namespace testutil
