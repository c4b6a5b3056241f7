// tangent-bench: Google Benchmark for the CPU core. Ratios are what matter (this machine is noisy):
// run all of them in one process, compare items_per_second (vertices per second) side by side.
#include <tangent/frame_prep.hpp>
#include <tangent/light_vectors.hpp>
#include <tangent/mesh.hpp>
#include <tangent/scene.hpp>
#include <tangent/worker_pool.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <benchmark/benchmark.h>

#include <cstring>
#include <random>
#include <vector>

namespace {

// A mesh with `n` vertices of random positions and random orthonormal frames.
tangent::Mesh random_mesh(std::size_t n) {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    tangent::Mesh m;
    m.positions.resize(n);
    m.normals.resize(n);
    m.tangents.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        m.positions[i] = {u(rng) * 5, u(rng) * 5, u(rng) * 5};
        glm::vec3 nn = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 2));
        glm::vec3 t = glm::normalize(glm::cross(nn, glm::vec3(0.3f, 1, 0.1f)));
        m.normals[i] = nn;
        m.tangents[i] = glm::vec4(t, i % 7 == 0 ? -1.0f : 1.0f);
    }
    return m;
}

// The naive version: plain GLM, array of structs, position + T + B + N in, L + H out.
struct NaiveVertex {
    glm::vec3 p, t, b, n;
};
struct NaiveOut {
    glm::vec3 l, h;
};

void naive_light_vectors(const std::vector<NaiveVertex>& in, glm::vec3 light, glm::vec3 eye,
                         std::vector<NaiveOut>& out) {
    for (std::size_t i = 0; i < in.size(); ++i) {
        const NaiveVertex& v = in[i];
        const glm::vec3 l = light - v.p;
        const glm::vec3 e = eye - v.p;
        const glm::mat3 tbn = glm::transpose(glm::mat3(v.t, v.b, v.n));
        const glm::vec3 h = glm::normalize(l) + glm::normalize(e);
        out[i].l = tbn * l;
        out[i].h = tbn * h;
    }
}

const glm::vec3 kLight(3.0f, 4.0f, 10.0f);
const glm::vec3 kEye(0.0f, 1.0f, 12.0f);

void BM_LightVectorsNaive(benchmark::State& state) {
    const std::size_t n = std::size_t(state.range(0));
    const tangent::Mesh m = random_mesh(n);
    std::vector<NaiveVertex> in(n);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec3 t(m.tangents[i]);
        in[i] = {m.positions[i], t, glm::cross(m.normals[i], t) * m.tangents[i].w, m.normals[i]};
    }
    std::vector<NaiveOut> out(n);
    for (auto _ : state) {
        naive_light_vectors(in, kLight, kEye, out);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(n));
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(n) *
                            std::int64_t(sizeof(NaiveVertex) + sizeof(NaiveOut)));
}

void kernel_bench(benchmark::State& state, bool half, tangent::WorkerPool* pool) {
    const std::size_t n = std::size_t(state.range(0));
    const tangent::LightingStreams s = tangent::make_lighting_streams(random_mesh(n));
    std::vector<float> l(3 * n), h(3 * n);
    const tangent::VertexRange all{0, std::uint32_t(n)};
    tangent::LightVectorRequest req;
    req.light = kLight;
    req.eye = kEye;
    req.want_half = half;
    for (auto _ : state) {
        if (pool) {
            tangent::compute_light_vectors_parallel(*pool, s, req, std::span(&all, 1), l.data(),
                                                    h.data());
        } else {
            tangent::compute_light_vectors(s, req, std::span(&all, 1), l.data(), h.data());
        }
        benchmark::DoNotOptimize(l.data());
        benchmark::DoNotOptimize(h.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(n));
    const std::size_t bytes = half ? s.bytes_per_vertex_lh() : (12 + 3) * sizeof(float);
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(n * bytes));
}

// The engine's kernel doing the naive version's job: L and H for every vertex.
void BM_LightVectors(benchmark::State& state) {
    kernel_bench(state, true, nullptr);
}
// Diffuse only (no specular planned): no H.
void BM_LightVectorsDiffuseOnly(benchmark::State& state) {
    kernel_bench(state, false, nullptr);
}
// L and H split over two threads.
void BM_LightVectorsParallel(benchmark::State& state) {
    static tangent::WorkerPool pool(2);
    kernel_bench(state, true, &pool);
}

// memcpy with the same memory traffic as BM_LightVectors: the kernel reads 48 and writes 24 bytes
// per vertex (72 in all); a memcpy of 36 bytes per vertex reads 36 and writes 36.
void BM_StreamCopy(benchmark::State& state) {
    const std::size_t n = std::size_t(state.range(0));
    const std::size_t bytes = n * (12 + 6) * sizeof(float) / 2;
    std::vector<char> src(bytes, 1), dst(bytes, 0);
    for (auto _ : state) {
        std::memcpy(dst.data(), src.data(), bytes);
        benchmark::DoNotOptimize(dst.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(n));
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(2 * bytes));
}

// One frame of the scene's CPU half: update() (dirty subtrees), frame() (culling, light reach) and
// the FramePreparer (light vectors for dot3 items, L and H), with state.range(1) per mille of the
// nodes moving each frame. Cost should follow what changed.
void BM_SceneFrame(benchmark::State& state) {
    const int n = int(state.range(0));
    const int moving = int(std::int64_t(n) * state.range(1) / 1000);
    tangent::Scene scene;
    const auto mesh = tangent::prepare_mesh(tangent::make_uv_sphere(0.4f, 8, 4));
    const tangent::NodeHandle cam = scene.create_node();
    (void)scene.set_trs(cam, tangent::Trs{{0, 0, 800}, {1, 0, 0, 0}, {1, 1, 1}});
    (void)scene.set_camera(cam, {1.0, 0.1, 5000.0});
    const tangent::NodeHandle light = scene.create_node();
    (void)scene.set_trs(light, tangent::Trs{{0, 0, 60}, {1, 0, 0, 0}, {1, 1, 1}});
    (void)scene.set_light(light, {});
    const int side = int(std::ceil(std::sqrt(double(n))));
    std::vector<tangent::NodeHandle> nodes;
    for (int i = 0; i < n; ++i) {
        const tangent::NodeHandle h = scene.create_node();
        (void)scene.set_matrix(
            h, glm::translate(glm::dmat4(1.0),
                              glm::dvec3(i % side - side / 2, i / side - side / 2, 0)));
        (void)scene.set_mesh(h, mesh, {0, 1}, {0, 1});
        nodes.push_back(h);
    }
    tangent::FramePreparer prep;
    // The plan the renderer hands the preparer: every item a dot3 item with specular.
    std::vector<tangent::PlannedItem> plan;
    auto planned = [&](const tangent::FrameDesc& f) -> std::span<const tangent::PlannedItem> {
        plan.assign(f.items.size(), {mesh.get(), tangent::ItemNeeds{true, true, true}});
        return plan;
    };
    {
        // First frame outside the timing: it computes every pair once.
        scene.update();
        tangent::PrepStats first;
        const tangent::FrameDesc& f = scene.frame(1280, 720);
        prep.prepare(f, planned(f), first);
    }
    std::size_t frame = 0, vertices = 0;
    for (auto _ : state) {
        ++frame;
        for (int k = 0; k < moving; ++k) {
            const int i = int((frame * 7919 + std::size_t(k) * 104729) % std::size_t(n));
            (void)scene.set_matrix(
                nodes[std::size_t(i)],
                glm::translate(glm::dmat4(1.0), glm::dvec3(i % side - side / 2, i / side - side / 2,
                                                           0.01 * double(frame % 10))));
        }
        scene.update();
        tangent::PrepStats stats;
        const tangent::FrameDesc& f = scene.frame(1280, 720);
        prep.prepare(f, planned(f), stats);
        vertices += stats.vertices_updated;
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * n);
    state.counters["vertices_updated_per_frame"] =
        double(vertices) / double(std::max<std::size_t>(frame, 1));
}

}  // namespace

BENCHMARK(BM_SceneFrame)
    ->Args({1000, 0})
    ->Args({1000, 10})
    ->Args({10000, 0})
    ->Args({10000, 10})
    ->Args({100000, 0})
    ->Args({100000, 10})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LightVectorsNaive)->Arg(10000)->Arg(100000)->Arg(1000000);
BENCHMARK(BM_LightVectors)->Arg(10000)->Arg(100000)->Arg(1000000);
BENCHMARK(BM_StreamCopy)->Arg(10000)->Arg(100000)->Arg(1000000);
BENCHMARK(BM_LightVectorsDiffuseOnly)->Arg(10000)->Arg(100000)->Arg(1000000);
BENCHMARK(BM_LightVectorsParallel)->Arg(100000)->Arg(1000000)->UseRealTime();

BENCHMARK_MAIN();
