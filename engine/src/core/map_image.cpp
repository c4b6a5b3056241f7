#include <tangent/map_image.hpp>
#include <tangent/material.hpp>

#include <atomic>
#include <mutex>

namespace tangent {

struct MapImage::State {
    std::shared_ptr<const ImageSource> source;
    std::shared_ptr<const Image8> fallback;  // null: the missing-texture checker
    const Image8* made_of = nullptr;  // the pixels it was made of (equality of source-less maps)
    mutable std::mutex mutex;
    mutable std::shared_ptr<const Image8> pixels;
    mutable std::atomic<const Image8*> raw{nullptr};  // pixels.get(), read without the lock
    mutable std::string error;
    mutable std::atomic<int> width{0}, height{0}, channels{0};
    void hold(std::shared_ptr<const Image8> p) const {  // under the lock (or alone)
        if (p) {
            width.store(p->width);
            height.store(p->height);
            channels.store(p->channels);
        }
        raw.store(p.get(), std::memory_order_release);
        pixels = std::move(p);
    }
};

Result<Image8> ImageSource::decode_owned(bool rgba) const {
    auto shared = decode();
    if (!shared) {
        return Error{shared.error()};
    }
    Image8 img = **shared;
    if (rgba) {
        add_opaque_alpha(img);
    }
    return img;
}

MapImage::MapImage(std::shared_ptr<const Image8> pixels) : MapImage(std::move(pixels), nullptr) {}

MapImage::MapImage(std::shared_ptr<const Image8> pixels,
                   std::shared_ptr<const ImageSource> source) {
    if (!pixels && !source) {
        return;
    }
    state_ = std::make_shared<State>();
    state_->source = std::move(source);
    state_->made_of = pixels.get();
    state_->hold(std::move(pixels));
}

MapImage MapImage::from_source(std::shared_ptr<const ImageSource> source, int width, int height,
                               int channels, std::shared_ptr<const Image8> fallback) {
    MapImage m(nullptr, std::move(source));
    if (m.state_) {
        m.state_->width.store(width);
        m.state_->height.store(height);
        m.state_->channels.store(channels);
        m.state_->fallback = std::move(fallback);
    }
    return m;
}

const Image8* MapImage::get() const {
    if (!state_) {
        return nullptr;
    }
    if (const Image8* p = state_->raw.load(std::memory_order_acquire)) {
        return p;
    }
    std::lock_guard lock(state_->mutex);
    if (!state_->pixels) {
        auto decoded = state_->source->decode();
        if (decoded && decoded.value()) {
            state_->hold(std::move(decoded).value());
            state_->error.clear();
        } else {
            state_->hold(state_->fallback ? state_->fallback : missing_texture_checker());
            state_->error = decoded ? "the source gave no image" : decoded.error();
        }
    }
    return state_->pixels.get();
}

std::shared_ptr<const Image8> MapImage::pixels() const {
    if (!get()) {
        return nullptr;
    }
    std::lock_guard lock(state_->mutex);
    return state_->pixels;
}

const Image8* MapImage::resident() const {
    return state_ ? state_->raw.load(std::memory_order_acquire) : nullptr;
}

const ImageSource* MapImage::source() const {
    return state_ ? state_->source.get() : nullptr;
}

bool MapImage::release() const {
    if (!state_ || !state_->source) {
        return false;
    }
    std::lock_guard lock(state_->mutex);
    state_->source->released();
    if (!state_->pixels) {
        return false;
    }
    state_->raw.store(nullptr, std::memory_order_release);
    state_->pixels.reset();
    return true;
}

int MapImage::width() const {
    return state_ ? state_->width.load() : 0;
}
int MapImage::height() const {
    return state_ ? state_->height.load() : 0;
}
int MapImage::channels() const {
    return state_ ? state_->channels.load() : 0;
}

std::string MapImage::error() const {
    if (!state_) {
        return {};
    }
    std::lock_guard lock(state_->mutex);
    return state_->error;
}

bool operator==(const MapImage& a, const MapImage& b) {
    if (a.state_ == b.state_) {
        return true;
    }
    if (!a.state_ || !b.state_) {
        return false;
    }
    if (a.state_->source || b.state_->source) {
        return a.state_->source == b.state_->source;
    }
    return a.state_->made_of == b.state_->made_of;
}

}  // namespace tangent
