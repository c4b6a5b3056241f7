// MapImage (tangent/map_image.hpp): a material map's pixels, released where a source can decode
// them again.
#include <tangent/map_image.hpp>
#include <tangent/material.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace {

std::shared_ptr<const tangent::Image8> image(int w, int h, std::uint8_t v) {
    auto img = std::make_shared<tangent::Image8>();
    img->width = w, img->height = h, img->channels = 3;
    img->pixels.assign(std::size_t(w) * h * 3, v);
    return img;
}

// Decodes a w x h image of value `v`, counting its decodes; fails while `fail` is set.
struct CountingSource final : tangent::ImageSource {
    int w = 4, h = 2;
    std::uint8_t v = 7;
    mutable std::atomic<int> decodes{0};
    bool fail = false;
    tangent::Result<std::shared_ptr<const tangent::Image8>> decode() const override {
        ++decodes;
        if (fail) {
            return tangent::Error{"bytes gone"};
        }
        return image(w, h, v);
    }
    std::size_t encoded_bytes() const override { return 3; }
};

}  // namespace

TEST(MapImageTest, PixelsAloneAreAlwaysHeldAndCannotBeReleased) {
    const auto px = image(2, 2, 9);
    const tangent::MapImage m(px);
    ASSERT_TRUE(m);
    EXPECT_EQ(m.get(), px.get());
    EXPECT_FALSE(m.release());
    EXPECT_EQ(m.resident(), px.get());
    EXPECT_EQ(m.width(), 2);
    EXPECT_FALSE(tangent::MapImage());
    EXPECT_EQ(tangent::MapImage().get(), nullptr);
    EXPECT_FALSE(tangent::MapImage(nullptr).release());
}

// Released, a map keeps its size and decodes again on the next read, once, for every copy.
TEST(MapImageTest, AReleasedMapDecodesAgainOnceForEveryCopy) {
    auto src = std::make_shared<CountingSource>();
    const tangent::MapImage m(image(4, 2, 7), src), copy = m;
    EXPECT_TRUE(m == copy);
    EXPECT_TRUE(m.release());
    EXPECT_FALSE(m.release());  // nothing left to drop
    EXPECT_EQ(copy.resident(), nullptr);
    EXPECT_EQ(copy.width(), 4);  // without decoding
    EXPECT_EQ(copy.channels(), 3);
    EXPECT_EQ(src->decodes, 0);
    ASSERT_TRUE(copy.get());
    EXPECT_EQ(copy->pixels, image(4, 2, 7)->pixels);
    EXPECT_EQ(m.get(), copy.get());
    EXPECT_EQ(src->decodes, 1);
    EXPECT_EQ(m.id(), copy.id());
}

// A map made from its source alone knows its size only once read; a source that fails gives the
// missing-texture checker and says why, and a later release and read tries again.
TEST(MapImageTest, AFailingSourceGivesTheCheckerAndTheReason) {
    auto src = std::make_shared<CountingSource>();
    src->fail = true;
    const tangent::MapImage m = tangent::MapImage::from_source(src);
    EXPECT_EQ(m.width(), 0);
    EXPECT_EQ(m.get(), tangent::missing_texture_checker().get());
    EXPECT_EQ(m.error(), "bytes gone");
    EXPECT_GT(m.width(), 0);
    src->fail = false;
    EXPECT_TRUE(m.release());
    EXPECT_EQ(m->width, 4);
    EXPECT_EQ(m.error(), "");
    EXPECT_EQ(src->decodes, 2);
}

// A pinned copy holds its pixels through a release of the map; two maps of one source are equal.
TEST(MapImageTest, APinnedCopyOutlivesARelease) {
    auto src = std::make_shared<CountingSource>();
    const tangent::MapImage m(image(4, 2, 7), src);
    const tangent::MapImage pinned = m.pinned();
    const tangent::Image8* held = pinned.get();
    EXPECT_TRUE(m.release());
    EXPECT_EQ(pinned.resident(), held);
    EXPECT_EQ(held->pixels[0], 7);
    EXPECT_TRUE(tangent::MapImage::from_source(src) == m);
    EXPECT_FALSE(tangent::MapImage(image(4, 2, 7)) == tangent::MapImage(image(4, 2, 7)));
}

// Reads from several threads at once decode a released map once, all seeing the same pixels.
TEST(MapImageTest, ConcurrentReadsDecodeOnce) {
    auto src = std::make_shared<CountingSource>();
    const tangent::MapImage m = tangent::MapImage::from_source(src);
    std::vector<const tangent::Image8*> seen(8);
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < seen.size(); ++i) {
        threads.emplace_back([&, i] { seen[i] = m.get(); });
    }
    for (auto& t : threads) {
        t.join();
    }
    EXPECT_EQ(src->decodes, 1);
    for (const auto* p : seen) {
        EXPECT_EQ(p, seen[0]);
    }
}

// sanitize_material checks a released map without decoding it (an edit of a material must not
// decode its maps again): its source's decode is checked when it is read.
TEST(MapImageTest, SanitizingAReleasedMapDoesNotDecodeIt) {
    auto src = std::make_shared<CountingSource>();
    tangent::MaterialDesc m;
    m.diffuse_texture = tangent::MapImage(image(4, 2, 7), src);
    m.normal_map = tangent::MapImage::from_source(src);
    m.diffuse_texture.release();
    EXPECT_TRUE(tangent::sanitize_material(m).empty());
    EXPECT_EQ(src->decodes, 0);
    EXPECT_EQ(m.diffuse_texture.source(), src.get());
}
