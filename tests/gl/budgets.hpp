#pragma once
// Error budgets of each tier against the analytic reference on the three-sphere scene, RMSE in
// units of full scale per sphere's screen rectangle, at 320x180 with the default scene set-up
// (64-segment sphere, 512x256 textures, 128-texel cube map). Set from measurement (README,
// "Accuracy of the tiers") with about 1.5x margin; the tests hold every tier to them.
#include <string>

namespace budgets {

// Measured: plain 0.0048, bump 0.0071, bump_specular 0.0086.
inline constexpr double kPerPixel = 0.012;
// Measured: plain 0.0055, bump 0.0092; bump_specular 0.0136 with >= 4 units (m = 32 exactly),
// 0.0388 with 3 (m ~ 16), 0.0841 with 2 (m ~ 8).
inline constexpr double kDot3Diffuse = 0.014;
inline double dot3_specular(int units) {
    return units >= 4 ? 0.02 : units == 3 ? 0.06 : 0.12;
}
// Measured: plain 0.0049, bump 0.0391, bump_specular 0.0742 (0.0696 without separate specular).
inline constexpr double kGouraudPlain = 0.008;
inline constexpr double kGouraudBump = 0.06;
inline constexpr double kGouraudBumpSpecular = 0.11;

// The budget for material `name` ("plain", "bump", "bump_specular") drawn by `tier`.
inline double for_material(const std::string& tier, const std::string& name, int units) {
    if (tier == "perpixel") {
        return kPerPixel;
    }
    if (tier == "dot3") {
        return name == "bump_specular" ? dot3_specular(units) : kDot3Diffuse;
    }
    return name == "plain" ? kGouraudPlain : name == "bump" ? kGouraudBump : kGouraudBumpSpecular;
}

}  // namespace budgets
