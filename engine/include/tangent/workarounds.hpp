#pragma once
// The workarounds Tangent carries at run time, in one table (Magnum's KnownWorkarounds idea): each
// has a name, the reason, where it lives and the test that triggers it, and can be switched off
// to see whether it is still needed: TANGENT_DISABLE_WORKAROUNDS=name[,name], or in code where
// its row says (e.g. PanelDesc::latch_keys). The report and the panel list them with their state.
// Build- and test-level workarounds (CMake, sanitizer suppressions) are in the README.
#include <tangent/capabilities.hpp>
#include <tangent/mask.hpp>
#include <tangent/result.hpp>

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace tangent {

struct Workaround {
    std::string_view name;
    std::string_view reason;
    std::string_view where;  // the code that carries it, and its switch in code
    std::string_view test;   // the test that triggers it
};

std::span<const Workaround> known_workarounds();

// The names the code that carries a workaround checks (rows of known_workarounds()).
inline constexpr std::string_view kWorkaroundImguiLostKeyPress = "imgui-186-lost-key-press";
inline constexpr std::string_view kWorkaroundLlvmpipeHeapTrim = "llvmpipe-heap-trim";

// The host's half of llvmpipe-heap-trim, an opt-in for the process (a library does not change the
// host's allocator behind its back; the demo and tools call it): on llvmpipe, glibc keeps up to
// 64 MiB of freed heap instead of returning it, so the driver's per-draw allocations stop faulting
// in fresh pages. Returns whether it applied (false on other drivers and without glibc).
bool apply_llvmpipe_heap_trim(const Capabilities& supported);
// Where that kept heap is the freed decode and upload buffers of a level's textures rather than
// the driver's per-draw churn, it is tens of MB held for nothing: a host that applied the trim
// calls this after a frame that uploaded textures (the demo: after a frame whose
// FrameStats::texture_bytes changed) to return the heap's free pages to the kernel (glibc's
// malloc_trim; a few ms, never on a steady frame), and sets RendererDesc::
// return_heap_after_uploads for the renderer to call it after each upload inside the frame, before
// the frame's first draws compile their shaders. Returns whether any were returned.
bool return_freed_heap();

// A comma-separated list of workaround names; an unknown or empty name is an error naming
// `source` and the name.
Result<std::vector<std::string>> parse_workaround_list(std::string_view value,
                                                       std::string_view source);
// TANGENT_DISABLE_WORKAROUNDS (unset or empty: none disabled).
Result<std::vector<std::string>> disabled_workarounds_from_environment(
    const EnvLookup& getenv = {});

}  // namespace tangent
