#pragma once
// Machine-readable descriptions of engine state, as JSON text (so no JSON library header leaks).
#include <tangent/capabilities.hpp>

#include <string>

namespace tangent {

// {"gl_version": "4.5", "version_string": ..., "vendor": ..., "renderer": ..., "glsl_version": ...,
//  "max_texture_units": N, "features": {"multitexture": true, ...}, "missing": {"glsl": "..."},
//  "extensions": [...]}. `with_extensions` = false leaves the (long) extension list out.
std::string capabilities_json(const Capabilities& caps, bool with_extensions = true);

}  // namespace tangent
