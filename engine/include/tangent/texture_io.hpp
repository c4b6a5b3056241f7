#pragma once
// File I/O for texture maths, through OpenImageIO.
#include <tangent/result.hpp>
#include <tangent/texture_math.hpp>

#include <string>

namespace tangent {

// Reads channel 0 of any image OpenImageIO knows as float: 8- and 16-bit integer images map to
// [0, 1] at full precision, float images keep their values. Errors name the path.
Result<HeightField> load_height_map(const std::string& path);

// Writes the six faces side by side (+X, -X, +Y, -Y, +Z, -Z) as one 6N x N RGB8 image.
Status save_cubemap_strip(const CubeMap& cube, const std::string& path);

}  // namespace tangent
