#include <tangent/crowd.hpp>
#include <tangent/three_spheres.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <charconv>
#include <cmath>

namespace tangent {
namespace {

constexpr double kSpacing = 2.5;  // centre to centre, spheres of radius 1 (as the OSG peer's)

bool parse_number(std::string_view s, double& out) {
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc{} && ptr == s.data() + s.size() && std::isfinite(out);
}

glm::dvec3 grid_position(int i, int side) {
    return {(i % side - (side - 1) / 2.0) * kSpacing, (i / side - (side - 1) / 2.0) * kSpacing,
            0.0};
}

}  // namespace

bool is_crowd_spec(std::string_view scene) {
    return scene.starts_with("crowd:");
}

Result<CrowdDesc> parse_crowd(std::string_view spec) {
    const std::string text(spec);
    auto bad = [&](const std::string& why) {
        return Error{"scene '" + text + "': " + why + " (expected crowd:N or crowd:N:MOVING%)"};
    };
    if (!is_crowd_spec(spec)) {
        return bad("not a crowd");
    }
    std::string_view rest = spec.substr(6);
    const std::size_t colon = rest.find(':');
    double n = 0.0, moving = 0.0;
    if (!parse_number(rest.substr(0, colon), n) || n != std::floor(n) || n < 1 || n > kMaxCrowd) {
        return bad("N must be a whole number from 1 to " + std::to_string(kMaxCrowd));
    }
    if (colon != std::string_view::npos) {
        std::string_view m = rest.substr(colon + 1);
        if (m.ends_with('%')) {
            m.remove_suffix(1);
        }
        if (!parse_number(m, moving) || moving < 0.0 || moving > 100.0) {
            return bad("MOVING% must be a number from 0 to 100");
        }
    }
    CrowdDesc d;
    d.count = int(n);
    d.moving_percent = moving;
    return d;
}

CrowdNodes add_crowd(Renderer& renderer, Scene& scene, const CrowdDesc& desc) {
    CrowdNodes c;
    const auto sphere = [](int segments) {
        return make_uv_sphere(1.0f, std::max(3, segments), std::max(2, segments / 2));
    };
    std::vector<Mesh> levels;
    for (const int d : {2, 3, 4}) {
        if (desc.authored_lods && desc.segments / d >= 6) {
            levels.push_back(sphere(desc.segments / d));
        }
    }
    auto mesh = prepare_mesh_with_lods(sphere(desc.segments), std::move(levels), "crowd sphere");
    c.mesh = renderer.add_mesh(mesh);
    const SceneSphere base = make_three_sphere_scene().spheres[2];  // bump_specular
    const glm::dvec3 tints[3] = {{0.85, 0.55, 0.45}, {0.5, 0.75, 0.5}, {0.55, 0.6, 0.9}};
    for (int m = 0; m < 3; ++m) {
        SceneSphere s = base;
        s.name = "crowd_" + std::to_string(m);
        s.diffuse = tints[m];
        const SceneTextures t =
            make_scene_textures(s, desc.texture_width, std::max(1, desc.texture_width / 2));
        c.materials[std::size_t(m)] = renderer.add_material(scene_material(s, t));
    }
    const int side = int(std::ceil(std::sqrt(double(desc.count))));
    const std::size_t moving = std::size_t(std::llround(desc.count * desc.moving_percent / 100.0));
    c.nodes.reserve(std::size_t(desc.count));
    for (int i = 0; i < desc.count; ++i) {
        const NodeHandle h = scene.create_node({}, "crowd " + std::to_string(i));
        (void)scene.set_matrix(h, glm::translate(glm::dmat4(1.0), grid_position(i, side)));
        (void)scene.set_mesh(h, mesh, c.mesh, c.materials[std::size_t(i % 3)]);
        c.nodes.push_back(h);
    }
    for (std::size_t k = 0; k < moving; ++k) {  // spread evenly over the grid
        c.moving.push_back(k * std::size_t(desc.count) / moving);
    }
    const double half = (side - 1) / 2.0 * kSpacing + 1.0;
    c.bounds = {{-half, -half, -1.0}, {half, half, 1.0}, true};
    c.light = scene.create_node({}, "crowd light");
    (void)scene.set_matrix(c.light, glm::translate(glm::dmat4(1.0), glm::dvec3(half, half, half)));
    (void)scene.set_light(c.light, SceneLight{});
    c.camera = scene.create_node({}, "crowd camera");
    const double distance = half / std::tan(0.5 * 0.6) * 1.1;  // fov 0.6 rad sees the grid's height
    (void)scene.set_matrix(c.camera,
                           glm::inverse(glm::lookAt(glm::dvec3(0.0, 0.0, distance), glm::dvec3(0.0),
                                                    glm::dvec3(0, 1, 0))));
    (void)scene.set_camera(c.camera, SceneCamera{0.6, distance * 0.01, distance * 10.0});
    return c;
}

void animate_crowd(Scene& scene, const CrowdNodes& crowd, std::uint64_t frame) {
    const int side = int(std::ceil(std::sqrt(double(crowd.nodes.size()))));
    for (const std::size_t i : crowd.moving) {
        const double angle = 0.05 * double(frame) + 0.1 * double(i);
        const glm::dmat4 m = glm::rotate(
            glm::translate(glm::dmat4(1.0), grid_position(int(i), side)), angle, {0.0, 1.0, 0.0});
        (void)scene.set_matrix(crowd.nodes[i], m);
    }
}

}  // namespace tangent
