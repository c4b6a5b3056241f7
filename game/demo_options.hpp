#pragma once
// tangent-demo's command line (DESIGN §9 — outside scripts rely on these flags).
#include <tangent/crowd.hpp>
#include <tangent/mask.hpp>
#include <tangent/result.hpp>

#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

namespace demo {

struct Options {
    bool headless = false;      // forced by --headless, or chosen when no display exists
    std::optional<int> frames;  // --frames N; headless default 120, windowed: until closed
    int width = 1280;           // --size WxH
    int height = 720;
    std::string scene;  // --scene PATH.gltf|glb|crowd:N[:M]; empty = built-in three spheres
    std::optional<tangent::CrowdDesc> crowd;  // --scene crowd:N[:M]
    tangent::CapabilityMask
        mask;                 // --technique, --disable-ext, --max-gl-version, --max-texture-units
    bool diffuse = true;      // --no-diffuse
    bool specular = true;     // --no-specular
    glm::vec3 ambient{0.0f};  // --ambient V or R,G,B: the scene ambient (FrameDesc::ambient)
    double lod_pixels = 0.0;  // --lod-pixels V (RendererDesc::lod_pixels; 0: full meshes only)
    // --environment studio|none|PATH (Scene::set_environment), its intensity and rotation about +Y
    // in radians (--environment-intensity, --environment-rotation). Unset: a glTF scene gets the
    // default rig's studio (unless --orbit-light), the built-in scenes none.
    std::optional<std::string> environment;
    // --orbit-light: a glTF without lights gets the orbiting point light instead of the default
    // rig (instantiate_gltf's default_lighting).
    bool orbit_light = false;
    float environment_intensity = 1.0f;
    float environment_rotation = 0.0f;
    bool animate = false;                 // --animate: play the glTF's first animation (looped)
    bool compress_textures = false;       // --compress-textures (RendererDesc::compress_textures)
    bool dot3_fused_specular = true;      // --dot3-alpha-specular: false (RendererDesc's field)
    bool release_uploaded_images = true;  // --keep-decoded-maps: false (RendererDesc's field)
    std::string screenshot;               // --screenshot PATH.png
    std::string report;                   // --report PATH.json
    std::optional<bool> panel;  // --panel / --no-panel; default: on in a window, off headless
    std::string materials;      // --materials DIR; empty = beside the scene / assets/materials
    std::string select;         // --select NAME: the material the panel opens on
    std::vector<std::string> disabled_workarounds;  // TANGENT_DISABLE_WORKAROUNDS
    bool accuracy = false;  // --accuracy: the report's "accuracy" (the last frame vs its reference)
    // --profile compat|core (else TANGENT_GL_PROFILE): the context the demo asks for.
    std::optional<tangent::GlProfile> profile;
    bool help = false;
};

// Parses argv[1..]; errors name the flag and the bad value. Flags may be given as "--flag value" or
// "--flag=value".
tangent::Result<Options> parse_options(const std::vector<std::string>& args);

const char* usage();

}  // namespace demo
