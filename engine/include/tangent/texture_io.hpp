#pragma once
// File I/O for texture maths, through OpenImageIO.
#include <tangent/environment.hpp>
#include <tangent/result.hpp>
#include <tangent/texture_math.hpp>

#include <string>

namespace tangent {

// Reads channel 0 of any image OpenImageIO knows as float: 8- and 16-bit integer images map to
// [0, 1] at full precision, float images keep their values. Errors name the path.
Result<HeightField> load_height_map(const std::string& path);

// An environment from an equirectangular image (Radiance .hdr, OpenEXR, PNG, anything OpenImageIO
// reads; twice as wide as tall), in linear light (8-bit images are decoded from sRGB), as a cube
// map of `size`^2 faces (tangent::cube_from_equirect). One error naming the path and what is wrong:
// missing, not an image, 0x0 or not 2:1, NaN/Inf or negative texels.
Result<EnvironmentCube> load_environment(const std::string& path, int size = 128);

// Writes the six faces side by side (+X, -X, +Y, -Y, +Z, -Z) as one 6N x N RGB8 image.
Status save_cubemap_strip(const CubeMap& cube, const std::string& path);

}  // namespace tangent
