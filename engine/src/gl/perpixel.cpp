// The perpixel tier: eq. 3 per pixel in GLSL 1.10, on GL 2.0 or the ARB shader-object trio.
// One program per variant of what a material and the passes use (kDiffuse ... kDoubleSided), built
// on first use; a variant that fails to build is reported as the draw's failure, and the renderer
// re-picks that material after the frame (never inside the draw loop).
#include "tier_module.hpp"

#include <tangent/lighting.hpp>
#include <tangent/transform.hpp>

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <map>

namespace tangent {
namespace {

constexpr int kMaxLights = 8;
constexpr GLuint kTangentAttribute = 6;

// Shader variant bits: a program holds only the code its material and passes use, and loops over
// exactly the item's lights (the count, 0-8, in the bits from kLightShift up).
constexpr unsigned kDiffuse = 1, kSpecular = 2, kDiffuseTex = 4, kNormalMap = 8, kDoubleSided = 16;
constexpr unsigned kLightShift = 5;  // 4 bits
// Instanced: lit in world space, each instance's model matrix from attributes 8-11.
constexpr unsigned kInstanced = 1u << 9;
// The glTF material's extra terms (tangent/pbr.hpp): a specular map (its alpha the roughness), an
// occlusion map weighting the frame's ambient, an emissive colour and map.
constexpr unsigned kSpecularTex = 1u << 10, kRoughnessTex = 1u << 11, kOcclusionTex = 1u << 12,
                   kEmissiveTex = 1u << 13, kAmbient = 1u << 14, kEmissive = 1u << 15;
constexpr unsigned kAlphaMask = 1u << 16;    // glTF MASK: discard below the cutoff
constexpr unsigned kAlphaBlend = 1u << 22;   // glTF BLEND: the coverage as the output's alpha
constexpr unsigned kVertexColor = 1u << 23;  // COLOR_0 multiplies kd and the coverage
constexpr unsigned kSpots = 1u << 24;        // some light of the item is a spot: its cone code
constexpr unsigned kNormalRg = 1u << 25;     // the normal map holds x and y (RGTC2): z rebuilt
// A map read from TEXCOORD_1 (its mapping names set 1 and the mesh has it), one bit per map in
// Maps order (diffuse, normal, specular, occlusion, emissive) from kUv1Shift up.
constexpr unsigned kUv1Shift = 17;  // 5 bits
// A map whose texture transform is not the identity (KHR_texture_transform), one bit per map in
// Maps order from kXfShift up: only those pay for the transform per pixel (8% of the paper scene's
// frame on llvmpipe when every map took it).
constexpr unsigned kXfShift = 26;  // 5 bits
constexpr int kMapCount = 5;
// The frame's environment (TierContext::environment): SH irradiance and the prefiltered
// reflection chain, on the unit after the maps.
constexpr unsigned kEnvironment = 1u << 31;
// Colour encodings (tangent/color.hpp): the frame's sRGB output encoded by the shader (no
// sRGB-capable framebuffer), and an sRGB material's colour maps decoded by it (no sRGB textures).
constexpr std::uint64_t kSrgbOutput = 1ull << 32, kSrgbMaps = 1ull << 33;
constexpr GLuint kModelAttribute = 8;

// What the vertex shader hands the fragment shader; compiled into both.
const char* kVaryings = R"(
varying vec3 v_pos;
varying vec3 v_n;
varying vec3 v_t;
varying float v_w;
varying vec2 v_uv;
varying vec2 v_uv1;
varying vec4 v_color;
)";

// POSITION, NORMAL, UV0, MVP and FRAG_COLOR come from the profile's prologue (kCompatVertex ...):
// fixed-function built-ins on a compatibility context, attributes and uniforms on a core profile.
// Instanced, the same in world space: the model matrix is s R + t with s > 0 (uniform frames, not
// mirrored), so it carries normals and tangents too (the fragment shader normalizes).
const char* kVertexShader = R"(
attribute vec4 a_tangent;
#ifdef INSTANCED
attribute vec4 a_model0;
attribute vec4 a_model1;
attribute vec4 a_model2;
attribute vec4 a_model3;
uniform mat4 u_view_proj;
#endif
void main() {
#ifdef INSTANCED
    mat4 model = mat4(a_model0, a_model1, a_model2, a_model3);
    vec4 world = model * POSITION;
    v_pos = world.xyz;
    v_n = mat3(model[0].xyz, model[1].xyz, model[2].xyz) * NORMAL;
    v_t = mat3(model[0].xyz, model[1].xyz, model[2].xyz) * a_tangent.xyz;
    gl_Position = u_view_proj * world;
#else
    v_pos = POSITION.xyz;
    v_n = NORMAL;
    v_t = a_tangent.xyz;
    gl_Position = MVP * POSITION;
#endif
    v_w = a_tangent.w < 0.0 ? -1.0 : 1.0;
    v_uv = UV0;
    v_uv1 = UV1;
#ifdef VERTEX_COLOR
    v_color = COLOR;
#endif
}
)";

const char* kCompatVertex = R"(
#define POSITION gl_Vertex
#define NORMAL gl_Normal
#define UV0 gl_MultiTexCoord0.xy
#define UV1 gl_MultiTexCoord1.xy
#define COLOR gl_Color
#define MVP gl_ModelViewProjectionMatrix
)";
const char* kCompatFragment = R"(
#define FRAG_COLOR gl_FragColor
)";
// GLSL 1.50 (GL 3.2 core): `in`/`out` for attribute/varying, texture() for texture2D.
const char* kCoreVertex = R"(
#define attribute in
#define varying out
in vec4 a_position;
in vec3 a_normal;
in vec2 a_uv;
in vec2 a_uv1;
in vec4 a_color;
uniform mat4 u_mvp;
#define POSITION a_position
#define NORMAL a_normal
#define UV0 a_uv
#define UV1 a_uv1
#define COLOR a_color
#define MVP u_mvp
)";
const char* kCoreFragment = R"(
#define varying in
#define texture2D texture
out vec4 frag_color;
#define FRAG_COLOR frag_color
)";

// Attribute locations (bound before linking). 6 for the tangent keeps clear of the slots some
// compatibility drivers alias to gl_Normal and gl_Color.
constexpr GLuint kPositionAttribute = 0, kColorAttribute = 1, kNormalAttribute = 2,
                 kUvAttribute = 3, kUv1Attribute = 4;

// Eq. 3 per pixel with the conventions of tangent/lighting.hpp, in the object's baked space.
const char* kFragmentShader = R"(
uniform vec4 u_light[8];       // xyz, w = 1 point / 0 direction towards the light
uniform vec3 u_light_color[8];
uniform vec4 u_spot[8];       // xyz the cone's axis, w = 1 for a spot (tangent::spot_attenuation)
uniform vec4 u_spot_cone[8];  // x scale, y offset
uniform vec3 u_eye;
uniform vec3 u_diffuse;
uniform vec3 u_specular;
uniform float u_shininess;
uniform float u_normal_scale;
uniform sampler2D u_diffuse_tex;
uniform sampler2D u_normal_tex;
uniform sampler2D u_specular_tex;
uniform sampler2D u_occlusion_tex;
uniform sampler2D u_emissive_tex;
uniform vec3 u_ambient;
uniform vec3 u_emissive;
uniform float u_occlusion_strength;
uniform float u_alpha;
uniform float u_alpha_cutoff;
// Each map's texture transform (TextureMapping::row0, row1), in Maps order; *_SET is the
// coordinate set it reads, *_UV the set through the transform where the map has one
// (variant_defines).
uniform vec3 u_xf[10];
vec2 xf(int k, vec2 uv) {
    vec3 p = vec3(uv, 1.0);
    return vec2(dot(u_xf[2 * k], p), dot(u_xf[2 * k + 1], p));
}
// tangent::srgb_to_linear and linear_to_srgb, per channel.
vec3 srgb_decode(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}
vec3 srgb_encode(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
#ifdef SRGB_MAPS
#define COLOUR_MAP(c) srgb_decode(c)
#else
#define COLOUR_MAP(c) (c)
#endif
// tangent::shininess_from_roughness
float shininess_of(float r) {
    float r4 = r * r * r * r;
    return r4 <= 2.0 / 10002.0 ? 10000.0 : clamp(2.0 / r4 - 2.0, 1.0, 10000.0);
}
#ifdef ENVIRONMENT
uniform vec3 u_sh[9];          // tangent::ShIrradiance times the frame's intensity
uniform samplerCube u_env;     // the prefiltered chain: mip k for m = 4096 / 4^k
uniform float u_env_last;      // its last mip
uniform float u_env_intensity;
uniform mat3 u_env_frame;      // baked directions (and normals) into the environment's frame
uniform float u_env_size;      // its level 0's faces, texels wide
// The level GL picks for a cube map read along d (its derivatives over the major axis: the face
// coordinates'), for textureCube's bias to land on the material's level without textureCubeLod.
float env_gl_lod(vec3 d) {
    vec3 a = abs(d);
    float ma = max(a.x, max(a.y, a.z));
    float rho = max(length(dFdx(d)), length(dFdy(d))) / max(ma, 1e-6) * u_env_size * 0.5;
    return log2(max(rho, 1e-6));
}
vec3 sh_irradiance(vec3 d) {
    vec3 e = u_sh[0] * 0.282095 + u_sh[1] * (0.488603 * d.y) + u_sh[2] * (0.488603 * d.z) +
             u_sh[3] * (0.488603 * d.x) + u_sh[4] * (1.092548 * d.x * d.y) +
             u_sh[5] * (1.092548 * d.y * d.z) + u_sh[6] * (0.315392 * (3.0 * d.z * d.z - 1.0)) +
             u_sh[7] * (1.092548 * d.x * d.z) + u_sh[8] * (0.546274 * (d.x * d.x - d.y * d.y));
    return max(e, vec3(0.0));
}
// tangent::environment_term: kd E(n) + F(ks, n.v) R(r, m), times ao (the diffuse part where the
// diffuse pass is drawn, the reflection where the specular pass is).
vec3 environment_light(vec3 n, vec3 vn, vec3 albedo, vec3 ks, float shininess) {
    float eao = 1.0;
#ifdef OCCLUSION_TEX
    eao = 1.0 + u_occlusion_strength * (texture2D(u_occlusion_tex, OCCLUSION_UV).r - 1.0);
#endif
    // u_env_frame is a rotation: unit n and vn stay unit.
    vec3 ne = u_env_frame * n;
    vec3 ve = u_env_frame * vn;
    vec3 col = vec3(0.0);
#ifdef DIFFUSE
    col += albedo * sh_irradiance(ne);
#endif
#ifdef SPECULAR
    float c = clamp(dot(ne, ve), 0.0, 1.0);
    float k = 1.0 - c;
    float k2 = k * k;
    vec3 fr = ks + (vec3(1.0) - ks) * (k2 * k2 * k);
    float level = clamp(log2(4096.0 / max(shininess, 1e-3)) * 0.5, 0.0, u_env_last);
    vec3 r = 2.0 * dot(ne, ve) * ne - ve;
    col += fr * u_env_intensity * ENV_LOD(r, level).rgb;
#endif
    return eao * col;
}
#endif
void main() {
    vec3 ng = normalize(v_n);
    vec3 n = ng;
#ifdef NORMAL_MAP
    vec3 t = v_t - ng * dot(ng, v_t);
    t = dot(t, t) > 0.0 ? normalize(t) : vec3(1.0, 0.0, 0.0);
    vec3 b = cross(ng, t) * v_w;
#ifdef NORMAL_RG
    vec2 xy = max((texture2D(u_normal_tex, NORMAL_UV).xy * 255.0 - 128.0) / 127.0, -1.0);
    vec3 tn = vec3(xy, sqrt(max(1.0 - dot(xy, xy), 0.0)));
#else
    vec3 c = texture2D(u_normal_tex, NORMAL_UV).xyz * 255.0;
    vec3 tn = max((c - 128.0) / 127.0, -1.0);
#endif
    tn.xy *= u_normal_scale;
    // normalize(tn) first would change nothing: the sum is normalized, and a positive factor on
    // tn does not move it. Too short (a zero texel, or a tangent along the normal): the normal.
    vec3 m = t * tn.x + b * tn.y + ng * tn.z;
    float ml = length(m);
    n = ml > 1e-6 ? m / ml : ng;
#endif
#ifdef DOUBLE_SIDED
    if (!gl_FrontFacing) {
        n = -n;
        ng = -ng;
    }
#endif
    vec3 albedo = u_diffuse;
#ifdef DIFFUSE_TEX
    vec4 dt = texture2D(u_diffuse_tex, DIFFUSE_UV);
    albedo *= COLOUR_MAP(dt.rgb);
#endif
#ifdef VERTEX_COLOR
    albedo *= v_color.rgb;
#endif
    float coverage = u_alpha;
#ifdef DIFFUSE_TEX
    coverage *= dt.a;
#endif
#ifdef VERTEX_COLOR
    coverage *= v_color.a;
#endif
#ifdef ALPHA_MASK
    if (coverage < u_alpha_cutoff) {
        discard;
    }
#endif
    vec3 ks = u_specular;
    float shininess = u_shininess;
#ifdef SPECULAR_TEX
    vec4 st = texture2D(u_specular_tex, SPECULAR_UV);
    ks *= COLOUR_MAP(st.rgb);
#ifdef ROUGHNESS_TEX
    shininess = shininess_of(st.a);
#endif
#endif
    vec3 v = u_eye - v_pos;
    float vl = length(v);
    vec3 vn = v / max(vl, 1e-30);  // the unit view vector (unused where vl is 0)
    vec3 col = vec3(0.0);
#ifdef AMBIENT
    float ao = 1.0;
#ifdef OCCLUSION_TEX
    ao = 1.0 + u_occlusion_strength * (texture2D(u_occlusion_tex, OCCLUSION_UV).r - 1.0);
#endif
    col += u_ambient * albedo * ao;
#endif
#ifdef ENVIRONMENT
    col += environment_light(n, vn, albedo, ks, shininess);
#endif
#ifdef EMISSIVE
    vec3 e = u_emissive;
#ifdef EMISSIVE_TEX
    e *= COLOUR_MAP(texture2D(u_emissive_tex, EMISSIVE_UV).rgb);
#endif
    col += e;
#endif
    // No branches: llvmpipe runs both sides of each under a mask, so the tests are selects and a
    // light that does not reach the pixel adds zero (18% of the paper scene's perpixel frame).
    // The divisions are guarded so that the terms a select drops are finite.
    for (int i = 0; i < LIGHTS; ++i) {
        vec3 l = u_light[i].w > 0.5 ? u_light[i].xyz - v_pos : u_light[i].xyz;
        float ll = length(l);
        l /= max(ll, 1e-30);
        float ndl = dot(n, l);
        bool lit = ll > 0.0 && dot(ng, l) > 0.0 && ndl > 0.0;
        vec3 lc = lit ? u_light_color[i] : vec3(0.0);
#ifdef SPOTS
        float a = clamp(dot(-l, u_spot[i].xyz) * u_spot_cone[i].x + u_spot_cone[i].y, 0.0, 1.0);
        lc *= u_spot[i].w > 0.5 ? a * a : 1.0;
#endif
#ifdef DIFFUSE
        col += min(ndl, 1.0) * albedo * lc;
#endif
#ifdef SPECULAR
        vec3 h = l + vn;
        float hl = length(h);
        float ndh = clamp(dot(n, h / max(hl, 1e-30)), 0.0, 1.0);
        float s = shininess == 0.0 ? 1.0 : pow(ndh, shininess);
        col += (vl > 0.0 && hl > 1e-6 && ndh > 0.0 ? s : 0.0) * ks * lc;
#endif
    }
#ifdef SRGB_OUTPUT
    col = srgb_encode(col);
#endif
#ifdef ALPHA_BLEND
    FRAG_COLOR = vec4(col, clamp(coverage, 0.0, 1.0));
#else
    FRAG_COLOR = vec4(col, 1.0);
#endif
}
)";

// The GLSL entry points, chosen once: core names on GL >= 2.0, the ARB shader-object trio's before
// it (their functions are not aliases of the core ones). Compile and link status share their enum
// values (GL_COMPILE_STATUS == GL_OBJECT_COMPILE_STATUS_ARB, GL_LINK_STATUS ==
// GL_OBJECT_LINK_STATUS_ARB), and GLhandleARB is GLuint on this platform.
struct GlslApi {
    PFNGLCREATESHADERPROC create_shader;
    PFNGLSHADERSOURCEPROC shader_source;
    PFNGLCOMPILESHADERPROC compile_shader;
    PFNGLGETSHADERIVPROC shader_iv;
    PFNGLGETSHADERINFOLOGPROC shader_log;
    PFNGLCREATEPROGRAMPROC create_program;
    PFNGLATTACHSHADERPROC attach;
    PFNGLBINDATTRIBLOCATIONPROC bind_attrib;
    PFNGLLINKPROGRAMPROC link;
    PFNGLGETPROGRAMIVPROC program_iv;
    PFNGLGETPROGRAMINFOLOGPROC program_log;
    PFNGLDELETESHADERPROC delete_shader;
    PFNGLDELETEPROGRAMPROC delete_program;
    PFNGLUSEPROGRAMPROC use;
    PFNGLGETUNIFORMLOCATIONPROC uniform_location;
    PFNGLUNIFORM1IPROC uniform1i;
    PFNGLUNIFORM1FPROC uniform1f;
    PFNGLUNIFORM3FVPROC uniform3fv;
    PFNGLUNIFORM4FVPROC uniform4fv;
    PFNGLENABLEVERTEXATTRIBARRAYPROC enable_attrib;
    PFNGLDISABLEVERTEXATTRIBARRAYPROC disable_attrib;
    PFNGLVERTEXATTRIBPOINTERPROC attrib_pointer;
};

GlslApi glsl_api(bool core) {
    if (core) {
        return {glCreateShader,
                glShaderSource,
                glCompileShader,
                glGetShaderiv,
                glGetShaderInfoLog,
                glCreateProgram,
                glAttachShader,
                glBindAttribLocation,
                glLinkProgram,
                glGetProgramiv,
                glGetProgramInfoLog,
                glDeleteShader,
                glDeleteProgram,
                glUseProgram,
                glGetUniformLocation,
                glUniform1i,
                glUniform1f,
                glUniform3fv,
                glUniform4fv,
                glEnableVertexAttribArray,
                glDisableVertexAttribArray,
                glVertexAttribPointer};
    }
    // glShaderSourceARB takes `const GLcharARB**` where glShaderSource takes `const GLchar*
    // const*`.
    const PFNGLSHADERSOURCEPROC arb_source = [](GLuint sh, GLsizei n, const GLchar* const* text,
                                                const GLint* length) {
        glShaderSourceARB(sh, n, const_cast<const GLcharARB**>(text), length);
    };
    return {glCreateShaderObjectARB,
            arb_source,
            glCompileShaderARB,
            glGetObjectParameterivARB,
            glGetInfoLogARB,
            glCreateProgramObjectARB,
            glAttachObjectARB,
            glBindAttribLocationARB,
            glLinkProgramARB,
            glGetObjectParameterivARB,
            glGetInfoLogARB,
            glDeleteObjectARB,
            glDeleteObjectARB,
            glUseProgramObjectARB,
            glGetUniformLocationARB,
            glUniform1iARB,
            glUniform1fARB,
            glUniform3fvARB,
            glUniform4fvARB,
            glEnableVertexAttribArrayARB,
            glDisableVertexAttribArrayARB,
            glVertexAttribPointerARB};
}

// `shader_lod`: a GLSL 1.10 program may use textureCubeLod (GL_ARB_shader_texture_lod); without
// it the environment's level goes through textureCube's bias, less the level the driver picks
// (env_gl_lod: estimated from the reflection vector's screen derivatives).
std::string variant_defines(std::uint64_t key, bool core, bool shader_lod) {
    std::string defines = core ? "#version 150\n" : "#version 110\n";
    if (key & kEnvironment) {
        if (core) {
            defines += "#define ENV_LOD(d, l) textureLod(u_env, d, l)\n";
        } else if (shader_lod) {
            defines +=
                "#extension GL_ARB_shader_texture_lod : require\n"
                "#define ENV_LOD(d, l) textureCubeLod(u_env, d, l)\n";
        } else {
            defines += "#define ENV_LOD(d, l) textureCube(u_env, d, (l) - env_gl_lod(d))\n";
        }
    }
    const std::pair<std::uint64_t, const char*> bits[] = {{kDiffuse, "DIFFUSE"},
                                                          {kSpecular, "SPECULAR"},
                                                          {kDiffuseTex, "DIFFUSE_TEX"},
                                                          {kNormalMap, "NORMAL_MAP"},
                                                          {kDoubleSided, "DOUBLE_SIDED"},
                                                          {kInstanced, "INSTANCED"},
                                                          {kSpecularTex, "SPECULAR_TEX"},
                                                          {kRoughnessTex, "ROUGHNESS_TEX"},
                                                          {kOcclusionTex, "OCCLUSION_TEX"},
                                                          {kEmissiveTex, "EMISSIVE_TEX"},
                                                          {kAmbient, "AMBIENT"},
                                                          {kEmissive, "EMISSIVE"},
                                                          {kAlphaMask, "ALPHA_MASK"},
                                                          {kAlphaBlend, "ALPHA_BLEND"},
                                                          {kVertexColor, "VERTEX_COLOR"},
                                                          {kSpots, "SPOTS"},
                                                          {kNormalRg, "NORMAL_RG"},
                                                          {kEnvironment, "ENVIRONMENT"},
                                                          {kSrgbOutput, "SRGB_OUTPUT"},
                                                          {kSrgbMaps, "SRGB_MAPS"}};
    for (const auto& [bit, name] : bits) {
        if (key & bit) {
            defines += std::string("#define ") + name + "\n";
        }
    }
    const char* maps[kMapCount] = {"DIFFUSE", "NORMAL", "SPECULAR", "OCCLUSION", "EMISSIVE"};
    for (unsigned k = 0; k < unsigned(kMapCount); ++k) {
        const std::string set = std::string(maps[k]) + "_SET";
        defines += "#define " + set + (key & (1u << (kUv1Shift + k)) ? " v_uv1\n" : " v_uv\n");
        defines += std::string("#define ") + maps[k] + "_UV " +
                   (key & (1u << (kXfShift + k)) ? "xf(" + std::to_string(k) + ", " + set + ")\n"
                                                 : set + "\n");
    }
    defines.append("#define LIGHTS ")
        .append(std::to_string((key >> kLightShift) & 15u))
        .append("\n");
    return defines;
}

// Uniforms, looked up once per program.
enum Uniform : std::size_t {
    kLight,
    kLightColor,
    kEye,
    kDiffuseColor,
    kSpecularColor,
    kShininess,
    kNormalScale,
    kDiffuseSampler,
    kNormalSampler,
    kMvp,
    kViewProj,
    kSpecularSampler,
    kOcclusionSampler,
    kEmissiveSampler,
    kAmbientColor,
    kEmissiveColor,
    kOcclusionStrength,
    kSpot,
    kSpotCone,
    kAlpha,
    kAlphaCutoff,
    kTransforms,
    kSh,
    kEnvSampler,
    kEnvLast,
    kEnvIntensity,
    kEnvFrame,
    kEnvSize,
    kUniformCount
};
static constexpr const char* kUniformNames[kUniformCount] = {"u_light",
                                                             "u_light_color",
                                                             "u_eye",
                                                             "u_diffuse",
                                                             "u_specular",
                                                             "u_shininess",
                                                             "u_normal_scale",
                                                             "u_diffuse_tex",
                                                             "u_normal_tex",
                                                             "u_mvp",
                                                             "u_view_proj",
                                                             "u_specular_tex",
                                                             "u_occlusion_tex",
                                                             "u_emissive_tex",
                                                             "u_ambient",
                                                             "u_emissive",
                                                             "u_occlusion_strength",
                                                             "u_spot",
                                                             "u_spot_cone",
                                                             "u_alpha",
                                                             "u_alpha_cutoff",
                                                             "u_xf",
                                                             "u_sh",
                                                             "u_env",
                                                             "u_env_last",
                                                             "u_env_intensity",
                                                             "u_env_frame",
                                                             "u_env_size"};
struct Program {
    GLuint id = 0;
    std::array<GLint, kUniformCount> loc{};
};

// The textures an item samples and the terms it has. Units are dense, in this order: diffuse,
// normal, specular, occlusion, emissive; what does not fit the unit count is left out (noted).
struct Maps {
    bool diffuse = false, normal = false, specular = false, occlusion = false, emissive = false;
    bool ambient = false, emissive_on = false, environment = false;
    int unit_environment = -1;
    int unit_diffuse = -1, unit_normal = -1, unit_specular = -1, unit_occlusion = -1,
        unit_emissive = -1;
    unsigned uv1 = 0;  // maps read from TEXCOORD_1, as key bits (kUv1Shift)
    unsigned xf = 0;   // maps with a texture transform, as key bits (kXfShift)
    // Each map's mapping, in Maps order.
    std::array<const TextureMapping*, kMapCount> mapping{};
};

Maps maps_of(TierContext& ctx, const TierItem& t) {
    const bool uv = t.arrays.uvs != nullptr;
    const MaterialDesc& d = t.desc;
    Maps m;
    m.ambient = glm::any(glm::greaterThan(t.frame.ambient, glm::vec3(0.0f)));
    m.emissive_on = glm::any(glm::greaterThan(d.emissive, glm::vec3(0.0f)));
    const bool env = ctx.environment != nullptr;
    const int units = std::max(1, ctx.active->max_texture_units);
    int next = 0;
    auto take = [&](bool wanted, bool& on, int& unit) {
        on = wanted && next < units;
        unit = on ? next++ : -1;
        if (wanted && !on) {
            ctx.note("material '" + d.name + "': perpixel has " + std::to_string(units) +
                     " texture units; a map is left out");
        }
    };
    const bool mask = d.alpha_mode != AlphaMode::Opaque;  // the coverage is needed
    take((t.diffuse || m.ambient || env || mask) && d.diffuse_texture && uv, m.diffuse,
         m.unit_diffuse);
    take(d.normal_map && uv, m.normal, m.unit_normal);
    take((t.specular || env) && d.specular_texture && uv, m.specular, m.unit_specular);
    take((m.ambient || env) && d.occlusion_texture && uv, m.occlusion, m.unit_occlusion);
    take(m.emissive_on && d.emissive_texture && uv, m.emissive, m.unit_emissive);
    take(env, m.environment, m.unit_environment);
    m.mapping = {&d.diffuse_uv, &d.normal_uv, &d.specular_uv, &d.occlusion_uv, &d.emissive_uv};
    const bool on[kMapCount] = {m.diffuse, m.normal, m.specular, m.occlusion, m.emissive};
    for (int k = 0; k < kMapCount; ++k) {
        if (on[k] && m.mapping[std::size_t(k)]->texcoord == 1 && t.arrays.uvs1) {
            m.uv1 |= 1u << (kUv1Shift + unsigned(k));
        }
        if (on[k] && !m.mapping[std::size_t(k)]->identity()) {
            m.xf |= 1u << (kXfShift + unsigned(k));
        }
    }
    return m;
}

class PerPixelTier final : public TierModule {
  public:
    // `gl2`: GL >= 2.0 (core entry point names); `core_profile`: GLSL 1.50 on buffers.
    // `shader_lod`: GL_ARB_shader_texture_lod (variant_defines).
    PerPixelTier(bool gl2, bool core_profile, bool shader_lod)
        : gl_(glsl_api(gl2)), core_profile_(core_profile), shader_lod_(shader_lod) {}

    TierDrawn draw(TierContext& ctx, const TierItem& t) override {
        std::string error;
        const Maps m = maps_of(ctx, t);  // once per draw: the key, the samplers, the bindings
        const Program* prog = use_program(ctx, t, m, 0, error);
        if (!prog) {
            return {0, "perpixel shader failed (" + error + ")"};
        }
        set_uniforms(ctx, t, m, *prog);
        bind_textures(ctx, t, m);
        blend_if_asked(ctx, t.desc);
        draw_arrays(ctx, t.arrays, m.uv1 != 0);
        return {1, {}};
    }

    bool draws_runs(const TierContext& ctx) const override { return ctx.instancing; }

    // One instanced draw: the run's model matrices as per-instance attributes, lit in world space.
    TierDrawn draw_run(TierContext& ctx, std::span<const TierItem> run) override {
        std::string error;
        const TierItem& t = run.front();
        const Maps m = maps_of(ctx, t);
        const Program* prog = use_program(ctx, t, m, kInstanced, error);
        if (!prog) {
            return {0, "perpixel shader failed (" + error + ")"};
        }
        set_uniforms(ctx, t, m, *prog, true);
        bind_textures(ctx, t, m);
        if (m.environment) {
            ctx.stats->environment_items += run.size() - 1;  // bind_textures counted one
        }
        blend_if_asked(ctx, t.desc);
        const InstanceArray models = instance_data(ctx, run);
        draw_arrays(ctx, t.arrays, m.uv1 != 0, &models, run.size());
        return {1, {}};
    }

    // The program stays bound across the frame's perpixel items; the fixed-function tiers (and
    // the host, when it restores nothing) get none.
    void end_frame(TierContext& ctx, int) override {
        run_index_ = 0;
        if (current_) {
            ctx.count(Feature::Glsl);
            gl_.use(0);
            current_ = 0;
        }
    }

    Renderer::GlObjects held() const override {
        Renderer::GlObjects o;
        o.programs = int(programs_.size());
        o.vertex_arrays = vao_ ? 1 : 0;
        for (const Instances& in : instances_) {
            o.buffers += in.buffer ? 1 : 0;
        }
        return o;
    }
    // The instance buffers' model matrices (FrameStats::buffer_bytes).
    std::size_t held_bytes() const override {
        std::size_t bytes = 0;
        for (const Instances& in : instances_) {
            bytes += in.buffer ? in.data.size() * sizeof(float) : 0;
        }
        return bytes;
    }

    void release(TierContext& ctx) override {
        end_frame(ctx, 0);
        for (auto& [key, prog] : programs_) {
            ctx.count(Feature::Glsl);
            gl_.delete_program(prog.id);
        }
        programs_.clear();
        if (vao_) {
            glDeleteVertexArrays(1, &vao_);
            vao_ = 0;
        }
        for (Instances& in : instances_) {
            if (in.buffer) {
                ctx.count(Feature::VertexBufferObject);
                ctx.forget_buffer(in.buffer);
                glDeleteBuffers(1, &in.buffer);
            }
        }
        instances_.clear();
    }

    bool uses_normal_map() const override { return true; }

  private:
    // BLEND: over what is behind, by the coverage the shader writes to alpha (depth written, as
    // in the fixed-function tiers). The framebuffer's alpha is then garbage: the renderer puts it
    // back to 1 at the end of the frame.
    static void blend_if_asked(TierContext& ctx, const MaterialDesc& d) {
        if (d.alpha_mode == AlphaMode::Blend) {
            ctx.state.blend(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
            ctx.alpha_scratch = true;
        }
    }

    // The program of the item's variant (plus `extra` bits), bound; null when it did not build.
    const Program* use_program(TierContext& ctx, const TierItem& t, const Maps& m,
                               std::uint64_t extra, std::string& error) {
        const unsigned lights = unsigned(std::min<std::size_t>(t.item.lights.size(), kMaxLights));
        bool spots = false;
        for (std::size_t k = 0; k < lights; ++k) {
            spots |= t.frame.lights[t.item.lights[k]].spot.has_value();
        }
        const bool rough = m.specular && t.desc.roughness_in_specular_alpha;
        const bool srgb_maps = t.desc.color_encoding == ColorEncoding::Srgb && !ctx.srgb_textures;
        const std::uint64_t key =
            (t.diffuse ? kDiffuse : 0u) | (t.specular ? kSpecular : 0u) |
            (m.diffuse ? kDiffuseTex : 0u) | (m.normal ? kNormalMap : 0u) |
            (t.desc.double_sided ? kDoubleSided : 0u) | lights << kLightShift |
            (m.specular ? kSpecularTex : 0u) | (rough ? kRoughnessTex : 0u) |
            (m.occlusion ? kOcclusionTex : 0u) | (m.emissive ? kEmissiveTex : 0u) |
            (m.ambient ? kAmbient : 0u) | (m.emissive_on ? kEmissive : 0u) |
            (t.desc.alpha_mode == AlphaMode::Mask ? kAlphaMask : 0u) |
            (t.desc.alpha_mode == AlphaMode::Blend ? kAlphaBlend : 0u) |
            (t.arrays.colors ? kVertexColor : 0u) | (spots ? kSpots : 0u) | m.uv1 | m.xf |
            (m.normal && ctx.compress_normals ? kNormalRg : 0u) |
            (m.environment ? kEnvironment : 0u) | (ctx.shader_encodes ? kSrgbOutput : 0u) |
            (srgb_maps ? kSrgbMaps : 0u) | extra;
        const Program* prog = program(ctx, key, error);
        if (prog && current_ != prog->id) {  // items come sorted: runs of one program
            ctx.count(Feature::Glsl);
            gl_.use(prog->id);
            current_ = prog->id;
        }
        return prog;
    }

    // The run's model matrices, 16 floats each: in a buffer (written only when they changed since
    // the run with this index last frame) or, without buffers, in client memory.
    struct InstanceArray {
        GLuint buffer = 0;  // 0: `data` is an address
        const void* data = nullptr;
    };
    InstanceArray instance_data(TierContext& ctx, std::span<const TierItem> run) {
        if (run_index_ >= instances_.size()) {
            instances_.resize(run_index_ + 1);
        }
        Instances& in = instances_[run_index_++];
        scratch_.resize(16 * run.size());
        for (std::size_t i = 0; i < run.size(); ++i) {
            const glm::mat4 m(run[i].item.model);
            std::copy_n(glm::value_ptr(m), 16, scratch_.begin() + std::ptrdiff_t(16 * i));
        }
        if (!ctx.buffers) {
            in.data.swap(scratch_);
            return {0, in.data.data()};
        }
        if (!in.buffer) {
            ctx.count(Feature::VertexBufferObject);
            glGenBuffers(1, &in.buffer);
        }
        ctx.bind_array_buffer(in.buffer);
        if (scratch_.size() != in.data.size()) {
            ctx.count(Feature::VertexBufferObject);
            glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(scratch_.size() * sizeof(float)),
                         scratch_.data(), GL_DYNAMIC_DRAW);
            ctx.stats->bytes_uploaded += scratch_.size() * sizeof(float);
            in.data.swap(scratch_);
        } else {
            write_changed(ctx, in.data);
        }
        return {in.buffer, nullptr};  // offset 0
    }

    // Writes the matrices of scratch_ that differ from `held` (a run of the same size), as one
    // span from the first changed to the last: one moved node costs its own 64 bytes.
    void write_changed(TierContext& ctx, std::vector<float>& held) {
        const auto first = std::mismatch(scratch_.begin(), scratch_.end(), held.begin()).first;
        if (first == scratch_.end()) {
            return;
        }
        const auto last = std::mismatch(scratch_.rbegin(), scratch_.rend(), held.rbegin()).first;
        const std::size_t begin = std::size_t(first - scratch_.begin()) / 16 * 16;
        const std::size_t end =
            (scratch_.size() - std::size_t(last - scratch_.rbegin()) + 15) / 16 * 16;
        ctx.count(Feature::VertexBufferObject);
        glBufferSubData(GL_ARRAY_BUFFER, GLintptr(begin * sizeof(float)),
                        GLsizeiptr((end - begin) * sizeof(float)), scratch_.data() + begin);
        ctx.stats->bytes_uploaded += (end - begin) * sizeof(float);
        held.swap(scratch_);
    }

    const Program* program(TierContext& ctx, std::uint64_t key, std::string& error) {
        if (auto it = programs_.find(key); it != programs_.end()) {
            return &it->second;
        }
        if (failed_.count(key)) {
            error = "previously failed";
            return nullptr;
        }
        Program p;
        p.id = build(ctx, variant_defines(key, core_profile_, shader_lod_), error);
        if (!p.id) {
            failed_.insert(key);
            return nullptr;
        }
        for (std::size_t u = 0; u < kUniformCount; ++u) {
            ctx.count(Feature::Glsl);
            p.loc[u] = gl_.uniform_location(p.id, kUniformNames[u]);
        }
        return &(programs_[key] = p);
    }

    GLuint compile(TierContext& ctx, GLenum type, const std::string& defines, const char* body,
                   std::string& error) {
        ctx.count(Feature::Glsl);
        const GLuint sh = gl_.create_shader(type);
        const bool vertex = type == GL_VERTEX_SHADER;
        const char* prologue = core_profile_ ? (vertex ? kCoreVertex : kCoreFragment)
                                             : (vertex ? kCompatVertex : kCompatFragment);
        const char* parts[4] = {defines.c_str(), prologue, kVaryings, body};
        GLint ok = 0;
        gl_.shader_source(sh, 4, parts, nullptr);
        gl_.compile_shader(sh);
        gl_.shader_iv(sh, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            char buf[2048] = {};
            gl_.shader_log(sh, sizeof buf, nullptr, buf);
            error =
                std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + buf;
            gl_.delete_shader(sh);
            return 0;
        }
        return sh;
    }

    GLuint build(TierContext& ctx, const std::string& defines, std::string& error) {
        const GLuint vs = compile(ctx, GL_VERTEX_SHADER, defines, kVertexShader, error);
        const GLuint fs =
            vs ? compile(ctx, GL_FRAGMENT_SHADER, defines, kFragmentShader, error) : 0;
        GLuint prog = 0;
        ctx.count(Feature::Glsl);
        if (vs && fs) {
            GLint ok = 0;
            prog = gl_.create_program();
            gl_.attach(prog, vs);
            gl_.attach(prog, fs);
            gl_.bind_attrib(prog, kTangentAttribute, "a_tangent");
            for (GLuint c = 0; c < 4; ++c) {
                const std::string name = "a_model" + std::to_string(c);
                gl_.bind_attrib(prog, kModelAttribute + c, name.c_str());
            }
            if (core_profile_) {
                gl_.bind_attrib(prog, kPositionAttribute, "a_position");
                gl_.bind_attrib(prog, kNormalAttribute, "a_normal");
                gl_.bind_attrib(prog, kUvAttribute, "a_uv");
                gl_.bind_attrib(prog, kUv1Attribute, "a_uv1");
                gl_.bind_attrib(prog, kColorAttribute, "a_color");
            }
            gl_.link(prog);
            gl_.program_iv(prog, GL_LINK_STATUS, &ok);
            if (!ok) {
                char buf[2048] = {};
                gl_.program_log(prog, sizeof buf, nullptr, buf);
                error = std::string("link: ") + buf;
                gl_.delete_program(prog);
                prog = 0;
            }
        }
        for (const GLuint sh : {vs, fs}) {
            if (sh) {
                gl_.delete_shader(sh);
            }
        }
        return prog;
    }

    // Lights and eye in the item's baked space, or in world space for an instanced run.
    void set_uniforms(TierContext& ctx, const TierItem& t, const Maps& m, const Program& p,
                      bool world = false) {
        const ObjectFrame of = world ? ObjectFrame{} : t.item.frame;
        const auto& lights = t.item.lights;
        const int n = std::min<int>(int(lights.size()), kMaxLights);
        if (int(lights.size()) > kMaxLights) {
            ctx.note("perpixel: " + std::to_string(lights.size()) +
                     " lights, only the first 8 are used");
        }
        glm::vec4 pos[kMaxLights], spot[kMaxLights], cone[kMaxLights];
        glm::vec3 colors[kMaxLights];
        for (int i = 0; i < n; ++i) {
            const LightDesc& l = t.frame.lights[lights[i]];
            pos[i] = l.kind == LightKind::Point
                         ? glm::vec4(glm::vec3(world_point_to_baked(of, l.position)), 1.0f)
                         : glm::vec4(glm::vec3(world_direction_to_baked(of, l.direction)), 0.0f);
            colors[i] = l.color * l.intensity;
            spot[i] = cone[i] = glm::vec4(0.0f);
            if (l.spot) {  // the axis is -direction
                spot[i] = glm::vec4(glm::vec3(world_direction_to_baked(of, -l.direction)), 1.0f);
                cone[i] = glm::vec4(glm::vec2(spot_scale_offset(*l.spot)), 0.0f, 0.0f);
            }
        }
        ctx.count(Feature::Glsl);
        if (n > 0) {
            gl_.uniform4fv(p.loc[kLight], n, glm::value_ptr(pos[0]));
            gl_.uniform3fv(p.loc[kLightColor], n, glm::value_ptr(colors[0]));
            gl_.uniform4fv(p.loc[kSpot], n, glm::value_ptr(spot[0]));
            gl_.uniform4fv(p.loc[kSpotCone], n, glm::value_ptr(cone[0]));
        }
        const glm::vec3 eye(world_point_to_baked(of, t.eye_world));
        gl_.uniform3fv(p.loc[kEye], 1, glm::value_ptr(eye));
        gl_.uniform3fv(p.loc[kDiffuseColor], 1, glm::value_ptr(t.desc.diffuse));
        gl_.uniform3fv(p.loc[kSpecularColor], 1, glm::value_ptr(t.desc.specular));
        gl_.uniform1f(p.loc[kShininess], float(sanitize_shininess(t.desc.shininess)));
        gl_.uniform1f(p.loc[kNormalScale], t.desc.normal_scale);
        const std::pair<Uniform, int> samplers[] = {{kDiffuseSampler, m.unit_diffuse},
                                                    {kNormalSampler, m.unit_normal},
                                                    {kSpecularSampler, m.unit_specular},
                                                    {kOcclusionSampler, m.unit_occlusion},
                                                    {kEmissiveSampler, m.unit_emissive}};
        for (const auto& [u, unit] : samplers) {
            if (unit >= 0) {
                gl_.uniform1i(p.loc[u], unit);
            }
        }
        gl_.uniform3fv(p.loc[kAmbientColor], 1, glm::value_ptr(t.frame.ambient));
        gl_.uniform3fv(p.loc[kEmissiveColor], 1, glm::value_ptr(t.desc.emissive));
        gl_.uniform1f(p.loc[kOcclusionStrength], t.desc.occlusion_strength);
        gl_.uniform1f(p.loc[kAlpha], t.desc.alpha);
        gl_.uniform1f(p.loc[kAlphaCutoff], t.desc.alpha_cutoff);
        glm::vec3 rows[2 * kMapCount];
        for (std::size_t k = 0; k < std::size_t(kMapCount); ++k) {
            const auto [r0, r1] = m.mapping[k]->rows();
            rows[2 * k] = glm::vec3(r0);
            rows[2 * k + 1] = glm::vec3(r1);
        }
        gl_.uniform3fv(p.loc[kTransforms], 2 * kMapCount, glm::value_ptr(rows[0]));
        if (m.environment) {
            set_environment(*ctx.environment, of, m, p);
        }
        const glm::mat4 view_proj(t.frame.camera.projection * t.frame.camera.view);
        if (world) {
            glUniformMatrix4fv(p.loc[kViewProj], 1, GL_FALSE, glm::value_ptr(view_proj));
        } else if (core_profile_) {
            const glm::mat4 mvp(glm::dmat4(view_proj) * t.item.model);
            glUniformMatrix4fv(p.loc[kMvp], 1, GL_FALSE, glm::value_ptr(mvp));
        }
    }

    // The environment's uniforms: baked directions into its frame (R, then its rotation).
    void set_environment(const FrameEnvironment& env, const ObjectFrame& of, const Maps& m,
                         const Program& p) {
        const glm::mat3 frame = env.from_world * glm::mat3(of.rotation);
        gl_.uniform3fv(p.loc[kSh], 9, glm::value_ptr(env.sh[0]));
        gl_.uniform1i(p.loc[kEnvSampler], m.unit_environment);
        gl_.uniform1f(p.loc[kEnvLast], env.last_level);
        gl_.uniform1f(p.loc[kEnvIntensity], env.intensity);
        glUniformMatrix3fv(p.loc[kEnvFrame], 1, GL_FALSE, glm::value_ptr(frame));
        gl_.uniform1f(p.loc[kEnvSize], env.size);
    }

    // Each map on its unit (maps_of), as set_uniforms told the samplers; unit 0 active after.
    void bind_textures(TierContext& ctx, const TierItem& t, const Maps& m) {
        const MaterialDesc& d = t.desc;
        // Upload first: an upload binds to the active unit and would replace a binding made
        // before it. A glTF material's ks was baked with its kd and waits, held (16.8 MB at
        // 2048^2), for its own upload: compressed, its texture is a third of that, so it goes up
        // before the normal map is decoded; uncompressed, its texture (with mips) is more than its
        // pixels, and it goes up after.
        const GLuint kd = m.diffuse ? ctx.diffuse_texture(t.gl, d, false) : 0;
        auto specular = [&] {
            return m.specular ? ctx.color_texture(t.gl.specular_tex, d.specular_texture,
                                                  d.specular_uv, ctx.srgb_maps(d))
                              : 0;
        };
        const GLuint ks_early = ctx.compress ? specular() : 0;
        const GLuint normal = m.normal ? ctx.normal_texture(t.gl, d, ctx.compress_normals) : 0;
        const std::pair<int, GLuint> bound[] = {
            {m.unit_diffuse, kd},
            {m.unit_normal, normal},
            {m.unit_specular, ctx.compress ? ks_early : specular()},
            {m.unit_occlusion, m.occlusion ? ctx.color_texture(t.gl.occlusion_tex,
                                                               d.occlusion_texture, d.occlusion_uv)
                                           : 0},
            {m.unit_emissive, m.emissive ? ctx.emissive_map(t.gl, d) : 0}};
        for (const auto& [unit, tex] : bound) {
            if (unit >= 0) {
                ctx.active_texture(unit);
                glBindTexture(GL_TEXTURE_2D, tex);
            }
        }
        if (m.environment) {
            ctx.active_texture(m.unit_environment);
            glBindTexture(GL_TEXTURE_CUBE_MAP, ctx.environment->texture);
            ++ctx.stats->environment_items;
        }
        ctx.active_texture(0);
    }

    // `instances` > 0: an instanced draw, the model matrices at `models` (offset or address).
    // `uv1`: a map reads TEXCOORD_1 (client unit 1's coordinates on a compatibility profile).
    void draw_arrays(TierContext& ctx, const MeshArrays& a, bool uv1,
                     const InstanceArray* models = nullptr, std::size_t instances = 0) {
        if (core_profile_) {
            bind_core_arrays(ctx, a, uv1);
            draw(ctx, a, uv1, models, instances);
            return;
        }
        ctx.bind_array_buffer(a.vertex_buffer);
        glEnableClientState(GL_NORMAL_ARRAY);
        glNormalPointer(GL_FLOAT, 0, a.normals);
        if (a.uvs) {
            glEnableClientState(GL_TEXTURE_COORD_ARRAY);
            glTexCoordPointer(2, GL_FLOAT, 0, a.uvs);
        }
        if (uv1) {
            ctx.client_active_texture(1);
            glEnableClientState(GL_TEXTURE_COORD_ARRAY);
            glTexCoordPointer(2, GL_FLOAT, 0, a.uvs1);
        }
        if (a.colors) {
            glEnableClientState(GL_COLOR_ARRAY);
            glColorPointer(4, GL_FLOAT, 0, a.colors);
        }
        ctx.count(Feature::Glsl);
        gl_.enable_attrib(kTangentAttribute);
        gl_.attrib_pointer(kTangentAttribute, 4, GL_FLOAT, GL_FALSE, 0, a.tangents);
        draw(ctx, a, uv1, models, instances);
        gl_.disable_attrib(kTangentAttribute);
        if (a.colors) {
            glDisableClientState(GL_COLOR_ARRAY);
        }
        if (uv1) {
            glDisableClientState(GL_TEXTURE_COORD_ARRAY);
            ctx.client_active_texture(0);
        }
        if (a.uvs) {
            glDisableClientState(GL_TEXTURE_COORD_ARRAY);
        }
        glDisableClientState(GL_NORMAL_ARRAY);
    }

    // The draw: one item, or `instances` with a model matrix each (attributes 8-11, divisor 1,
    // switched off again after it).
    void draw(TierContext& ctx, const MeshArrays& a, bool uv1, const InstanceArray* models,
              std::size_t instances) {
        const std::size_t client = a.client_bytes(true, a.uvs != nullptr, true, uv1, true);
        if (instances == 0) {
            ctx.draw_triangles(a, client);
            return;
        }
        ctx.count(Feature::Instancing);
        ctx.bind_array_buffer(models->buffer);
        const auto* base = static_cast<const char*>(models->data);
        for (GLuint c = 0; c < 4; ++c) {
            glVertexAttribPointer(kModelAttribute + c, 4, GL_FLOAT, GL_FALSE, 16 * sizeof(float),
                                  base + c * 4 * sizeof(float));
            glVertexAttribDivisor(kModelAttribute + c, 1);
            glEnableVertexAttribArray(kModelAttribute + c);
        }
        ctx.draw_instanced(a, GLsizei(instances),
                           client + (a.in_buffers() ? 0 : instances * 16 * sizeof(float)));
        for (GLuint c = 0; c < 4; ++c) {
            glVertexAttribDivisor(kModelAttribute + c, 0);
            glDisableVertexAttribArray(kModelAttribute + c);
        }
    }

    // Core profile: the same attributes as generic arrays of our vertex array object, from the
    // mesh's buffers (the tier is unavailable on a core profile without them).
    void bind_core_arrays(TierContext& ctx, const MeshArrays& a, bool uv1) {
        if (!vao_) {
            glGenVertexArrays(1, &vao_);
        }
        ctx.bind_vertex_array(vao_);
        ctx.bind_array_buffer(a.vertex_buffer);
        struct Attribute {
            GLuint location;
            int components;
            const void* data;  // an offset (positions: 0)
            bool present;
        };
        const Attribute attributes[] = {{kPositionAttribute, 3, a.positions, true},
                                        {kNormalAttribute, 3, a.normals, true},
                                        {kUvAttribute, 2, a.uvs, a.uvs != nullptr},
                                        {kUv1Attribute, 2, a.uvs1, uv1},
                                        {kColorAttribute, 4, a.colors, a.colors != nullptr},
                                        {kTangentAttribute, 4, a.tangents, true}};
        ctx.count(Feature::Glsl);
        for (const Attribute& at : attributes) {
            if (!at.present) {
                glDisableVertexAttribArray(at.location);  // its constant value (0, 0, 0, 1)
                continue;
            }
            glVertexAttribPointer(at.location, at.components, GL_FLOAT, GL_FALSE, 0, at.data);
            glEnableVertexAttribArray(at.location);
        }
    }

    GlslApi gl_;
    bool core_profile_ = false;
    bool shader_lod_ = false;
    struct Instances {
        GLuint buffer = 0;
        std::vector<float> data;  // as last written
    };
    std::vector<Instances> instances_;  // by run index within the frame
    std::size_t run_index_ = 0;
    std::vector<float> scratch_;
    GLuint vao_ = 0;                             // core profiles
    GLuint current_ = 0;                         // the program bound now (0 between frames)
    std::map<std::uint64_t, Program> programs_;  // by variant key
    std::set<std::uint64_t> failed_;
};

}  // namespace

std::unique_ptr<TierModule> make_perpixel_tier(const Capabilities& active) {
    return std::make_unique<PerPixelTier>(active.gl_version >= GlVersion{2, 0}, active.core_profile,
                                          active.has(Feature::ShaderTextureLod) &&
                                              active.extensions.has("GL_ARB_shader_texture_lod"));
}

}  // namespace tangent
