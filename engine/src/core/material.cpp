#include <tangent/material.hpp>

#include <cmath>

namespace tangent {
namespace {

bool finite3(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Whether the image has pixels for its shape, and 3 or 4 channels (1 too where `grey`: occlusion,
// which only its first channel is read of). A released map (a source, no pixels held) is not
// decoded to be checked: its source's decode is checked when it is read (a failed one gives the
// missing-texture checker), so an edit of a material does not decode its maps again.
bool usable(const MapImage& map, bool grey = false) {
    const Image8* img = map.resident();
    if (!img) {
        return map && map.source();
    }
    return img->width > 0 && img->height > 0 && img->channels >= (grey ? 1 : 3) &&
           img->channels <= 4 && img->channels != 2 &&
           img->pixels.size() == std::size_t(img->width) * img->height * img->channels;
}

}  // namespace

void sanitize_mapping(TextureMapping& t, const std::string& what, std::vector<std::string>& w) {
    const bool finite = std::isfinite(t.offset.x) && std::isfinite(t.offset.y) &&
                        std::isfinite(t.rotation) && std::isfinite(t.scale.x) &&
                        std::isfinite(t.scale.y);
    if (!finite) {
        w.push_back(what + ": texture transform not finite, using none");
        t.offset = glm::vec2(0.0f), t.rotation = 0.0f, t.scale = glm::vec2(1.0f);
    }
    if (t.texcoord != 0 && t.texcoord != 1) {
        w.push_back(what + ": texCoord " + std::to_string(t.texcoord) +
                    " not supported (0 and 1 are), using 0");
        t.texcoord = 0;
    }
}

bool TextureMapping::identity() const {
    return offset == glm::vec2(0.0f) && rotation == 0.0f && scale == glm::vec2(1.0f);
}

std::array<glm::dvec3, 2> TextureMapping::rows() const {
    const double c = std::cos(double(rotation)), s = std::sin(double(rotation));
    return {glm::dvec3(c * scale.x, s * scale.y, offset.x),
            glm::dvec3(-s * scale.x, c * scale.y, offset.y)};
}

glm::dvec2 TextureMapping::apply(glm::dvec2 uv) const {
    if (identity()) {
        return uv;
    }
    const auto [r0, r1] = rows();
    const glm::dvec3 p(uv, 1.0);
    return {glm::dot(r0, p), glm::dot(r1, p)};
}

bool TextureMapping::same_transform(const TextureMapping& o) const {
    return texcoord == o.texcoord && offset == o.offset && rotation == o.rotation &&
           scale == o.scale;
}

MaterialNeeds material_needs(const MaterialDesc& m) {
    MaterialNeeds n;
    n.diffuse = m.diffuse_enabled;
    n.specular =
        m.specular_enabled && (m.specular.x > 0.0f || m.specular.y > 0.0f || m.specular.z > 0.0f);
    n.bump = m.normal_map != nullptr;
    n.diffuse_texture = m.diffuse_texture != nullptr;
    return n;
}

std::shared_ptr<const Image8> missing_texture_checker() {
    static const std::shared_ptr<const Image8> img = [] {
        auto i = std::make_shared<Image8>();
        i->width = i->height = 8;
        i->channels = 3;
        for (int y = 0; y < 8; ++y) {
            for (int x = 0; x < 8; ++x) {
                const bool on = ((x / 2) + (y / 2)) % 2 == 0;
                i->pixels.insert(i->pixels.end(),
                                 {std::uint8_t(on ? 255 : 0), 0, std::uint8_t(on ? 255 : 0)});
            }
        }
        return i;
    }();
    return img;
}

std::shared_ptr<const Image8> flat_normal_map() {
    static const std::shared_ptr<const Image8> img = [] {
        auto i = std::make_shared<Image8>();
        i->width = i->height = 1;
        i->channels = 3;
        i->pixels = {128, 128, 255};
        return i;
    }();
    return img;
}

std::vector<std::string> sanitize_material(MaterialDesc& m) {
    std::vector<std::string> w;
    const std::string who = "material '" + m.name + "': ";
    if (m.diffuse_texture && !usable(m.diffuse_texture)) {
        w.push_back(who + "diffuse texture unusable, using the missing-texture checker");
        m.diffuse_texture = missing_texture_checker();
    }
    if (m.normal_map && !usable(m.normal_map)) {
        w.push_back(who + "normal map unusable, using a flat one");
        m.normal_map = flat_normal_map();
    }
    if (!finite3(m.diffuse)) {
        w.push_back(who + "diffuse colour not finite, using magenta");
        m.diffuse = {1.0f, 0.0f, 1.0f};
    }
    if (!finite3(m.specular)) {
        w.push_back(who + "specular colour not finite, using black");
        m.specular = {0.0f, 0.0f, 0.0f};
    }
    m.diffuse = glm::max(m.diffuse, glm::vec3(0.0f));
    m.specular = glm::max(m.specular, glm::vec3(0.0f));
    if (!(m.shininess >= 0.0f)) {
        w.push_back(who + "shininess " + std::to_string(m.shininess) + " invalid, using 0");
        m.shininess = 0.0f;
    }
    if (!std::isfinite(m.normal_scale)) {
        w.push_back(who + "normal scale not finite, using 1");
        m.normal_scale = 1.0f;
    }
    for (const auto& [tex, name] :
         {std::pair{&m.specular_texture, "specular"}, std::pair{&m.occlusion_texture, "occlusion"},
          std::pair{&m.emissive_texture, "emissive"}}) {
        if (*tex && !usable(*tex, tex == &m.occlusion_texture)) {
            w.push_back(who + name + " texture unusable, left out");
            *tex = nullptr;
        }
    }
    for (const auto& [map, name] :
         {std::pair{&m.diffuse_uv, "diffuse"}, std::pair{&m.normal_uv, "normal"},
          std::pair{&m.specular_uv, "specular"}, std::pair{&m.occlusion_uv, "occlusion"},
          std::pair{&m.emissive_uv, "emissive"}}) {
        sanitize_mapping(*map, who + name + " texture", w);
    }
    if (!finite3(m.emissive)) {
        w.push_back(who + "emissive colour not finite, using black");
        m.emissive = glm::vec3(0.0f);
    }
    m.emissive = glm::max(m.emissive, glm::vec3(0.0f));
    if (!(m.alpha >= 0.0f && m.alpha <= 1.0f) || !std::isfinite(m.alpha_cutoff)) {
        w.push_back(who + "alpha or alpha cutoff not a number in range, using 1 and 0.5");
        m.alpha = 1.0f;
        m.alpha_cutoff = 0.5f;
    }
    if (!(m.occlusion_strength >= 0.0f && m.occlusion_strength <= 1.0f)) {
        w.push_back(who + "occlusion strength " + std::to_string(m.occlusion_strength) +
                    " outside [0, 1], using 1");
        m.occlusion_strength = 1.0f;
    }
    return w;
}

}  // namespace tangent
