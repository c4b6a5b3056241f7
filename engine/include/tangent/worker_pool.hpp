#pragma once
// A thread pool for splitting the light-vector kernel over big meshes, for hosts that prepare
// their own vectors. The renderer does not use it (its frames are split by item, not by vertex),
// so it stays out of the headers the renderer pulls in.
#include <tangent/light_vectors.hpp>

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

namespace tangent {

// A small persistent thread pool for splitting the kernel over big meshes. Threads are created
// once; run() allocates nothing and returns when every task is done.
class WorkerPool {
  public:
    explicit WorkerPool(unsigned threads);  // 0 = hardware concurrency
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;
    unsigned size() const { return unsigned(workers_.size()) + 1; }  // workers + the caller
    // Calls task(i) for i in [0, count) across the pool (the caller takes part). The task is passed
    // by reference, never copied or type-erased onto the heap.
    template <class F>
    void run(std::size_t count, F& task) {
        run_raw(
            count, [](void* f, std::size_t i) { (*static_cast<F*>(f))(i); }, &task);
    }

  private:
    using RawTask = void (*)(void*, std::size_t);
    void run_raw(std::size_t count, RawTask fn, void* ctx);
    void worker_loop();
    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    RawTask fn_ = nullptr;
    void* ctx_ = nullptr;
    std::size_t count_ = 0, next_ = 0, finished_ = 0;
    std::uint64_t generation_ = 0;
    bool stop_ = false;
};

// compute_light_vectors split into about equal vertex counts over `pool`. L is bit-identical to the
// serial call; H agrees to within the kernel tolerance (a vertex may move between the vectorized
// body and the scalar remainder, which compute 1/|v| differently in the last bits).
void compute_light_vectors_parallel(WorkerPool& pool, const LightingStreams& s,
                                    const LightVectorRequest& request,
                                    std::span<const VertexRange> ranges, float* out_l,
                                    float* out_h);

}  // namespace tangent
