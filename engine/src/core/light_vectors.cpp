#include <tangent/worker_pool.hpp>

#include <algorithm>
#include <cmath>

namespace tangent {

LightingStreams make_lighting_streams(const Mesh& m) {
    LightingStreams s;
    s.count = m.positions.size();
    for (auto* v :
         {&s.px, &s.py, &s.pz, &s.tx, &s.ty, &s.tz, &s.bx, &s.by, &s.bz, &s.nx, &s.ny, &s.nz}) {
        v->resize(s.count);
    }
    for (std::size_t i = 0; i < s.count; ++i) {
        const glm::vec3 p = m.positions[i];
        const glm::vec3 n = i < m.normals.size() ? m.normals[i] : glm::vec3(0, 0, 1);
        const glm::vec4 t4 = i < m.tangents.size() ? m.tangents[i] : glm::vec4(1, 0, 0, 1);
        const glm::vec3 t(t4);
        const glm::vec3 b = glm::cross(n, t) * (t4.w < 0.0f ? -1.0f : 1.0f);
        s.px[i] = p.x, s.py[i] = p.y, s.pz[i] = p.z;
        s.tx[i] = t.x, s.ty[i] = t.y, s.tz[i] = t.z;
        s.bx[i] = b.x, s.by[i] = b.y, s.bz[i] = b.z;
        s.nx[i] = n.x, s.ny[i] = n.y, s.nz[i] = n.z;
    }
    return s;
}

std::vector<VertexRange> referenced_ranges(std::span<const std::uint32_t> indices,
                                           std::size_t vertex_count) {
    std::vector<bool> used(vertex_count, false);
    for (std::uint32_t i : indices) {
        if (i < vertex_count) {
            used[i] = true;
        }
    }
    std::vector<VertexRange> out;
    for (std::size_t i = 0; i < vertex_count;) {
        if (!used[i]) {
            ++i;
            continue;
        }
        std::size_t j = i;
        while (j < vertex_count && used[j]) {
            ++j;
        }
        out.push_back({std::uint32_t(i), std::uint32_t(j)});
        i = j;
    }
    return out;
}

void compute_light_vectors_reference(const LightingStreams& s, const LightVectorRequest& r,
                                     std::span<const VertexRange> ranges, float* out_l,
                                     float* out_h) {
    for (const VertexRange& range : ranges) {
        for (std::size_t i = range.begin; i < std::min<std::size_t>(range.end, s.count); ++i) {
            const glm::dvec3 p(s.px[i], s.py[i], s.pz[i]);
            const glm::dvec3 t(s.tx[i], s.ty[i], s.tz[i]);
            const glm::dvec3 b(s.bx[i], s.by[i], s.bz[i]);
            const glm::dvec3 n(s.nx[i], s.ny[i], s.nz[i]);
            const glm::dvec3 light(r.light);
            const glm::dvec3 l = r.kind == LightKind::Point ? light - p : light;
            out_l[3 * i + 0] = float(glm::dot(t, l));
            out_l[3 * i + 1] = float(glm::dot(b, l));
            out_l[3 * i + 2] = float(glm::dot(n, l));
            if (r.want_half && out_h) {
                const glm::dvec3 v = glm::dvec3(r.eye) - p;
                const double ll = glm::length(l), lv = glm::length(v);
                glm::dvec3 h(0.0);
                if (ll > 0.0 && lv > 0.0) {
                    h = l / ll + v / lv;
                }
                out_h[3 * i + 0] = float(glm::dot(t, h));
                out_h[3 * i + 1] = float(glm::dot(b, h));
                out_h[3 * i + 2] = float(glm::dot(n, h));
            }
        }
    }
}

WorkerPool::WorkerPool(unsigned threads) {
    if (threads == 0) {
        threads = std::max(1u, std::thread::hardware_concurrency());
    }
    for (unsigned i = 1; i < threads; ++i) {
        workers_.emplace_back([this] { worker_loop(); });
    }
}

WorkerPool::~WorkerPool() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) {
        t.join();
    }
}

void WorkerPool::worker_loop() {
    std::uint64_t seen = 0;
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) {
            return;
        }
        seen = generation_;
        while (next_ < count_) {
            const std::size_t i = next_++;
            const RawTask fn = fn_;
            void* ctx = ctx_;
            lock.unlock();
            fn(ctx, i);
            lock.lock();
            if (++finished_ == count_) {
                done_.notify_all();
            }
        }
    }
}

void WorkerPool::run_raw(std::size_t count, RawTask fn, void* ctx) {
    if (count == 0) {
        return;
    }
    std::unique_lock lock(mutex_);
    fn_ = fn;
    ctx_ = ctx;
    count_ = count;
    next_ = 0;
    finished_ = 0;
    ++generation_;
    wake_.notify_all();
    while (next_ < count_) {
        const std::size_t i = next_++;
        lock.unlock();
        fn(ctx, i);
        lock.lock();
        ++finished_;
    }
    done_.wait(lock, [&] { return finished_ == count_; });
    fn_ = nullptr;
    ctx_ = nullptr;
    count_ = 0;
}

void compute_light_vectors_parallel(WorkerPool& pool, const LightingStreams& s,
                                    const LightVectorRequest& request,
                                    std::span<const VertexRange> ranges, float* out_l,
                                    float* out_h) {
    std::size_t total = 0;
    for (const VertexRange& r : ranges) {
        total += r.end > r.begin ? r.end - r.begin : 0;
    }
    const std::size_t parts = pool.size();
    // Below ~256k vertices waking the pool costs more than the second core saves (tangent-bench:
    // at 100k vertices two threads ran at 0.95x one thread, at 1M at 2.1x).
    if (parts <= 1 || total < 262144) {
        compute_light_vectors(s, request, ranges, out_l, out_h);
        return;
    }
    // Each task walks the ranges and keeps its share [lo, hi) of the referenced vertices, cut at
    // 64-vertex boundaries so tasks never write the same cache line.
    const std::size_t share = ((total + parts - 1) / parts + 63) & ~std::size_t(63);
    auto task = [&](std::size_t part) {
        const std::size_t lo = part * share, hi = std::min(total, lo + share);
        std::size_t seen = 0;
        for (const VertexRange& r : ranges) {
            const std::size_t n = r.end > r.begin ? r.end - r.begin : 0;
            const std::size_t a = std::max(lo, seen), b = std::min(hi, seen + n);
            if (a < b) {
                const VertexRange sub{std::uint32_t(r.begin + (a - seen)),
                                      std::uint32_t(r.begin + (b - seen))};
                compute_light_vectors(s, request, std::span(&sub, 1), out_l, out_h);
            }
            seen += n;
        }
    };
    pool.run(parts, task);
}

}  // namespace tangent
