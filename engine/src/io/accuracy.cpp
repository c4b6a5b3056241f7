#include <tangent/accuracy.hpp>
#include <tangent/frame_reference.hpp>

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

namespace tangent {

namespace {

// The material with its maps held by the copy (MapImage::pinned): the reference reads them on a
// worker thread while the renderer may release the material's own.
MaterialDesc pinned(const MaterialDesc& m) {
    MaterialDesc p = m;
    for (MapImage* map : p.maps()) {
        *map = map->pinned();
    }
    return p;
}

}  // namespace

std::shared_ptr<FrameSnapshot> FrameSnapshot::take(
    const FrameDesc& f, const std::function<const PreparedMesh*(MeshHandle)>& meshes,
    const std::function<const MaterialDesc*(MaterialHandle)>& materials) {
    auto s = std::make_shared<FrameSnapshot>();
    s->frame = f;
    s->lights.assign(f.lights.begin(), f.lights.end());
    s->items.assign(f.items.begin(), f.items.end());
    s->item_lights.resize(s->items.size());
    for (std::size_t i = 0; i < s->items.size(); ++i) {
        DrawItem& item = s->items[i];
        s->item_lights[i].assign(item.lights.begin(), item.lights.end());
        item.lights = s->item_lights[i];
        if (!s->mesh(item.mesh)) {
            if (const PreparedMesh* pm = meshes(item.mesh)) {
                s->meshes.emplace_back(item.mesh, std::make_shared<const PreparedMesh>(*pm));
            }
        }
        if (!s->material(item.material)) {
            if (const MaterialDesc* m = materials(item.material)) {
                s->materials.emplace_back(item.material, pinned(*m));
            }
        }
    }
    s->frame.lights = s->lights;
    s->frame.items = s->items;
    return s;
}

const PreparedMesh* FrameSnapshot::mesh(MeshHandle h) const {
    for (const auto& [handle, pm] : meshes) {
        if (handle.index == h.index && handle.generation == h.generation) {
            return pm.get();
        }
    }
    return nullptr;
}

const MaterialDesc* FrameSnapshot::material(MaterialHandle h) const {
    for (const auto& [handle, m] : materials) {
        if (handle.index == h.index && handle.generation == h.generation) {
            return &m;
        }
    }
    return nullptr;
}

int accuracy_height(const FrameDesc& frame, int width) {
    return std::max(1, int(std::lround(double(width) * frame.height / std::max(frame.width, 1))));
}

namespace {

Image8 resized(const Image8& img, int width, int height) {
    if (img.width == width && img.height == height) {
        return img;
    }
    const OIIO::ImageBuf src(
        OIIO::ImageSpec(img.width, img.height, img.channels, OIIO::TypeDesc::UINT8),
        const_cast<std::uint8_t*>(img.pixels.data()));
    OIIO::ImageBuf dst(OIIO::ImageSpec(width, height, img.channels, OIIO::TypeDesc::UINT8));
    OIIO::ImageBufAlgo::resize(dst, src, "box");
    Image8 out{width, height, img.channels,
               std::vector<std::uint8_t>(std::size_t(width) * height * img.channels)};
    dst.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, out.pixels.data());
    return out;
}

double psnr(double rmse) {
    return rmse > 0.0 ? 20.0 * std::log10(1.0 / rmse) : 99.0;
}

// The heat map and the per-material sums of squared errors, from the item under each pixel.
void per_pixel(const Image8& drawn, const Image8& ref, const std::vector<std::int32_t>& hits,
               const FrameSnapshot& s, FrameAccuracy& out) {
    out.heat = Image8{ref.width, ref.height, 4, std::vector<std::uint8_t>(ref.pixels.size())};
    std::map<std::uint32_t, std::size_t> slot;  // material index -> per_material entry
    std::vector<double> sums;
    for (std::size_t p = 0; p < hits.size(); ++p) {
        double sq = 0.0, worst = 0.0;
        for (int c = 0; c < 3; ++c) {
            const double e = (double(drawn.pixels[p * drawn.channels + c]) -
                              double(ref.pixels[p * ref.channels + c])) /
                             255.0;
            sq += e * e;
            worst = std::max(worst, std::abs(e));
        }
        const double t = std::min(worst / 0.25, 1.0);
        const std::uint8_t heat[4] = {std::uint8_t(255.0 * std::min(2.0 * t, 1.0)),
                                      std::uint8_t(255.0 * std::max(0.0, 2.0 * t - 1.0)), 0, 255};
        std::copy_n(heat, 4, out.heat.pixels.data() + p * 4);
        if (hits[p] < 0) {
            continue;
        }
        const MaterialHandle h = s.items[std::size_t(hits[p])].material;
        auto [it, added] = slot.try_emplace(h.index, out.per_material.size());
        if (added) {
            const MaterialDesc* m = s.material(h);
            out.per_material.push_back({h, m ? m->name : std::string("?"), 0, 0.0, 0.0});
            sums.push_back(0.0);
        }
        ++out.per_material[it->second].pixels;
        sums[it->second] += sq / 3.0;
    }
    for (std::size_t i = 0; i < out.per_material.size(); ++i) {
        MaterialAccuracy& m = out.per_material[i];
        m.rmse = std::sqrt(sums[i] / double(m.pixels));
        m.psnr_db = psnr(m.rmse);
    }
}

// The item under each pixel of a `width` x `height` grid, from a finer grid (nearest sample).
std::vector<std::int32_t> coarser(const std::vector<std::int32_t>& hits, int rw, int rh, int width,
                                  int height) {
    std::vector<std::int32_t> out(std::size_t(width) * height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const int sx = std::min(rw - 1, int((x + 0.5) * rw / width));
            const int sy = std::min(rh - 1, int((y + 0.5) * rh / height));
            out[std::size_t(y) * width + x] = hits[std::size_t(sy) * rw + sx];
        }
    }
    return out;
}

}  // namespace

Result<AccuracyReference> render_accuracy_reference(const FrameSnapshot& s, int drawn_width,
                                                    int width, int height) {
    // The reference samples textures at level 0: rendered at up to twice the compared size and
    // box-filtered down like the drawn frame, so texture minification does not read as error.
    FrameDesc f = s.frame;
    f.width = std::max(width, std::min(drawn_width, 2 * width));
    f.height = std::max(1, int(std::lround(double(f.width) * height / width)));
    f.viewport.reset();
    std::vector<std::int32_t> hits;
    FrameReferenceDesc rd;
    rd.diffuse = f.diffuse;
    rd.specular = f.specular;
    rd.hit_items = &hits;
    rd.environment = s.environment.get();
    const auto t0 = std::chrono::steady_clock::now();
    auto ref = render_frame_reference(
        f, [&](MeshHandle h) { return s.mesh(h); }, [&](MaterialHandle h) { return s.material(h); },
        rd);
    if (!ref) {
        return Error{ref.error()};
    }
    AccuracyReference out;
    out.reference_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.image = resized(*ref, width, height);
    out.items = coarser(hits, f.width, f.height, width, height);
    return out;
}

Result<FrameAccuracy> compare_to_reference(const FrameSnapshot& s, const AccuracyReference& ref,
                                           const Image8& drawn) {
    if (drawn.width < 1 || drawn.height < 1 || drawn.pixels.empty()) {
        return Error{"accuracy: no drawn image to compare"};
    }
    FrameAccuracy out;
    out.reference_ms = ref.reference_ms;
    out.width = ref.image.width;
    out.height = ref.image.height;
    const Image8 small = resized(drawn, out.width, out.height);
    const ImageErrors e = compare_images(small, ref.image, 0.1);
    out.rmse = e.rmse;
    out.psnr_db = e.psnr_db;
    per_pixel(small, ref.image, ref.items, s, out);
    return out;
}

Result<FrameAccuracy> measure_frame_accuracy(const FrameSnapshot& s, const Image8& drawn, int width,
                                             int height) {
    if (drawn.width < 1 || drawn.height < 1 || drawn.pixels.empty()) {
        return Error{"accuracy: no drawn image to compare"};
    }
    auto ref = render_accuracy_reference(s, drawn.width, width, height);
    if (!ref) {
        return Error{ref.error()};
    }
    return compare_to_reference(s, *ref, drawn);
}

}  // namespace tangent
