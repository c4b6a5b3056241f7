#include <tangent/workarounds.hpp>

#include "list_text.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace tangent {

std::span<const Workaround> known_workarounds() {
    static const std::array<Workaround, 2> table = {{
        {kWorkaroundImguiLostKeyPress,
         "Dear ImGui 1.86 keeps keys as state (io.KeysDown), so a key pressed and released within "
         "one glfwPollEvents (a slow frame, a scripted key) never reads as pressed: the panel "
         "counts GLFW's Escape and F1 press events itself",
         "engine/src/gl/imgui_gl.cpp; PanelDesc::latch_keys",
         "WindowGLTest.AKeyPressedAndReleasedBetweenTwoPollsIsNotLost"},
        {kWorkaroundLlvmpipeHeapTrim,
         "llvmpipe allocates each draw's vertex data on the heap and frees it; glibc then returns "
         "the top of the heap to the kernel, so every draw faults fresh pages in (a profile of "
         "crowd:1000 at 64x36: a third of the time in page faults, 102 ms a frame); keeping 64 "
         "MiB of freed heap (M_TRIM_THRESHOLD) gives 35 ms",
         "engine/src/core/workarounds.cpp; apply_llvmpipe_heap_trim() (the demo calls it, sets "
         "RendererDesc::return_heap_after_uploads, and calls return_freed_heap() after a frame "
         "that uploaded textures)",
         "WorkaroundsTest.HeapTrimAppliesOnlyOnLlvmpipe"},
    }};
    return table;
}

bool apply_llvmpipe_heap_trim(const Capabilities& supported) {
    if (supported.renderer.find("llvmpipe") == std::string::npos) {
        return false;
    }
#if defined(__GLIBC__)
    return mallopt(M_TRIM_THRESHOLD, 64 << 20) == 1;
#else
    return false;
#endif
}

bool return_freed_heap() {
#if defined(__GLIBC__)
    return malloc_trim(0) == 1;
#else
    return false;
#endif
}

namespace {

std::string known_names() {
    std::string out;
    for (const Workaround& w : known_workarounds()) {
        out += (out.empty() ? "" : ", ") + std::string(w.name);
    }
    return out;
}

}  // namespace

Result<std::vector<std::string>> parse_workaround_list(std::string_view value,
                                                       std::string_view source) {
    std::vector<std::string> names;
    const auto table = known_workarounds();
    for (const std::string_view item : detail::split_list(value)) {
        const bool known = std::any_of(table.begin(), table.end(),
                                       [&](const Workaround& w) { return w.name == item; });
        if (!known) {
            return Error{std::string(source) + ": " +
                         (item.empty() ? std::string("empty workaround name")
                                       : "unknown workaround '" + std::string(item) + "'") +
                         " (known: " + known_names() + ")"};
        }
        names.emplace_back(item);
    }
    return names;
}

Result<std::vector<std::string>> disabled_workarounds_from_environment(const EnvLookup& lookup) {
    const char* v =
        lookup ? lookup("TANGENT_DISABLE_WORKAROUNDS") : std::getenv("TANGENT_DISABLE_WORKAROUNDS");
    if (!v || !*v) {
        return std::vector<std::string>{};
    }
    return parse_workaround_list(v, "TANGENT_DISABLE_WORKAROUNDS");
}

}  // namespace tangent
