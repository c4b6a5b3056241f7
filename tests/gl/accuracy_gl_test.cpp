// Smoke test of tangent-accuracy --quick: the CSV's shape and the orderings the sweep must show.
#include "../unit/gltf_fixture.hpp"
#include "subprocess.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace {

struct Row {
    std::string technique, variant;
    double rmse = 0, psnr = 0, max = 0, ms = 0, cpu = 0;
};

}  // namespace

TEST(AccuracyGLTest, QuickSweepHasTheContractColumnsAndTheExpectedOrderings) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("tangent-accuracy-" + std::to_string(getpid()));
    const auto gltf = gltf_fixture::write(gltf_fixture::dir("accuracy"), "quad");
    const auto r = testutil::run(testutil::kCleanEnv,
                                 testutil::bin("tangent-accuracy") + " --out " + dir.string() +
                                     " --quick --scene " + gltf.string(),
                                 true);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* f : {"results.csv", "details.csv", "report.md", "accuracy_vs_time.png",
                          "heat_perpixel.png", "heat_dot3.png", "heat_gouraud.png"}) {
        EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    }
    std::ifstream in(dir / "results.csv");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line,
              "scene,technique,variant,rmse,psnr_db,max_abs_err,frame_ms_median,cpu_update_ms");
    std::map<std::string, Row> rows;  // by "technique variant"
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::vector<std::string> cells;
        for (std::string c; std::getline(ss, c, ',');) {
            cells.push_back(c);
        }
        ASSERT_EQ(cells.size(), 8u) << line;
        EXPECT_TRUE(cells[0] == "three_spheres" || cells[0] == "quad") << cells[0];
        Row row{cells[1],
                cells[2],
                std::stod(cells[3]),
                std::stod(cells[4]),
                std::stod(cells[5]),
                std::stod(cells[6]),
                std::stod(cells[7])};
        EXPECT_GE(row.rmse, 0.0);
        EXPECT_GT(row.ms, 0.0);
        rows[(cells[0] == "three_spheres" ? "" : cells[0] + " ") + row.technique + " " +
             row.variant] = row;
    }
    ASSERT_GE(rows.size(), 30u);
    // Finer tessellation lowers gouraud error.
    EXPECT_LT(rows.at("gouraud tessellation:segments=128").rmse,
              rows.at("gouraud tessellation:segments=8").rmse);
    // A bigger cube map does not raise dot3 error.
    EXPECT_LE(rows.at("dot3 cube_map:cube=128").rmse, rows.at("dot3 cube_map:cube=32").rmse + 1e-4);
    EXPECT_LE(rows.at("dot3 cube_map:cube=32").rmse, rows.at("dot3 cube_map:cube=8").rmse + 1e-4);
    // Perpixel has the lowest error of the three tiers.
    EXPECT_LT(rows.at("perpixel baseline:default").rmse, rows.at("dot3 baseline:default").rmse);
    EXPECT_LT(rows.at("perpixel baseline:default").rmse, rows.at("gouraud baseline:default").rmse);
    // More spare units or passes approximate the exponent better.
    EXPECT_LT(rows.at("dot3 specular_passes:units=2+passes=8").rmse,
              rows.at("dot3 specular_passes:units=2+passes=1").rmse);
    // The specular in one pass is no further from eq. 3 than through destination alpha.
    EXPECT_LE(rows.at("dot3 specular_pass:one-pass").rmse,
              rows.at("dot3 specular_pass:alpha-then-colour").rmse + 1e-4);
    // S3TC colour maps are lossy: the bumped tiers draw further from the reference with them.
    for (const std::string t : {"perpixel", "dot3"}) {
        EXPECT_GT(rows.at(t + " texture_compression:s3tc").rmse,
                  rows.at(t + " texture_compression:off").rmse)
            << t;
    }
    // The glTF scene against its per-pixel CPU evaluation: every tier measured, perpixel closest.
    for (const char* t : {"perpixel", "dot3", "gouraud"}) {
        EXPECT_TRUE(rows.count(std::string("quad ") + t + " baseline:default")) << t;
    }
    EXPECT_LT(rows.at("quad perpixel baseline:default").rmse, 0.01);
    EXPECT_LE(rows.at("quad perpixel baseline:default").rmse,
              rows.at("quad dot3 baseline:default").rmse);
    EXPECT_TRUE(std::filesystem::exists(dir / "quad_reference.png"));
    std::filesystem::remove_all(dir);
    std::filesystem::remove_all(gltf.parent_path());
}
