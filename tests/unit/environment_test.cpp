// Environment lighting's CPU half (tangent/environment.hpp): the cube map's geometry, the studio's
// level rule, SH irradiance against the integral it stands for, the prefiltered chain against the
// lobe integrals, and the sources' bad input.
#include <tangent/environment.hpp>
#include <tangent/texture_io.hpp>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

namespace {

using tangent::EnvironmentCube;

EnvironmentCube constant_cube(int size, glm::vec3 c) {
    EnvironmentCube cube;
    cube.size = size;
    for (auto& f : cube.faces) {
        f.assign(std::size_t(size * size), c);
    }
    return cube;
}

// n directions spread evenly over the sphere (a Fibonacci lattice).
std::vector<glm::vec3> sphere_points(int n) {
    std::vector<glm::vec3> out;
    for (int i = 0; i < n; ++i) {
        const float y = 1.0f - 2.0f * (float(i) + 0.5f) / float(n);
        const float r = std::sqrt(1.0f - y * y), phi = 2.39996323f * float(i);
        out.emplace_back(r * std::cos(phi), y, r * std::sin(phi));
    }
    return out;
}

float luminance(glm::vec3 c) {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

}  // namespace

TEST(EnvironmentTest, EachTexelsDirectionLooksUpThatTexel) {
    EnvironmentCube cube = constant_cube(5, glm::vec3(0));
    for (int f = 0; f < 6; ++f) {
        for (int y = 0; y < 5; ++y) {
            for (int x = 0; x < 5; ++x) {
                cube.at(f, x, y) = glm::vec3(float(f), float(x), float(y));
            }
        }
    }
    for (int f = 0; f < 6; ++f) {
        for (int y = 0; y < 5; ++y) {
            for (int x = 0; x < 5; ++x) {
                const glm::vec3 d =
                    tangent::cube_direction(f, (x + 0.5f) / 2.5f - 1.0f, (y + 0.5f) / 2.5f - 1.0f);
                const glm::vec3 got = tangent::sample_cube(cube, d);
                EXPECT_NEAR(got.x, float(f), 1e-4f);
                EXPECT_NEAR(got.y, float(x), 1e-4f);
                EXPECT_NEAR(got.z, float(y), 1e-4f);
            }
        }
    }
}

TEST(EnvironmentTest, TexelSolidAnglesSumToTheSphere) {
    for (int size : {1, 7, 64}) {
        double sum = 0.0;
        for (int y = 0; y < size; ++y) {
            for (int x = 0; x < size; ++x) {
                sum += 6.0 * tangent::cube_texel_solid_angle(size, x, y);
            }
        }
        EXPECT_NEAR(sum, 4.0 * M_PI, 1e-4) << size;
    }
}

TEST(EnvironmentTest, TheStudiosLevelFollowsItsRuleAndIsDeterministic) {
    const EnvironmentCube a = tangent::studio_environment(32), b = tangent::studio_environment(32);
    double mean = 0.0;
    for (int f = 0; f < 6; ++f) {
        EXPECT_EQ(a.faces[std::size_t(f)], b.faces[std::size_t(f)]);
        for (int y = 0; y < 32; ++y) {
            for (int x = 0; x < 32; ++x) {
                mean += luminance(a.at(f, x, y)) * tangent::cube_texel_solid_angle(32, x, y);
            }
        }
    }
    EXPECT_NEAR(mean / (4.0 * M_PI), tangent::kStudioMeanRadiance, 1e-4);
    // A white Lambertian surface averaged over every facing reflects the mean radiance.
    const tangent::ShIrradiance sh = tangent::project_irradiance(a);
    double reflected = 0.0;
    const auto normals = sphere_points(2000);
    for (glm::vec3 n : normals) {
        reflected += luminance(sh.at(n));
    }
    EXPECT_NEAR(reflected / double(normals.size()), tangent::kStudioMeanRadiance, 0.01);
}

TEST(EnvironmentTest, ShIrradianceOfAConstantEnvironmentIsExact) {
    const tangent::ShIrradiance sh =
        tangent::project_irradiance(constant_cube(16, {0.2f, 0.5f, 1.0f}));
    for (glm::vec3 n : sphere_points(50)) {
        const glm::vec3 e = sh.at(n);
        EXPECT_NEAR(e.r, 0.2f, 1e-4f);
        EXPECT_NEAR(e.g, 0.5f, 1e-4f);
        EXPECT_NEAR(e.b, 1.0f, 1e-4f);
    }
}

// The SH's own error, measured against summing every texel: what the 9 coefficients lose.
TEST(EnvironmentTest, ShIrradianceOfTheStudioIsCloseToTheIntegral) {
    const EnvironmentCube studio = tangent::studio_environment(32);
    const tangent::ShIrradiance sh = tangent::project_irradiance(studio);
    double worst = 0.0, sum = 0.0;
    const auto normals = sphere_points(200);
    for (glm::vec3 n : normals) {
        const float exact = luminance(tangent::integrate_irradiance(studio, n));
        const double rel = std::abs(luminance(sh.at(n)) - exact) / exact;
        worst = std::max(worst, rel);
        sum += rel;
    }
    std::printf("SH irradiance of the studio: mean relative error %.4f, worst %.4f\n",
                sum / double(normals.size()), worst);
    EXPECT_LT(sum / double(normals.size()), 0.05);
    EXPECT_LT(worst, 0.2);
}

TEST(EnvironmentTest, PrefilteringAConstantKeepsItAtEveryLevel) {
    const auto pre = tangent::prefilter_environment(constant_cube(32, glm::vec3(0.7f)), 6, 4);
    ASSERT_EQ(pre.levels.size(), 6u);
    for (std::size_t k = 0; k < pre.levels.size(); ++k) {
        EXPECT_EQ(pre.levels[k].size, std::max(32 >> k, tangent::kMinLevelSize));
        for (const auto& face : pre.levels[k].faces) {
            for (glm::vec3 c : face) {
                ASSERT_NEAR(c.g, 0.7f, 1e-5f) << "level " << k;
            }
        }
    }
}

// Each level against the lobe integral over every texel of the source, at directions spread over
// the sphere: the filtered importance sampling's error.
TEST(EnvironmentTest, EachPrefilteredLevelIsCloseToItsLobeIntegral) {
    const EnvironmentCube studio = tangent::studio_environment(64);
    const auto pre = tangent::prefilter_environment(studio, 6);
    const auto dirs = sphere_points(40);
    for (int k = 1; k < 6; ++k) {
        const float m = tangent::PrefilteredEnvironment::exponent(k);
        EXPECT_FLOAT_EQ(pre.level_for(m), float(k));
        double sum = 0.0;
        for (glm::vec3 d : dirs) {
            const float exact = luminance(tangent::integrate_phong_lobe(studio, d, m / 4.0f));
            sum += std::abs(luminance(pre.sample(d, m)) - exact) / exact;
        }
        std::printf("prefiltered level %d (m %.0f): mean relative error %.4f\n", k, m,
                    sum / double(dirs.size()));
        EXPECT_LT(sum / double(dirs.size()), 0.03) << "level " << k;
    }
}

TEST(EnvironmentTest, AnEquirectangularImageMapsToTheDirectionsItShows) {
    tangent::ImageRgbF img;
    img.width = 256;
    img.height = 128;
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            const float theta = (float(y) + 0.5f) / float(img.height) * float(M_PI);
            img.texels.emplace_back(std::cos(theta) + 1.0f, 0.5f, 0.5f);  // 1 + d.y
        }
    }
    auto cube = tangent::cube_from_equirect(img, 16, "sky.hdr");
    ASSERT_TRUE(cube) << cube.error();
    for (glm::vec3 d : sphere_points(100)) {
        EXPECT_NEAR(tangent::sample_cube(*cube, d).r, 1.0f + d.y, 0.03f);
    }
}

TEST(EnvironmentTest, BadSourcesAreRefusedNamingWhatIsWrong) {
    tangent::ImageRgbF empty;
    auto e = tangent::cube_from_equirect(empty, 16, "sky.hdr");
    ASSERT_FALSE(e);
    EXPECT_EQ(e.error(), "sky.hdr: the environment image is empty (0x0)");
    tangent::ImageRgbF bad{2, 1, {{0.5f, 0.5f, 0.5f}, {0.5f, NAN, 0.5f}}};
    auto n = tangent::cube_from_equirect(bad, 16, "sky.hdr");
    ASSERT_FALSE(n);
    EXPECT_NE(n.error().find("sky.hdr: texel (1, 0) is NaN or infinite"), std::string::npos);
    bad.texels[1] = {0.5f, -0.1f, 0.5f};
    auto neg = tangent::cube_from_equirect(bad, 16, "sky.hdr");
    ASSERT_FALSE(neg);
    EXPECT_NE(neg.error().find("sky.hdr: texel (1, 0) is negative"), std::string::npos);
    std::array<tangent::ImageRgbF, 6> faces;
    for (auto& f : faces) {
        f = {4, 4, std::vector<glm::vec3>(16, glm::vec3(1))};
    }
    faces[3] = {4, 2, std::vector<glm::vec3>(8, glm::vec3(1))};
    auto f = tangent::cube_from_faces(faces, "room");
    ASSERT_FALSE(f);
    EXPECT_NE(f.error().find("room: face 3 is 4x2; every face must be the same square (4x4)"),
              std::string::npos);
}

// The cost the goal names (a 1024x512 equirectangular image, 128^2 faces, 6 levels, the
// SH): printed, not asserted (tangent-bench's environment benchmark is the measure).
TEST(EnvironmentTest, PreparingAnEnvironmentFromAnImage) {
    tangent::ImageRgbF img{1024, 512, {}};
    img.texels.resize(1024 * 512);
    for (std::size_t i = 0; i < img.texels.size(); ++i) {
        img.texels[i] = glm::vec3(float(i % 1024) / 1024.0f, float(i / 1024) / 512.0f, 0.5f);
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto cube = tangent::cube_from_equirect(img, 128, "sky");
    ASSERT_TRUE(cube);
    const auto sh = tangent::project_irradiance(*cube);
    const auto pre = tangent::prefilter_environment(*cube, 6);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "environment from a 1024x512 image: cube 128^2, SH, 6 prefiltered levels: %.0f ms\n", ms);
    EXPECT_EQ(pre.levels.back().size, tangent::kMinLevelSize);
    EXPECT_GT(sh.coefficients[0].r, 0.0f);
}

namespace {

// Writes a w x h float RGB image (any format OpenImageIO writes from the extension).
void write_float_image(const std::string& path, int w, int h,
                       const std::function<glm::vec3(int, int)>& texel) {
    std::vector<float> px;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const glm::vec3 c = texel(x, y);
            px.insert(px.end(), {c.r, c.g, c.b});
        }
    }
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(path, OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    out->close();
}

}  // namespace

// A Radiance .hdr sky written by OpenImageIO, read back as linear radiance; then each bad file.
TEST(EnvironmentFileTest, AnHdrSkyLoadsAndBadFilesSayWhatIsWrong) {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() / ("tangent-env-" + std::to_string(getpid()));
    fs::create_directories(d);
    const std::string sky = (d / "sky.hdr").string();
    write_float_image(sky, 64, 32, [](int, int y) {
        return glm::vec3(y < 16 ? 3.0f : 0.25f);  // a bright upper half over a dark lower one
    });
    auto cube = tangent::load_environment(sky, 16);
    ASSERT_TRUE(cube) << cube.error();
    EXPECT_NEAR(tangent::sample_cube(*cube, {0, 1, 0}).r, 3.0f, 0.05f);
    EXPECT_NEAR(tangent::sample_cube(*cube, {0, -1, 0}).r, 0.25f, 0.01f);

    const std::string nan = (d / "nan.exr").string();
    write_float_image(nan, 8, 4, [](int x, int) { return glm::vec3(x == 3 ? NAN : 1.0f); });
    const std::string negative = (d / "negative.exr").string();
    write_float_image(negative, 8, 4, [](int x, int) { return glm::vec3(x == 2 ? -1.0f : 1.0f); });
    const std::string square = (d / "square.hdr").string();
    write_float_image(square, 8, 8, [](int, int) { return glm::vec3(1.0f); });
    const std::string text = (d / "notes.hdr").string();
    std::ofstream(text) << "not an image\n";
    const std::pair<std::string, std::string> bad[] = {
        {(d / "missing.hdr").string(), "cannot read the environment image"},
        {text, "cannot read the environment image"},
        {square, "is 8x8; an equirectangular one is twice as wide as tall"},
        {nan, "texel (3, 0) is NaN or infinite"},
        {negative, "texel (2, 0) is negative"},
    };
    for (const auto& [path, says] : bad) {
        auto r = tangent::load_environment(path, 8);
        ASSERT_FALSE(r) << path;
        EXPECT_EQ(r.error().rfind(path + ": ", 0), 0u) << r.error();
        EXPECT_NE(r.error().find(says), std::string::npos) << r.error();
    }
    fs::remove_all(d);
}
