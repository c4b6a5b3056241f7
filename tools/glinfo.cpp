// tangent-glinfo: prints the supported and active capability sets of a headless context as JSON,
// and the tier each kind of material would get. Honours the TANGENT_* mask variables and Mesa's own
// overrides, so scripts and tests can see exactly what a masked or emulated driver offers.
// (Mesa itself may print "Warning: ..." lines on stdout before the JSON.)
#include <tangent/mask.hpp>
#include <tangent/platform.hpp>
#include <tangent/report.hpp>
#include <tangent/tier.hpp>

#include <nlohmann/json.hpp>

#include <cstring>
#include <iostream>

int main(int argc, char** argv) {
    bool with_extensions = false;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--extensions") == 0) {
            with_extensions = true;
        } else if (std::strcmp(argv[i], "--help") == 0) {
            std::cout << "usage: tangent-glinfo [--extensions]\n"
                         "Prints {supported, active, tiers} as JSON for a headless EGL context.\n"
                         "Mask: TANGENT_DISABLE_EXTENSIONS, TANGENT_MAX_GL_VERSION,\n"
                         "TANGENT_MAX_TEXTURE_UNITS, TANGENT_TECHNIQUE.\n";
            return 0;
        } else {
            std::cerr << "tangent-glinfo: unknown argument '" << argv[i] << "' (see --help)\n";
            return 2;
        }
    }
    auto mask = tangent::mask_from_environment();
    if (!mask) {
        std::cerr << "tangent-glinfo: " << mask.error() << "\n";
        return 2;
    }
    auto ctx = tangent::HeadlessContext::create({16, 16, false});
    if (!ctx) {
        std::cerr << "tangent-glinfo: " << ctx.error() << "\n";
        return 1;
    }
    const tangent::Capabilities supported = tangent::probe_capabilities();
    const tangent::Capabilities active = tangent::apply_mask(supported, *mask);
    nlohmann::json out;
    out["supported"] =
        nlohmann::json::parse(tangent::capabilities_json(supported, with_extensions));
    out["active"] = nlohmann::json::parse(tangent::capabilities_json(active, with_extensions));
    const struct {
        const char* name;
        tangent::MaterialNeeds needs;
    } kinds[] = {{"plain", {true, false, false, true}},
                 {"bump", {true, false, true, true}},
                 {"bump_specular", {true, true, true, true}}};
    for (const auto& k : kinds) {
        const auto choice = tangent::choose_tier(active, mask->technique, k.needs);
        out["tiers"][k.name] = {{"technique", tangent::tier_name(choice.tier)},
                                {"reason", choice.reason}};
    }
    std::cout << out.dump(2) << "\n";
    return 0;
}
