#pragma once
// The smallest real render the engine has before the material tiers land: the paper's three spheres
// lit per vertex by fixed-function GL 1.1 (the future gouraud tier's state setup). Draws into the
// current context's default framebuffer.
#include <tangent/mesh.hpp>

#include <glm/glm.hpp>

namespace tangent {

struct PreviewDesc {
    int width = 1280;
    int height = 720;
    int sphere_segments = 48;
    int sphere_rings = 24;
    glm::vec3 light_position{0.0f, 2.0f, 4.0f};  // world space, point light
    glm::vec3 light_color{1.0f, 1.0f, 1.0f};
    glm::vec3 diffuse{0.8f, 0.55f, 0.35f};
    glm::vec3 specular{0.6f, 0.6f, 0.6f};
    float shininess = 32.0f;  // clamped to GL's 128
    bool draw_diffuse = true;
    bool draw_specular = true;
};

// Stats of one preview frame.
struct PreviewStats {
    int draw_calls = 0;
    int vertices = 0;
};

PreviewStats draw_three_spheres_preview(const PreviewDesc& desc);

}  // namespace tangent
