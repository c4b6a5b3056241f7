#pragma once
// Internals of tangent::Renderer shared by its translation units (engine/src/gl only).
#include <tangent/frame_prep.hpp>
#include <tangent/renderer.hpp>
#include <tangent/transform.hpp>

#include <epoxy/gl.h>

#include <array>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace tangent {

// Slots are reused after removal; a removal bumps the slot's generation, so old handles go stale.
struct MeshEntry {
    std::shared_ptr<const PreparedMesh> data;
    std::uint32_t generation = 1;
    bool alive = false;
};

struct MaterialEntry {
    MaterialDesc desc;
    std::optional<Tier> forced;
    TierChoice choice;
    std::uint32_t generation = 1;
    bool alive = false;
    GLuint diffuse_tex = 0;
    GLuint normal_tex = 0;
    bool perpixel_failed = false;    // its shader did not build: capped at dot3
    std::string last_exponent_note;  // the dot3 exponent line last logged for it
};

struct Renderer::Impl {
    Capabilities supported;
    Capabilities active;
    CapabilityMask mask;
    RendererDesc desc;
    std::vector<MeshEntry> meshes;
    std::vector<MaterialEntry> materials;
    std::vector<std::uint32_t> free_meshes, free_materials;  // slots to reuse
    std::vector<std::uint32_t> live_materials;               // slot indices, in order of adding
    std::size_t live_meshes = 0;
    // The last frame's (mesh, material) pairs: what "in use" means for remove_material.
    std::vector<std::pair<MeshHandle, MaterialHandle>> last_items;
    FramePreparer preparer;
    std::vector<std::string> log;
    std::set<std::string> logged;
    FrameStats stats;
    std::uint64_t frame = 0;

    // Shared GL objects, created on first use by the tier that needs them.
    GLuint cube_map = 0;                  // dot3
    GLuint white_tex = 0;                 // dot3 spare units
    GLuint flat_normal = 0;               // dot3 materials without a normal map
    std::map<unsigned, GLuint> programs;  // perpixel variants by feature key
    std::set<unsigned> failed_programs;

    // GPU timing: a ring of GL_TIME_ELAPSED queries read back only when available (no stall).
    bool gpu_timing = false;
    std::array<GLuint, 4> timer_queries{};
    std::array<bool, 4> timer_pending{};
    std::size_t timer_next = 0;
    double last_gpu_ms = -1.0;
    void begin_gpu_timer();
    void end_gpu_timer();

    // Scratch, reused every frame.
    std::vector<float> colors;

    // Logs a line once. The set of lines already said is bounded (kMaxLogged): past it, it starts
    // over, so a line may be said again after thousands of others.
    void note(const std::string& line);
    static constexpr std::size_t kMaxLogged = 4096;
    void choose(MaterialEntry& m, std::string_view name);
    void release_unused();
    void release_textures(MaterialEntry& m);

    // Counted GL entry points: every call that needs a feature goes through one of these.
    void count(Feature f) { ++stats.feature_calls.calls[static_cast<std::size_t>(f)]; }
    void active_texture(int unit);
    void client_active_texture(int unit);

    // GLSL entry points: core names on GL >= 2.0, the ARB shader-object trio's before it (their
    // functions are not aliases of the core ones). Each call is counted.
    bool glsl_core() const { return active.gl_version >= GlVersion{2, 0}; }
    GLuint glsl_create_shader(GLenum type);
    void glsl_delete(GLuint object, bool program);
    void glsl_use(GLuint program);
    GLint glsl_uniform(GLuint program, const char* name);

    GLuint upload_color_texture(const Image8& img);
    GLuint upload_normal_map(const Image8& img);
    GLuint ensure_cube_map();
    GLuint ensure_white();
    GLuint ensure_flat_normal();
    GLuint ensure_program(unsigned key, std::string& error);

    // The tiers. Each draws one item with everything set up by render() (matrices, arrays bound to
    // `mesh`); they return the passes drawn.
    // `it` says what to draw (mesh, frame, the lights that reach it and, for dot3, their vectors).
    int draw_gouraud(const PreparedItem& it, MaterialEntry& m, const FrameDesc& f, bool diffuse,
                     bool specular);
    int draw_dot3(const PreparedItem& it, MaterialEntry& m, const FrameDesc& f, bool diffuse,
                  bool specular);
    int draw_perpixel(const PreparedItem& it, MaterialEntry& m, const FrameDesc& f,
                      glm::dvec3 eye_world, bool diffuse, bool specular);
};

}  // namespace tangent
