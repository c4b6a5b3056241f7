#include <tangent/scene.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

namespace tangent {
namespace {

using Clock = std::chrono::steady_clock;

// Frustum planes (a, b, c, d), inside where a x + b y + c z + d >= 0 (Gribb & Hartmann).
std::array<glm::dvec4, 6> frustum_planes(const glm::dmat4& view_proj) {
    const glm::dmat4 m = glm::transpose(view_proj);
    return {m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] + m[2], m[3] - m[2]};
}

bool outside(const std::array<glm::dvec4, 6>& planes, const Aabb& b) {
    for (const glm::dvec4& p : planes) {
        // The box corner furthest along the plane normal.
        const glm::dvec3 v(p.x >= 0 ? b.max.x : b.min.x, p.y >= 0 ? b.max.y : b.min.y,
                           p.z >= 0 ? b.max.z : b.min.z);
        if (p.x * v.x + p.y * v.y + p.z * v.z + p.w < 0.0) {
            return true;
        }
    }
    return false;
}

double distance_to_box(glm::dvec3 p, const Aabb& b) {
    const glm::dvec3 d = glm::max(glm::max(b.min - p, p - b.max), glm::dvec3(0.0));
    return glm::length(d);
}

}  // namespace

glm::dmat4 Trs::matrix() const {
    return glm::translate(glm::dmat4(1.0), translation) * glm::mat4_cast(rotation) *
           glm::scale(glm::dmat4(1.0), scale);
}

CameraDesc frame_bounds(const Aabb& bounds, double aspect) {
    const glm::dvec3 centre = bounds.valid ? (bounds.min + bounds.max) * 0.5 : glm::dvec3(0.0);
    const double radius =
        bounds.valid ? std::max(1e-3, glm::length(bounds.max - bounds.min) * 0.5) : 1.0;
    // Three-quarter, from +Z; a model flat along Y (a floor, a plane facing up) or X (a wall facing
    // the side) would be a sliver from there, so it is seen from above or from +X.
    glm::dvec3 from(0.6, 0.45, 1.0);
    if (bounds.valid) {
        const glm::dvec3 e = bounds.max - bounds.min;
        const double widest = std::max({e.x, e.y, e.z});
        if (e.y < 0.25 * widest && e.y <= e.x && e.y <= e.z) {
            from = {0.6, 1.4, 1.0};
        } else if (e.x < 0.25 * widest && e.x <= e.z) {
            from = {1.0, 0.45, 0.6};
        }
    }
    CameraDesc cam;
    cam.view = glm::lookAt(centre + glm::normalize(from) * radius * std::sqrt(9.09), centre,
                           glm::dvec3(0, 1, 0));
    cam.projection = glm::perspective(0.6, aspect, radius * 0.01, radius * 100.0);
    return cam;
}

Aabb transform_bounds(const Aabb& b, const glm::dmat4& w) {
    Aabb out;
    if (!b.valid) {
        return out;
    }
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 c(k & 1 ? b.max.x : b.min.x, k & 2 ? b.max.y : b.min.y,
                           k & 4 ? b.max.z : b.min.z);
        const glm::dvec3 p = glm::dvec3(w * glm::dvec4(c, 1.0));
        if (!out.valid) {
            out = {p, p, true};
        } else {
            out.min = glm::min(out.min, p);
            out.max = glm::max(out.max, p);
        }
    }
    return out;
}

Scene::Node* Scene::get(NodeHandle h) {
    return h.index < nodes_.size() && nodes_[h.index].alive &&
                   nodes_[h.index].generation == h.generation
               ? &nodes_[h.index]
               : nullptr;
}

const Scene::Node* Scene::get(NodeHandle h) const {
    return const_cast<Scene*>(this)->get(h);
}

bool Scene::alive(NodeHandle h) const {
    return get(h) != nullptr;
}

NodeHandle Scene::create_node(NodeHandle parent, std::string name) {
    std::uint32_t i;
    if (!free_.empty()) {
        i = free_.back();
        free_.pop_back();
    } else {
        i = std::uint32_t(nodes_.size());
        nodes_.emplace_back();
        nodes_[i].generation = 0;
    }
    Node& n = nodes_[i];
    const std::uint32_t gen = n.generation + 1;
    n = Node{};
    n.generation = gen;
    n.alive = true;
    n.name = std::move(name);
    if (Node* p = get(parent)) {
        n.parent = parent.index;
        p->children.push_back(i);
    }
    ++live_;
    mark_dirty(i);
    structure_changed_ = true;
    return {i, gen};
}

Status Scene::destroy_node(NodeHandle h) {
    Node* n = get(h);
    if (!n) {
        return Error{"destroy_node: stale or invalid node handle " + std::to_string(h.index)};
    }
    if (n->parent != UINT32_MAX) {
        auto& siblings = nodes_[n->parent].children;
        siblings.erase(std::remove(siblings.begin(), siblings.end(), h.index), siblings.end());
    }
    structure_changed_ = true;
    std::vector<std::uint32_t> stack{h.index};
    while (!stack.empty()) {
        const std::uint32_t i = stack.back();
        stack.pop_back();
        Node& d = nodes_[i];
        stack.insert(stack.end(), d.children.begin(), d.children.end());
        if (camera_node_ == i) {
            camera_node_ = UINT32_MAX;
        }
        if (d.light) {
            light_list_.erase(std::lower_bound(light_list_.begin(), light_list_.end(), i));
        }
        const std::uint32_t gen = d.generation;
        d = Node{};
        d.generation = gen;  // the next create_node bumps it
        free_.push_back(i);
        --live_;
    }
    return Ok{};
}

void Scene::mark_dirty(std::uint32_t i) {
    nodes_[i].dirty = true;
    if (!nodes_[i].queued) {
        nodes_[i].queued = true;
        dirty_.push_back(i);
    }
}

Status Scene::set_trs(NodeHandle h, const Trs& trs) {
    Node* n = get(h);
    if (!n) {
        return Error{"set_trs: stale or invalid node handle " + std::to_string(h.index)};
    }
    n->local = trs.matrix();
    mark_dirty(h.index);
    return Ok{};
}

Status Scene::set_matrix(NodeHandle h, const glm::dmat4& local) {
    Node* n = get(h);
    if (!n) {
        return Error{"set_matrix: stale or invalid node handle " + std::to_string(h.index)};
    }
    n->local = local;
    mark_dirty(h.index);
    return Ok{};
}

Status Scene::attach_to_view(NodeHandle h, std::optional<glm::dmat4> in_view) {
    if (!get(h)) {
        return Error{"attach_to_view: stale or invalid node handle " + std::to_string(h.index)};
    }
    std::erase_if(view_attached_, [&](const ViewAttached& a) { return a.node == h; });
    if (in_view) {
        view_attached_.push_back({h, *in_view, std::nullopt});
    }
    return Ok{};
}

// The nodes attached to the view, moved to where `cam` puts them (only those whose world differs,
// so a still camera moves nothing), and the world transforms brought up to date.
void Scene::follow_view(const CameraDesc& cam) {
    std::erase_if(view_attached_, [&](const ViewAttached& a) { return !alive(a.node); });
    if (view_attached_.empty()) {
        return;
    }
    const glm::dmat4 eye = glm::inverse(cam.view);
    bool moved = false;
    for (ViewAttached& a : view_attached_) {
        const Node& n = nodes_[a.node.index];
        const glm::dmat4 world = eye * a.in_view;
        if (n.dirty || a.placed != world || n.world != a.got) {  // camera, host or parent moved
            const glm::dmat4 parent =
                n.parent != UINT32_MAX ? nodes_[n.parent].world : glm::dmat4(1.0);
            (void)set_matrix(a.node, glm::inverse(parent) * world);
            a.placed = world;
            moved = true;
        }
    }
    if (moved) {
        const double earlier_ms = update_ms_;
        const std::size_t earlier = stats_.worlds_updated;
        update();
        update_ms_ += earlier_ms;
        stats_.worlds_updated += earlier;
        for (ViewAttached& a : view_attached_) {
            a.got = nodes_[a.node.index].world;
        }
    }
}

Result<glm::dmat4> Scene::local(NodeHandle h) const {
    const Node* n = get(h);
    if (!n) {
        return Error{"local: stale or invalid node handle " + std::to_string(h.index)};
    }
    return n->local;
}

Result<glm::dmat4> Scene::world(NodeHandle h) const {
    const Node* n = get(h);
    if (!n) {
        return Error{"world: stale or invalid node handle " + std::to_string(h.index)};
    }
    return n->world;
}

Result<std::string> Scene::name(NodeHandle h) const {
    const Node* n = get(h);
    if (!n) {
        return Error{"name: stale or invalid node handle " + std::to_string(h.index)};
    }
    return n->name;
}

std::vector<NodeHandle> Scene::children(NodeHandle h) const {
    std::vector<NodeHandle> out;
    if (const Node* n = get(h)) {
        for (std::uint32_t c : n->children) {
            out.push_back({c, nodes_[c].generation});
        }
    }
    return out;
}

std::vector<NodeHandle> Scene::roots() const {
    std::vector<NodeHandle> out;
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
        if (nodes_[i].alive && nodes_[i].parent == UINT32_MAX) {
            out.push_back({i, nodes_[i].generation});
        }
    }
    return out;
}

Status Scene::set_mesh(NodeHandle h, std::shared_ptr<const PreparedMesh> mesh, MeshHandle gpu,
                       MaterialHandle material) {
    Node* n = get(h);
    if (!n) {
        return Error{"set_mesh: stale or invalid node handle " + std::to_string(h.index)};
    }
    n->mesh = std::move(mesh);
    n->gpu_mesh = gpu;
    n->material = material;
    mark_dirty(h.index);  // its world bounds change
    structure_changed_ = true;
    return Ok{};
}

Status Scene::set_light(NodeHandle h, const SceneLight& light) {
    Node* n = get(h);
    if (!n) {
        return Error{"set_light: stale or invalid node handle " + std::to_string(h.index)};
    }
    if (!n->light) {
        light_list_.insert(std::lower_bound(light_list_.begin(), light_list_.end(), h.index),
                           h.index);
    }
    n->light = light;
    structure_changed_ = true;
    return Ok{};
}

Status Scene::clear_light(NodeHandle h) {
    Node* n = get(h);
    if (!n) {
        return Error{"clear_light: stale or invalid node handle " + std::to_string(h.index)};
    }
    if (!n->light) {
        return Error{"clear_light: node '" + n->name + "' has no light"};
    }
    n->light.reset();
    structure_changed_ = true;
    light_list_.erase(std::lower_bound(light_list_.begin(), light_list_.end(), h.index));
    return Ok{};
}

Status Scene::clear_mesh(NodeHandle h) {
    Node* n = get(h);
    if (!n) {
        return Error{"clear_mesh: stale or invalid node handle " + std::to_string(h.index)};
    }
    if (!n->mesh) {
        return Error{"clear_mesh: node '" + n->name + "' has no mesh"};
    }
    n->mesh.reset();
    n->gpu_mesh = {};
    n->material = {};
    mark_dirty(h.index);
    structure_changed_ = true;
    return Ok{};
}

Status Scene::set_world_position(NodeHandle h, const glm::dvec3& position) {
    Node* n = get(h);
    if (!n) {
        return Error{"set_world_position: stale or invalid node handle " + std::to_string(h.index)};
    }
    const glm::dmat4 parent = n->parent != UINT32_MAX ? nodes_[n->parent].world : glm::dmat4(1.0);
    glm::dmat4 local = n->local;
    local[3] = glm::inverse(parent) * glm::dvec4(position, 1.0);
    return set_matrix(h, local);
}

std::optional<SceneLight> Scene::light(NodeHandle h) const {
    const Node* n = get(h);
    return n ? n->light : std::nullopt;
}

std::vector<NodeHandle> Scene::light_nodes() const {
    std::vector<NodeHandle> out;
    out.reserve(light_list_.size());
    for (const std::uint32_t i : light_list_) {
        out.push_back({i, nodes_[i].generation});
    }
    return out;
}

Status Scene::set_camera(NodeHandle h, const SceneCamera& camera) {
    Node* n = get(h);
    if (!n) {
        return Error{"set_camera: stale or invalid node handle " + std::to_string(h.index)};
    }
    n->camera = camera;
    camera_node_ = h.index;
    structure_changed_ = true;
    return Ok{};
}

void Scene::update_subtree(std::uint32_t root, const glm::dmat4& parent_world) {
    std::vector<std::pair<std::uint32_t, glm::dmat4>> stack{{root, parent_world}};
    while (!stack.empty()) {
        auto [i, pw] = stack.back();
        stack.pop_back();
        Node& n = nodes_[i];
        n.world = pw * n.local;
        n.world_bounds = n.mesh ? transform_bounds(n.mesh->bounds, n.world) : Aabb{};
        n.dirty = false;
        ++stats_.worlds_updated;
        if (n.mesh || n.light) {
            moved_.push_back(i);
        }
        for (std::uint32_t c : n.children) {
            stack.emplace_back(c, n.world);
        }
    }
}

void Scene::update() {
    const auto t0 = Clock::now();
    stats_.worlds_updated = 0;
    for (std::uint32_t i : dirty_) {
        if (i < nodes_.size()) {
            nodes_[i].queued = false;
        }
        if (i >= nodes_.size() || !nodes_[i].alive || !nodes_[i].dirty) {
            continue;  // destroyed, or already done as part of a dirty ancestor's subtree
        }
        // Skip it when an ancestor is dirty too: that ancestor's subtree update covers it.
        bool ancestor_dirty = false;
        for (std::uint32_t p = nodes_[i].parent; p != UINT32_MAX; p = nodes_[p].parent) {
            ancestor_dirty |= nodes_[p].dirty;
        }
        if (ancestor_dirty) {
            continue;
        }
        const std::uint32_t p = nodes_[i].parent;
        update_subtree(i, p == UINT32_MAX ? glm::dmat4(1.0) : nodes_[p].world);
    }
    dirty_.clear();
    stats_.nodes = live_;
    update_ms_ = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

CameraDesc Scene::view_camera(int width, int height) const {
    CameraDesc cam;
    const double aspect = double(width) / double(std::max(height, 1));
    if (camera_override_) {
        cam = *camera_override_;
    } else if (camera_node_ != UINT32_MAX && nodes_[camera_node_].alive) {
        const Node& c = nodes_[camera_node_];
        cam.view = glm::inverse(c.world);
        const SceneCamera& sc = *c.camera;
        cam.projection = sc.orthographic ? glm::ortho(-sc.ymag * aspect, sc.ymag * aspect, -sc.ymag,
                                                      sc.ymag, sc.znear, sc.zfar)
                                         : glm::perspective(sc.fov_y, aspect, sc.znear, sc.zfar);
    } else {
        cam.view = glm::lookAt(glm::dvec3(0, 0, 5), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
        cam.projection = glm::perspective(0.6, aspect, 0.1, 1000.0);
    }
    return cam;
}

const FrameDesc& Scene::frame(int width, int height) {
    const auto t0 = Clock::now();
    const CameraDesc cam = view_camera(width, height);
    follow_view(cam);
    const bool same_view = frame_.version != 0 && width == frame_.width &&
                           height == frame_.height && cam.view == frame_.camera.view &&
                           cam.projection == frame_.camera.projection;
    if (structure_changed_ || !same_view || !update_items()) {
        build_frame(cam, width, height);
    }
    moved_.clear();
    frame_.environment = environment_;
    frame_.environment_intensity = environment_intensity_;
    frame_.environment_rotation = environment_rotation_;
    frame_.output = output_;
    frame_.diffuse = diffuse_;
    frame_.specular = specular_;
    frame_.ambient = ambient_;
    stats_.cpu_ms =
        update_ms_ + std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return frame_;
}

// The frame again with the moved mesh nodes' worlds, when nothing else differs: they stay inside
// the view and reach the same lights (false: build it anew).
bool Scene::update_items() {
    changed_.clear();
    const auto planes = frustum_planes(frame_.camera.projection * frame_.camera.view);
    std::vector<std::uint32_t> reach;
    for (const std::uint32_t i : moved_) {
        const Node& n = nodes_[i];
        if (!n.alive || n.light) {
            return false;  // a light moved: every item's vectors may change
        }
        const std::uint32_t item = i < item_of_.size() ? item_of_[i] : UINT32_MAX;
        const bool visible = n.world_bounds.valid && !outside(planes, n.world_bounds);
        if (item == UINT32_MAX) {
            if (visible) {
                return false;  // it comes into view
            }
            continue;
        }
        reach.clear();
        lights_reaching(n.world_bounds, reach);
        for (std::uint32_t& c : reach) {
            c = remap_[c];  // UINT32_MAX: a light the frame left out, as it reached nothing
        }
        const auto& was = items_[item].lights;
        if (!visible || !std::equal(reach.begin(), reach.end(), was.begin(), was.end())) {
            return false;
        }
        changed_.push_back(item);
    }
    for (const std::uint32_t item : changed_) {
        const std::uint32_t node = std::uint32_t(items_[item].id & 0xffffffffu);
        items_[item].world = nodes_[node].world;
    }
    frame_.base_version = frame_.version;
    frame_.version += changed_.empty() ? 0 : 1;
    frame_.changed_items = changed_;
    return true;
}

// Indices (into candidates_) of the lights that reach `bounds`.
void Scene::lights_reaching(const Aabb& bounds, std::vector<std::uint32_t>& out) const {
    for (std::uint32_t c = 0; c < candidates_.size(); ++c) {
        const double range = candidate_ranges_[c];
        if (candidates_[c].kind == LightKind::Directional || range <= 0.0 ||
            distance_to_box(candidates_[c].position, bounds) <= range) {
            out.push_back(c);
        }
    }
}

void Scene::build_frame(const CameraDesc& cam, int width, int height) {
    lights_.clear();
    candidates_.clear();
    candidate_ranges_.clear();
    items_.clear();
    item_lights_.clear();
    item_of_.assign(nodes_.size(), UINT32_MAX);
    const auto planes = frustum_planes(cam.projection * cam.view);
    // Candidate lights (those that shine at all), then the visible mesh nodes.
    std::vector<std::uint32_t> visible;
    stats_.lights = 0;
    stats_.nodes_culled = 0;
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
        const Node& n = nodes_[i];
        if (!n.alive) {
            continue;
        }
        if (n.light) {
            ++stats_.lights;
            if (n.light->intensity > 0.0f && glm::length(n.light->color) > 0.0f) {
                candidates_.push_back(light_desc(i));
                candidate_ranges_.push_back(n.light->range);
            }
        }
        if (n.mesh && n.world_bounds.valid) {
            if (outside(planes, n.world_bounds)) {
                ++stats_.nodes_culled;
            } else {
                visible.push_back(i);
            }
        }
    }
    // Which lights reach each visible node; only lights that reach something stay in the frame.
    std::vector<std::size_t> offsets{0};
    for (const std::uint32_t i : visible) {
        lights_reaching(nodes_[i].world_bounds, item_lights_);
        offsets.push_back(item_lights_.size());
    }
    remap_.assign(candidates_.size(), UINT32_MAX);
    for (const std::uint32_t c : item_lights_) {
        remap_[c] = 0;  // used
    }
    for (std::uint32_t c = 0; c < candidates_.size(); ++c) {
        if (remap_[c] == 0) {
            remap_[c] = std::uint32_t(lights_.size());
            lights_.push_back(candidates_[c]);
        }
    }
    for (std::uint32_t& c : item_lights_) {
        c = remap_[c];
    }
    stats_.pairs_planned = item_lights_.size();
    for (std::size_t v = 0; v < visible.size(); ++v) {
        const Node& n = nodes_[visible[v]];
        DrawItem item;
        item.mesh = n.gpu_mesh;
        item.material = n.material;
        item.world = n.world;
        item.id = (std::uint64_t(n.generation) << 32) | visible[v];
        item.all_lights = false;
        item.lights = std::span<const std::uint32_t>(item_lights_.data() + offsets[v],
                                                     offsets[v + 1] - offsets[v]);
        item_of_[visible[v]] = std::uint32_t(items_.size());
        items_.push_back(item);
    }
    stats_.nodes_visible = visible.size();
    stats_.lights_used = lights_.size();
    const std::uint64_t version = frame_.version + 1;
    frame_ = FrameDesc{};
    frame_.width = width;
    frame_.height = height;
    frame_.camera = cam;
    frame_.lights = lights_;
    frame_.items = items_;
    frame_.version = version;  // base_version 0: a new frame, everything looked at
    structure_changed_ = false;
}

LightDesc Scene::light_desc(std::uint32_t i) const {
    const Node& n = nodes_[i];
    LightDesc d;
    d.id = (std::uint64_t(n.generation) << 32) | i;
    d.kind = n.light->kind;
    d.color = n.light->color;
    d.intensity = n.light->intensity;
    d.position = glm::dvec3(n.world[3]);
    const glm::dvec3 z = glm::dvec3(n.world[2]);
    d.direction = glm::length(z) > 0.0 ? glm::normalize(z) : glm::dvec3(0, 0, 1);
    d.spot = n.light->kind == LightKind::Point ? n.light->spot : std::nullopt;
    return d;
}

}  // namespace tangent
