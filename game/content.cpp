#include "content.hpp"

#include <tangent/three_spheres_draw.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace demo {

void Content::load(tangent::Renderer& renderer, const Options& opt, const tangent::GltfScene* gltf,
                   tangent::EnvironmentHandle environment) {
    graph_.set_environment(environment, opt.environment_intensity, opt.environment_rotation);
    if (opt.crowd) {
        // Asked for levels from the start: the sphere carries its own, as a game's asset would
        // (otherwise they would be 50% more vertices for dot3's light vectors, unused).
        tangent::CrowdDesc crowd = *opt.crowd;
        crowd.authored_lods = opt.lod_pixels > 0.0;
        load_crowd(renderer, crowd);
        return;
    }
    if (!gltf) {
        const tangent::ThreeSphereScene spheres = tangent::make_three_sphere_scene();
        orbiting_ = tangent::add_three_spheres(renderer, graph_, spheres).light;
        const glm::dvec3 l0 = spheres.light_position;
        orbit_radius_ = std::hypot(l0.x, l0.z);
        orbit_phase_ = std::atan2(l0.x, l0.z);
        orbit_height_ = l0.y;
        orbit_distance_ = glm::length(spheres.eye - spheres.target);
        return;
    }
    for (const std::string& w : gltf->warnings) {
        std::cerr << "tangent-demo: " << w << "\n";
    }
    // The default rig unless --orbit-light; its studio unless --environment named one (or none).
    tangent::GltfInstanceOptions rig;
    rig.default_lighting = !opt.orbit_light;
    rig.default_environment = !opt.environment;
    rig.environment_size = 128;
    instance_ = tangent::instantiate_gltf(*gltf, renderer, graph_, rig);
    graph_.set_environment(graph_.environment(), opt.environment_intensity,
                           opt.environment_rotation);
    renderer.wait_for_environment(graph_.environment());  // every frame lit by it, headless too
    gltf_ = gltf;
    const tangent::GltfInstance& instance = instance_;
    double radius = 1.0;
    if (instance.bounds.valid) {
        orbit_centre_ = (instance.bounds.min + instance.bounds.max) * 0.5;
        radius = std::max(1e-3, glm::length(instance.bounds.max - instance.bounds.min) * 0.5);
    }
    orbit_distance_ = 3.0 * radius;
    if (!instance.has_camera) {
        scene_camera_ = tangent::frame_bounds(instance.bounds, double(opt.width) / opt.height);
    }
    if (!instance.has_light && opt.orbit_light) {
        std::cerr << "tangent-demo: " << opt.scene
                  << " has no lights; adding an orbiting point light (--orbit-light)\n";
        orbiting_ = graph_.create_node({}, "demo light");
        (void)graph_.set_light(orbiting_, {});
        orbit_radius_ = 2.0 * radius;
        orbit_height_ = radius;
    } else if (!instance.has_light) {
        std::cerr << "tangent-demo: " << opt.scene
                  << " has no lights; lit by the default rig (a key light fixed to the view"
                  << (rig.default_environment ? ", the studio environment" : "")
                  << "; --orbit-light for the orbiting point light)\n";
    }
}

void Content::load_crowd(tangent::Renderer& renderer, const tangent::CrowdDesc& crowd) {
    crowd_ = tangent::add_crowd(renderer, graph_, crowd);
    graph_.update();
    orbiting_ = crowd_->light;
    const double half = crowd_->bounds.max.x;
    orbit_radius_ = half;
    orbit_height_ = 0.5 * half;
    orbit_phase_ = 0.6;
    orbit_distance_ = glm::length(glm::dvec3(graph_.world(crowd_->camera).value()[3]));
}

void Content::animate(std::uint64_t frame) {
    if (crowd_) {
        tangent::animate_crowd(graph_, *crowd_, frame);
    }
}

double Content::animation_length() const {
    return gltf_ && !gltf_->animations.empty() ? gltf_->animations.front().duration() : 0.0;
}

void Content::pose(double seconds) {
    const double length = animation_length();
    if (length <= 0.0) {
        return;
    }
    const double t = std::fmod(std::max(0.0, seconds), length);
    if (auto st = tangent::animate_gltf(*gltf_, instance_, graph_, 0, t); !st) {
        std::cerr << "tangent-demo: " << st.error() << "\n";
    }
}

tangent::CameraDesc Content::initial_camera(int width, int height) {
    return frame(width, height, std::nullopt).camera;
}

void Content::orbit_light(double angle) {
    if (!graph_.alive(orbiting_)) {
        return;
    }
    const double a = orbit_phase_ + angle;
    (void)graph_.set_world_position(
        orbiting_, orbit_centre_ + glm::dvec3(orbit_radius_ * std::sin(a), orbit_height_,
                                              orbit_radius_ * std::cos(a)));
}

const tangent::FrameDesc& Content::frame(int width, int height,
                                         const std::optional<tangent::CameraDesc>& camera) {
    graph_.set_camera_override(camera ? camera : scene_camera_);
    graph_.update();
    return graph_.frame(width, height);
}

}  // namespace demo
