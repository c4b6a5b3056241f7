#pragma once
// Texture maths on the CPU: height map -> normal map, 8-bit signed encodings, the normalization
// cube map, normal-map mip chains, and the DOT3 combiner as the hardware computes it.
//
// Tangent-space normal maps are OpenGL convention (green up) unless asked otherwise: x = +u (image
// right), y = image up (-v in glTF's UVs, the bitangent B of tangent/mesh.hpp), z = out of the
// surface.
#include <tangent/image.hpp>

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace tangent {

enum class EdgeMode : std::uint8_t { Wrap, Clamp };
enum class HeightKernel : std::uint8_t { Central, Sobel };
enum class GreenAxis : std::uint8_t { Up, Down };  // Up: OpenGL; Down: DirectX (y flipped)

// Heights in any unit (integer images load as [0, 1]), row 0 at the image's top. Float storage
// keeps 16-bit and float inputs at full precision.
struct HeightField {
    int width = 0;
    int height = 0;
    std::vector<float> values;
    float at(int x, int y) const { return values[std::size_t(y) * width + x]; }
};

struct NormalMapDesc {
    // Height units per texel that make a 45° slope: N = normalize(-s dh/dx, -s dh/dy, 1).
    float strength = 1.0f;
    EdgeMode edge = EdgeMode::Wrap;  // Wrap: a tileable input gives a seamlessly tiling normal map
    // Central: (h[x+1] - h[x-1]) / 2. Sobel: the 3x3 Sobel operator / 8, the same scale on a ramp
    // but smoothed across the gradient.
    HeightKernel kernel = HeightKernel::Sobel;
    GreenAxis green = GreenAxis::Up;
};

struct NormalField {
    int width = 0;
    int height = 0;
    std::vector<glm::vec3> normals;  // unit unless a mip level kept its length
    glm::vec3 at(int x, int y) const { return normals[std::size_t(y) * width + x]; }
};

// A flat input gives exactly (0, 0, 1) everywhere.
NormalField height_to_normals(const HeightField& heights, const NormalMapDesc& desc = {});

// 8-bit signed encodings of a component in [-1, 1].
//  Centre128:   c = 128 + round(127 v), decode (c - 128) / 127. 0 <-> 128 exactly, so a flat normal
//               (0, 0, 1) is (128, 128, 255) and decodes exactly flat. Used for normal maps (the
//               perpixel tier decodes it exactly).
//  Centre127_5: c = round(127.5 v + 127.5), decode (c - 127.5) / 127.5: what ARB_texture_env_dot3
//               computes (2 c/255 - 1), so the least error for data only DOT3 reads (the
//               normalization cube map). 0 cannot be represented: it reads as +-0.0039.
// The dot3 tier reads normal maps with the hardware's 127.5 centre, so it sees a Centre128 flat
// texel as (0.0039, 0.0039, 1.0): a 0.32° tilt, part of that tier's error budget.
enum class SnormCentre : std::uint8_t { Centre128, Centre127_5 };
std::uint8_t encode_snorm8(float v, SnormCentre centre);
float decode_snorm8(std::uint8_t c, SnormCentre centre);

// RGB8 image of a normal field (alpha-free, 3 channels).
Image8 encode_normal_map(const NormalField& field, SnormCentre centre = SnormCentre::Centre128);
// Decodes channels 0..2 and applies glTF's normalTexture.scale: n = normalize(x s, y s, z). Scale 0
// gives flat; texels that decode to zero length give flat.
NormalField decode_normal_map(const Image8& image, float scale = 1.0f,
                              SnormCentre centre = SnormCentre::Centre128);

// Mip chain down to 1x1 by 2x2 box filtering (the last row/column repeats on odd sizes). Each level
// is renormalized unless keep_length (then the averaged length, <= 1, is kept, e.g. for Toksvig);
// zero length falls back to flat either way. Element 0 is a copy of `level0`.
std::vector<NormalField> normal_mip_chain(const NormalField& level0, bool keep_length = false);
// The chain one level at a time, so an uploader holds two levels, not the whole float chain:
// normal_mip_next(f) is normal_mip_chain(f)[1]; normal_mip_next(image) equals
// normal_mip_next(decode_normal_map(image)) without the float copy of level 0, and
// renormalize_normal_map(image) equals encode_normal_map(decode_normal_map(image)) (scale 1,
// Centre128 both ways).
NormalField normal_mip_next(const NormalField& level, bool keep_length = false);
NormalField normal_mip_next(const Image8& level0);
Image8 renormalize_normal_map(const Image8& image);

// One band of rows of a level of a streamed normal-map chain: rows [y, y + rows) of the level's
// width x height texels, 3 bytes each (RGB, Centre128), row after row.
struct NormalBand {
    int level = 0, width = 0, height = 0;
    int y = 0, rows = 0;
    const std::uint8_t* rgb = nullptr;
};
// The whole encoded chain, a band at a time, for an uploader that hands the driver bands: level 0
// is renormalize_normal_map(level0) and level k + 1 is encode_normal_map(normal_mip_next(level k's
// normals)), byte for byte, but no level is ever held whole: a band of each level's bytes and one
// row of its normals (the even row waiting for the odd one below it). Each level's bands come top
// to bottom, band_rows rows each (its last band may be shorter); the levels interleave. Nothing
// comes for an image of fewer than 3 channels or no texels.
void stream_normal_mip_chain(const Image8& level0, int band_rows,
                             const std::function<void(const NormalBand&)>& band);

// Cube maps follow GL's layout: faces in the order +X, -X, +Y, -Y, +Z, -Z; texel (i, j) of a face
// is column i, row j, with row 0 the first row uploaded (t near 0).
struct CubeCoord {
    int face = 0;
    double s = 0.0;  // [0, 1]
    double t = 0.0;
};
// GL's face selection (largest |component|; ties go to x, then y, then z) and (s, t) on the face.
CubeCoord cube_coord(glm::dvec3 direction);
// Direction through the centre of texel (i, j) of `face` on a cube of `size` texels (not unit).
glm::dvec3 cube_texel_direction(int face, int i, int j, int size);

struct CubeMap {
    int size = 0;
    std::array<Image8, 6> faces;  // RGB8
};
// A normalization cube map: texel d stores normalize(d), range-compressed.
CubeMap make_normalization_cubemap(int size, SnormCentre centre = SnormCentre::Centre127_5);
// Nearest-texel lookup, decoded. k d samples the same texel as d for any k > 0.
glm::vec3 sample_cubemap_nearest(const CubeMap& cube, glm::dvec3 direction,
                                 SnormCentre centre = SnormCentre::Centre127_5);

// GL_DOT3_RGB of ARB_texture_env_dot3 on 8-bit inputs: 4 sum((a/255 - .5)(b/255 - .5)) clamped to
// [0, 1]. Vectors facing away from each other give exactly 0.
float dot3_combine(const std::uint8_t a[3], const std::uint8_t b[3]);

}  // namespace tangent
