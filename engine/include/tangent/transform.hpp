#pragma once
// Moving lights into an object's space, exactly, whatever the node's transform does.
//
// A world matrix W = [A | t] is split as A = s R P': R orthogonal (a reflection when det A < 0),
// P' symmetric positive definite with det 1 (the non-uniform stretch and shear), s > 0 the uniform
// scale. The light-vector kernel works in the "baked" space x_B = P' x_object = R^T (x_world - t) /
// s:
//  - a node's vertex streams are baked with P' once (and again only if its stretch changes; for a
//    uniform scale P' = I and the mesh is used as is), with T by P', N by P'^-1, w unchanged;
//  - each frame the light and eye go into baked space in double precision, relative to the object
//    (so a scene 1e6 units from the origin loses nothing), and without s (so scales of 1e-20 or
//    1e20 never overflow float maths).
// Tangent-space vectors computed there equal those from world-space frames (T_w = normalize(A T),
// N_w = normalize(A^-T N), B_w = cross(N_w, T_w) w sign(det A)) up to the positive factor 1/s.
#include <tangent/mesh.hpp>

#include <glm/glm.hpp>

namespace tangent {

struct ObjectFrame {
    glm::dmat3 rotation{1.0};  // R, det +1 or -1
    glm::dmat3 stretch{1.0};   // P', symmetric positive definite, det 1
    double scale = 1.0;        // s
    glm::dvec3 translation{0.0};
    bool mirrored = false;  // det A < 0: reverse the winding (glFrontFace) when drawing
    bool uniform = true;    // P' == I within 1e-9: the mesh needs no baking
    bool singular = false;  // A not invertible (a zero scale): nothing to light or draw
};

ObjectFrame decompose_world(const glm::dmat4& world);

// World point (light or eye position) into baked space: R^T (p - t) / s.
glm::dvec3 world_point_to_baked(const ObjectFrame& f, glm::dvec3 world_point);
// World direction (towards a directional light) into baked space: R^T d, renormalized. Baked space
// is an orthogonal image of world space up to scale, so directions keep their angles.
glm::dvec3 world_direction_to_baked(const ObjectFrame& f, glm::dvec3 world_direction);

// The mesh in baked space: positions P' p, tangents P' T made perpendicular to the new normal
// P'^-1 N, both unit, w unchanged. Frames stay orthonormal.
Mesh bake_stretch(const Mesh& mesh, const glm::dmat3& stretch);

// Inverse-transpose of W's linear part with the sign of det kept (so mirrored normals still point
// out), rescaled so its largest element is 1: finite for scales from 1e-30 to 1e30.
glm::dmat3 normal_matrix(const glm::dmat4& world);

// Handedness of a frame after W: w sign(det A).
inline float world_handedness(float w, const glm::dmat4& world) {
    return glm::determinant(glm::dmat3(world)) < 0.0 ? -w : w;
}

}  // namespace tangent
