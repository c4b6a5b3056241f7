// Scene assembly: CPU data from io (a GltfScene) into the renderer (gl) and the scene graph (core).
// It lives above both, in the umbrella library, so io never includes the renderer.
#include <tangent/animation.hpp>
#include <tangent/environment.hpp>
#include <tangent/gltf.hpp>
#include <tangent/material_library.hpp>
#include <tangent/renderer.hpp>
#include <tangent/scene_assembly.hpp>

namespace tangent {

glm::dmat4 default_key_light_in_view() {
    const glm::dvec3 z = glm::normalize(glm::dvec3(-0.6, 0.6, 1.0));
    const glm::dvec3 x = glm::normalize(glm::cross(glm::dvec3(0.0, 1.0, 0.0), z));
    const glm::dvec3 y = glm::cross(z, x);
    return glm::dmat4(glm::dvec4(x, 0.0), glm::dvec4(y, 0.0), glm::dvec4(z, 0.0),
                      glm::dvec4(0.0, 0.0, 0.0, 1.0));
}

namespace {

// GltfInstanceOptions::default_lighting: the key light where the file brings none, the studio
// environment where the scene names none.
void add_default_rig(GltfInstance& inst, Renderer& renderer, Scene& scene,
                     const GltfInstanceOptions& options) {
    const bool environment = options.default_environment && !scene.environment().valid();
    if (inst.has_light && !environment) {
        return;  // nothing to add
    }
    auto studio = std::make_shared<const EnvironmentCube>(
        studio_environment(std::clamp(options.environment_size, 8, 1024)));
    if (!inst.has_light) {
        SceneLight key;
        key.kind = LightKind::Directional;
        key.intensity = key_light_intensity(project_irradiance(*studio));
        inst.default_light = scene.create_node({}, "default key light");
        (void)scene.set_light(inst.default_light, key);
        (void)scene.attach_to_view(inst.default_light, default_key_light_in_view());
    }
    if (environment) {
        if (auto added = renderer.add_environment(std::move(studio), "studio")) {
            inst.default_environment = *added;
            scene.set_environment(*added);
        }
    }
}

}  // namespace

GltfInstance instantiate_gltf(const GltfScene& g, Renderer& renderer, Scene& scene,
                              const GltfInstanceOptions& options) {
    GltfInstance inst;
    for (const MaterialDesc& m : g.materials) {
        inst.materials.push_back(renderer.add_material(m));
    }
    MaterialDesc def;
    def.name = "default";
    inst.default_material = renderer.add_material(def);
    std::vector<MeshHandle>& meshes = inst.meshes;
    for (const GltfPrimitive& p : g.primitives) {
        meshes.push_back(renderer.add_mesh(p.mesh));
    }
    inst.nodes.resize(g.nodes.size());
    // Parents first: walk until every node is created.
    std::vector<bool> done(g.nodes.size(), false);
    for (std::size_t pass = 0, made = 0; made < g.nodes.size() && pass <= g.nodes.size(); ++pass) {
        for (std::size_t i = 0; i < g.nodes.size(); ++i) {
            const GltfNode& n = g.nodes[i];
            if (done[i] || (n.parent >= 0 && !done[std::size_t(n.parent)])) {
                continue;
            }
            const NodeHandle parent =
                n.parent >= 0 ? inst.nodes[std::size_t(n.parent)] : NodeHandle{};
            const NodeHandle h = scene.create_node(parent, n.name);
            (void)scene.set_matrix(h, n.local);
            for (std::size_t k = 0; k < n.primitives.size(); ++k) {
                const GltfPrimitive& p = g.primitives[std::size_t(n.primitives[k])];
                // Each primitive is its own child node so one node can carry several materials.
                const NodeHandle ph = n.primitives.size() == 1
                                          ? h
                                          : scene.create_node(h, n.name + "#" + std::to_string(k));
                const MaterialHandle mat = p.material >= 0 ? inst.materials[std::size_t(p.material)]
                                                           : inst.default_material;
                (void)scene.set_mesh(ph, p.mesh, meshes[std::size_t(n.primitives[k])], mat);
            }
            if (n.light) {
                (void)scene.set_light(h, *n.light);
                inst.has_light = true;
            }
            if (n.camera && !inst.has_camera) {
                (void)scene.set_camera(h, *n.camera);
                inst.has_camera = true;
            }
            inst.nodes[i] = h;
            done[i] = true;
            ++made;
        }
    }
    if (options.default_lighting) {
        add_default_rig(inst, renderer, scene, options);
    }
    if (options.srgb_output) {
        scene.set_output(ColorEncoding::Srgb);
    }
    scene.update();
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
        for (int pi : g.nodes[i].primitives) {
            const Aabb b = transform_bounds(g.primitives[std::size_t(pi)].mesh->bounds,
                                            *scene.world(inst.nodes[i]));
            if (!b.valid) {
                continue;
            }
            if (!inst.bounds.valid) {
                inst.bounds = b;
            } else {
                inst.bounds.min = glm::min(inst.bounds.min, b.min);
                inst.bounds.max = glm::max(inst.bounds.max, b.max);
            }
        }
    }
    return inst;
}

Status remove_gltf(GltfInstance& inst, Renderer& renderer, Scene& scene, MaterialLibrary* files) {
    for (const NodeHandle n : inst.nodes) {
        if (scene.alive(n)) {
            (void)scene.destroy_node(n);  // a subtree may already be gone with its parent
        }
    }
    if (scene.alive(inst.default_light)) {
        (void)scene.destroy_node(inst.default_light);
    }
    Status first = Ok{};
    auto keep_first = [&](Status s) {
        if (!s && first) {
            first = std::move(s);
        }
    };
    if (inst.default_environment.valid()) {
        if (scene.environment() == inst.default_environment) {
            scene.set_environment({});
        }
        if (renderer.has_environment(inst.default_environment)) {
            keep_first(renderer.remove_environment(inst.default_environment));
        }
    }
    // Meshes first: a material is in use only while a live mesh draws it.
    for (const MeshHandle m : inst.meshes) {
        if (renderer.mesh(m)) {
            keep_first(renderer.remove_mesh(m));
        }
    }
    inst.materials.push_back(inst.default_material);
    for (const MaterialHandle m : inst.materials) {
        if (files && files->binding(m)) {
            keep_first(files->unbind(m));
        }
        if (renderer.material(m)) {
            keep_first(renderer.remove_material(m));
        }
    }
    inst = GltfInstance{};
    return first;
}

Status animate_gltf(const GltfScene& gltf, const GltfInstance& instance, Scene& scene,
                    std::size_t index, double seconds) {
    if (index >= gltf.animations.size()) {
        return Error{"animate_gltf: animation " + std::to_string(index) + " out of range (" +
                     std::to_string(gltf.animations.size()) + " animations)"};
    }
    std::vector<Trs> base, pose;
    std::vector<bool> touched;
    base.reserve(gltf.nodes.size());
    for (const GltfNode& n : gltf.nodes) {
        base.push_back(n.trs);
    }
    pose_at(gltf.animations[index], seconds, base, pose, touched);
    for (std::size_t i = 0; i < touched.size() && i < instance.nodes.size(); ++i) {
        if (touched[i]) {
            if (auto st = scene.set_trs(instance.nodes[i], pose[i]); !st) {
                return st;
            }
        }
    }
    return Ok{};
}

}  // namespace tangent
