// The light-vector kernel's hot loop, alone in its translation unit because it is compiled with
// -ffast-math (engine/CMakeLists.txt): that lets GCC vectorize the selects around 1/sqrt and use
// RSQRTPS plus one Newton-Raphson step for 1/|v| (about 22 bits, well inside the kernel's 2e-6
// tolerance). Its inputs are finite by construction (frames are sanitized when a mesh is built),
// which is what -ffinite-math-only assumes.
#include <tangent/light_vectors.hpp>

#include <algorithm>
#include <cmath>

// Workaround "clang-template-clones": clang 14 cannot multiversion function templates, and the
// fuzzing build (tools/fuzz, clang's libFuzzer) compiles this file; it gets the baseline build
// only.
#if defined(__clang__)
#define TANGENT_KERNEL_CLONES
#else
#define TANGENT_KERNEL_CLONES \
    __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif

namespace tangent {

namespace {

// 1/|v| or 0 for a zero vector. Computed unconditionally and then selected: a division under a
// condition may not be if-converted (it could trap), which would keep the loop scalar.
inline float inv_len_or_zero(float x, float y, float z) {
    const float d = x * x + y * y + z * z;
    const float inv = 1.0f / std::sqrt(std::max(d, 1e-30f));
    return d > 1e-30f ? inv : 0.0f;  // select, not branch
}

// The hot loop. target_clones builds AVX-512, AVX2+FMA and baseline SSE2 versions, one picked at
// load time for the CPU; all are vectorized across vertices (SoA loads, interleaved stores).
template <bool kPoint, bool kHalf>
TANGENT_KERNEL_CLONES void kernel(std::size_t begin, std::size_t end, const float* __restrict px,
                                  const float* __restrict py, const float* __restrict pz,
                                  const float* __restrict tx, const float* __restrict ty,
                                  const float* __restrict tz, const float* __restrict bx,
                                  const float* __restrict by, const float* __restrict bz,
                                  const float* __restrict nx, const float* __restrict ny,
                                  const float* __restrict nz, float lx0, float ly0, float lz0,
                                  float ex, float ey, float ez, float* __restrict out_l,
                                  float* __restrict out_h) {
    for (std::size_t i = begin; i < end; ++i) {
        float lx = lx0, ly = ly0, lz = lz0;
        if constexpr (kPoint) {
            lx -= px[i];
            ly -= py[i];
            lz -= pz[i];
        }
        out_l[3 * i + 0] = tx[i] * lx + ty[i] * ly + tz[i] * lz;
        out_l[3 * i + 1] = bx[i] * lx + by[i] * ly + bz[i] * lz;
        out_l[3 * i + 2] = nx[i] * lx + ny[i] * ly + nz[i] * lz;
        if constexpr (kHalf) {
            const float vx = ex - px[i], vy = ey - py[i], vz = ez - pz[i];
            const float il = inv_len_or_zero(lx, ly, lz);
            const float iv = inv_len_or_zero(vx, vy, vz);
            float hx = lx * il + vx * iv, hy = ly * il + vy * iv, hz = lz * il + vz * iv;
            // L or V undefined: no half vector.
            const float keep = ((il > 0.0f) & (iv > 0.0f)) ? 1.0f : 0.0f;
            hx *= keep, hy *= keep, hz *= keep;
            out_h[3 * i + 0] = tx[i] * hx + ty[i] * hy + tz[i] * hz;
            out_h[3 * i + 1] = bx[i] * hx + by[i] * hy + bz[i] * hz;
            out_h[3 * i + 2] = nx[i] * hx + ny[i] * hy + nz[i] * hz;
        }
    }
}

template <bool kPoint, bool kHalf>
void run_ranges(const LightingStreams& s, const LightVectorRequest& r,
                std::span<const VertexRange> ranges, float* out_l, float* out_h) {
    for (const VertexRange& range : ranges) {
        const std::size_t end = std::min<std::size_t>(range.end, s.count);
        if (range.begin >= end) {
            continue;
        }
        kernel<kPoint, kHalf>(range.begin, end, s.px.data(), s.py.data(), s.pz.data(), s.tx.data(),
                              s.ty.data(), s.tz.data(), s.bx.data(), s.by.data(), s.bz.data(),
                              s.nx.data(), s.ny.data(), s.nz.data(), r.light.x, r.light.y,
                              r.light.z, r.eye.x, r.eye.y, r.eye.z, out_l, out_h);
    }
}

}  // namespace

void compute_light_vectors(const LightingStreams& s, const LightVectorRequest& r,
                           std::span<const VertexRange> ranges, float* out_l, float* out_h) {
    const bool point = r.kind == LightKind::Point;
    const bool half = r.want_half && out_h != nullptr;
    if (point && half) {
        run_ranges<true, true>(s, r, ranges, out_l, out_h);
    } else if (point) {
        run_ranges<true, false>(s, r, ranges, out_l, out_h);
    } else if (half) {
        run_ranges<false, true>(s, r, ranges, out_l, out_h);
    } else {
        run_ranges<false, false>(s, r, ranges, out_l, out_h);
    }
}

}  // namespace tangent
