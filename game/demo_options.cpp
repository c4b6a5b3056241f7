#include "demo_options.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace demo {
namespace {

bool parse_int(std::string_view s, int& out) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return !s.empty() && ec == std::errc{} && p == s.data() + s.size();
}

bool ends_with(std::string_view s, std::string_view suffix) {
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

const char* usage() {
    return "usage: tangent-demo [flags]\n"
           "  --headless              render offscreen (EGL) even when a display exists\n"
           "  --frames N              exit after N frames (headless default 120; windowed: until "
           "closed)\n"
           "  --size WxH              framebuffer size (default 1280x720)\n"
           "  --scene PATH            a .gltf or .glb scene instead of the three spheres\n"
           "  --scene crowd:N[:M]     N bump-mapped spheres in a grid, M% of them turning\n"
           "  --technique T           auto|perpixel|dot3|gouraud: the best tier allowed\n"
           "  --disable-ext A,B       pretend the driver lacks these GL extensions\n"
           "  --max-gl-version X.Y    pretend the driver is at most GL X.Y\n"
           "  --max-texture-units N   pretend the driver has at most N texture units\n"
           "  --emulate NAME          gl11|gl13|units2: an old driver in one flag (the panel's\n"
           "                          Emulate presets), merged with the flags above\n"
           "  --profile P             compat|core: the GL context's profile (default compat; core\n"
           "                          runs perpixel only)\n"
           "  --no-diffuse            do not draw the diffuse passes\n"
           "  --no-specular           do not draw the specular passes\n"
           "  --ambient V|R,G,B       the scene ambient, each in [0, 1] (default 0: none)\n"
           "  --environment E         studio|none|PATH: what surrounds the scene (an\n"
           "                          equirectangular .hdr/.exr/.png, 2:1); default: studio for\n"
           "                          a glTF scene, none for the built-in ones\n"
           "  --environment-intensity V  its scale, in [0, 100] (default 1)\n"
           "  --environment-rotation R   its turn about +Y, radians (default 0)\n"
           "  --orbit-light           light a glTF without lights by a point light orbiting it,\n"
           "                          not the default rig (the studio and a key light fixed to\n"
           "                          the view)\n"
           "  --lod-pixels V          levels of detail for perpixel and dot3 items: the largest\n"
           "                          geometric error drawn, in pixels (default 0: every item its\n"
           "                          full mesh)\n"
           "  --compress-textures     upload colour maps S3TC- and perpixel's normal maps\n"
           "                          RGTC-compressed where the driver can (less memory)\n"
           "  --keep-decoded-maps     keep every material map decoded on the CPU after its upload\n"
           "                          (default: released, decoded again when read)\n"
           "  --dot3-alpha-specular   dot3's specular through destination alpha (an alpha pass\n"
           "                          and a colour pass) even where one pass would hold it\n"
           "  --animate               play the glTF scene's first animation, looped (60 frames a\n"
           "                          second headless; the panel's Lights tab plays and scrubs)\n"
           "  --screenshot PATH.png   write the last frame\n"
           "  --report PATH.json      write GL info, capabilities, tiers, frame times, stats\n"
           "  --panel                 draw the ImGui panel headless too (windowed: on; F1 hides "
           "it)\n"
           "  --no-panel              no panel in a window either\n"
           "  --accuracy              the report's \"accuracy\": the last frame against its CPU\n"
           "                          reference (RMSE, PSNR, per material; the panel's Accuracy "
           "tab)\n"
           "  --select NAME           the material the panel opens on (default: the first)\n"
           "  --materials DIR         material files (JSON) to load, watch and save (default:\n"
           "                          SCENE_DIR/materials for --scene, else assets/materials)\n"
           "  --help                  this text\n"
           "In a window: left-drag orbits, the wheel zooms, a click selects a material, F1 hides\n"
           "the panel, Escape quits.\n"
           "Environment: TANGENT_DISABLE_EXTENSIONS, TANGENT_MAX_GL_VERSION,\n"
           "TANGENT_MAX_TEXTURE_UNITS, TANGENT_TECHNIQUE, TANGENT_GL_PROFILE (flags win over "
           "them),\n"
           "TANGENT_DISABLE_WORKAROUNDS (names from the report's \"workarounds\").\n"
           "Exit codes: 0 success, 2 bad flags, 1 any other error.\n";
}

namespace {

// A flag without a value; false when `flag` is not one.
bool set_switch(const std::string& flag, Options& o) {
    if (flag == "--headless") {
        o.headless = true;
    } else if (flag == "--no-diffuse") {
        o.diffuse = false;
    } else if (flag == "--no-specular") {
        o.specular = false;
    } else if (flag == "--accuracy") {
        o.accuracy = true;
    } else if (flag == "--animate") {
        o.animate = true;
    } else if (flag == "--orbit-light") {
        o.orbit_light = true;
    } else if (flag == "--compress-textures") {
        o.compress_textures = true;
    } else if (flag == "--keep-decoded-maps") {
        o.release_uploaded_images = false;
    } else if (flag == "--dot3-alpha-specular") {
        o.dot3_fused_specular = false;
    } else if (flag == "--panel" || flag == "--no-panel") {
        o.panel = flag == "--panel";
    } else if (flag == "--help" || flag == "-h") {
        o.help = true;
    } else {
        return false;
    }
    return true;
}

tangent::Status set_size(const std::string& s, Options& o) {
    const auto x = s.find('x');
    int w = 0, h = 0;
    if (x == std::string::npos || !parse_int(std::string_view(s).substr(0, x), w) ||
        !parse_int(std::string_view(s).substr(x + 1), h) || w < 1 || h < 1 || w > 16384 ||
        h > 16384) {
        return tangent::Error{"--size: '" + s + "' is not WIDTHxHEIGHT with each side in 1..16384"};
    }
    o.width = w;
    o.height = h;
    return tangent::Ok{};
}

// The capability-mask flags (DESIGN §5): --technique, --disable-ext, --max-gl-version,
// --max-texture-units.
tangent::Status set_mask_flag(const std::string& flag, const std::string& s,
                              tangent::CapabilityMask& m) {
    if (flag == "--technique") {
        auto t = tangent::parse_technique(s, "--technique");
        if (!t) {
            return tangent::Error{t.error()};
        }
        m.technique = *t;
    } else if (flag == "--disable-ext") {
        auto list = tangent::parse_extension_list(s, "--disable-ext");
        if (!list) {
            return tangent::Error{list.error()};
        }
        m.disabled_extensions.insert(m.disabled_extensions.end(), list->begin(), list->end());
    } else if (flag == "--max-gl-version") {
        auto ver = tangent::parse_max_gl_version(s, "--max-gl-version");
        if (!ver) {
            return tangent::Error{ver.error()};
        }
        m.max_gl_version = *ver;
    } else {
        auto n = tangent::parse_max_texture_units(s, "--max-texture-units");
        if (!n) {
            return tangent::Error{n.error()};
        }
        m.max_texture_units = *n;
    }
    return tangent::Ok{};
}

// --ambient V (grey) or R,G,B: finite, in [0, 1].
tangent::Status set_ambient(const std::string& s, Options& o) {
    std::vector<float> v;
    std::size_t start = 0;
    while (start <= s.size()) {
        const std::size_t comma = std::min(s.find(',', start), s.size());
        const std::string part = s.substr(start, comma - start);
        char* end = nullptr;
        const float x = std::strtof(part.c_str(), &end);
        if (part.empty() || *end != '\0' || !std::isfinite(x) || x < 0.0f || x > 1.0f) {
            return tangent::Error{"--ambient: '" + s +
                                  "' is not a level in [0, 1] or three of them (R,G,B)"};
        }
        v.push_back(x);
        start = comma + 1;
    }
    if (v.size() != 1 && v.size() != 3) {
        return tangent::Error{"--ambient: '" + s + "' has " + std::to_string(v.size()) +
                              " values; give one (grey) or three (R,G,B)"};
    }
    o.ambient = v.size() == 1 ? glm::vec3(v[0]) : glm::vec3(v[0], v[1], v[2]);
    return tangent::Ok{};
}

// A path flag whose value must not be empty.
tangent::Status set_path(const std::string& flag, const std::string& s, std::string& out) {
    if (s.empty()) {
        return tangent::Error{flag + ": empty path"};
    }
    out = s;
    return tangent::Ok{};
}

// --environment studio|none|PATH, --environment-intensity V in [0, 100], --environment-rotation R.
tangent::Status set_environment(const std::string& flag, const std::string& s, Options& o) {
    if (flag == "--environment") {
        if (s.empty()) {
            return tangent::Error{"--environment: wants studio, none or an image's path"};
        }
        o.environment = s;
        return tangent::Ok{};
    }
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    const bool intensity = flag == "--environment-intensity";
    if (s.empty() || *end != '\0' || !std::isfinite(v) || (intensity && (v < 0.0 || v > 100.0)) ||
        std::abs(v) > 1e6) {
        return tangent::Error{flag + ": '" + s + "' is not " +
                              (intensity ? "a number in [0, 100]" : "an angle in radians")};
    }
    (intensity ? o.environment_intensity : o.environment_rotation) = float(v);
    return tangent::Ok{};
}

// A flag with a value; an error naming the flag when the value is bad or the flag unknown.
tangent::Status set_value(const std::string& flag, const std::string& s, Options& o) {
    if (flag == "--frames") {
        int n = 0;
        if (!parse_int(s, n) || n < 1) {
            return tangent::Error{"--frames: '" + s + "' is not a positive frame count"};
        }
        o.frames = n;
    } else if (flag == "--size") {
        return set_size(s, o);
    } else if (flag == "--scene") {
        if (tangent::is_crowd_spec(s)) {
            auto crowd = tangent::parse_crowd(s);
            if (!crowd) {
                return tangent::Error{"--scene: " + crowd.error()};
            }
            o.crowd = *crowd;
        } else if (!ends_with(s, ".gltf") && !ends_with(s, ".glb")) {
            return tangent::Error{"--scene: '" + s +
                                  "' is not a .gltf or .glb file, nor crowd:N[:MOVING%]"};
        }
        o.scene = s;
    } else if (flag == "--technique" || flag == "--disable-ext" || flag == "--max-gl-version" ||
               flag == "--max-texture-units") {
        return set_mask_flag(flag, s, o.mask);
    } else if (flag == "--screenshot") {
        return set_path(flag, s, o.screenshot);
    } else if (flag == "--report") {
        return set_path(flag, s, o.report);
    } else if (flag == "--materials") {
        return set_path(flag, s, o.materials);
    } else if (flag == "--emulate") {
        auto m = tangent::mask_preset(s, "--emulate");
        if (!m) {
            return tangent::Error{m.error()};
        }
        o.mask = tangent::merge_masks(o.mask, *m);
    } else if (flag == "--ambient") {
        return set_ambient(s, o);
    } else if (flag == "--environment" || flag == "--environment-intensity" ||
               flag == "--environment-rotation") {
        return set_environment(flag, s, o);
    } else if (flag == "--lod-pixels") {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0' || !std::isfinite(v) || v < 0.0 || v > 100.0) {
            return tangent::Error{
                "--lod-pixels: '" + s +
                "' is not a number of pixels in [0, 100] (0: no levels of detail)"};
        }
        o.lod_pixels = v;
    } else if (flag == "--profile") {
        auto p = tangent::parse_gl_profile(s, "--profile");
        if (!p) {
            return tangent::Error{p.error()};
        }
        o.profile = *p;
    } else {
        o.select = s;  // --select
    }
    return tangent::Ok{};
}

bool takes_value(const std::string& flag) {
    for (const char* f :
         {"--frames", "--size", "--scene", "--technique", "--disable-ext", "--max-gl-version",
          "--max-texture-units", "--screenshot", "--report", "--materials", "--select", "--profile",
          "--emulate", "--ambient", "--lod-pixels", "--environment", "--environment-intensity",
          "--environment-rotation"}) {
        if (flag == f) {
            return true;
        }
    }
    return false;
}

}  // namespace

tangent::Result<Options> parse_options(const std::vector<std::string>& args) {
    Options o;
    for (std::size_t i = 0; i < args.size(); ++i) {
        std::string flag = args[i];
        std::optional<std::string> inline_value;
        if (auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
            inline_value = flag.substr(eq + 1);
            flag = flag.substr(0, eq);
        }
        if (Options probe; set_switch(flag, probe)) {
            if (inline_value) {
                return tangent::Error{flag + ": takes no value (got '" + *inline_value + "')"};
            }
            set_switch(flag, o);
            continue;
        }
        if (!takes_value(flag)) {
            return tangent::Error{"unknown flag '" + args[i] + "' (see --help)"};
        }
        if (!inline_value && i + 1 >= args.size()) {
            return tangent::Error{flag + ": missing value"};
        }
        const std::string value = inline_value ? *inline_value : args[++i];
        if (auto s = set_value(flag, value, o); !s) {
            return tangent::Error{s.error()};
        }
    }
    return o;
}

}  // namespace demo
