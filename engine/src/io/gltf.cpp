#include <tangent/gltf.hpp>

#include <tangent/pbr.hpp>
#include <tangent/tangent_frames.hpp>
#include "gltf_bytes.hpp"
#include "gltf_files.hpp"
#include "gltf_images.hpp"
#include "gltf_json_pass.hpp"
#include "gltf_lod.hpp"
#include "image_read.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <tiny_gltf.h>

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace tinygltf {
// Exported by libtinygltf (2.7) but declared only in its implementation section.
std::string base64_encode(unsigned char const* bytes, unsigned int len);
}  // namespace tinygltf

namespace tangent {
namespace {

using io::EncodedImage;

bool ends_with(const std::string& s, const char* e) {
    const std::size_t n = std::strlen(e);
    return s.size() >= n && s.compare(s.size() - n, n, e) == 0;
}

class Reader {
  public:
    Reader(const tinygltf::Model& m, const std::string& path) : m_(m), path_(path) {}

    // Elements of accessor `index` as floats, `want` components each (VEC2/VEC3/VEC4), checked
    // against its buffer view and buffer.
    Result<std::vector<float>> floats(int index, int want, const std::string& what) {
        auto a = accessor(index, what);
        if (!a) {
            return Error{a.error()};
        }
        const tinygltf::Accessor& acc = *a.value();
        const int comps = tinygltf::GetNumComponentsInType(std::uint32_t(acc.type));
        if (comps != want) {
            return Error{where(what, index) + ": expected " + std::to_string(want) +
                         " components, found " + std::to_string(comps)};
        }
        const int csize = tinygltf::GetComponentSizeInBytes(std::uint32_t(acc.componentType));
        if (csize <= 0 || (acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT &&
                           acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                           acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                           acc.componentType != TINYGLTF_COMPONENT_TYPE_BYTE &&
                           acc.componentType != TINYGLTF_COMPONENT_TYPE_SHORT)) {
            return Error{where(what, index) + ": unsupported component type " +
                         std::to_string(acc.componentType)};
        }
        auto bytes = elements(acc, index, what, std::size_t(comps) * std::size_t(csize));
        if (!bytes) {
            return Error{bytes.error()};
        }
        const auto [data, stride] = bytes.value();
        std::vector<float> out(acc.count * std::size_t(comps));
        for (std::size_t i = 0; i < acc.count; ++i) {
            const unsigned char* e = data + i * stride;
            for (int c = 0; c < comps; ++c) {
                float v = 0.0f;
                switch (acc.componentType) {
                    case TINYGLTF_COMPONENT_TYPE_FLOAT:
                        std::memcpy(&v, e + c * 4, 4);
                        break;
                    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                        v = acc.normalized ? e[c] / 255.0f : float(e[c]);
                        break;
                    case TINYGLTF_COMPONENT_TYPE_BYTE:
                        v = acc.normalized ? std::max(float(std::int8_t(e[c])) / 127.0f, -1.0f)
                                           : float(std::int8_t(e[c]));
                        break;
                    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                        std::uint16_t u;
                        std::memcpy(&u, e + c * 2, 2);
                        v = acc.normalized ? u / 65535.0f : float(u);
                        break;
                    }
                    default: {
                        std::int16_t u;
                        std::memcpy(&u, e + c * 2, 2);
                        v = acc.normalized ? std::max(u / 32767.0f, -1.0f) : float(u);
                        break;
                    }
                }
                out[i * std::size_t(comps) + std::size_t(c)] = v;
            }
        }
        return out;
    }

    Result<std::vector<std::uint32_t>> indices(int index, const std::string& what) {
        auto a = accessor(index, what);
        if (!a) {
            return Error{a.error()};
        }
        const tinygltf::Accessor& acc = *a.value();
        if (acc.type != TINYGLTF_TYPE_SCALAR) {
            return Error{where(what, index) + ": indices must be SCALAR"};
        }
        const int csize = tinygltf::GetComponentSizeInBytes(std::uint32_t(acc.componentType));
        if (acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
            return Error{where(what, index) + ": index component type " +
                         std::to_string(acc.componentType) + " is not unsigned byte/short/int"};
        }
        auto bytes = elements(acc, index, what, std::size_t(csize));
        if (!bytes) {
            return Error{bytes.error()};
        }
        const auto [data, stride] = bytes.value();
        std::vector<std::uint32_t> out(acc.count);
        for (std::size_t i = 0; i < acc.count; ++i) {
            const unsigned char* e = data + i * stride;
            if (csize == 1) {
                out[i] = e[0];
            } else if (csize == 2) {
                std::uint16_t u;
                std::memcpy(&u, e, 2);
                out[i] = u;
            } else {
                std::memcpy(&out[i], e, 4);
            }
        }
        return out;
    }

    // Raw element bytes of any accessor, packed (stride removed).
    Result<std::pair<std::size_t, std::vector<unsigned char>>> raw(int index,
                                                                   const std::string& what) {
        auto a = accessor(index, what);
        if (!a) {
            return Error{a.error()};
        }
        const tinygltf::Accessor& acc = *a.value();
        const int comps = tinygltf::GetNumComponentsInType(std::uint32_t(acc.type));
        const int csize = tinygltf::GetComponentSizeInBytes(std::uint32_t(acc.componentType));
        if (comps <= 0 || csize <= 0) {
            return Error{where(what, index) + ": unknown type or component type"};
        }
        const std::size_t elem = std::size_t(comps) * std::size_t(csize);
        auto bytes = elements(acc, index, what, elem);
        if (!bytes) {
            return Error{bytes.error()};
        }
        const auto [data, stride] = bytes.value();
        std::vector<unsigned char> out(acc.count * elem);
        for (std::size_t i = 0; i < acc.count; ++i) {
            std::memcpy(out.data() + i * elem, data + i * stride, elem);
        }
        return std::make_pair(elem, std::move(out));
    }

    std::string where(const std::string& what, int accessor_index) const {
        return path_ + ": " + what + " (accessor " + std::to_string(accessor_index) + ")";
    }

    // Components per element of accessor `index` (VEC3: 3), 0 when it is out of range.
    int components(int index) const {
        return index >= 0 && std::size_t(index) < m_.accessors.size()
                   ? tinygltf::GetNumComponentsInType(
                         std::uint32_t(m_.accessors[std::size_t(index)].type))
                   : 0;
    }

  private:
    Result<const tinygltf::Accessor*> accessor(int index, const std::string& what) {
        if (index < 0 || std::size_t(index) >= m_.accessors.size()) {
            return Error{path_ + ": " + what + ": accessor index " + std::to_string(index) +
                         " out of range (" + std::to_string(m_.accessors.size()) + " accessors)"};
        }
        return &m_.accessors[std::size_t(index)];
    }

    using Bytes = std::pair<const unsigned char*, std::size_t>;

    // The bytes of the accessor's elements (`elem` bytes each) and their stride: in its buffer
    // view, or, for a sparse accessor or one without a view (zeros), a packed copy of the reader's
    // own with the sparse values put in (glTF 2.0 3.6.2.3).
    Result<Bytes> elements(const tinygltf::Accessor& acc, int index, const std::string& what,
                           std::size_t elem) {
        if (!acc.sparse.isSparse && acc.bufferView >= 0) {
            return span_of(acc, index, what, elem);
        }
        if (acc.count > (1u << 28)) {
            return Error{where(what, index) + ": " + std::to_string(acc.count) +
                         " elements is more than 2^28"};
        }
        std::vector<unsigned char>& out = owned_.emplace_back(acc.count * elem, 0);
        if (acc.bufferView >= 0) {
            auto base = span_of(acc, index, what, elem);
            if (!base) {
                return Error{base.error()};
            }
            for (std::size_t i = 0; i < acc.count; ++i) {
                std::memcpy(out.data() + i * elem, base->first + i * base->second, elem);
            }
        }
        if (acc.sparse.isSparse) {
            if (Status st = apply_sparse(acc, index, what, elem, out); !st) {
                return Error{st.error()};
            }
        }
        return Bytes{out.data(), elem};
    }

    // The sparse substitution into `out`: sparse.count indices (unsigned byte/short/int, each
    // below count) and as many tightly packed values, each within its buffer view.
    Status apply_sparse(const tinygltf::Accessor& acc, int index, const std::string& what,
                        std::size_t elem, std::vector<unsigned char>& out) {
        const auto& sp = acc.sparse;
        const std::string w = where(what, index) + ": sparse ";
        if (sp.count < 1 || std::size_t(sp.count) > acc.count) {
            return Error{w + "count " + std::to_string(sp.count) + " is not in 1.." +
                         std::to_string(acc.count)};
        }
        const int ct = sp.indices.componentType;
        if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
            return Error{w + "indices' component type " + std::to_string(ct) +
                         " is not unsigned byte/short/int"};
        }
        const std::size_t isize = std::size_t(tinygltf::GetComponentSizeInBytes(std::uint32_t(ct)));
        const std::size_t n = std::size_t(sp.count);
        auto idx = view_span(sp.indices.bufferView, std::size_t(sp.indices.byteOffset), n, isize,
                             isize, w + "indices");
        auto val = view_span(sp.values.bufferView, std::size_t(sp.values.byteOffset), n, elem, elem,
                             w + "values");
        if (!idx || !val) {
            return Error{!idx ? idx.error() : val.error()};
        }
        for (std::size_t k = 0; k < n; ++k) {
            std::uint32_t at = 0;
            std::memcpy(&at, *idx + k * isize, isize);  // little-endian
            if (at >= acc.count) {
                return Error{w + "index " + std::to_string(at) + " (entry " + std::to_string(k) +
                             ") is not below the accessor's count " + std::to_string(acc.count)};
            }
            std::memcpy(out.data() + std::size_t(at) * elem, *val + k * elem, elem);
        }
        return Ok{};
    }

    // `count` elements of `elem` bytes, `stride` apart, from `offset` into buffer view `view`,
    // checked against the view and its buffer.
    Result<const unsigned char*> view_span(int view, std::size_t offset, std::size_t count,
                                           std::size_t elem, std::size_t stride,
                                           const std::string& w) {
        if (view < 0 || std::size_t(view) >= m_.bufferViews.size()) {
            return Error{w + ": buffer view " + std::to_string(view) + " out of range"};
        }
        const tinygltf::BufferView& bv = m_.bufferViews[std::size_t(view)];
        if (bv.buffer < 0 || std::size_t(bv.buffer) >= m_.buffers.size()) {
            return Error{w + ": buffer " + std::to_string(bv.buffer) + " out of range"};
        }
        const tinygltf::Buffer& buf = m_.buffers[std::size_t(bv.buffer)];
        std::uint64_t need = 0;
        const bool overflows = io::mul_overflows(stride, count - 1, &need) ||
                               io::add_overflows(need, elem, &need) ||
                               io::add_overflows(need, offset, &need);
        if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset ||
            overflows || need > bv.byteLength) {
            return Error{w + ": " + std::to_string(count) + " elements do not fit buffer view " +
                         std::to_string(view) + " (" + std::to_string(bv.byteLength) +
                         " bytes) in its buffer"};
        }
        return buf.data.data() + bv.byteOffset + offset;
    }

    Result<Bytes> span_of(const tinygltf::Accessor& acc, int index, const std::string& what,
                          std::size_t elem) {
        if (acc.bufferView < 0 || std::size_t(acc.bufferView) >= m_.bufferViews.size()) {
            return Error{where(what, index) + ": buffer view " + std::to_string(acc.bufferView) +
                         " out of range"};
        }
        const tinygltf::BufferView& bv = m_.bufferViews[std::size_t(acc.bufferView)];
        if (bv.buffer < 0 || std::size_t(bv.buffer) >= m_.buffers.size()) {
            return Error{where(what, index) + ": buffer " + std::to_string(bv.buffer) +
                         " out of range"};
        }
        const tinygltf::Buffer& buf = m_.buffers[std::size_t(bv.buffer)];
        const std::size_t stride = bv.byteStride ? bv.byteStride : elem;
        if (stride < elem) {
            return Error{where(what, index) + ": byte stride " + std::to_string(stride) +
                         " smaller than an element"};
        }
        if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset) {
            return Error{where(what, index) + ": buffer view " + std::to_string(acc.bufferView) +
                         " exceeds buffer " + std::to_string(bv.buffer) + " (" +
                         std::to_string(buf.data.size()) + " bytes)"};
        }
        if (acc.count > 0) {
            // byteOffset + stride x (count - 1) + elem, every step checked for overflow.
            std::uint64_t need = 0;
            const bool overflows = io::mul_overflows(stride, acc.count - 1, &need) ||
                                   io::add_overflows(need, elem, &need) ||
                                   io::add_overflows(need, acc.byteOffset, &need);
            if (overflows || need > bv.byteLength || acc.count > (1u << 28)) {
                return Error{where(what, index) + ": " + std::to_string(acc.count) +
                             " elements need " +
                             (overflows ? std::string("more than 2^64") : std::to_string(need)) +
                             " bytes, buffer view " + std::to_string(acc.bufferView) + " has " +
                             std::to_string(bv.byteLength)};
            }
        }
        return Bytes{buf.data.data() + bv.byteOffset + acc.byteOffset, stride};
    }

    const tinygltf::Model& m_;
    const std::string& path_;
    std::deque<std::vector<unsigned char>> owned_;  // sparse accessors' elements, packed
};

// POSITION (required), NORMAL, TEXCOORD_0, TEXCOORD_1 and COLOR_0 (where present, counts checked
// against POSITION) and the triangle list (indices checked against the vertex count, or 0..n-1
// without indices) of one primitive. Shared by the importer and tangent-tangents so both refuse the
// same files.
Result<Mesh> read_triangles(Reader& reader, const tinygltf::Primitive& p, const std::string& path,
                            const std::string& what) {
    auto attr = [&](const char* name) {
        auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
    };
    if (attr("POSITION") < 0) {
        return Error{path + ": " + what + ": no POSITION"};
    }
    auto pos = reader.floats(attr("POSITION"), 3, what + " POSITION");
    if (!pos) {
        return Error{pos.error()};
    }
    const std::size_t n = pos->size() / 3;
    Mesh mesh;
    for (std::size_t k = 0; k < n; ++k) {
        mesh.positions.emplace_back((*pos)[3 * k], (*pos)[3 * k + 1], (*pos)[3 * k + 2]);
    }
    auto optional = [&](const char* name, int comps) -> Result<std::vector<float>> {
        if (attr(name) < 0) {
            return std::vector<float>{};
        }
        auto v = reader.floats(attr(name), comps, what + " " + name);
        if (!v) {
            return Error{v.error()};
        }
        if (v->size() != n * std::size_t(comps)) {
            return Error{path + ": " + what + ": " + name + " has " +
                         std::to_string(v->size() / std::size_t(comps)) + " elements, POSITION " +
                         std::to_string(n)};
        }
        return v;
    };
    auto nrm = optional("NORMAL", 3);
    if (!nrm) {
        return Error{nrm.error()};
    }
    for (std::size_t k = 0; k < nrm->size() / 3; ++k) {
        mesh.normals.emplace_back((*nrm)[3 * k], (*nrm)[3 * k + 1], (*nrm)[3 * k + 2]);
    }
    auto uv = optional("TEXCOORD_0", 2);
    if (!uv) {
        return Error{uv.error()};
    }
    for (std::size_t k = 0; k < uv->size() / 2; ++k) {
        mesh.uvs.emplace_back((*uv)[2 * k], (*uv)[2 * k + 1]);
    }
    auto uv1 = optional("TEXCOORD_1", 2);
    if (!uv1) {
        return Error{uv1.error()};
    }
    for (std::size_t k = 0; k < uv1->size() / 2; ++k) {
        mesh.uvs1.emplace_back((*uv1)[2 * k], (*uv1)[2 * k + 1]);
    }
    // COLOR_0: VEC3 (alpha 1) or VEC4, float or normalized unsigned byte/short.
    const int cc = reader.components(attr("COLOR_0")) == 3 ? 3 : 4;
    auto col = optional("COLOR_0", cc);
    if (!col) {
        return Error{col.error()};
    }
    for (std::size_t k = 0; k < col->size() / std::size_t(cc); ++k) {
        const float* c = col->data() + std::size_t(cc) * k;
        auto unit = [](float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 1.0f; };
        mesh.colors.emplace_back(unit(c[0]), unit(c[1]), unit(c[2]), cc == 4 ? unit(c[3]) : 1.0f);
    }
    if (p.indices >= 0) {
        auto idx = reader.indices(p.indices, what + " indices");
        if (!idx) {
            return Error{idx.error()};
        }
        for (std::size_t k = 0; k < idx->size(); ++k) {
            if ((*idx)[k] >= n) {
                return Error{reader.where(what + " indices", p.indices) + ": index " +
                             std::to_string(k) + " is " + std::to_string((*idx)[k]) + ", beyond " +
                             std::to_string(n) + " vertices"};
            }
        }
        mesh.indices = std::move(idx).value();
    } else {
        for (std::uint32_t k = 0; k < n; ++k) {
            mesh.indices.push_back(k);
        }
    }
    return mesh;
}

Trs node_trs(const tinygltf::Node& n) {
    Trs trs;
    if (n.translation.size() == 3) {
        trs.translation = {n.translation[0], n.translation[1], n.translation[2]};
    }
    if (n.rotation.size() == 4) {
        trs.rotation =
            glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
    }
    if (n.scale.size() == 3) {
        trs.scale = {n.scale[0], n.scale[1], n.scale[2]};
    }
    return trs;
}

glm::dmat4 node_matrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        glm::dmat4 m;
        std::copy(n.matrix.begin(), n.matrix.end(), glm::value_ptr(m));
        return m;
    }
    return node_trs(n).matrix();
}

// The maps made so far, by image index and kind: a texture used by two materials, or as two maps
// of one kind, is one MapImage (decoded once, released for both), with its source. An image used
// as a colour map and as a normal map is two (each with its own fallback where its body does not
// decode: the checker, a flat normal map), decoded for each when read; its bytes are held once.
struct DecodedImages {
    std::vector<MapImage> images;
    std::vector<MapImage> normals;
    std::vector<MapImage> reds;  // first channel only (occlusion)
    std::vector<std::shared_ptr<const EncodedImage>> sources;
};

// What a texture is decoded as: colour (RGB or RGBA), a normal map (3 channels needed) or grey
// (its first channel: occlusion).
enum class MapKind : std::uint8_t { Colour, Normal, Grey };

// How errors and warnings name image `index`: its index, and its URI where it has one.
std::string image_name(const tinygltf::Model& m, std::size_t index) {
    const std::string& uri = m.images[index].uri;
    return "image " + std::to_string(index) + (uri.empty() ? "" : " ('" + uri + "')");
}

// Image `index`'s source (made once); its red-only variant where `red`.
std::shared_ptr<const EncodedImage> encoded_source(const tinygltf::Model& m, std::size_t index,
                                                   bool red, DecodedImages& decoded) {
    decoded.sources.resize(m.images.size());
    auto& slot = decoded.sources[index];
    if (!slot) {
        slot = std::make_shared<const EncodedImage>(m.images[index], image_name(m, index));
    }
    return red ? std::make_shared<const EncodedImage>(*slot, true) : slot;
}

MapImage texture_image(const tinygltf::Model& m, int texture, const std::string& path,
                       const std::string& what, std::vector<std::string>& warnings, MapKind kind,
                       DecodedImages& decoded) {
    if (texture < 0) {
        return nullptr;
    }
    const bool normal = kind == MapKind::Normal;
    auto fallback = [&](const std::string& why) -> MapImage {
        warnings.push_back(path + ": " + what + ": " + why + ", using " +
                           (normal ? "a flat normal map" : "the missing-texture checker"));
        return normal ? flat_normal_map() : missing_texture_checker();
    };
    if (std::size_t(texture) >= m.textures.size()) {
        return fallback("texture " + std::to_string(texture) + " out of range");
    }
    const int source = m.textures[std::size_t(texture)].source;
    if (source < 0 || std::size_t(source) >= m.images.size()) {
        return fallback("texture " + std::to_string(texture) + " has no image");
    }
    const tinygltf::Image& img = m.images[std::size_t(source)];
    const std::string name = image_name(m, std::size_t(source));
    if (img.image.empty() || img.width < 1 || img.height < 1 || img.component < 1) {
        return fallback(name + " is missing or unreadable");
    }
    if (normal && img.component < 3) {
        return fallback("image " + std::to_string(source) + " has " +
                        std::to_string(img.component) + " channel(s); a normal map needs 3");
    }
    const bool red = kind == MapKind::Grey;
    auto& cache = red ? decoded.reds : normal ? decoded.normals : decoded.images;
    cache.resize(m.images.size());
    MapImage& slot = cache[std::size_t(source)];
    if (!slot) {
        // Not decoded here: the header gave its size (keep_encoded_image), and the first read
        // decodes it (an upload, which releases it after). A body that does not decode then is the
        // fallback, which the renderer says when it draws it (convert_material, for the inputs it
        // bakes from).
        slot = MapImage::from_source(encoded_source(m, std::size_t(source), red, decoded),
                                     img.width, img.height,
                                     red                  ? 1
                                     : img.component >= 4 ? 4
                                                          : 3,
                                     normal ? flat_normal_map() : nullptr);
    }
    return slot;
}

// What decodes texture `texture`'s image again: null where it did not decode (a fallback stands in
// for it, and stays).
std::shared_ptr<const ImageSource> image_source(const tinygltf::Model& m, int texture,
                                                DecodedImages& decoded) {
    if (texture < 0 || std::size_t(texture) >= m.textures.size()) {
        return nullptr;
    }
    const int source = m.textures[std::size_t(texture)].source;
    if (source < 0 || std::size_t(source) >= decoded.images.size() ||
        !decoded.images[std::size_t(source)] ||
        !decoded.images[std::size_t(source)].error().empty()) {
        return nullptr;
    }
    return encoded_source(m, std::size_t(source), false, decoded);
}

}  // namespace

namespace {
Result<GltfScene> convert(const std::string& path, tinygltf::Model& model, bool ok,
                          const std::string& err, const std::string& warn, const GltfFiles& files);
}  // namespace

namespace {

// tinygltf's outcome on bytes the pre-pass passed.
struct Parsed {
    bool ok = false;
    std::string err, warn;
};

// `bytes` through the pre-pass (check_gltf_bytes; `required_extensions`: refusing those Tangent
// does not implement), then through tinygltf into `model`; `loader` carries the caller's file
// callbacks. `images`: where to count the decoded-bytes budget with
// keep_encoded_image as the image callback (null: the caller set its own).
Result<Parsed> parse(tinygltf::TinyGLTF& loader, tinygltf::Model& model,
                     std::span<const std::uint8_t> bytes, bool glb, const std::string& name,
                     const std::string& base_dir, const GltfBudgets& budgets, io::ImageLoad* images,
                     bool required_extensions = true) {
    if (bytes.size() > std::size_t(UINT32_MAX)) {
        return Error{name + ": larger than 4 GiB"};
    }
    auto checked = io::check_gltf_bytes(bytes, glb, name, budgets, required_extensions);
    if (!checked) {
        return Error{checked.error()};
    }
    if (images) {
        *images = {&model, checked->accessor_bytes, budgets.decoded_bytes};
        loader.SetImageLoader(io::keep_encoded_image, images);
    }
    Parsed p;
    try {  // tinygltf 2.7 can throw (data.at(0) of an empty buffer); nothing escapes to the game
        p.ok = glb ? loader.LoadBinaryFromMemory(&model, &p.err, &p.warn, bytes.data(),
                                                 unsigned(bytes.size()), base_dir)
                   : loader.LoadASCIIFromString(&model, &p.err, &p.warn,
                                                reinterpret_cast<const char*>(bytes.data()),
                                                unsigned(bytes.size()), base_dir);
    } catch (const std::exception& e) {
        return Error{name + ": not a readable glTF file (" + e.what() + ")"};
    }
    return p;
}

Result<std::vector<std::uint8_t>> read_file(const std::string& path) {
    std::ifstream f(path, std::ios::binary | std::ios::ate);
    if (!f) {
        return Error{path + ": cannot be opened"};
    }
    const std::streamoff size = f.tellg();
    if (size < 0 || std::uint64_t(size) > UINT32_MAX) {
        return Error{path + ": " + (size < 0 ? "cannot be read" : "larger than 4 GiB")};
    }
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
    f.seekg(0);
    if (!f.read(reinterpret_cast<char*>(bytes.data()), size)) {
        return Error{path + ": cannot be read"};
    }
    return bytes;
}

bool has_glb_extension(const std::string& path) {
    return ends_with(path, ".glb") || ends_with(path, ".GLB");
}

Result<GltfScene> load(std::span<const std::uint8_t> bytes, bool glb, const std::string& name,
                       const std::string& base_dir, const GltfLoadOptions& options) {
    GltfFiles files = confine_to(base_dir, options.trusted_roots);
    tinygltf::TinyGLTF loader;
    const tinygltf::FsCallbacks fs = confined_fs(files);
    loader.SetFsCallbacks(fs);
    // EXT_meshopt_compression and KHR_draco_mesh_compression decoded first: what tinygltf and the
    // pre-pass see is the decoded file.
    const io::BufferReader read = [&](const std::string& uri) -> Result<std::vector<std::uint8_t>> {
        std::vector<unsigned char> out;
        std::string err;
        const std::string path = (std::filesystem::path(base_dir) / uri).string();
        std::error_code ec;
        if (const auto size = std::filesystem::file_size(path, ec);
            !ec && size > options.budgets.decoded_bytes) {
            return Error{"'" + uri + "' is " + io::bytes_text(size) +
                         ", past the decoded-bytes budget"};
        }
        if (!fs.ReadWholeFile(&out, &err, path, fs.user_data)) {
            return Error{"'" + uri + "' cannot be read (" + err + ")"};
        }
        return out;
    };
    auto decoded = io::decode_compressed(bytes, glb, name, options.budgets, read);
    if (!decoded) {
        return Error{decoded.error()};
    }
    if (*decoded) {
        bytes = **decoded;
    }
    tinygltf::Model model;
    io::ImageLoad images;
    auto parsed = parse(loader, model, bytes, glb, name, base_dir, options.budgets, &images);
    if (!parsed) {
        return Error{parsed.error()};
    }
    auto scene = convert(name, model, parsed->ok, parsed->err, parsed->warn, files);
    if (scene) {
        scene->decoded_bytes = images.decoded;
    }
    return scene;
}

}  // namespace

Result<GltfScene> load_gltf(const std::string& path, const GltfLoadOptions& options) {
    auto bytes = read_file(path);
    if (!bytes) {
        return Error{bytes.error()};
    }
    return load(*bytes, has_glb_extension(path), path,
                std::filesystem::path(path).parent_path().string(), options);
}

Result<GltfScene> load_gltf_from_memory(std::span<const std::uint8_t> bytes,
                                        const std::string& name, const std::string& base_dir,
                                        const GltfLoadOptions& options) {
    // A .glb starts with the magic "glTF"; anything else is read as JSON.
    const bool glb = bytes.size() >= 4 && bytes[0] == 'g' && bytes[1] == 'l' && bytes[2] == 'T' &&
                     bytes[3] == 'F';
    return load(bytes, glb, name, base_dir, options);
}

namespace {

glm::dvec3 vec3_of(const tinygltf::Value& c) {
    return {c.Get(0).GetNumberAsDouble(), c.Get(1).GetNumberAsDouble(),
            c.Get(2).GetNumberAsDouble()};
}

// KHR_materials_specular's colour x factor, where the material has it.
std::optional<glm::vec3> specular_extension(const tinygltf::Material& gm) {
    auto it = gm.extensions.find("KHR_materials_specular");
    if (it == gm.extensions.end()) {
        return std::nullopt;
    }
    double factor = 1.0;
    glm::dvec3 color(1.0);
    if (it->second.Has("specularFactor")) {
        factor = it->second.Get("specularFactor").GetNumberAsDouble();
    }
    if (it->second.Has("specularColorFactor")) {
        const auto& c = it->second.Get("specularColorFactor");
        if (c.IsArray() && c.ArrayLen() == 3) {
            color = vec3_of(c);
        }
    }
    return glm::vec3(color * factor);
}

// A textureInfo inside an extension (KHR_materials_pbrSpecularGlossiness' diffuseTexture and
// specularGlossinessTexture) as tinygltf's own: index, texCoord, its extensions; index -1 without.
tinygltf::TextureInfo texture_info(const tinygltf::Value& ext, const char* key) {
    tinygltf::TextureInfo info;
    if (!ext.Has(key) || !ext.Get(key).IsObject()) {
        return info;
    }
    const tinygltf::Value& v = ext.Get(key);
    if (v.Has("index") && v.Get("index").IsInt()) {
        info.index = v.Get("index").GetNumberAsInt();
    }
    if (v.Has("texCoord") && v.Get("texCoord").IsInt()) {
        info.texCoord = v.Get("texCoord").GetNumberAsInt();
    }
    if (v.Has("extensions") && v.Get("extensions").IsObject()) {
        const tinygltf::Value& e = v.Get("extensions");
        for (const std::string& name : e.Keys()) {
            info.extensions[name] = e.Get(name);
        }
    }
    return info;
}

// The specularGlossinessTexture as the specular map: its RGB the specular colour (sRGB), its
// alpha 1 - glossinessFactor x glossiness, the roughness perpixel and the reference read per
// pixel (roughness_in_specular_alpha); null without pixels. `mean_roughness` out.
std::shared_ptr<const Image8> roughness_from_glossiness(const Image8& sg, double gloss_factor,
                                                        double& mean_roughness) {
    auto out = std::make_shared<Image8>();
    out->width = sg.width, out->height = sg.height, out->channels = 4;
    out->pixels.resize(std::size_t(sg.width) * std::size_t(sg.height) * 4);
    double sum = 0.0;
    for (int y = 0; y < sg.height; ++y) {
        for (int x = 0; x < sg.width; ++x) {
            const std::uint8_t* p = sg.at(x, y);
            std::uint8_t* q = out->at(x, y);
            const int c = sg.channels;
            q[0] = p[0], q[1] = p[std::min(1, c - 1)], q[2] = p[std::min(2, c - 1)];
            const double gloss = (c == 4 ? p[3] / 255.0 : 1.0) * gloss_factor;
            const double rough = std::clamp(1.0 - gloss, 0.0, 1.0);
            q[3] = std::uint8_t(std::lround(rough * 255.0));
            sum += rough;
        }
    }
    mean_roughness = sum / std::max(1.0, double(sg.width) * sg.height);
    return out;
}

// KHR_materials_pbrSpecularGlossiness, the paper's model already (diffuse, specular, glossiness);
// false when the material does not have it. Its textures: apply_specular_glossiness_maps.
bool apply_specular_glossiness(const tinygltf::Material& gm, MaterialDesc& d) {
    auto sg = gm.extensions.find("KHR_materials_pbrSpecularGlossiness");
    if (sg == gm.extensions.end()) {
        return false;
    }
    const tinygltf::Value& v = sg->second;
    d.diffuse = glm::vec3(1.0f);  // the extension's defaults: diffuse and specular 1, glossiness 1
    if (v.Has("diffuseFactor") && v.Get("diffuseFactor").IsArray() &&
        v.Get("diffuseFactor").ArrayLen() >= 3) {
        d.diffuse = glm::vec3(vec3_of(v.Get("diffuseFactor")));
        if (v.Get("diffuseFactor").ArrayLen() == 4) {
            const double a = v.Get("diffuseFactor").Get(3).GetNumberAsDouble();
            d.alpha = std::isfinite(a) ? float(std::clamp(a, 0.0, 1.0)) : 1.0f;
        }
    }
    d.specular = glm::vec3(1.0f);
    if (v.Has("specularFactor") && v.Get("specularFactor").IsArray() &&
        v.Get("specularFactor").ArrayLen() == 3) {
        d.specular = glm::vec3(vec3_of(v.Get("specularFactor")));
    }
    const double gloss =
        v.Has("glossinessFactor") ? v.Get("glossinessFactor").GetNumberAsDouble() : 1.0;
    d.shininess = float(shininess_from_roughness(1.0 - gloss));
    return true;
}

// emissiveFactor x KHR_materials_emissive_strength (a non-finite or negative strength is 1,
// warned).
glm::vec3 emissive_colour(const tinygltf::Material& gm, const std::string& path,
                          const std::string& what, std::vector<std::string>& warnings) {
    glm::dvec3 e(0.0);
    if (gm.emissiveFactor.size() == 3) {
        e = {gm.emissiveFactor[0], gm.emissiveFactor[1], gm.emissiveFactor[2]};
    }
    if (auto it = gm.extensions.find("KHR_materials_emissive_strength");
        it != gm.extensions.end() && it->second.Has("emissiveStrength")) {
        const double k = it->second.Get("emissiveStrength").GetNumberAsDouble();
        if (std::isfinite(k) && k >= 0.0) {
            e *= k;
        } else {
            warnings.push_back(path + ": " + what + ": emissiveStrength " + std::to_string(k) +
                               " is not a finite non-negative number, using 1");
        }
    }
    return glm::vec3(e);
}

// KHR_texture_transform's `name` (an array of 2 numbers) into `out`; a malformed or non-finite one
// keeps the default, warned.
void transform_pair(const tinygltf::Value& ext, const char* name, glm::vec2& out,
                    const std::string& where, std::vector<std::string>& warnings) {
    if (!ext.Has(name)) {
        return;
    }
    const tinygltf::Value& v = ext.Get(name);
    const bool ok = v.IsArray() && v.ArrayLen() == 2 && v.Get(0).IsNumber() &&
                    v.Get(1).IsNumber() && std::isfinite(v.Get(0).GetNumberAsDouble()) &&
                    std::isfinite(v.Get(1).GetNumberAsDouble()) &&
                    std::abs(v.Get(0).GetNumberAsDouble()) < 1e30 &&
                    std::abs(v.Get(1).GetNumberAsDouble()) < 1e30;
    if (!ok) {
        warnings.push_back(where + ": KHR_texture_transform " + name +
                           " is not two finite numbers, using the default");
        return;
    }
    out = {float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble())};
}

// The texture's sampler: wrap modes and filters (glTF's GL enums); an unknown value takes the
// default, warned.
void apply_sampler(const tinygltf::Model& model, int texture, TextureMapping& t,
                   const std::string& where, std::vector<std::string>& warnings) {
    if (texture < 0 || std::size_t(texture) >= model.textures.size()) {
        return;
    }
    const int s = model.textures[std::size_t(texture)].sampler;
    if (s < 0 || std::size_t(s) >= model.samplers.size()) {
        return;
    }
    const tinygltf::Sampler& sm = model.samplers[std::size_t(s)];
    auto wrap = [&](int v, const char* name) {
        switch (v) {
            case TINYGLTF_TEXTURE_WRAP_REPEAT:
                return Wrap::Repeat;
            case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
                return Wrap::ClampToEdge;
            case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
                return Wrap::MirroredRepeat;
            default:
                warnings.push_back(where + ": sampler " + std::to_string(s) + " " + name + " " +
                                   std::to_string(v) + " unknown, using REPEAT");
                return Wrap::Repeat;
        }
    };
    t.wrap_s = wrap(sm.wrapS, "wrapS");
    t.wrap_t = wrap(sm.wrapT, "wrapT");
    t.nearest_mag = sm.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    switch (sm.minFilter) {
        case -1:
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST:
            t.nearest_min = true, t.mipmaps = false;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR:
            t.mipmaps = false;
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
            t.nearest_min = true;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR:
            break;
        default:
            warnings.push_back(where + ": sampler " + std::to_string(s) + " minFilter " +
                               std::to_string(sm.minFilter) +
                               " unknown, using LINEAR_MIPMAP_LINEAR");
    }
    if (sm.magFilter != -1 && sm.magFilter != TINYGLTF_TEXTURE_FILTER_NEAREST &&
        sm.magFilter != TINYGLTF_TEXTURE_FILTER_LINEAR) {
        warnings.push_back(where + ": sampler " + std::to_string(s) + " magFilter " +
                           std::to_string(sm.magFilter) + " unknown, using LINEAR");
    }
}

// How a textureInfo is read: its texCoord, KHR_texture_transform and the texture's sampler.
template <class Info>
TextureMapping mapping_of(const tinygltf::Model& model, const Info& info, const std::string& where,
                          std::vector<std::string>& warnings) {
    TextureMapping t;
    t.texcoord = info.texCoord;
    if (auto it = info.extensions.find("KHR_texture_transform"); it != info.extensions.end()) {
        const tinygltf::Value& ext = it->second;
        transform_pair(ext, "offset", t.offset, where, warnings);
        transform_pair(ext, "scale", t.scale, where, warnings);
        if (ext.Has("rotation")) {
            const tinygltf::Value& r = ext.Get("rotation");
            const double v = r.IsNumber() ? r.GetNumberAsDouble() : NAN;
            if (std::isfinite(v) && std::abs(v) < 1e30) {
                t.rotation = float(v);
            } else {
                warnings.push_back(where +
                                   ": KHR_texture_transform rotation is not a finite number, "
                                   "using 0");
            }
        }
        if (ext.Has("texCoord") && ext.Get("texCoord").IsInt()) {
            t.texcoord = ext.Get("texCoord").GetNumberAsInt();
        }
    }
    apply_sampler(model, info.index, t, where, warnings);
    sanitize_mapping(t, where, warnings);
    return t;
}

// alphaMode, alphaCutoff and baseColorFactor's alpha (before resolve_pbr, which keeps the base
// texture's alpha for MASK and BLEND).
void set_alpha_mode(const tinygltf::Material& gm, const std::string& path, const std::string& what,
                    MaterialDesc& d, std::vector<std::string>& warnings) {
    const auto& f = gm.pbrMetallicRoughness.baseColorFactor;
    d.alpha = f.size() == 4 && std::isfinite(f[3]) ? float(std::clamp(f[3], 0.0, 1.0)) : 1.0f;
    if (gm.alphaMode == "MASK") {
        d.alpha_mode = AlphaMode::Mask;
        if (std::isfinite(gm.alphaCutoff) && gm.alphaCutoff >= 0.0) {
            d.alpha_cutoff = float(gm.alphaCutoff);
        } else {
            warnings.push_back(path + ": " + what + ": alphaCutoff " +
                               std::to_string(gm.alphaCutoff) +
                               " is not a non-negative number, "
                               "using 0.5");
        }
    } else if (gm.alphaMode == "BLEND") {
        d.alpha_mode = AlphaMode::Blend;
    } else if (!gm.alphaMode.empty() && gm.alphaMode != "OPAQUE") {
        warnings.push_back(path + ": " + what + ": unknown alphaMode '" + gm.alphaMode +
                           "', drawn OPAQUE");
    }
}

MaterialDesc convert_material(const tinygltf::Model& model, std::size_t i, const std::string& path,
                              std::vector<std::string>& warnings, DecodedImages& decoded) {
    const tinygltf::Material& gm = model.materials[i];
    const std::string what = "material " + std::to_string(i) + " '" + gm.name + "'";
    auto texture = [&](int index, const char* name, MapKind kind = MapKind::Colour) {
        return texture_image(model, index, path, what + " " + name, warnings, kind, decoded);
    };
    auto mapping = [&](const auto& info, const char* name) {
        return mapping_of(model, info, path + ": " + what + " " + name, warnings);
    };
    // An input kd and ks are baked from, decoded now: one that does not decode is the checker,
    // said here (the maps the renderer decodes are said when drawn).
    auto baked_from = [&](const MapImage& map, const char* name) {
        auto px = map.pixels();
        if (const std::string why = map.error(); !why.empty()) {
            warnings.push_back(path + ": " + what + " " + name + ": " + why +
                               ", using the missing-texture checker");
        }
        return px;
    };
    MaterialDesc d;
    d.name = gm.name.empty() ? "material " + std::to_string(i) : gm.name;
    d.color_encoding = ColorEncoding::Srgb;  // base colour and emissive textures (glTF 2.0 3.9.2)
    const auto& pbr = gm.pbrMetallicRoughness;
    glm::dvec3 base(1.0);
    if (pbr.baseColorFactor.size() >= 3) {
        base = {pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]};
    }
    set_alpha_mode(gm, path, what, d, warnings);
    if (apply_specular_glossiness(gm, d)) {
        const tinygltf::Value& sg = gm.extensions.at("KHR_materials_pbrSpecularGlossiness");
        const tinygltf::TextureInfo diffuse = texture_info(sg, "diffuseTexture");
        d.diffuse_texture = texture(diffuse.index, "diffuseTexture");
        d.diffuse_uv = mapping(diffuse, "diffuseTexture");
        const tinygltf::TextureInfo spec = texture_info(sg, "specularGlossinessTexture");
        if (spec.index >= 0) {
            const MapImage map = texture(spec.index, "specularGlossinessTexture");
            const double gloss =
                sg.Has("glossinessFactor") ? sg.Get("glossinessFactor").GetNumberAsDouble() : 1.0;
            double mean_roughness = 1.0;
            if (auto px = baked_from(map, "specularGlossinessTexture")) {
                d.specular_texture = MapImage(roughness_from_glossiness(
                    *px, std::isfinite(gloss) ? std::clamp(gloss, 0.0, 1.0) : 1.0, mean_roughness));
                d.roughness_in_specular_alpha = true;
                d.shininess = float(shininess_from_roughness(mean_roughness));
            }
            d.specular_uv = mapping(spec, "specularGlossinessTexture");
        }
    } else {
        PbrInputs p;
        p.base_color = glm::vec3(base);
        const MapImage base_map = texture(pbr.baseColorTexture.index, "baseColorTexture");
        const MapImage mr_map =
            texture(pbr.metallicRoughnessTexture.index, "metallicRoughnessTexture");
        p.base_texture = baked_from(base_map, "baseColorTexture");
        p.metallic = float(std::clamp(pbr.metallicFactor, 0.0, 1.0));
        p.roughness = float(std::clamp(pbr.roughnessFactor, 0.0, 1.0));
        p.metal_rough_texture = baked_from(mr_map, "metallicRoughnessTexture");
        p.specular = specular_extension(gm);
        p.base_uv = mapping(pbr.baseColorTexture, "baseColorTexture");
        p.metal_rough_uv = mapping(pbr.metallicRoughnessTexture, "metallicRoughnessTexture");
        if (p.base_texture && p.metal_rough_texture &&
            p.base_uv.texcoord != p.metal_rough_uv.texcoord) {
            warnings.push_back(path + ": " + what +
                               ": baseColorTexture and metallicRoughnessTexture use different "
                               "texCoords; kd and ks are baked on the base colour's");
        }
        p.base_source = image_source(model, pbr.baseColorTexture.index, decoded);
        p.metal_rough_source = image_source(model, pbr.metallicRoughnessTexture.index, decoded);
        d.pbr = std::move(p);
        resolve_pbr(d, PbrBakeTime::OnFirstRead);  // kd and ks baked when first read
        release_pbr_textures(d);                   // their bake and an edit decode the inputs again
        // Decoded for the bake's size and roughness alone: not held through the rest of the load
        // (a level's every base colour and metal/rough map side by side).
        base_map.release();
        mr_map.release();
    }
    d.normal_map = texture(gm.normalTexture.index, "normalTexture", MapKind::Normal);
    d.normal_scale = float(gm.normalTexture.scale);
    d.normal_uv = mapping(gm.normalTexture, "normalTexture");
    d.occlusion_texture = texture(gm.occlusionTexture.index, "occlusionTexture", MapKind::Grey);
    d.occlusion_uv = mapping(gm.occlusionTexture, "occlusionTexture");
    d.emissive_uv = mapping(gm.emissiveTexture, "emissiveTexture");
    d.occlusion_strength = float(std::clamp(gm.occlusionTexture.strength, 0.0, 1.0));
    d.emissive = emissive_colour(gm, path, what, warnings);
    d.emissive_texture = texture(gm.emissiveTexture.index, "emissiveTexture");
    d.double_sided = gm.doubleSided;
    return d;
}

// The primitive's TANGENT where it has NORMAL too (glTF: tangents without normals are ignored).
Status read_tangents(Reader& reader, int accessor, const std::string& path, const std::string& what,
                     Mesh& mesh, std::vector<std::string>& warnings) {
    if (accessor < 0) {
        return Ok{};
    }
    if (mesh.normals.empty()) {
        warnings.push_back(path + ": " + what +
                           ": TANGENT without NORMAL ignored (flat normals made)");
        return Ok{};
    }
    auto tan = reader.floats(accessor, 4, what + " TANGENT");
    if (!tan) {
        return Error{tan.error()};
    }
    const std::size_t n = mesh.vertex_count();
    if (tan->size() != 4 * n) {
        return Error{path + ": " + what + ": TANGENT has " + std::to_string(tan->size() / 4) +
                     " elements, POSITION " + std::to_string(n)};
    }
    for (std::size_t k = 0; k < n; ++k) {
        mesh.tangents.emplace_back((*tan)[4 * k], (*tan)[4 * k + 1], (*tan)[4 * k + 2],
                                   (*tan)[4 * k + 3]);
    }
    return Ok{};
}

// One triangle primitive as a PreparedMesh; nullopt (with a warning) for other modes.
Result<std::optional<GltfPrimitive>> convert_primitive(const tinygltf::Model& model, Reader& reader,
                                                       std::size_t mi, std::size_t pi,
                                                       const std::string& path,
                                                       std::vector<std::string>& warnings) {
    const tinygltf::Mesh& gm = model.meshes[mi];
    const tinygltf::Primitive& p = gm.primitives[pi];
    const std::string what =
        "mesh " + std::to_string(mi) + " '" + gm.name + "' primitive " + std::to_string(pi);
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1) {
        warnings.push_back(path + ": " + what + ": mode " + std::to_string(p.mode) +
                           " is not triangles, skipped");
        return std::optional<GltfPrimitive>{};
    }
    auto attr = [&](const char* name) {
        auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
    };
    auto read = read_triangles(reader, p, path, what);
    if (!read) {
        return Error{read.error()};
    }
    Mesh mesh = std::move(read).value();
    for (std::size_t k = 0; k < mesh.vertex_count(); ++k) {
        const glm::vec3 v = mesh.positions[k];
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
            return Error{reader.where(what + " POSITION", attr("POSITION")) + ": vertex " +
                         std::to_string(k) + " is NaN or infinite"};
        }
    }
    if (auto st = read_tangents(reader, attr("TANGENT"), path, what, mesh, warnings); !st) {
        return Error{st.error()};
    }
    if (p.material >= int(model.materials.size())) {
        return Error{path + ": " + what + ": material " + std::to_string(p.material) +
                     " out of range"};
    }
    GltfPrimitive prim;
    prim.material = p.material;
    auto prepared = prepare_mesh(std::move(mesh), path + ": " + what);
    warnings.insert(warnings.end(), prepared->warnings.begin(), prepared->warnings.end());
    prim.mesh = std::move(prepared);
    return std::optional<GltfPrimitive>(std::move(prim));
}

// A spot's cone: non-finite or out-of-range angles take glTF's defaults and inner > outer is
// clamped to outer (a hard edge), each with a warning naming the light.
SpotCone spot_cone(const tinygltf::Light& l, const std::string& path,
                   std::vector<std::string>& warnings) {
    const std::string who = path + ": light '" + l.name + "': ";
    SpotCone c;
    const double half_pi = 1.5707963267948966;
    if (std::isfinite(l.spot.outerConeAngle) && l.spot.outerConeAngle > 0.0 &&
        l.spot.outerConeAngle <= half_pi) {
        c.outer = l.spot.outerConeAngle;
    } else {
        warnings.push_back(who + "outerConeAngle " + std::to_string(l.spot.outerConeAngle) +
                           " outside (0, pi/2], using pi/4");
    }
    if (std::isfinite(l.spot.innerConeAngle) && l.spot.innerConeAngle >= 0.0) {
        c.inner = l.spot.innerConeAngle;
    } else {
        warnings.push_back(who + "innerConeAngle " + std::to_string(l.spot.innerConeAngle) +
                           " is not a non-negative number, using 0");
    }
    if (c.inner > c.outer) {
        warnings.push_back(who + "innerConeAngle " + std::to_string(c.inner) +
                           " is beyond outerConeAngle " + std::to_string(c.outer) +
                           "; clamped to it (a hard edge)");
        c.inner = c.outer;
    }
    return c;
}

// KHR_lights_punctual lights.
std::vector<SceneLight> convert_lights(const tinygltf::Model& model, const std::string& path,
                                       std::vector<std::string>& warnings) {
    std::vector<SceneLight> lights;
    for (const tinygltf::Light& l : model.lights) {
        SceneLight s;
        s.kind = l.type == "directional" ? LightKind::Directional : LightKind::Point;
        if (l.type == "spot") {
            s.spot = spot_cone(l, path, warnings);
        }
        if (l.color.size() == 3) {
            s.color = glm::vec3(l.color[0], l.color[1], l.color[2]);
        }
        s.intensity = std::isfinite(l.intensity) && l.intensity >= 0 ? float(l.intensity) : 1.0f;
        s.range = l.range > 0 ? l.range : 0.0;
        lights.push_back(s);
    }
    return lights;
}

void convert_camera(const tinygltf::Model& model, int camera, const std::string& path, GltfNode& g,
                    std::vector<std::string>& warnings) {
    if (camera < 0 || std::size_t(camera) >= model.cameras.size()) {
        return;
    }
    const tinygltf::Camera& c = model.cameras[std::size_t(camera)];
    SceneCamera sc;
    if (c.type == "orthographic") {
        const auto& o = c.orthographic;
        sc.orthographic = true;
        const bool ok = std::isfinite(o.ymag) && o.ymag > 0.0;
        sc.ymag = ok ? o.ymag : 1.0;
        sc.znear = std::isfinite(o.znear) && o.znear >= 0.0 ? o.znear : 0.0;
        sc.zfar = std::isfinite(o.zfar) && o.zfar > sc.znear ? o.zfar : sc.znear + 1000.0;
        if (!ok) {
            warnings.push_back(path + ": camera " + std::to_string(camera) + ": ymag " +
                               std::to_string(o.ymag) + " is not positive, using 1");
        }
        g.camera = sc;
        return;
    }
    if (c.type != "perspective") {
        warnings.push_back(path + ": camera " + std::to_string(camera) + ": unknown type '" +
                           c.type + "' ignored");
        return;
    }
    sc.fov_y = c.perspective.yfov > 0 ? c.perspective.yfov : 0.6;
    sc.znear = c.perspective.znear > 0 ? c.perspective.znear : 0.1;
    sc.zfar = c.perspective.zfar > sc.znear ? c.perspective.zfar : 1000.0;
    g.camera = sc;
}

// Node i: name, matrix, children (each with one parent), mesh primitives, camera, light.
Status convert_node(const tinygltf::Model& model, std::size_t i,
                    const std::vector<SceneLight>& lights,
                    const std::vector<std::vector<int>>& mesh_primitives, GltfScene& out) {
    const tinygltf::Node& n = model.nodes[i];
    const std::string& path = out.path;
    GltfNode& g = out.nodes[i];
    g.name = n.name.empty() ? "node " + std::to_string(i) : n.name;
    g.local = node_matrix(n);
    g.has_matrix = n.matrix.size() == 16;
    g.trs = node_trs(n);
    for (int c : n.children) {
        if (c < 0 || std::size_t(c) >= model.nodes.size() || std::size_t(c) == i) {
            return Error{path + ": node " + std::to_string(i) + ": child " + std::to_string(c) +
                         " out of range"};
        }
        if (out.nodes[std::size_t(c)].parent >= 0) {
            return Error{path + ": node " + std::to_string(c) + " has two parents"};
        }
        out.nodes[std::size_t(c)].parent = int(i);
    }
    if (n.mesh >= 0) {
        if (std::size_t(n.mesh) >= model.meshes.size()) {
            return Error{path + ": node " + std::to_string(i) + ": mesh " + std::to_string(n.mesh) +
                         " out of range"};
        }
        g.primitives = mesh_primitives[std::size_t(n.mesh)];
    }
    convert_camera(model, n.camera, path, g, out.warnings);
    if (auto it = n.extensions.find("KHR_lights_punctual");
        it != n.extensions.end() && it->second.Has("light")) {
        const int li = it->second.Get("light").GetNumberAsInt();
        if (li < 0 || std::size_t(li) >= lights.size()) {
            return Error{path + ": node " + std::to_string(i) + ": light " + std::to_string(li) +
                         " out of range"};
        }
        g.light = lights[std::size_t(li)];
    }
    return Ok{};
}

// One channel of animation `ai`: its sampler's keys read and checked (validate_channel); false
// for a channel left out with a warning (morph-target weights).
Result<bool> convert_channel(const tinygltf::Model& model, Reader& reader, std::size_t ai,
                             std::size_t ci, const std::string& path, AnimationChannel& c,
                             std::vector<std::string>& warnings) {
    const tinygltf::Animation& a = model.animations[ai];
    const tinygltf::AnimationChannel& ch = a.channels[ci];
    const std::string what =
        path + ": animation " + std::to_string(ai) + " channel " + std::to_string(ci);
    static const std::map<std::string, AnimationPath> kPaths = {
        {"translation", AnimationPath::Translation},
        {"rotation", AnimationPath::Rotation},
        {"scale", AnimationPath::Scale}};
    if (ch.target_path == "weights") {
        warnings.push_back(what + ": morph-target weights are not supported, channel left out");
        return false;
    }
    const auto p = kPaths.find(ch.target_path);
    if (p == kPaths.end()) {
        return Error{what + ": unknown target path '" + ch.target_path + "'"};
    }
    if (ch.sampler < 0 || std::size_t(ch.sampler) >= a.samplers.size()) {
        return Error{what + ": sampler " + std::to_string(ch.sampler) + " out of range"};
    }
    const tinygltf::AnimationSampler& sm = a.samplers[std::size_t(ch.sampler)];
    static const std::map<std::string, Interpolation> kModes = {
        {"", Interpolation::Linear},
        {"LINEAR", Interpolation::Linear},
        {"STEP", Interpolation::Step},
        {"CUBICSPLINE", Interpolation::CubicSpline}};
    const auto mode = kModes.find(sm.interpolation);
    if (mode == kModes.end()) {
        return Error{what + ": unknown interpolation '" + sm.interpolation + "'"};
    }
    c.node = ch.target_node;
    c.path = p->second;
    c.interpolation = mode->second;
    auto times = reader.floats(sm.input, 1, "animation " + std::to_string(ai) + " input");
    if (!times) {
        return Error{times.error()};
    }
    auto values = reader.floats(sm.output, c.path == AnimationPath::Rotation ? 4 : 3,
                                "animation " + std::to_string(ai) + " output");
    if (!values) {
        return Error{values.error()};
    }
    c.times = std::move(times).value();
    c.values = std::move(values).value();
    if (auto st = validate_channel(c, model.nodes.size(), what); !st) {
        return Error{st.error()};
    }
    if (model.nodes[std::size_t(c.node)].matrix.size() == 16) {
        return Error{what + ": target node " + std::to_string(c.node) +
                     " has a matrix (glTF animates only nodes given as TRS)"};
    }
    return true;
}

Status convert_animations(const tinygltf::Model& model, GltfScene& out) {
    Reader reader(model, out.path);
    for (std::size_t ai = 0; ai < model.animations.size(); ++ai) {
        Animation anim;
        anim.name = model.animations[ai].name.empty() ? "animation " + std::to_string(ai)
                                                      : model.animations[ai].name;
        for (std::size_t ci = 0; ci < model.animations[ai].channels.size(); ++ci) {
            AnimationChannel c;
            auto kept = convert_channel(model, reader, ai, ci, out.path, c, out.warnings);
            if (!kept) {
                return Error{kept.error()};
            }
            if (*kept) {
                anim.channels.push_back(std::move(c));
            }
        }
        out.animations.push_back(std::move(anim));
    }
    return Ok{};
}

// A cycle would make some node its own ancestor.
Status check_cycles(const GltfScene& out) {
    for (std::size_t i = 0; i < out.nodes.size(); ++i) {
        std::size_t steps = 0;
        for (int p = out.nodes[i].parent; p >= 0; p = out.nodes[std::size_t(p)].parent) {
            if (++steps > out.nodes.size()) {
                return Error{out.path + ": node " + std::to_string(i) + " is part of a cycle"};
            }
        }
    }
    return Ok{};
}

// Meshes: one PreparedMesh per triangle primitive; per glTF mesh, its primitives' indices.
Result<std::vector<std::vector<int>>> convert_meshes(const tinygltf::Model& model, GltfScene& out) {
    Reader reader(model, out.path);
    std::vector<std::vector<int>> mesh_primitives(model.meshes.size());
    for (std::size_t mi = 0; mi < model.meshes.size(); ++mi) {
        for (std::size_t pi = 0; pi < model.meshes[mi].primitives.size(); ++pi) {
            auto prim = convert_primitive(model, reader, mi, pi, out.path, out.warnings);
            if (!prim) {
                return Error{prim.error()};
            }
            if (*prim) {
                mesh_primitives[mi].push_back(int(out.primitives.size()));
                out.primitives.push_back(std::move(**prim));
            }
        }
    }
    return mesh_primitives;
}

// The loaded model as CPU data, element kind by element kind (materials, meshes, lights, nodes).
Result<GltfScene> convert(const std::string& path, tinygltf::Model& model, bool ok,
                          const std::string& err, const std::string& warn, const GltfFiles& files) {
    if (auto st = check_uris(model, path, files); !st) {
        return Error{st.error()};
    }
    if (!ok) {
        std::string e = err.empty() ? warn : err;
        while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) {
            e.pop_back();
        }
        return Error{path + ": " + (e.empty() ? "not a readable glTF file" : e)};
    }
    GltfScene out;
    out.path = path;
    if (!warn.empty()) {
        out.warnings.push_back(path + ": " + warn);
    }
    for (const std::string& e : model.extensionsUsed) {
        out.extensions_used.push_back(e);
        if (!io::implemented_extension(e)) {
            out.extensions_ignored.push_back(e);
            out.warnings.push_back(path + ": uses the extension " + e +
                                   ", which Tangent ignores: lost is " +
                                   io::ignored_extension_loss(e));
        }
    }
    if (!model.skins.empty()) {  // issue 30's skinning is not built yet: said, not silent
        out.warnings.push_back(path + ": " + std::to_string(model.skins.size()) +
                               " skin(s) not supported yet: skinned meshes are drawn in their "
                               "bind pose");
    }
    for (const tinygltf::Mesh& m : model.meshes) {
        const bool targets = std::any_of(m.primitives.begin(), m.primitives.end(),
                                         [](const auto& p) { return !p.targets.empty(); });
        if (targets) {
            out.warnings.push_back(path + ": mesh '" + m.name +
                                   "' has morph targets, not supported yet: its base mesh is "
                                   "drawn");
        }
    }
    DecodedImages decoded;
    for (std::size_t i = 0; i < model.materials.size(); ++i) {
        out.materials.push_back(convert_material(model, i, path, out.warnings, decoded));
    }
    auto mesh_primitives = convert_meshes(model, out);
    if (!mesh_primitives) {
        return Error{mesh_primitives.error()};
    }
    const std::vector<SceneLight> lights = convert_lights(model, path, out.warnings);
    out.nodes.resize(model.nodes.size());
    for (std::size_t i = 0; i < model.nodes.size(); ++i) {
        if (auto st = convert_node(model, i, lights, *mesh_primitives, out); !st) {
            return Error{st.error()};
        }
    }
    if (auto st = check_cycles(out); !st) {
        return Error{st.error()};
    }
    apply_msft_lod(model, out);
    if (auto st = convert_animations(model, out); !st) {
        return Error{st.error()};
    }
    return out;
}

}  // namespace

namespace {

// Rewriting tangents never touches images: each is written back as it came. A file or bufferView
// image keeps its uri or view; a data-URI image (which tinygltf decodes and forgets the URI of)
// keeps its encoded bytes here and is written back as the same data URI.
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
    if (image->uri.empty() && image->bufferView < 0) {
        image->image.assign(bytes, bytes + size);
    }
    return true;
}

bool keep_image_uri(const std::string*, const std::string*, const tinygltf::Image* image, bool,
                    std::string* out_uri, void*) {
    if (!image->uri.empty() || image->bufferView >= 0 || image->image.empty()) {
        return false;  // "not written": tinygltf keeps the original uri or bufferView
    }
    *out_uri = "data:" + (image->mimeType.empty() ? std::string("image/png") : image->mimeType) +
               ";base64," +
               tinygltf::base64_encode(image->image.data(), unsigned(image->image.size()));
    return true;
}

// Appends `data` to buffer 0 as a new buffer view and accessor; returns the accessor index.
int append_accessor(tinygltf::Model& m, const void* data, std::size_t bytes, int component,
                    int type, std::size_t count, int target) {
    if (m.buffers.empty()) {
        m.buffers.emplace_back();
    }
    tinygltf::Buffer& buf = m.buffers[0];
    while (buf.data.size() % 4) {
        buf.data.push_back(0);
    }
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buf.data.size();
    view.byteLength = bytes;
    view.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buf.data.insert(buf.data.end(), p, p + bytes);
    m.bufferViews.push_back(view);
    tinygltf::Accessor acc;
    acc.bufferView = int(m.bufferViews.size() - 1);
    acc.componentType = component;
    acc.type = type;
    acc.count = count;
    m.accessors.push_back(acc);
    return int(m.accessors.size() - 1);
}

}  // namespace

namespace {

// An attribute of a primitive whose vertices were split: the split copies appended, as a new
// accessor (POSITION with its new bounds).
Result<int> split_attribute(tinygltf::Model& model, Reader& reader, const std::string& in,
                            const std::string& what, const std::string& name, int index,
                            const Mesh& mesh, const TangentReport& rep, std::size_t n) {
    auto raw = reader.raw(index, what + " " + name);
    if (!raw) {
        return Error{raw.error()};
    }
    auto [elem, bytes] = std::move(raw).value();
    if (bytes.size() != n * elem) {
        return Error{in + ": " + what + ": " + name + " count differs from POSITION"};
    }
    for (std::uint32_t src : rep.split_sources) {
        const std::size_t at = bytes.size();
        bytes.resize(at + elem);
        std::memcpy(bytes.data() + at, bytes.data() + std::size_t(src) * elem, elem);
    }
    // A copy: append_accessor grows model.accessors, which would leave a reference dangling
    // (ASan found it).
    const tinygltf::Accessor old = model.accessors[std::size_t(index)];
    const int a = append_accessor(model, bytes.data(), bytes.size(), old.componentType, old.type,
                                  mesh.positions.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
    model.accessors[std::size_t(a)].normalized = old.normalized;
    if (name == "POSITION") {
        glm::dvec3 lo(1e300), hi(-1e300);
        for (const glm::vec3& v : mesh.positions) {
            lo = glm::min(lo, glm::dvec3(v));
            hi = glm::max(hi, glm::dvec3(v));
        }
        model.accessors[std::size_t(a)].minValues = {lo.x, lo.y, lo.z};
        model.accessors[std::size_t(a)].maxValues = {hi.x, hi.y, hi.z};
    }
    return a;
}

// One primitive: tangents generated and written (every attribute rewritten where vertices were
// split); the line saying what was done, or why it was left as is.
Result<std::string> write_primitive_tangents(tinygltf::Model& model, Reader& reader,
                                             const std::string& in, std::size_t mi, std::size_t pi,
                                             bool force) {
    tinygltf::Primitive& p = model.meshes[mi].primitives[pi];
    const std::string what = "mesh " + std::to_string(mi) + " primitive " + std::to_string(pi);
    auto has = [&](const char* name) { return p.attributes.count(name) > 0; };
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1) {
        return what + ": not triangles, left as is";
    }
    if (!has("POSITION") || !has("NORMAL") || !has("TEXCOORD_0")) {
        return what + ": needs POSITION, NORMAL and TEXCOORD_0, left as is";
    }
    if (has("TANGENT") && !force) {
        return what + ": has TANGENT, kept (use --force to regenerate)";
    }
    auto read = read_triangles(reader, p, in, what);
    if (!read) {
        return Error{read.error()};
    }
    Mesh mesh = std::move(read).value();
    const std::size_t n = mesh.vertex_count();
    const TangentReport rep = generate_tangents(mesh);
    std::map<std::string, int> attributes;
    for (const auto& [name, index] : p.attributes) {
        if (name == "TANGENT") {
            continue;
        }
        if (rep.split_vertices == 0) {
            attributes[name] = index;
            continue;
        }
        auto a = split_attribute(model, reader, in, what, name, index, mesh, rep, n);
        if (!a) {
            return Error{a.error()};
        }
        attributes[name] = *a;
    }
    attributes["TANGENT"] = append_accessor(model, mesh.tangents.data(), mesh.tangents.size() * 16,
                                            TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4,
                                            mesh.positions.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
    p.attributes = attributes;
    if (rep.split_vertices > 0 || p.indices < 0) {
        p.indices = append_accessor(model, mesh.indices.data(), mesh.indices.size() * 4,
                                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                    mesh.indices.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    }
    return what + ": tangents written (" + std::to_string(rep.split_vertices) +
           " vertices split at mirrored seams, " + std::to_string(rep.fallback_frames) +
           " fallback frames)";
}

// External images stay external: copied beside the output when it lives elsewhere.
void copy_external_images(const tinygltf::Model& model, const std::string& in,
                          const std::string& out, std::vector<std::string>& log) {
    namespace fs = std::filesystem;
    const fs::path in_dir = fs::path(in).parent_path(), out_dir = fs::path(out).parent_path();
    std::error_code ec;
    for (const tinygltf::Image& img : model.images) {
        if (!img.uri.empty() && img.uri.rfind("data:", 0) != 0 &&
            !fs::equivalent(in_dir.empty() ? "." : in_dir, out_dir.empty() ? "." : out_dir, ec)) {
            fs::create_directories((out_dir / img.uri).parent_path(), ec);
            fs::copy_file(in_dir / img.uri, out_dir / img.uri, fs::copy_options::overwrite_existing,
                          ec);
            if (ec) {
                log.push_back("image '" + img.uri + "' could not be copied beside " + out + ": " +
                              ec.message());
            }
        }
    }
}

}  // namespace

Result<std::vector<std::string>> write_gltf_tangents(const std::string& in, const std::string& out,
                                                     bool force) {
    const std::string base_dir = std::filesystem::path(in).parent_path().string();
    GltfFiles files = confine_to(base_dir, {});
    tinygltf::TinyGLTF io;
    io.SetFsCallbacks(confined_fs(files));
    io.SetImageLoader(keep_image_bytes, nullptr);
    io.SetImageWriter(keep_image_uri, nullptr);
    tinygltf::Model model;
    auto bytes = read_file(in);
    if (!bytes) {
        return Error{bytes.error()};
    }
    // Rewriting tangents needs no extension understood: what it does not read it writes back.
    auto parsed = parse(io, model, *bytes, ends_with(in, ".glb"), in, base_dir, {}, nullptr, false);
    if (!parsed) {
        return Error{parsed.error()};
    }
    if (auto st = check_uris(model, in, files); !st) {
        return Error{st.error()};
    }
    if (!parsed->ok) {
        return Error{in + ": " +
                     (parsed->err.empty() ? std::string("not a readable glTF file") : parsed->err)};
    }
    std::vector<std::string> log;
    Reader reader(model, in);
    for (std::size_t mi = 0; mi < model.meshes.size(); ++mi) {
        for (std::size_t pi = 0; pi < model.meshes[mi].primitives.size(); ++pi) {
            auto line = write_primitive_tangents(model, reader, in, mi, pi, force);
            if (!line) {
                return Error{line.error()};
            }
            log.push_back(std::move(line).value());
        }
    }
    for (tinygltf::Buffer& b : model.buffers) {
        b.uri.clear();  // embedded in the output
    }
    copy_external_images(model, in, out, log);
    if (!io.WriteGltfSceneToFile(&model, out, false, true, true, ends_with(out, ".glb"))) {
        return Error{out + ": cannot write glTF"};
    }
    return log;
}

}  // namespace tangent
