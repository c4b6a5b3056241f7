#pragma once
// Debug counters a host or a test reads to prove what the renderer did (FrameStats carries them).
// Renderer::live_gl_objects() (renderer.hpp) is the other half: GL objects held, for leak checks.
#include <tangent/capabilities.hpp>

#include <array>
#include <cstdint>

namespace tangent {

// Cumulative count of GL calls made per feature (proof that a removed feature is never called).
struct FeatureCalls {
    std::array<std::uint64_t, kFeatureCount> calls{};
    std::uint64_t of(Feature f) const { return calls[static_cast<std::size_t>(f)]; }
};

}  // namespace tangent
