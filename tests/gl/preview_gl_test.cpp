#include <tangent/platform.hpp>
#include <tangent/preview.hpp>

#include <gtest/gtest.h>

namespace {

struct SphereStats {
    double mean = 0;
    int max = 0;
};

// Luminance statistics inside the disc where sphere `i` (0..2) projects in the preview's camera.
SphereStats sphere_stats(const tangent::Image8& img, int i) {
    // The preview places spheres at x = -2.5, 0, 2.5 with a 35° vertical FOV from z = 9.
    const double half_h = std::tan(35.0 * 3.14159265358979 / 360.0) * 9.0;
    const double px_per_unit = img.height / (2.0 * half_h);
    const int cx = int(img.width / 2 + (i - 1) * 2.5 * px_per_unit);
    const int cy = img.height / 2;
    const int r = int(0.8 * px_per_unit);
    SphereStats s;
    int n = 0;
    for (int y = cy - r; y <= cy + r; ++y) {
        for (int x = cx - r; x <= cx + r; ++x) {
            if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r * r) {
                continue;
            }
            const std::uint8_t* p = img.at(x, y);
            const int lum = (p[0] * 2 + p[1] * 5 + p[2]) / 8;
            s.mean += lum;
            s.max = std::max(s.max, lum);
            ++n;
        }
    }
    s.mean /= std::max(n, 1);
    return s;
}

}  // namespace

TEST(PreviewGLTest, ThreeLitSpheresAndOnlyTheThirdHasAHighlight) {
    auto ctx = tangent::HeadlessContext::create({320, 180});
    ASSERT_TRUE(ctx) << ctx.error();
    tangent::enable_gl_debug_output(tangent::probe_capabilities());
    tangent::PreviewDesc d;
    d.width = 320;
    d.height = 180;
    const auto stats = tangent::draw_three_spheres_preview(d);
    EXPECT_EQ(stats.draw_calls, 3);
    const tangent::Image8 img = (*ctx)->read_pixels();
    ASSERT_EQ(img.width, 320);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    const SphereStats s0 = sphere_stats(img, 0), s1 = sphere_stats(img, 1),
                      s2 = sphere_stats(img, 2);
    const int bg = (img.at(2, 2)[0] * 2 + img.at(2, 2)[1] * 5 + img.at(2, 2)[2]) / 8;
    EXPECT_GT(s0.mean, bg + 20);
    EXPECT_GT(s1.mean, bg + 20);
    EXPECT_GT(s2.max, s1.max + 15) << "the specular sphere must show a highlight";
    EXPECT_NEAR(s0.max, s1.max, 25);  // plain and bump render alike until the bump tiers land
}

TEST(PreviewGLTest, NoSpecularMakesTheThirdSphereMatchThePlainOne) {
    auto ctx = tangent::HeadlessContext::create({320, 180});
    ASSERT_TRUE(ctx) << ctx.error();
    tangent::PreviewDesc d;
    d.width = 320;
    d.height = 180;
    d.light_position = {0.0f, 2.0f, 6.0f};  // centred: spheres 0 and 2 see it symmetrically
    d.draw_specular = false;
    tangent::draw_three_spheres_preview(d);
    const tangent::Image8 img = (*ctx)->read_pixels();
    const SphereStats s0 = sphere_stats(img, 0), s2 = sphere_stats(img, 2);
    EXPECT_NEAR(s0.mean, s2.mean, 2.0);
    EXPECT_NEAR(s0.max, s2.max, 4);
}
