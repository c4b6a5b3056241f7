// Material files: parsing with file:line:column errors, writing, the watcher's hot reload.
#include <tangent/image.hpp>
#include <tangent/material_file.hpp>
#include <tangent/pbr.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

namespace fs = std::filesystem;
using namespace tangent;

namespace {

fs::path scratch(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("tangent-matfile-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

void write(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

// Moves the file's modification time forward so a rewrite within the clock's granularity is
// still seen as a change (what an editor's save looks like a moment later).
void touch_later(const fs::path& p, int seconds) {
    fs::last_write_time(p, fs::last_write_time(p) + std::chrono::seconds(seconds));
}

// Writes a 4x2 RGB PNG of value `v` at `p`.
void write_flat_png(const fs::path& p, std::uint8_t v) {
    Image8 img;
    img.width = 4;
    img.height = 2;
    img.channels = 3;
    img.pixels.assign(4 * 2 * 3, v);
    ASSERT_TRUE(save_image(img, p.string()));
}

MaterialDesc base_material() {
    MaterialDesc m;
    m.name = "brick";
    m.diffuse = {0.5f, 0.4f, 0.3f};
    m.specular = {0.2f, 0.2f, 0.2f};
    m.shininess = 16.0f;
    return m;
}

}  // namespace

TEST(MaterialFileTest, ParsesEveryKey) {
    const char* text = R"({
  "tangent_material": 1,
  "name": "brick",
  "diffuse": [0.8, 0.7, 0.6],
  "diffuse_texture": "bricks.png",
  "specular": [0.1, 0.2, 0.3],
  "shininess": 64,
  "normal_map": "",
  "normal_scale": 0.5,
  "double_sided": true,
  "diffuse_pass": false,
  "specular_pass": true,
  "technique": "dot3"
})";
    auto f = parse_material_file(text, "m.json");
    ASSERT_TRUE(f) << f.error();
    EXPECT_EQ(f->name, "brick");
    EXPECT_FLOAT_EQ(f->diffuse->y, 0.7f);
    EXPECT_EQ(*f->diffuse_texture, "bricks.png");
    EXPECT_FLOAT_EQ(f->specular->z, 0.3f);
    EXPECT_FLOAT_EQ(*f->shininess, 64.0f);
    EXPECT_EQ(*f->normal_map, "");
    EXPECT_FLOAT_EQ(*f->normal_scale, 0.5f);
    EXPECT_TRUE(*f->double_sided);
    EXPECT_FALSE(*f->diffuse_pass);
    EXPECT_TRUE(*f->specular_pass);
    EXPECT_TRUE(f->has_technique);
    EXPECT_EQ(f->technique, Tier::Dot3);
}

TEST(MaterialFileTest, AbsentKeysKeepTheScenesValues) {
    auto f = parse_material_file(R"({"shininess": 100})", "m.json");
    ASSERT_TRUE(f) << f.error();
    std::vector<std::string> warnings;
    const MaterialDesc m = apply_material_file(base_material(), *f, ".", warnings);
    EXPECT_FLOAT_EQ(m.shininess, 100.0f);
    EXPECT_FLOAT_EQ(m.diffuse.x, 0.5f);
    EXPECT_FLOAT_EQ(m.specular.x, 0.2f);
    EXPECT_EQ(m.name, "brick");
    EXPECT_TRUE(warnings.empty());
}

TEST(MaterialFileTest, SyntaxErrorsNameLineAndColumn) {
    // Line 3 is missing its comma: the parser fails at the next key.
    const char* text = "{\n  \"shininess\": 32\n  \"diffuse\": [1, 1, 1]\n}";
    auto f = parse_material_file(text, "dir/brick.json");
    ASSERT_FALSE(f);
    EXPECT_EQ(f.error().rfind("dir/brick.json:3:3: ", 0), 0u) << f.error();
    EXPECT_NE(f.error().find("syntax error"), std::string::npos) << f.error();

    auto truncated = parse_material_file("{\n  \"shininess\": ", "t.json");
    ASSERT_FALSE(truncated);
    EXPECT_EQ(truncated.error().rfind("t.json:2:", 0), 0u) << truncated.error();

    auto empty = parse_material_file("", "e.json");
    ASSERT_FALSE(empty);
    EXPECT_EQ(empty.error().rfind("e.json:1:1: ", 0), 0u) << empty.error();
}

TEST(MaterialFileTest, ValueErrorsPointAtTheirKey) {
    struct Case {
        const char* text;
        const char* prefix;
        const char* says;
    };
    const Case cases[] = {
        {"{\n  \"name\": \"a\",\n    \"shininess\": \"high\"\n}", "k.json:3:5: ", "'shininess'"},
        {"{\"diffuse\": [1, 2]}", "k.json:1:2: ", "array of 3 numbers"},
        {"{\"diffuse\": [1, -2, 0]}", "k.json:1:2: ", "component 1"},
        {"{\"specular\": [1, 1, \"x\"]}", "k.json:1:2: ", "component 2"},
        {"{\"shininess\": -1}", "k.json:1:2: ", "must not be negative"},
        {"{\"normal_scale\": 1e40}", "k.json:1:2: ", "finite"},
        {"{\"double_sided\": 1}", "k.json:1:2: ", "true or false"},
        {"{\"normal_map\": 3}", "k.json:1:2: ", "path string"},
        {"{\"technique\": \"fast\"}", "k.json:1:2: ", "technique"},
        {"{\"tangent_material\": 2}", "k.json:1:2: ", "version"},
        {"{\n\n      \"shinines\": 3}", "k.json:3:7: ", "not a material file key"},
        {"{\"a\\\"b\": 3}", "k.json:1:2: ", "not a material file key"},
        {"{\"shininess\": 3, \"shininess\": 4}", "k.json:1:18: ", "appears twice"},
        {"  [1, 2, 3]", "k.json:1:3: ", "one JSON object"},
        {"{\"metallic\": 1.5}", "k.json:1:2: ", "in [0, 1]"},
        {"{\"occlusion_strength\": -0.5}", "k.json:1:2: ", "in [0, 1]"},
        {"{\"emissive\": [0, 1]}", "k.json:1:2: ", "array of 3 numbers"},
    };
    for (const Case& c : cases) {
        auto f = parse_material_file(c.text, "k.json");
        ASSERT_FALSE(f) << c.text;
        EXPECT_EQ(f.error().rfind(c.prefix, 0), 0u) << c.text << " -> " << f.error();
        EXPECT_NE(f.error().find(c.says), std::string::npos) << c.text << " -> " << f.error();
    }
}

TEST(MaterialFileTest, WriteThenReadRoundTrips) {
    const fs::path dir = scratch("roundtrip");
    MaterialFile f;
    f.name = "bump+spec";
    f.diffuse = glm::vec3(0.85f, 0.6f, 0.4f);
    f.specular = glm::vec3(0.6f);
    f.shininess = 32.5f;
    f.normal_scale = 0.25f;
    f.double_sided = false;
    f.diffuse_pass = true;
    f.specular_pass = false;
    f.diffuse_texture = "textures/a.png";
    f.has_technique = true;
    f.technique = std::nullopt;
    const std::string path = (dir / "sub" / "m.json").string();
    ASSERT_TRUE(write_material_file(f, path));
    EXPECT_FALSE(fs::exists(path + ".tmp"));
    const std::string text = material_file_json(f);
    // Floats are written in their shortest form, as a person would.
    EXPECT_NE(text.find("0.85"), std::string::npos) << text;
    EXPECT_EQ(text.find("0.8500000"), std::string::npos) << text;
    EXPECT_NE(text.find("\"technique\": \"auto\""), std::string::npos) << text;
    auto back = read_material_file(path);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->name, f.name);
    EXPECT_EQ(*back->diffuse, *f.diffuse);
    EXPECT_EQ(*back->specular, *f.specular);
    EXPECT_EQ(*back->shininess, *f.shininess);
    EXPECT_EQ(*back->normal_scale, *f.normal_scale);
    EXPECT_EQ(*back->specular_pass, false);
    EXPECT_EQ(*back->diffuse_texture, "textures/a.png");
    EXPECT_FALSE(back->normal_map.has_value());
    EXPECT_TRUE(back->has_technique);
    EXPECT_FALSE(back->technique.has_value());
    fs::remove_all(dir);
}

TEST(MaterialFileTest, TexturesLoadRelativeToTheFileAndMissingOnesBecomeDefaults) {
    const fs::path dir = scratch("textures");
    write_flat_png(dir / "albedo.png", 200);
    auto f = parse_material_file(R"({"diffuse_texture": "albedo.png", "normal_map": "gone.png"})",
                                 "m.json");
    ASSERT_TRUE(f);
    std::vector<std::string> warnings;
    MaterialDesc base = base_material();
    base.normal_map = flat_normal_map();
    const MaterialDesc m = apply_material_file(base, *f, dir, warnings);
    ASSERT_TRUE(m.diffuse_texture);
    EXPECT_EQ(m.diffuse_texture->width, 4);
    EXPECT_EQ(m.diffuse_texture->pixels[0], 200);
    EXPECT_EQ(m.normal_map, flat_normal_map());
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("gone.png"), std::string::npos) << warnings[0];

    auto none = parse_material_file(R"({"normal_map": ""})", "m.json");
    ASSERT_TRUE(none);
    EXPECT_EQ(apply_material_file(base, *none, dir, warnings).normal_map, nullptr);
    fs::remove_all(dir);
}

// A material file's texture keeps the file's bytes as its source (load_map_image): released once
// uploaded, it decodes those bytes again, the same pixels, even after the file on disk changed (a
// reload, not a decode, picks that up). A missing or broken file is one error naming it.
TEST(MaterialFileTest, AFileTextureDecodesTheBytesItWasReadFromAfterARelease) {
    const fs::path dir = scratch("texture-bytes");
    write_flat_png(dir / "albedo.png", 200);
    auto f = parse_material_file(R"({"diffuse_texture": "albedo.png"})", "m.json");
    ASSERT_TRUE(f);
    std::vector<std::string> warnings;
    const MaterialDesc m = apply_material_file(base_material(), *f, dir, warnings);
    EXPECT_TRUE(warnings.empty());
    ASSERT_TRUE(m.diffuse_texture.source());
    EXPECT_EQ(m.diffuse_texture.source()->encoded_bytes(), fs::file_size(dir / "albedo.png"));
    write_flat_png(dir / "albedo.png", 10);
    EXPECT_TRUE(m.diffuse_texture.release());
    ASSERT_TRUE(m.diffuse_texture.get());
    EXPECT_EQ(m.diffuse_texture->pixels, std::vector<std::uint8_t>(4 * 2 * 3, 200));
    EXPECT_EQ(m.diffuse_texture.error(), "");

    auto gone = load_map_image((dir / "gone.png").string());
    ASSERT_FALSE(gone);
    EXPECT_NE(gone.error().find("gone.png"), std::string::npos) << gone.error();
    std::ofstream(dir / "junk.png") << "not a png";
    auto junk = load_map_image((dir / "junk.png").string());
    ASSERT_FALSE(junk);
    EXPECT_NE(junk.error().find("junk.png"), std::string::npos) << junk.error();
    fs::remove_all(dir);
}

TEST(MaterialFileTest, StemsAreFileNames) {
    EXPECT_EQ(material_file_stem("bump_specular"), "bump_specular");
    EXPECT_EQ(material_file_stem("bump+spec"), "bump_spec");
    EXPECT_EQ(material_file_stem("../../etc/passwd"), "etc_passwd");
    EXPECT_EQ(material_file_stem(""), "material");
    EXPECT_EQ(material_file_stem("   "), "material");
}

TEST(MaterialWatcherTest, LoadsAtBindAndReloadsWhatChanged) {
    const fs::path dir = scratch("watch");
    const fs::path file = dir / "brick.json";
    write(file, R"({"shininess": 50})");
    MaterialWatcher w;
    const std::size_t i = w.add(file.string(), base_material());
    EXPECT_TRUE(w.at(i).from_file);
    EXPECT_FLOAT_EQ(w.at(i).desc.shininess, 50.0f);
    EXPECT_TRUE(w.poll(true).empty()) << "unchanged file reloaded";

    write(file, R"({"shininess": 70, "technique": "gouraud"})");
    touch_later(file, 1);
    const auto changed = w.poll(true);
    ASSERT_EQ(changed.size(), 1u);
    EXPECT_FLOAT_EQ(w.at(i).desc.shininess, 70.0f);
    EXPECT_EQ(w.at(i).technique, Tier::Gouraud);
    EXPECT_EQ(w.reloads(), 2u);
    fs::remove_all(dir);
}

TEST(MaterialWatcherTest, GarbageKeepsThePreviousMaterialAndSaysWhere) {
    const fs::path dir = scratch("garbage");
    const fs::path file = dir / "brick.json";
    write(file, R"({"shininess": 50})");
    MaterialWatcher w;
    const std::size_t i = w.add(file.string(), base_material());
    write(file, "{\n  \"shininess\": 60,\n  \"diffuse\": [1, 1,\n");
    touch_later(file, 1);
    EXPECT_TRUE(w.poll(true).empty());
    EXPECT_FLOAT_EQ(w.at(i).desc.shininess, 50.0f);
    EXPECT_EQ(w.at(i).error.rfind(file.string() + ":4:", 0), 0u) << w.at(i).error;
    EXPECT_EQ(w.failed_reloads(), 1u);

    // Fixing the file clears the error.
    write(file, R"({"shininess": 60})");
    touch_later(file, 2);
    EXPECT_EQ(w.poll(true).size(), 1u);
    EXPECT_TRUE(w.at(i).error.empty());
    EXPECT_FLOAT_EQ(w.at(i).desc.shininess, 60.0f);

    // Deleting it leaves the material as it is.
    fs::remove(file);
    EXPECT_TRUE(w.poll(true).empty());
    EXPECT_FLOAT_EQ(w.at(i).desc.shininess, 60.0f);
    fs::remove_all(dir);
}

TEST(MaterialWatcherTest, AFileThatAppearsLaterIsLoaded) {
    const fs::path dir = scratch("appear");
    const fs::path file = dir / "brick.json";
    MaterialWatcher w;
    const std::size_t i = w.add(file.string(), base_material());
    EXPECT_FALSE(w.at(i).from_file);
    EXPECT_TRUE(w.poll(true).empty());
    write(file, R"({"diffuse": [0, 1, 0]})");
    ASSERT_EQ(w.poll(true).size(), 1u);
    EXPECT_EQ(w.at(i).desc.diffuse, glm::vec3(0, 1, 0));
    fs::remove_all(dir);
}

TEST(MaterialWatcherTest, PollLooksAtFilesOnlyEveryInterval) {
    const fs::path dir = scratch("interval");
    const fs::path file = dir / "brick.json";
    write(file, R"({"shininess": 1})");
    MaterialWatcher w;
    w.interval = std::chrono::milliseconds(200);
    const std::size_t i = w.add(file.string(), base_material());
    (void)w.poll();  // starts the interval
    write(file, R"({"shininess": 2})");
    touch_later(file, 1);
    EXPECT_TRUE(w.poll().empty()) << "looked before the interval passed";
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    EXPECT_EQ(w.poll().size(), 1u);
    EXPECT_FLOAT_EQ(w.at(i).desc.shininess, 2.0f);
    fs::remove_all(dir);
}

TEST(MaterialWatcherTest, SaveWritesTheEditAndDoesNotReloadIt) {
    const fs::path dir = scratch("save");
    const fs::path file = dir / "brick.json";
    MaterialWatcher w;
    MaterialDesc base = base_material();
    base.normal_map = flat_normal_map();  // the scene's own texture (e.g. embedded in a glb)
    const std::size_t i = w.add(file.string(), base);
    MaterialDesc edited = base;
    edited.shininess = 99.0f;
    edited.specular_enabled = false;
    ASSERT_TRUE(w.save(i, edited, Tier::Dot3));
    EXPECT_TRUE(w.poll(true).empty()) << "our own save came back as a reload";
    auto f = read_material_file(file.string());
    ASSERT_TRUE(f) << f.error();
    EXPECT_FLOAT_EQ(*f->shininess, 99.0f);
    EXPECT_FALSE(*f->specular_pass);
    EXPECT_EQ(f->technique, Tier::Dot3);
    EXPECT_FALSE(f->normal_map.has_value()) << "the scene's texture has no path to write";
    EXPECT_FALSE(f->diffuse_texture.has_value());

    // A cleared scene texture is written as "", a loaded one as its path relative to the file.
    edited.normal_map = nullptr;
    edited.diffuse_texture = missing_texture_checker();
    w.set_texture_path(i, false, (dir / "tex" / "albedo.png").string());
    ASSERT_TRUE(w.save(i, edited, std::nullopt));
    f = read_material_file(file.string());
    ASSERT_TRUE(f) << f.error();
    EXPECT_EQ(*f->normal_map, "");
    EXPECT_EQ(*f->diffuse_texture, "tex/albedo.png");
    fs::remove_all(dir);
}

// The glTF keys: emissive and occlusion strength on any material; metallic and roughness edit a
// glTF material's inputs and resolve it again (kd of a metal is 0); on a plain material they are
// ignored with a warning. A saved glTF material writes its inputs, not what is resolved from them.
TEST(MaterialFileTest, GltfKeysEditTheMetalRoughInputs) {
    auto f = parse_material_file(
        "{\"emissive\": [0.5, 0.25, 0], \"occlusion_strength\": 0.5, \"metallic\": 1, "
        "\"roughness\": 0.5}",
        "g.json");
    ASSERT_TRUE(f) << f.error();
    MaterialDesc gltf = base_material();
    PbrInputs p;
    p.base_color = glm::vec3(0.8f, 0.2f, 0.1f);
    p.metallic = 0.0f;
    p.roughness = 1.0f;
    gltf.pbr = p;
    std::vector<std::string> warnings;
    const MaterialDesc m = apply_material_file(gltf, *f, ".", warnings);
    EXPECT_TRUE(warnings.empty());
    EXPECT_EQ(m.emissive, glm::vec3(0.5f, 0.25f, 0.0f));
    EXPECT_EQ(m.occlusion_strength, 0.5f);
    ASSERT_TRUE(m.pbr);
    EXPECT_EQ(m.pbr->metallic, 1.0f);
    EXPECT_EQ(m.diffuse, glm::vec3(0.0f));  // a metal: no kd
    EXPECT_NEAR(m.specular.r, 0.8f, 1e-6f);
    EXPECT_NEAR(m.shininess, 30.0f, 1e-4f);  // 2 / 0.5^4 - 2
    const MaterialDesc plain = apply_material_file(base_material(), *f, ".", warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("metallic / roughness ignored"), std::string::npos);
    EXPECT_EQ(plain.diffuse, base_material().diffuse);
    const std::string json = material_file_json(*f);
    auto again = parse_material_file(json, "again.json");
    ASSERT_TRUE(again) << again.error();
    EXPECT_EQ(again->roughness, 0.5f);
    EXPECT_EQ(again->emissive, f->emissive);
}

// alpha_mode, alpha and alpha_cutoff: parsed, applied, written back; a glTF material switched to
// BLEND keeps its base texture's alpha (resolved again); bad values are one error naming the key.
TEST(MaterialFileTest, AlphaKeysSetTheModeAndItsCoverage) {
    auto f = parse_material_file(
        "{\"alpha_mode\": \"blend\", \"alpha\": 0.25, \"alpha_cutoff\": 0.75}", "a.json");
    ASSERT_TRUE(f) << f.error();
    MaterialDesc gltf = base_material();
    auto rgba = std::make_shared<Image8>();
    rgba->width = 2, rgba->height = 1, rgba->channels = 4;
    rgba->pixels = {200, 100, 50, 0, 200, 100, 50, 255};
    PbrInputs p;
    p.base_texture = rgba;
    p.metallic = 0.0f;
    gltf.pbr = p;
    resolve_pbr(gltf);
    ASSERT_EQ(gltf.diffuse_texture->channels, 3);  // opaque: no coverage kept
    std::vector<std::string> warnings;
    const MaterialDesc m = apply_material_file(gltf, *f, ".", warnings);
    EXPECT_TRUE(warnings.empty());
    EXPECT_EQ(m.alpha_mode, AlphaMode::Blend);
    EXPECT_EQ(m.alpha, 0.25f);
    EXPECT_EQ(m.alpha_cutoff, 0.75f);
    ASSERT_EQ(m.diffuse_texture->channels, 4);
    EXPECT_EQ(m.diffuse_texture->at(0, 0)[3], 0);
    EXPECT_EQ(m.diffuse_texture->at(1, 0)[3], 255);
    auto again = parse_material_file(material_file_json(*f), "again.json");
    ASSERT_TRUE(again) << again.error();
    EXPECT_EQ(again->alpha_mode, AlphaMode::Blend);
    EXPECT_EQ(again->alpha, 0.25f);
    for (const char* bad :
         {R"({"alpha_mode": "glass"})", R"({"alpha": 1.5})", R"({"alpha_cutoff": "half"})"}) {
        auto b = parse_material_file(bad, "bad.json");
        ASSERT_FALSE(b) << bad;
        EXPECT_NE(b.error().find("bad.json:1:"), std::string::npos) << b.error();
    }
}

// "color_encoding": a material file says how its colour maps are encoded; an sRGB glTF material
// edited to linear bakes kd again in the new encoding, and a save keeps it.
TEST(MaterialFileTest, ColorEncodingSetsHowTheColourMapsAreRead) {
    auto f = parse_material_file(R"({"color_encoding": "linear"})", "c.json");
    ASSERT_TRUE(f) << f.error();
    ASSERT_TRUE(f->color_encoding);
    EXPECT_EQ(*f->color_encoding, tangent::ColorEncoding::Linear);
    MaterialDesc gltf = base_material();
    gltf.color_encoding = tangent::ColorEncoding::Srgb;
    auto base = std::make_shared<Image8>();
    base->width = 1, base->height = 1, base->channels = 3;
    base->pixels = {188, 188, 188};
    PbrInputs p;
    p.base_texture = base;
    p.base_color = glm::vec3(0.5f);
    p.metallic = 0.0f;
    gltf.pbr = p;
    resolve_pbr(gltf);
    EXPECT_EQ(gltf.diffuse_texture->at(0, 0)[0], 137);  // 0.5 x 0.503 linear, encoded again
    std::vector<std::string> warnings;
    const MaterialDesc m = apply_material_file(gltf, *f, ".", warnings);
    EXPECT_TRUE(warnings.empty());
    EXPECT_EQ(m.color_encoding, tangent::ColorEncoding::Linear);
    EXPECT_EQ(m.diffuse_texture->at(0, 0)[0], 94);  // the byte as a value: 0.5 x 188
    auto again = parse_material_file(material_file_json(*f), "again.json");
    ASSERT_TRUE(again) << again.error();
    EXPECT_EQ(again->color_encoding, tangent::ColorEncoding::Linear);
    auto s = parse_material_file(R"({"color_encoding": "srgb"})", "s.json");
    ASSERT_TRUE(s && s->color_encoding);
    EXPECT_EQ(*s->color_encoding, tangent::ColorEncoding::Srgb);
    for (const char* bad : {R"({"color_encoding": "gamma"})", R"({"color_encoding": 1})"}) {
        auto b = parse_material_file(bad, "bad.json");
        ASSERT_FALSE(b) << bad;
        EXPECT_NE(b.error().find("bad.json:1:"), std::string::npos) << b.error();
        EXPECT_NE(b.error().find("'color_encoding' must be one of linear, srgb"), std::string::npos)
            << b.error();
    }
}
