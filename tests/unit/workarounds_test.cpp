#include <tangent/process_memory.hpp>
#include <tangent/workarounds.hpp>

#include <gtest/gtest.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <memory>
#include <set>
#include <vector>

// Every runtime workaround has a name, a reason, a place and the test that triggers it; names are
// unique, and the switch accepts only known names, with an error naming the variable and the name.
TEST(WorkaroundsTest, EveryRowIsCompleteAndTheSwitchTakesOnlyKnownNames) {
    std::set<std::string_view> names;
    for (const tangent::Workaround& w : tangent::known_workarounds()) {
        EXPECT_FALSE(w.name.empty());
        EXPECT_FALSE(w.reason.empty()) << w.name;
        EXPECT_FALSE(w.where.empty()) << w.name;
        EXPECT_NE(w.test.find("Test."), std::string_view::npos) << w.name;
        EXPECT_TRUE(names.insert(w.name).second) << "duplicate " << w.name;
    }
    ASSERT_FALSE(names.empty());
    const std::string first(*names.begin());
    auto one = tangent::parse_workaround_list(" " + first + " ", "X");
    ASSERT_TRUE(one) << one.error();
    EXPECT_EQ(*one, std::vector<std::string>{first});
    auto two = tangent::parse_workaround_list(first + "," + first, "X");
    ASSERT_TRUE(two) << two.error();
    EXPECT_EQ(two->size(), 2u);
    const auto bad = tangent::parse_workaround_list(first + ",no-such-thing", "TANGENT_X");
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().rfind("TANGENT_X: unknown workaround 'no-such-thing' (known: ", 0), 0u)
        << bad.error();
    EXPECT_FALSE(tangent::parse_workaround_list(first + ",", "X"));  // empty name
    auto env = [](const char* v) {
        return [v](const char* name) {
            return std::string_view(name) == "TANGENT_DISABLE_WORKAROUNDS" ? v : nullptr;
        };
    };
    auto none = tangent::disabled_workarounds_from_environment(env(nullptr));
    ASSERT_TRUE(none);
    EXPECT_TRUE(none->empty());
    auto from_env = tangent::disabled_workarounds_from_environment(env(first.c_str()));
    ASSERT_TRUE(from_env) << from_env.error();
    EXPECT_EQ(from_env->size(), 1u);
    const auto bad_env = tangent::disabled_workarounds_from_environment(env("nope"));
    ASSERT_FALSE(bad_env);
    EXPECT_NE(bad_env.error().find("TANGENT_DISABLE_WORKAROUNDS: unknown workaround 'nope'"),
              std::string::npos);
}

TEST(WorkaroundsTest, HeapTrimAppliesOnlyOnLlvmpipe) {
    tangent::Capabilities other;
    other.renderer = "Mesa Intel(R) UHD Graphics 630";
    EXPECT_FALSE(tangent::apply_llvmpipe_heap_trim(other));
    tangent::Capabilities llvmpipe;
    llvmpipe.renderer = "llvmpipe (LLVM 15.0.6, 256 bits)";
#if defined(__GLIBC__)
    // Applied where the allocator takes it: glibc's does, a sanitizer's own allocator does not.
    const bool takes = mallopt(M_TRIM_THRESHOLD, 64 << 20) == 1;
    EXPECT_EQ(tangent::apply_llvmpipe_heap_trim(llvmpipe), takes);
#else
    EXPECT_FALSE(tangent::apply_llvmpipe_heap_trim(llvmpipe));
#endif
}

// Freed heap that the trim keeps (here 40 MB of 1 KB blocks below one that is still held, so the
// top of the heap cannot shrink) goes back to the kernel: resident memory falls by most of it.
TEST(WorkaroundsTest, ReturningTheFreedHeapGivesItsPagesBack) {
#if defined(__GLIBC__)
    if (mallopt(M_TRIM_THRESHOLD, 64 << 20) != 1) {
        EXPECT_FALSE(tangent::return_freed_heap());  // a sanitizer's allocator: nothing to give
        return;
    }
    std::vector<std::unique_ptr<char[]>> blocks;
    for (int i = 0; i < 40000; ++i) {
        blocks.emplace_back(new char[1000]);
        std::fill_n(blocks.back().get(), 1000, char(i));
    }
    auto held = std::make_unique<char[]>(1000);  // above them: the top stays in use
    held[0] = 1;
    blocks.clear();
    const double freed = double(tangent::process_status_bytes("RssAnon"));
    EXPECT_TRUE(tangent::return_freed_heap());
    const double after = double(tangent::process_status_bytes("RssAnon"));
    EXPECT_LT(after, freed - 30e6) << freed << " -> " << after;
    EXPECT_EQ(held[0], 1);
#else
    EXPECT_FALSE(tangent::return_freed_heap());
#endif
}

// process_status_bytes reads /proc/self/status lines in bytes: this process is resident, its peak
// at least what it holds now; a key must match whole (VmRS is not VmRSS) and an unknown one is 0.
TEST(ProcessMemoryTest, StatusLinesAreReadInBytesAndWholeKeysOnly) {
    const std::size_t rss = tangent::process_status_bytes("VmRSS");
    EXPECT_GT(rss, 1u << 20);
    EXPECT_EQ(rss % 1024, 0u);
    EXPECT_GE(tangent::process_status_bytes("VmHWM"), rss);
    EXPECT_EQ(tangent::process_status_bytes("VmRS"), 0u);
    EXPECT_EQ(tangent::process_status_bytes("NoSuchKey"), 0u);
}
