#pragma once
// tangent-make-test-assets' glTF files, made once per test process in a scratch folder of
// `prefix` (removed when the process exits); a failure to make them fails the test.
#include "scratch.hpp"
#include "subprocess.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace testutil {

inline std::filesystem::path generated_assets(const std::string& prefix) {
    const std::filesystem::path d = scratch_folder(prefix);
    const auto r = run("", bin("tangent-make-test-assets") + " " + d.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return d;
}

}  // namespace testutil
