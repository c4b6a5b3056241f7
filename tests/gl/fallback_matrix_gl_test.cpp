// The fallback matrix: the scene under emulated lesser drivers, through our mask and through Mesa's
// own overrides, each in a fresh process (Mesa reads its overrides once per process) running
// tangent-shots. Every row checks the tier each material gets, why, no GL errors, each tier's
// image within its budget, and that features the row removes are never called.
#include "budgets.hpp"
#include "subprocess.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace {

const std::string& kClean = testutil::kCleanEnv;

struct Row {
    const char* name;
    std::string env;
    const char* auto_tier;                  // what every material gets with no cap
    const char* reason_part;                // must appear in the reasons of a fallback
    std::vector<const char*> never_called;  // features the row removes
    int units;                              // texture units the dot3 tier then has
};

const char* kAllOff =
    "GL_ARB_multitexture,GL_ARB_texture_cube_map,GL_ARB_texture_env_combine,GL_ARB_texture_env_"
    "dot3,"
    "GL_ARB_shader_objects,GL_ARB_vertex_buffer_object,GL_ARB_texture_storage,"
    "GL_ARB_texture_mirrored_repeat,GL_EXT_texture_compression_s3tc,GL_ARB_texture_compression_"
    "rgtc";
const char* kMesaAllOff =
    "'-GL_ARB_multitexture -GL_ARB_texture_cube_map -GL_ARB_texture_env_combine "
    "-GL_ARB_texture_env_dot3 -GL_ARB_shader_objects -GL_ARB_vertex_buffer_object "
    "-GL_ARB_texture_storage -GL_ARB_texture_mirrored_repeat -GL_EXT_texture_compression_s3tc "
    "-GL_ARB_texture_compression_rgtc'";

std::vector<Row> rows() {
    return {
        {"full", "", "perpixel", "best tier available", {}, 8},
        {"mask_no_glsl",
         "TANGENT_DISABLE_EXTENSIONS=GL_ARB_shader_objects",
         "dot3",
         "GL_ARB_shader_objects disabled by mask",
         {"glsl"},
         8},
        {"mask_no_glsl_no_dot3",
         "TANGENT_DISABLE_EXTENSIONS=GL_ARB_shader_objects,GL_ARB_texture_env_dot3",
         "gouraud",
         "GL_ARB_texture_env_dot3 disabled by mask",
         {"glsl", "texture_env_dot3"},
         8},
        {"mask_gl11",
         std::string("TANGENT_MAX_GL_VERSION=1.1 TANGENT_DISABLE_EXTENSIONS=") + kAllOff,
         "gouraud",
         "missing GL_ARB_multitexture (GL 1.1 < 1.3)",
         {"glsl", "multitexture", "texture_cube_map", "texture_env_combine", "texture_env_dot3",
          "vertex_buffer_object", "instancing", "texture_storage", "mirrored_repeat",
          "texture_compression_s3tc", "texture_compression_rgtc"},
         1},
        // GL 1.4 with the ARB shader objects but no vertex buffers: perpixel on client arrays.
        {"mask_no_vertex_buffers",
         "TANGENT_MAX_GL_VERSION=1.4 TANGENT_DISABLE_EXTENSIONS=GL_ARB_vertex_buffer_object",
         "perpixel",
         "best tier available",
         {"vertex_buffer_object", "instancing"},
         8},
        {"mask_2_units",
         "TANGENT_MAX_TEXTURE_UNITS=2 TANGENT_DISABLE_EXTENSIONS=GL_ARB_shader_objects",
         "dot3",
         "disabled by mask",
         {"glsl"},
         2},
        {"mask_3_units",
         "TANGENT_MAX_TEXTURE_UNITS=3 TANGENT_DISABLE_EXTENSIONS=GL_ARB_shader_objects",
         "dot3",
         "disabled by mask",
         {"glsl"},
         3},
        {"mask_2_units_glsl",
         "TANGENT_MAX_TEXTURE_UNITS=2",
         "perpixel",
         "best tier available",
         {},
         2},
        {"mesa_no_glsl",
         "MESA_GL_VERSION_OVERRIDE=1.3 MESA_EXTENSION_OVERRIDE=-GL_ARB_shader_objects",
         "dot3",
         "GL 1.3 < 2.0",
         {"glsl"},
         8},
        {"mesa_no_glsl_no_dot3",
         "MESA_GL_VERSION_OVERRIDE=1.2 MESA_EXTENSION_OVERRIDE='-GL_ARB_shader_objects "
         "-GL_ARB_texture_env_dot3'",
         "gouraud",
         "missing GL_ARB_texture_env_dot3 (GL 1.2 < 1.3)",
         {"glsl", "texture_env_dot3"},
         1},
        {"mesa_gl11",
         std::string("MESA_GL_VERSION_OVERRIDE=1.1 MESA_EXTENSION_OVERRIDE=") + kMesaAllOff,
         "gouraud",
         "(GL 1.1 < 1.3)",
         {"glsl", "multitexture", "texture_cube_map", "texture_env_combine", "texture_env_dot3",
          "vertex_buffer_object", "instancing", "texture_storage", "mirrored_repeat",
          "texture_compression_s3tc", "texture_compression_rgtc"},
         1},
        {"mesa_2_units",
         "MESA_GL_VERSION_OVERRIDE=1.3 MESA_EXTENSION_OVERRIDE=-GL_ARB_shader_objects "
         "TANGENT_MAX_TEXTURE_UNITS=2",
         "dot3",
         "GL 1.3 < 2.0",
         {"glsl"},
         2},
        {"mesa_3_units",
         "MESA_GL_VERSION_OVERRIDE=1.3 MESA_EXTENSION_OVERRIDE=-GL_ARB_shader_objects "
         "TANGENT_MAX_TEXTURE_UNITS=3",
         "dot3",
         "GL 1.3 < 2.0",
         {"glsl"},
         3},
        // A core-profile context (EGL, GL 3.3 core): perpixel on buffers, and the fixed-function
        // tiers' entry points never called.
        {"core_profile",
         "TANGENT_GL_PROFILE=core",
         "perpixel",
         "best tier available",
         {"texture_cube_map", "texture_env_combine", "texture_env_dot3", "separate_specular_color"},
         8},
    };
}

class FallbackMatrixGLTest : public ::testing::TestWithParam<Row> {};

}  // namespace

TEST_P(FallbackMatrixGLTest, TiersReasonsErrorsAndCalls) {
    const Row& row = GetParam();
    const auto dir = std::filesystem::temp_directory_path() /
                     ("tangent-matrix-" + std::string(row.name) + "-" + std::to_string(getpid()));
    const auto r = testutil::run(
        kClean + row.env, testutil::bin("tangent-shots") + " " + dir.string() + " --size 320x180",
        true);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(dir / "shots.json");
    const auto j = nlohmann::json::parse(in);
    ASSERT_FALSE(j["runs"].empty());
    const auto& first = j["runs"][0];  // no cap beyond the row's own: the automatic choice
    for (const auto& m : first["materials"]) {
        EXPECT_EQ(m["technique"], row.auto_tier) << m.dump();
        EXPECT_NE(m["reason"].get<std::string>().find(row.reason_part), std::string::npos)
            << m["reason"];
    }
    EXPECT_EQ(j["active"]["max_texture_units"].get<int>() >= row.units, true);
    for (const auto& run : j["runs"]) {
        EXPECT_TRUE(run["gl_errors"].empty()) << run["cap"] << " " << run["gl_errors"].dump();
        for (const char* feature : row.never_called) {
            EXPECT_EQ(run["feature_calls"][feature].get<std::uint64_t>(), 0u)
                << run["cap"] << " called " << feature;
        }
        for (const auto& m : run["materials"]) {
            const double budget = budgets::for_material(m["technique"], m["name"], row.units);
            EXPECT_LT(m["rmse"].get<double>(), budget) << run["cap"] << " " << m.dump();
        }
    }
    std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Rows, FallbackMatrixGLTest, ::testing::ValuesIn(rows()),
                         [](const auto& info) { return std::string(info.param.name); });
