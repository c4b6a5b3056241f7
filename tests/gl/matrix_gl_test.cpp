// tangent-matrix, the fallback matrix for a game's CI: rows in fresh processes, matrix.json and
// the contact sheet, a baseline that passes unchanged and fails (naming the rows) once a material
// changes, and bad rows or scenes as one clear error with nothing half-written.
#include "subprocess.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {

struct Dirs {
    fs::path root = fs::temp_directory_path() / ("tangent-matrix-" + std::to_string(getpid()));
    Dirs() {
        fs::remove_all(root);
        fs::create_directories(root);
    }
    ~Dirs() { fs::remove_all(root); }
    std::string write(const std::string& name, const std::string& text) const {
        fs::create_directories((root / name).parent_path());
        std::ofstream(root / name) << text;
        return (root / name).string();
    }
};

testutil::RunResult matrix(const std::string& args) {
    return testutil::run(testutil::kCleanEnv,
                         testutil::bin("tangent-matrix") + " --size 160x90 --frames 2 " + args,
                         true);
}

const char* kRows = R"([
  {"name": "full"},
  {"name": "dot3_2_units", "disable_extensions": ["GL_ARB_shader_objects"],
   "max_texture_units": 2}
])";

}  // namespace

// The benchmark scene goes through the same rows (the demo generates it in each row's process).
TEST(MatrixGLTest, RunsOnACrowd) {
    Dirs d;
    const std::string rows = d.write("rows.json", kRows);
    const std::string out = (d.root / "crowd").string();
    auto r = matrix("--scene crowd:12 --rows " + rows + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(fs::path(out) / "matrix.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["scene"], "crowd:12");
    ASSERT_EQ(j["rows"].size(), 2u);
    ASSERT_EQ(j["rows"][1]["materials"].size(), 3u);
    for (const auto& m : j["rows"][1]["materials"]) {
        EXPECT_EQ(m["name"].get<std::string>().rfind("crowd_", 0), 0u) << m.dump();
        EXPECT_EQ(m["technique"], "dot3") << m.dump();
    }
    EXPECT_TRUE(fs::exists(fs::path(out) / "contact_sheet.png"));
    EXPECT_FALSE(matrix("--scene crowd:0 --out " + (d.root / "bad").string()).exit_code == 0);
}

// A glTF scene gets the default rig's studio in every row: drawn through the cube map where a row
// has cube maps, as the ambient specular term where it has not (GL 1.1, gouraud); the built-in
// scene has no environment.
TEST(MatrixGLTest, EachRowSaysHowItDrawsTheEnvironment) {
    Dirs d;
    const std::string rows = d.write("rows.json", R"([
  {"name": "full"},
  {"name": "gl11", "max_gl_version": "1.1",
   "disable_extensions": ["GL_ARB_multitexture", "GL_ARB_texture_cube_map",
                          "GL_ARB_shader_objects"]}
])");
    const std::string out = (d.root / "env").string();
    auto r = matrix("--scene " + std::string(TANGENT_SOURCE_DIR) +
                    "/assets/scenes/panels/asset.gltf --rows " + rows + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(fs::path(out) / "matrix.json");
    const auto j = nlohmann::json::parse(in);
    ASSERT_EQ(j["rows"].size(), 2u);
    EXPECT_EQ(j["rows"][0]["environment"]["reflection"], "cube map") << j["rows"][0].dump();
    EXPECT_EQ(j["rows"][1]["environment"]["reflection"], "ambient specular") << j["rows"][1].dump();
    EXPECT_EQ(j["rows"][1]["materials"][0]["technique"], "gouraud");
    EXPECT_GT(j["rows"][1]["environment"]["passes"].get<int>(), 0);
    EXPECT_GT(j["rows"][0]["environment"]["items"].get<int>(), 0);
    const std::string plain = (d.root / "plain").string();
    ASSERT_EQ(matrix("--rows " + rows + " --out " + plain).exit_code, 0);
    std::ifstream pin(fs::path(plain) / "matrix.json");
    const auto p = nlohmann::json::parse(pin);
    EXPECT_EQ(p["rows"][0]["environment"]["reflection"], "none");
    EXPECT_EQ(p["rows"][0]["environment"]["passes"], 0);
}

TEST(MatrixGLTest, WritesTheMatrixAndHoldsAGameToItsBaseline) {
    Dirs d;
    const std::string rows = d.write("rows.json", kRows);
    const std::string base = (d.root / "base").string();
    auto r = matrix("--rows " + rows + " --out " + base);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(fs::path(base) / "matrix.json");
    const auto j = nlohmann::json::parse(in);
    ASSERT_EQ(j["rows"].size(), 2u);
    EXPECT_EQ(j["rows"][0]["materials"][2]["technique"], "perpixel");
    EXPECT_EQ(j["rows"][1]["materials"][2]["technique"], "dot3");
    EXPECT_NE(j["rows"][1]["materials"][2]["reason"].get<std::string>().find("disabled by mask"),
              std::string::npos);
    EXPECT_EQ(j["rows"][1]["best_row"], "full");
    EXPECT_DOUBLE_EQ(j["rows"][0]["rmse_vs_best"].get<double>(), 0.0);
    EXPECT_GT(j["rows"][1]["rmse_vs_best"].get<double>(), 0.0);
    EXPECT_GT(j["rows"][1]["passes"].get<int>(), j["rows"][0]["passes"].get<int>());
    EXPECT_TRUE(fs::exists(fs::path(base) / "contact_sheet.png"));
    EXPECT_TRUE(fs::exists(fs::path(base) / "dot3_2_units.png"));
    // Unchanged: within the tolerance of the baseline.
    r = matrix("--rows " + rows + " --out " + (d.root / "again").string() + " --baseline " + base +
               " --tolerance 0.002");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    // A material changed (the game's bump material file turns it red): both rows moved, named.
    d.write("materials/bump.json",
            R"({"tangent_material": 1, "name": "bump", "diffuse": [1.0, 0.0, 0.0]})");
    r = matrix("--rows " + rows + " --materials " + (d.root / "materials").string() + " --out " +
               (d.root / "changed").string() + " --baseline " + base + " --tolerance 0.002");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("2 row(s) moved"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("full (rmse"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("dot3_2_units (rmse"), std::string::npos) << r.output;
    // A forced tier change is named as such.
    d.write("materials/bump.json",
            R"({"tangent_material": 1, "name": "bump", "technique": "gouraud"})");
    r = matrix("--rows " + rows + " --materials " + (d.root / "materials").string() + " --out " +
               (d.root / "tier").string() + " --baseline " + base + " --tolerance 1");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("tier of 'bump' perpixel -> gouraud"), std::string::npos) << r.output;
}

TEST(MatrixGLTest, BadRowsAndScenesAreOneErrorAndNothingIsHalfWritten) {
    Dirs d;
    const std::string out = (d.root / "out").string();
    struct Case {
        std::string args;
        int code;
        std::string says;
    } cases[] = {
        {"--rows " + d.write("a.json", R"([{"name": "x", "max_units": 2}])"), 2,
         "rows.json: row 'x': unknown key or wrong type 'max_units'"},
        {"--rows " + d.write("b.json", R"([{"max_texture_units": 2}])"), 2,
         "rows.json: row 0: needs a \"name\" string"},
        {"--rows " + d.write("c.json", "{not json"), 2, "not a JSON array of rows"},
        {"--rows " + d.write("d.json", R"([{"name": "bad", "technique": "dot4"}])"), 2,
         "row 'bad': tangent-demo exited 2"},
        {"--rows " + d.write("e.json", R"([{"name": "../up"}])"), 2, "may hold only letters"},
        {"--scene " + (d.root / "missing.gltf").string(), 1, "row 'full': tangent-demo exited 1"},
        {"--tolerance -1", 2, "--tolerance: '-1' is not a valid value"},
    };
    for (const Case& c : cases) {
        const auto r = matrix(c.args + " --out " + out);
        EXPECT_EQ(r.exit_code, c.code) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_FALSE(fs::exists(out)) << c.args;
        for (const auto& e : fs::directory_iterator(d.root)) {
            EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << c.args;
        }
    }
}
