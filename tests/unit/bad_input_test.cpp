// The bad-input corpus (tests/data/bad, one file per failure kind): each file's exact outcome.
// Every file in the folder must have a row here, so a new case cannot go untested.
#include <tangent/gltf.hpp>
#include <tangent/image.hpp>
#include <tangent/material.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

namespace fs = std::filesystem;

namespace {

enum class Outcome { Error, Warning, Loads };

struct Case {
    const char* file;
    Outcome outcome;
    const char* says;  // must appear in the error or the first warning
};

const Case kCases[] = {
    {"accessor_out_of_bounds.gltf", Outcome::Error,
     "POSITION (accessor 0): 1000 elements need 12000 bytes, buffer view 0 has 72"},
    {"index_out_of_range.gltf", Outcome::Error,
     "indices (accessor 3): index 4 is 77, beyond 6 vertices"},
    {"nan_position.gltf", Outcome::Error, "POSITION (accessor 0): vertex 1 is NaN or infinite"},
    {"inf_position.gltf", Outcome::Error, "POSITION (accessor 0): vertex 0 is NaN or infinite"},
    {"unknown_required_extension.gltf", Outcome::Error,
     "requires the unsupported extension KHR_texture_basisu"},
    {"truncated.glb", Outcome::Error, "Invalid glTF binary"},
    {"not_a_glb.glb", Outcome::Error, "Invalid glTF binary"},
    {"empty.gltf", Outcome::Error, "File is empty"},
    {"truncated_object.gltf", Outcome::Error, "unexpected end of input"},
    {"trailing_comma.gltf", Outcome::Error, "unexpected ','"},
    {"missing_asset.gltf", Outcome::Error, "\"asset\" object not found"},
    {"non_utf8_name.gltf", Outcome::Error, "ill-formed UTF-8"},
    {"missing_image.gltf", Outcome::Warning, "missing_image.png"},
    {"two_channel_normal_map.gltf", Outcome::Warning,
     "has 2 channel(s); a normal map needs 3, using a flat normal map"},
    // tinygltf skips a "nodes" member of the wrong type: the scene simply has no nodes.
    {"nodes_not_an_array.gltf", Outcome::Loads, ""},
    {"zero_size_image.png", Outcome::Error, "Invalid IHDR data"},
    {"huge_image.png", Outcome::Error, "unsupported image size 100000x100000"},
    // Loads as a 2-channel image; a material refuses it as a colour texture (checker, warned).
    {"two_channel_normal.png", Outcome::Loads, ""},
};

fs::path corpus() {
    return fs::path(TANGENT_SOURCE_DIR) / "tests" / "data" / "bad";
}

}  // namespace

TEST(BadInputTest, EveryCorpusFileHasItsOutcomeAndMessage) {
    std::set<std::string> listed;
    for (const Case& c : kCases) {
        listed.insert(c.file);
        const fs::path path = corpus() / c.file;
        ASSERT_TRUE(fs::exists(path)) << path;
        std::string message;
        bool ok = false;
        if (path.extension() == ".png") {
            auto r = tangent::load_image8(path.string());
            ok = r.ok();
            message = ok ? "" : r.error();
            if (ok && std::string(c.file) == "two_channel_normal.png") {
                EXPECT_EQ(r->channels, 2);
                tangent::MaterialDesc m;
                m.name = "m";
                m.diffuse_texture = std::make_shared<tangent::Image8>(*r);
                const auto warnings = tangent::sanitize_material(m);
                ASSERT_EQ(warnings.size(), 1u);
                EXPECT_EQ(m.diffuse_texture, tangent::missing_texture_checker());
            }
        } else {
            auto r = tangent::load_gltf(path.string());
            ok = r.ok();
            if (!ok) {
                message = r.error();
            } else if (!r->warnings.empty()) {
                message = r->warnings[0];
            }
            if (ok && c.outcome == Outcome::Loads) {
                EXPECT_TRUE(r->nodes.empty()) << c.file;
            }
        }
        switch (c.outcome) {
            case Outcome::Error:
                EXPECT_FALSE(ok) << c.file;
                EXPECT_EQ(message.rfind(path.string(), 0), 0u)
                    << "the message must name the file: " << message;
                break;
            case Outcome::Warning:
                EXPECT_TRUE(ok) << c.file << ": " << message;
                break;
            case Outcome::Loads:
                EXPECT_TRUE(ok) << c.file << ": " << message;
                break;
        }
        EXPECT_NE(message.find(c.says), std::string::npos) << c.file << " said: " << message;
    }
    for (const auto& e : fs::directory_iterator(corpus())) {
        EXPECT_TRUE(listed.count(e.path().filename().string()))
            << "no row for " << e.path().filename();
    }
}
