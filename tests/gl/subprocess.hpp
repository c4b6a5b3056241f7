#pragma once
// Runs a tool in a child process. Mesa reads its overrides once per process, so every driver
// emulation test gets a fresh process with its own environment.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace testutil {

struct RunResult {
    int exit_code = -1;
    std::string output;  // stdout, and stderr too when merged
};

// `env` is a shell prefix such as "MESA_GL_VERSION_OVERRIDE=1.2 "; `merge_stderr` adds 2>&1.
inline RunResult run(const std::string& env, const std::string& command,
                     bool merge_stderr = false) {
    RunResult r;
    const std::string full =
        "env " + env + " " + command + (merge_stderr ? " 2>&1" : " 2>/dev/null");
    FILE* p = popen(full.c_str(), "r");
    if (!p) {
        return r;
    }
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) {
        r.output.append(buf.data(), n);
    }
    const int status = pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

// An env(1) prefix that clears every TANGENT_* and MESA_* override, so the parent's environment
// cannot leak into a child under test.
inline const std::string kCleanEnv =
    "-u TANGENT_DISABLE_EXTENSIONS -u TANGENT_MAX_GL_VERSION -u TANGENT_MAX_TEXTURE_UNITS "
    "-u TANGENT_TECHNIQUE -u TANGENT_DISABLE_WORKAROUNDS -u TANGENT_GL_PROFILE -u "
    "MESA_GL_VERSION_OVERRIDE "
    "-u MESA_EXTENSION_OVERRIDE ";

inline std::string bin(const char* name) {
    return std::string(TANGENT_BIN_DIR) + "/" + name;
}

}  // namespace testutil
