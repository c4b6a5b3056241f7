#pragma once
// A material map's image (MaterialDesc's textures): its decoded pixels and, where it has one, what
// decodes them again, so that a renderer need not keep a CPU copy of what it has uploaded.
#include <tangent/image.hpp>
#include <tangent/result.hpp>

#include <cstddef>
#include <memory>
#include <string>

namespace tangent {

// An image that can be decoded again. io's glTF loader keeps each texture's encoded bytes in one
// (a PNG is a fraction of its pixels); resolve_pbr keeps the inputs of the kd and ks maps it bakes.
class ImageSource {
  public:
    virtual ~ImageSource() = default;
    virtual Result<std::shared_ptr<const Image8>> decode() const = 0;
    // A decode that is the caller's alone, to write over (resolve_pbr bakes kd over the base colour
    // and ks over the metal/rough texture it reads). `rgba`: an RGB image comes with an opaque
    // alpha (add_opaque_alpha), room for ks's roughness. By default a copy of decode()'s; a source
    // that decodes afresh each time gives its decode without the copy.
    virtual Result<Image8> decode_owned(bool rgba) const;
    virtual std::size_t encoded_bytes() const = 0;  // what the source itself holds
    // Sources that give the same id share what they hold (count it once): one image's bytes
    // decoded two ways, say.
    virtual const void* held_id() const { return this; }
    // The map was released (MapImage::release, whether or not it held pixels): a source that keeps
    // a decode ready for the map's next read lets go of it (resolve_pbr's kd and ks are baked as a
    // pair, and the one not read yet waits for its read).
    virtual void released() const {}
};

// A map's image, read like a shared pointer to it: `if (m.normal_map)`, `m.normal_map->width`,
// `*m.normal_map`. A map made from pixels alone is those pixels, always held. A map with a source
// can be released (release()): its pixels go, and the next read decodes them again from the
// source, once (they stay until the next release). Copies share one image: a release through one
// copy releases it for every copy. Reads may come from several threads at once; a release must not
// race a raw read (get(), operator*) of the same image: a reader that may meet a release holds
// pixels() or a pinned() copy (the renderer releases inside render(), on its own thread, after
// each upload; FrameSnapshot pins what the reference reads on its worker). A source that fails to
// decode gives the missing-texture checker and keeps the reason (error()).
class MapImage {
  public:
    MapImage() = default;
    MapImage(std::nullptr_t) {}                      // NOLINT: no map
    MapImage(std::shared_ptr<const Image8> pixels);  // NOLINT: pixels alone
    MapImage(std::shared_ptr<Image8> pixels)         // NOLINT: pixels alone
        : MapImage(std::shared_ptr<const Image8>(std::move(pixels))) {}
    MapImage(std::shared_ptr<const Image8> pixels, std::shared_ptr<const ImageSource> source);
    // A released map from its source alone: decoded on first read. The size and channels where
    // known (a file's header), so that they read without decoding; `fallback` stands in where the
    // source fails (the missing-texture checker without one; a normal map wants a flat one).
    static MapImage from_source(std::shared_ptr<const ImageSource> source, int width = 0,
                                int height = 0, int channels = 0,
                                std::shared_ptr<const Image8> fallback = nullptr);

    explicit operator bool() const { return state_ != nullptr; }
    const Image8* get() const;  // null for no map; decodes a released one
    const Image8& operator*() const { return *get(); }
    const Image8* operator->() const { return get(); }
    std::shared_ptr<const Image8> pixels() const;  // as get(), shared
    // The pixels held now, never decoding: null for no map or a released one.
    const Image8* resident() const;
    const ImageSource* source() const;
    // Drops the pixels where the source can decode them again, and tells the source
    // (ImageSource::released); whether it dropped any.
    bool release() const;
    // The image's size and channels without decoding it: known once it has been decoded (or was
    // made from pixels); 0 for a map made from a source and never read.
    int width() const;
    int height() const;
    int channels() const;
    std::string error() const;  // why the last decode failed; empty when it did not
    const void* id() const { return state_.get(); }  // the same image in every copy
    // A copy that holds the pixels itself (decoding a released map), which no release of this
    // map drops: what a reader on another thread keeps (FrameSnapshot).
    MapImage pinned() const { return state_ ? MapImage(pixels()) : MapImage(); }
    void reset() { state_.reset(); }

    // Equal: the same image (a copy), or two maps made of the same pixels (or the same source).
    friend bool operator==(const MapImage& a, const MapImage& b);
    friend bool operator==(const MapImage& a, std::nullptr_t) { return !a.state_; }

  private:
    struct State;
    std::shared_ptr<State> state_;
};

// io: an image file as a map whose source is the file's bytes, read once: a release and the next
// read decode those bytes, not the file as it is on disk by then (a material file's hot reload, not
// a decode, is what picks up an edited texture). A format OpenImageIO cannot decode from memory is
// read from the file and kept decoded (no source). Errors as load_image8's.
Result<MapImage> load_map_image(const std::string& path);

}  // namespace tangent
