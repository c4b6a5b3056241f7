#include <tangent/texture_io.hpp>
#include <tangent/texture_math.hpp>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <tuple>

using tangent::SnormCentre;

namespace {

double angle_deg(glm::dvec3 a, glm::dvec3 b) {
    return glm::degrees(
        std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)));
}

tangent::HeightField field(int w, int h, auto fn) {
    tangent::HeightField f;
    f.width = w;
    f.height = h;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            f.values.push_back(float(fn(x, y)));
        }
    }
    return f;
}

}  // namespace

TEST(TextureMathTest, Centre128EncodingDecodesFlatExactly) {
    EXPECT_EQ(tangent::encode_snorm8(0.0f, SnormCentre::Centre128), 128);
    EXPECT_EQ(tangent::encode_snorm8(1.0f, SnormCentre::Centre128), 255);
    EXPECT_EQ(tangent::encode_snorm8(-1.0f, SnormCentre::Centre128), 1);
    EXPECT_EQ(tangent::decode_snorm8(128, SnormCentre::Centre128), 0.0f);
    EXPECT_EQ(tangent::decode_snorm8(255, SnormCentre::Centre128), 1.0f);
    EXPECT_EQ(tangent::decode_snorm8(0, SnormCentre::Centre128), -1.0f);  // clamped
    for (int c = 1; c < 256; ++c) {  // every code survives a round trip
        const float v = tangent::decode_snorm8(std::uint8_t(c), SnormCentre::Centre128);
        EXPECT_EQ(tangent::encode_snorm8(v, SnormCentre::Centre128), c);
    }
    tangent::NormalField flat{4, 4, std::vector<glm::vec3>(16, glm::vec3(0, 0, 1))};
    const tangent::Image8 img = tangent::encode_normal_map(flat);
    EXPECT_EQ(img.at(2, 2)[0], 128);
    EXPECT_EQ(img.at(2, 2)[1], 128);
    EXPECT_EQ(img.at(2, 2)[2], 255);
    const tangent::NormalField back = tangent::decode_normal_map(img);
    EXPECT_EQ(back.at(1, 3), glm::vec3(0, 0, 1));
}

TEST(TextureMathTest, Centre127_5EncodingIsTheDot3HardwareDecode) {
    for (int i = 0; i <= 2000; ++i) {
        const float v = -1.0f + i * 0.001f;
        const std::uint8_t c = tangent::encode_snorm8(v, SnormCentre::Centre127_5);
        EXPECT_LE(std::abs(tangent::decode_snorm8(c, SnormCentre::Centre127_5) - v),
                  0.5f / 127.5f + 1e-6f);
        EXPECT_NEAR(tangent::decode_snorm8(c, SnormCentre::Centre127_5), 2.0 * c / 255.0 - 1.0,
                    1e-7);
    }
    // 0 is not representable: the nearest codes read as +-0.0039.
    EXPECT_NEAR(
        std::abs(tangent::decode_snorm8(tangent::encode_snorm8(0.0f, SnormCentre::Centre127_5),
                                        SnormCentre::Centre127_5)),
        0.5f / 127.5f, 1e-6f);
}

TEST(TextureMathTest, FlatHeightGivesExactlyFlatNormals) {
    for (auto kernel : {tangent::HeightKernel::Central, tangent::HeightKernel::Sobel}) {
        for (auto edge : {tangent::EdgeMode::Wrap, tangent::EdgeMode::Clamp}) {
            const auto n = tangent::height_to_normals(field(7, 5, [](int, int) { return 0.37; }),
                                                      {3.0f, edge, kernel, tangent::GreenAxis::Up});
            for (const glm::vec3& v : n.normals) {
                EXPECT_EQ(v, glm::vec3(0, 0, 1));
            }
        }
    }
}

TEST(TextureMathTest, RampSlopesFollowTheConventions) {
    // Height rises to the right by 0.1 per texel and towards the image top by 0.05 per row.
    const auto h = field(16, 16, [](int x, int y) { return 0.1 * x - 0.05 * y; });
    for (auto kernel : {tangent::HeightKernel::Central, tangent::HeightKernel::Sobel}) {
        const auto up = tangent::height_to_normals(
            h, {2.0f, tangent::EdgeMode::Clamp, kernel, tangent::GreenAxis::Up});
        const glm::vec3 want = glm::normalize(glm::vec3(-0.2f, -0.1f, 1.0f));
        EXPECT_NEAR(glm::distance(up.at(8, 8), want), 0.0f, 1e-6f);  // faces left and down
        const auto down = tangent::height_to_normals(
            h, {2.0f, tangent::EdgeMode::Clamp, kernel, tangent::GreenAxis::Down});
        EXPECT_NEAR(down.at(8, 8).y, -up.at(8, 8).y, 1e-7f);
        EXPECT_EQ(down.at(8, 8).x, up.at(8, 8).x);
        // Clamped edges use one-sided halves: the slope halves at the border, never flips.
        EXPECT_LT(up.at(0, 8).x, 0.0f);
        EXPECT_GT(up.at(0, 8).x, up.at(8, 8).x);
    }
}

TEST(TextureMathTest, WrapEdgesTileSeamlessly) {
    auto tileable = [](int x, int y) {
        return 0.5 + 0.3 * std::sin(2 * 3.14159265358979 * x / 16.0) *
                         std::cos(2 * 3.14159265358979 * y / 8.0);
    };
    const auto single = tangent::height_to_normals(field(16, 8, tileable), {});
    const auto tiled = tangent::height_to_normals(field(32, 16, tileable), {});
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 32; ++x) {
            EXPECT_NEAR(glm::distance(tiled.at(x, y), single.at(x % 16, y % 8)), 0.0f, 1e-6f);
        }
    }
    const auto clamped =
        tangent::height_to_normals(field(16, 8, tileable), {1.0f, tangent::EdgeMode::Clamp});
    EXPECT_GT(glm::distance(clamped.at(0, 3), single.at(0, 3)), 1e-3f);
}

TEST(TextureMathTest, SixteenBitHeightKeepsItsPrecision) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("tangent-h16-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    const int w = 64, h = 4;
    std::vector<std::uint16_t> px(w * h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            px[y * w + x] = std::uint16_t(30000 + 3 * x);  // far below one 8-bit step per texel
        }
    }
    auto write = [&](const std::string& path, OIIO::TypeDesc type) {
        auto out = OIIO::ImageOutput::create(path);
        ASSERT_TRUE(out);
        OIIO::ImageSpec spec(w, h, 1, type);
        ASSERT_TRUE(out->open(path, spec));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT16, px.data()));
        out->close();
    };
    write((dir / "h16.png").string(), OIIO::TypeDesc::UINT16);
    write((dir / "h8.png").string(), OIIO::TypeDesc::UINT8);
    auto h16 = tangent::load_height_map((dir / "h16.png").string());
    auto h8 = tangent::load_height_map((dir / "h8.png").string());
    ASSERT_TRUE(h16) << h16.error();
    ASSERT_TRUE(h8) << h8.error();
    const tangent::NormalMapDesc d{1000.0f, tangent::EdgeMode::Clamp,
                                   tangent::HeightKernel::Central};
    const auto n16 = tangent::height_to_normals(*h16, d);
    const auto n8 = tangent::height_to_normals(*h8, d);
    const float want = -1000.0f * 3.0f / 65535.0f;
    int flat8 = 0;
    for (int x = 1; x < w - 1; ++x) {
        const glm::vec3 n = n16.at(x, 2);
        EXPECT_NEAR(n.x / n.z, want, 1e-4f) << x;  // every texel sees the same slope
        flat8 += n8.at(x, 2).x == 0.0f ? 1 : 0;
    }
    EXPECT_GT(flat8, w / 2) << "8 bits would lose the slope at most texels";
    std::filesystem::remove_all(dir);
}

TEST(TextureMathTest, NormalTextureScaleZeroAndHuge) {
    tangent::NormalField f{
        2, 1, {glm::normalize(glm::vec3(0.5f, -0.3f, 0.8f)), glm::vec3(0, 0, 1)}};
    const tangent::Image8 img = tangent::encode_normal_map(f);
    const auto zero = tangent::decode_normal_map(img, 0.0f);
    EXPECT_EQ(zero.at(0, 0), glm::vec3(0, 0, 1));
    const auto huge = tangent::decode_normal_map(img, 1e6f);
    EXPECT_NEAR(glm::length(huge.at(0, 0)), 1.0f, 1e-6f);
    EXPECT_NEAR(huge.at(0, 0).z, 0.0f, 1e-5f);     // tilted all the way into the plane
    EXPECT_EQ(huge.at(1, 0), glm::vec3(0, 0, 1));  // flat stays flat at any scale
    tangent::Image8 bad = img;
    bad.at(0, 0)[0] = bad.at(0, 0)[1] = bad.at(0, 0)[2] = 128;  // decodes to zero length
    EXPECT_EQ(tangent::decode_normal_map(bad).at(0, 0), glm::vec3(0, 0, 1));
}

TEST(TextureMathTest, MipChainRenormalizesAndFallsBackToFlat) {
    tangent::NormalField f;
    f.width = 4;
    f.height = 2;
    const glm::vec3 a = glm::normalize(glm::vec3(1, 0, 1)), b = glm::normalize(glm::vec3(-1, 0, 1));
    f.normals = {a, b, a, glm::vec3(1, 0, 0), a, b, a, glm::vec3(-1, 0, 0)};
    const auto chain = tangent::normal_mip_chain(f);
    ASSERT_EQ(chain.size(), 3u);  // 4x2, 2x1, 1x1
    EXPECT_EQ(chain[1].width, 2);
    EXPECT_EQ(chain[1].height, 1);
    EXPECT_EQ(chain[2].width, 1);
    EXPECT_NEAR(glm::distance(chain[1].at(0, 0), glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
    for (const auto& level : chain) {
        for (const glm::vec3& n : level.normals) {
            EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
        }
    }
    // Opposite normals cancel: flat, not NaN.
    tangent::NormalField opp{2, 1, {glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0)}};
    EXPECT_EQ(tangent::normal_mip_chain(opp)[1].at(0, 0), glm::vec3(0, 0, 1));
    const auto kept = tangent::normal_mip_chain(f, true);
    EXPECT_NEAR(glm::length(kept[1].at(0, 0)), std::sqrt(0.5f), 1e-6f);
}

TEST(TextureMathTest, CubeCoordsInvertTexelDirections) {
    const int n = 16;
    for (int f = 0; f < 6; ++f) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const auto c = tangent::cube_coord(tangent::cube_texel_direction(f, i, j, n));
                EXPECT_EQ(c.face, f);
                EXPECT_EQ(int(c.s * n), i);
                EXPECT_EQ(int(c.t * n), j);
            }
        }
    }
}

TEST(TextureMathTest, NormalizationCubeMapEdgesAndCornersAreUnitAndAccurate) {
    const auto cube = tangent::make_normalization_cubemap(128);
    std::vector<glm::dvec3> dirs = {{1, 1, 0}, {-1, 1, 0}, {0, -1, 1}, {1, 0, -1}};
    for (int sx : {-1, 1}) {
        for (int sy : {-1, 1}) {
            for (int sz : {-1, 1}) {
                dirs.emplace_back(sx, sy, sz);
            }
        }
    }
    std::mt19937 rng(11);
    std::normal_distribution<double> g;
    for (int k = 0; k < 2000; ++k) {
        dirs.emplace_back(g(rng), g(rng), g(rng));
    }
    for (const glm::dvec3& d : dirs) {
        const glm::vec3 s = tangent::sample_cubemap_nearest(cube, d);
        EXPECT_NEAR(glm::length(s), 1.0f, 0.01f) << d.x << "," << d.y << "," << d.z;
        EXPECT_LT(angle_deg(glm::dvec3(s), d), 1.0);
        for (double k : {1e-3, 7.0, 1e6}) {
            EXPECT_EQ(tangent::sample_cubemap_nearest(cube, d * k), s);
        }
    }
    // Accuracy grows with the face size.
    const auto small = tangent::make_normalization_cubemap(8);
    double err_small = 0, err_big = 0;
    for (const glm::dvec3& d : dirs) {
        err_small += angle_deg(glm::dvec3(tangent::sample_cubemap_nearest(small, d)), d);
        err_big += angle_deg(glm::dvec3(tangent::sample_cubemap_nearest(cube, d)), d);
    }
    EXPECT_LT(err_big, err_small / 4);
}

TEST(TextureMathTest, Dot3OfOppositeVectorsIsExactlyZero) {
    std::mt19937 rng(5);
    std::normal_distribution<float> g;
    for (int k = 0; k < 10000; ++k) {
        const glm::vec3 v = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
        std::uint8_t a[3], b[3];
        for (int c = 0; c < 3; ++c) {
            a[c] = tangent::encode_snorm8(v[c], SnormCentre::Centre127_5);
            b[c] = tangent::encode_snorm8(-v[c], SnormCentre::Centre127_5);
        }
        EXPECT_EQ(tangent::dot3_combine(a, b), 0.0f);
        EXPECT_NEAR(tangent::dot3_combine(a, a), 1.0f, 0.02f);
    }
}

TEST(TextureMathTest, BadHeightFilesAreErrorsNamingThePath) {
    auto r = tangent::load_height_map("/nonexistent/height.png");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("/nonexistent/height.png"), std::string::npos);
}

// The core's colour mip chain (the renderer's, which must not link an image library) against
// OpenImageIO's box-filtered resize, the oracle: equal within one code on power-of-two sizes, and
// every level of an odd-sized image averages all of its texels (the mean colour is kept).
TEST(ColorMipChainTest, MatchesOpenImageIOBoxResizeAndKeepsTheMean) {
    std::mt19937 rng(7);
    tangent::Image8 img;
    img.width = 32;
    img.height = 16;
    img.channels = 3;
    img.pixels.resize(std::size_t(img.width) * img.height * 3);
    for (std::uint8_t& p : img.pixels) {
        p = std::uint8_t(rng() & 255);
    }
    const std::vector<tangent::Image8> chain = tangent::color_mip_chain(img);
    ASSERT_EQ(chain.size(), 6u);  // 32x16 ... 1x1
    EXPECT_EQ(chain.back().width, 1);
    EXPECT_EQ(chain.back().height, 1);
    for (std::size_t i = 1; i < chain.size(); ++i) {
        const tangent::Image8& prev = chain[i - 1];
        const int w = chain[i].width, h = chain[i].height;
        OIIO::ImageBuf in(OIIO::ImageSpec(prev.width, prev.height, 3, OIIO::TypeDesc::UINT8));
        in.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, prev.pixels.data());
        const OIIO::ImageBuf out =
            OIIO::ImageBufAlgo::resize(in, "box", 0.0f, OIIO::ROI(0, w, 0, h, 0, 1, 0, 3));
        std::vector<std::uint8_t> expect(std::size_t(w) * h * 3);
        out.get_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, 3), OIIO::TypeDesc::UINT8, expect.data());
        for (std::size_t k = 0; k < expect.size(); ++k) {
            ASSERT_LE(std::abs(int(expect[k]) - int(chain[i].pixels[k])), 1) << "level " << i;
        }
    }
    tangent::Image8 odd;
    odd.width = 5;
    odd.height = 3;
    odd.channels = 1;
    odd.pixels = {0, 0, 0, 0, 250, 0, 0, 0, 0, 250, 0, 0, 0, 0, 250};
    const std::vector<tangent::Image8> oc = tangent::color_mip_chain(odd);
    ASSERT_EQ(oc.size(), 3u);                 // 5x3, 2x1, 1x1
    EXPECT_EQ(oc[1].pixels[1], 250 * 3 / 9);  // the last texel covers 3x3 texels, none dropped
    EXPECT_EQ(oc[2].pixels[0], (oc[1].pixels[0] + oc[1].pixels[1] + 1) / 2);
}

// Each texel of the next level is the rounded mean ((sum + n/2) / n) of the texels it covers: 2x2,
// and on an odd side the last one takes three. Even sides take a faster loop; both are this.
TEST(ColorMipChainTest, EachTexelIsTheRoundedMeanOfTheTexelsItCovers) {
    std::mt19937 rng(11);
    for (const auto& [w, h] : {std::pair{8, 6}, std::pair{7, 6}, std::pair{8, 5}, std::pair{5, 3},
                               std::pair{2, 2}, std::pair{1, 4}, std::pair{6, 1}}) {
        for (int channels = 1; channels <= 4; ++channels) {
            tangent::Image8 img;
            img.width = w, img.height = h, img.channels = channels;
            img.pixels.resize(std::size_t(w) * std::size_t(h) * std::size_t(channels));
            for (std::uint8_t& p : img.pixels) {
                p = std::uint8_t(rng() & 255);
            }
            const tangent::Image8 next = tangent::color_mip_next(img);
            const int ow = std::max(1, w / 2), oh = std::max(1, h / 2);
            ASSERT_EQ(next.width, ow);
            ASSERT_EQ(next.height, oh);
            const auto cover = [](int o, int out, int in) {  // [first, end) of the source
                const int first = std::min(2 * o, in - 1);
                return std::pair{first, o == out - 1 ? in : std::min(2 * o + 2, in)};
            };
            for (int y = 0; y < oh; ++y) {
                for (int x = 0; x < ow; ++x) {
                    const auto [x0, x1] = cover(x, ow, w);
                    const auto [y0, y1] = cover(y, oh, h);
                    const int n = (x1 - x0) * (y1 - y0);
                    for (int c = 0; c < channels; ++c) {
                        int sum = 0;
                        for (int sy = y0; sy < y1; ++sy) {
                            for (int sx = x0; sx < x1; ++sx) {
                                sum += img.at(sx, sy)[c];
                            }
                        }
                        ASSERT_EQ(next.at(x, y)[c], (sum + n / 2) / n)
                            << w << "x" << h << " channels " << channels << " at " << x << "," << y;
                    }
                }
            }
        }
    }
}

// upload_normal_map hands the driver its chain in bands (stream_normal_mip_chain): put back
// together, the bands are the whole chain's encoded levels byte for byte, each level's bands in
// order, full but for its last, on odd sizes, a row or a column of 1, and bands of 1, 4 and 64
// rows.
TEST(TextureMathTest, StreamedNormalBandsAreTheWholeChainsLevels) {
    std::mt19937 rng(5);
    for (const auto& [w, h, ch] : {std::tuple{33, 17, 3}, std::tuple{8, 8, 4}, std::tuple{1, 5, 3},
                                   std::tuple{70, 1, 3}, std::tuple{130, 66, 3}}) {
        tangent::Image8 img;
        img.width = w, img.height = h, img.channels = ch;
        img.pixels.resize(std::size_t(w) * h * std::size_t(ch));
        for (std::uint8_t& p : img.pixels) {
            p = std::uint8_t(rng() & 255);
        }
        std::vector<std::vector<std::uint8_t>> want{tangent::renormalize_normal_map(img).pixels};
        const std::vector<tangent::NormalField> chain =
            tangent::normal_mip_chain(tangent::decode_normal_map(img));
        for (std::size_t i = 1; i < chain.size(); ++i) {
            want.push_back(tangent::encode_normal_map(chain[i]).pixels);
        }
        for (const int band_rows : {1, 4, 64}) {
            std::vector<std::vector<std::uint8_t>> got(chain.size());
            std::vector<int> next_row(chain.size(), 0);
            tangent::stream_normal_mip_chain(img, band_rows, [&](const tangent::NormalBand& b) {
                ASSERT_LT(std::size_t(b.level), chain.size());
                ASSERT_EQ(b.width, chain[std::size_t(b.level)].width);
                ASSERT_EQ(b.height, chain[std::size_t(b.level)].height);
                ASSERT_EQ(b.y, next_row[std::size_t(b.level)]) << "bands out of order";
                ASSERT_TRUE(b.rows == band_rows || b.y + b.rows == b.height) << "a short band";
                next_row[std::size_t(b.level)] += b.rows;
                got[std::size_t(b.level)].insert(got[std::size_t(b.level)].end(), b.rgb,
                                                 b.rgb + std::size_t(b.rows) * b.width * 3);
            });
            for (std::size_t i = 0; i < chain.size(); ++i) {
                EXPECT_EQ(got[i], want[i])
                    << w << "x" << h << " level " << i << ", bands of " << band_rows;
            }
        }
    }
    tangent::Image8 grey;
    grey.width = grey.height = 4, grey.channels = 1;
    grey.pixels.assign(16, 128);
    int bands = 0;
    tangent::stream_normal_mip_chain(grey, 4, [&](const tangent::NormalBand&) { ++bands; });
    EXPECT_EQ(bands, 0) << "a one-channel image is no normal map";
}

// The uploader streams its mip chains a level at a time (engine/src/gl/tier_context.cpp); each
// streamed piece must equal what the whole-chain functions give, texel for texel, on odd sizes and
// on an RGBA normal map (alpha ignored) too.
TEST(TextureMathTest, StreamedMipLevelsEqualTheWholeChain) {
    std::mt19937 rng(11);
    for (const auto& [w, h, ch] :
         {std::tuple{33, 17, 3}, std::tuple{8, 8, 4}, std::tuple{1, 5, 3}}) {
        tangent::Image8 img;
        img.width = w;
        img.height = h;
        img.channels = ch;
        img.pixels.resize(std::size_t(w) * h * std::size_t(ch));
        for (std::uint8_t& p : img.pixels) {
            p = std::uint8_t(rng() & 255);
        }
        const std::vector<tangent::Image8> colour = tangent::color_mip_chain(img);
        tangent::Image8 level = img;
        for (std::size_t i = 1; i < colour.size(); ++i) {
            level = tangent::color_mip_next(level);
            ASSERT_EQ(level.pixels, colour[i].pixels) << w << "x" << h << " level " << i;
        }
        const tangent::NormalField f = tangent::decode_normal_map(img);
        EXPECT_EQ(tangent::renormalize_normal_map(img).pixels,
                  tangent::encode_normal_map(f).pixels);
        const std::vector<tangent::NormalField> chain = tangent::normal_mip_chain(f);
        ASSERT_GT(chain.size(), 1u);
        tangent::NormalField n = tangent::normal_mip_next(img);
        for (std::size_t i = 1; i < chain.size(); ++i) {
            ASSERT_EQ(n.width, chain[i].width);
            ASSERT_EQ(n.normals, chain[i].normals) << w << "x" << h << " level " << i;
            n = tangent::normal_mip_next(n);
        }
    }
}
