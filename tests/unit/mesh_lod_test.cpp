// Levels of detail (tangent/mesh_lod.hpp): what build_lods makes of a mesh, how far an item's level
// strays at most, and which level a camera picks.
#include <tangent/frame_prep.hpp>
#include <tangent/mesh_lod.hpp>

#include "core/subdivide.hpp"
#include "core/surface_distance.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

tangent::CameraDesc perspective(double fovy, double distance) {
    tangent::CameraDesc c;
    c.view = glm::lookAt(glm::dvec3(0.0, 0.0, distance), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    c.projection = glm::perspective(fovy, 16.0 / 9.0, 0.1, 1000.0);
    return c;
}

// The largest distance from the unit sphere of any point of the level's triangles, sampled on a
// barycentric grid (its vertices lie on the sphere; its flat faces cut inside it).
double deviation_from_unit_sphere(const tangent::Mesh& m, const std::vector<std::uint32_t>& lod) {
    double worst = 0.0;
    for (std::size_t t = 0; t + 2 < lod.size(); t += 3) {
        const glm::dvec3 a(m.positions[lod[t]]), b(m.positions[lod[t + 1]]),
            c(m.positions[lod[t + 2]]);
        for (int i = 0; i <= 8; ++i) {
            for (int j = 0; i + j <= 8; ++j) {
                const glm::dvec3 p = a + (b - a) * (i / 8.0) + (c - a) * (j / 8.0);
                worst = std::max(worst, std::abs(1.0 - glm::length(p)));
            }
        }
    }
    return worst;
}

}  // namespace

TEST(MeshLodTest, ASphereGetsCoarserLevelsWithinTheirBudget) {
    const auto p = tangent::prepare_mesh(tangent::make_uv_sphere(1.0f, 24, 12));
    const tangent::Mesh& m = p->mesh;
    const std::vector<tangent::MeshLod> lods = tangent::build_lods(m);
    ASSERT_FALSE(lods.empty());
    const tangent::LodDesc desc;
    std::size_t previous = m.indices.size(), total = 0;
    double previous_error = 0.0;
    for (const tangent::MeshLod& l : lods) {
        ASSERT_EQ(l.indices.size() % 3, 0u);
        EXPECT_LE(double(l.indices.size()), desc.ratio * double(previous));
        EXPECT_GT(l.error, previous_error);
        for (const std::uint32_t i : l.indices) {
            ASSERT_LT(i, m.positions.size());
        }
        // The measured error bounds what the level's faces do (against the true sphere, less the
        // full mesh's own sag below it), to within what sampling at 4 points a face can miss.
        const double real = deviation_from_unit_sphere(m, l.indices);
        const double full_sag = deviation_from_unit_sphere(m, m.indices);
        EXPECT_LE(real - full_sag, 1.1 * l.error) << l.indices.size() / 3 << " triangles";
        EXPECT_GE(real + full_sag, l.error) << l.indices.size() / 3 << " triangles";
        previous = l.indices.size();
        previous_error = l.error;
        total += l.indices.size();
    }
    EXPECT_LE(double(total), desc.max_index_fraction * double(m.indices.size()));
    EXPECT_LE(lods.size(), std::size_t(tangent::kMaxLodLevels));
}

TEST(MeshLodTest, SmallBrokenOrUnsimplifiableMeshesGetNoLevels) {
    EXPECT_TRUE(tangent::build_lods(tangent::make_cube(1.0f)).empty());  // 12 triangles
    tangent::Mesh nan = tangent::make_uv_sphere(1.0f, 24, 12);
    nan.positions[5].y = std::numeric_limits<float>::quiet_NaN();
    EXPECT_TRUE(tangent::build_lods(nan).empty());
    tangent::Mesh coloured = tangent::make_uv_sphere(1.0f, 24, 12);
    EXPECT_FALSE(tangent::build_lods(coloured).empty());
    coloured.colors.assign(coloured.positions.size(), glm::vec4(1.0f));
    EXPECT_TRUE(tangent::build_lods(coloured).empty());
    // A flat 32x32 grid loses its inside at no error, its border kept (128 edges).
    const auto plane = tangent::build_lods(tangent::make_plane(2.0f, 32));
    ASSERT_FALSE(plane.empty());
    EXPECT_LE(plane.back().indices.size() / 3, 400u);
    for (const tangent::MeshLod& l : plane) {
        EXPECT_LE(l.error, 1e-5);
    }
    EXPECT_TRUE(tangent::build_lods(tangent::Mesh{}).empty());
}

TEST(MeshLodTest, PointTriangleDistanceInEveryRegion) {
    const glm::dvec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
    using tangent::point_triangle_distance;
    EXPECT_DOUBLE_EQ(point_triangle_distance({0.5, 0.5, 3}, a, b, c), 3.0);           // the face
    EXPECT_DOUBLE_EQ(point_triangle_distance({-1, -1, 0}, a, b, c), std::sqrt(2.0));  // vertex a
    EXPECT_DOUBLE_EQ(point_triangle_distance({3, -1, 0}, a, b, c), std::sqrt(2.0));   // vertex b
    EXPECT_DOUBLE_EQ(point_triangle_distance({1, -2, 0}, a, b, c), 2.0);              // edge ab
    EXPECT_DOUBLE_EQ(point_triangle_distance({-3, 1, 0}, a, b, c), 3.0);              // edge ac
    EXPECT_NEAR(point_triangle_distance({2, 2, 0}, a, b, c), std::sqrt(2.0), 1e-12);  // edge bc
    EXPECT_DOUBLE_EQ(point_triangle_distance({5, 0, 0}, a, a, a), 5.0);               // degenerate
}

TEST(MeshLodTest, TheGridFindsTheNearestTriangleAsABruteForceDoes) {
    const tangent::Mesh m = tangent::make_torus(1.0f, 0.3f, 24, 12);
    const tangent::TriangleGrid grid(m.positions, m.indices);
    for (int k = 0; k < 200; ++k) {
        const glm::dvec3 p(std::sin(k * 1.7) * 2.0, std::cos(k * 0.9) * 0.8, std::sin(k * 0.37));
        double brute = 1e300;
        for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
            brute = std::min(
                brute, tangent::point_triangle_distance(p, glm::dvec3(m.positions[m.indices[t]]),
                                                        glm::dvec3(m.positions[m.indices[t + 1]]),
                                                        glm::dvec3(m.positions[m.indices[t + 2]])));
        }
        ASSERT_NEAR(grid.distance(p, 1e300), brute, 1e-12) << k;
        ASSERT_EQ(grid.distance(p, 0.05), std::min(brute, 0.05)) << k;
        // Asked for no more than a point within `enough`: the exact distance beyond it, and some
        // triangle's distance at most `enough` within it.
        const double got = grid.distance(p, 1e300, 0.2);
        if (brute > 0.2) {
            ASSERT_NEAR(got, brute, 1e-12) << k;
        } else {
            ASSERT_LE(got, 0.2) << k;
            ASSERT_GE(got, brute - 1e-12) << k;
        }
    }
}

// The Hausdorff measure stops each point's search at the worst distance so far (it cannot raise the
// maximum); that changes nothing in the result, which equals the brute-force two-sided measure.
TEST(MeshLodTest, TheSampledHausdorffDistanceIsTheBruteForceOne) {
    const tangent::Mesh m = tangent::make_torus(1.0f, 0.3f, 24, 12);
    const std::vector<tangent::MeshLod> lods = tangent::build_lods(m);
    ASSERT_FALSE(lods.empty());
    const std::vector<std::uint32_t>& coarse = lods.back().indices;
    const auto nearest = [&](const glm::dvec3& p, const std::vector<std::uint32_t>& list) {
        double best = 1e300;
        for (std::size_t t = 0; t + 2 < list.size(); t += 3) {
            best = std::min(best,
                            tangent::point_triangle_distance(p, glm::dvec3(m.positions[list[t]]),
                                                             glm::dvec3(m.positions[list[t + 1]]),
                                                             glm::dvec3(m.positions[list[t + 2]])));
        }
        return best;
    };
    double brute = 0.0;
    for (const std::uint32_t i : m.indices) {
        brute = std::max(brute, nearest(glm::dvec3(m.positions[i]), coarse));
    }
    for (std::size_t t = 0; t + 2 < coarse.size(); t += 3) {
        const glm::dvec3 p(m.positions[coarse[t]]), q(m.positions[coarse[t + 1]]),
            r(m.positions[coarse[t + 2]]);
        for (const glm::dvec3& s :
             {(p + q + r) / 3.0, (p + q) * 0.5, (q + r) * 0.5, (r + p) * 0.5}) {
            brute = std::max(brute, nearest(s, m.indices));
        }
    }
    ASSERT_GT(brute, 0.01);
    EXPECT_DOUBLE_EQ(lods.back().error, brute);
    EXPECT_NEAR(tangent::sampled_hausdorff(m.positions, m.indices, coarse, 1e300), brute, 1e-12);
    EXPECT_EQ(tangent::sampled_hausdorff(m.positions, m.indices, coarse, 0.5 * brute), 0.5 * brute);
}

// A simplified level can fold a triangle over; back-face culling would show it as a hole, so no
// level keeps one (the 24x12 sphere's 126-triangle level had two, and the torus's 230 two).
TEST(MeshLodTest, NoLevelFoldsATriangleOver) {
    for (const tangent::Mesh& m :
         {tangent::prepare_mesh(tangent::make_uv_sphere(1.0f, 24, 12))->mesh,
          tangent::prepare_mesh(tangent::make_uv_sphere(1.0f, 64, 32))->mesh,
          tangent::make_torus(1.0f, 0.3f, 48, 24)}) {
        const std::vector<tangent::MeshLod> lods = tangent::build_lods(m);
        ASSERT_FALSE(lods.empty());
        for (const tangent::MeshLod& l : lods) {
            for (std::size_t t = 0; t + 2 < l.indices.size(); t += 3) {
                const glm::dvec3 a(m.positions[l.indices[t]]), b(m.positions[l.indices[t + 1]]),
                    c(m.positions[l.indices[t + 2]]);
                const glm::dvec3 face = glm::normalize(glm::cross(b - a, c - a));
                const glm::dvec3 n = glm::normalize(glm::dvec3(m.normals[l.indices[t]]) +
                                                    glm::dvec3(m.normals[l.indices[t + 1]]) +
                                                    glm::dvec3(m.normals[l.indices[t + 2]]));
                ASSERT_GE(glm::dot(face, n), -0.1)
                    << m.triangle_count() << " triangles, level of " << l.indices.size() / 3;
            }
        }
    }
}

TEST(MeshLodTest, PixelsPerUnitFollowTheCameraAndTheScale) {
    const double fovy = 0.6;
    const tangent::CameraDesc cam = perspective(fovy, 10.0);
    const double px = tangent::lod_pixels_per_unit(glm::dmat4(1.0), glm::dvec3(0.0), 1.0, cam, 720);
    // At the sphere's nearest depth, 9: 720 / (2 * 9 * tan(0.3)).
    EXPECT_NEAR(px, 720.0 / (2.0 * 9.0 * std::tan(0.5 * fovy)), 1e-9);
    const glm::dmat4 twice = glm::scale(glm::dmat4(1.0), glm::dvec3(2.0));
    // Twice the size: twice the pixels per mesh unit, and nearer (depth 8).
    EXPECT_NEAR(tangent::lod_pixels_per_unit(twice, glm::dvec3(0.0), 1.0, cam, 720),
                2.0 * 720.0 / (2.0 * 8.0 * std::tan(0.5 * fovy)), 1e-9);
    // The camera inside the bounds, a degenerate view or matrix: only the full mesh.
    EXPECT_EQ(tangent::lod_pixels_per_unit(glm::dmat4(1.0), glm::dvec3(0.0), 20.0, cam, 720), 0.0);
    EXPECT_EQ(tangent::lod_pixels_per_unit(glm::dmat4(1.0), glm::dvec3(0.0), 1.0, cam, 0), 0.0);
    EXPECT_EQ(tangent::lod_pixels_per_unit(glm::dmat4(0.0), glm::dvec3(0.0), 1.0, cam, 720), 0.0);
    glm::dmat4 nan(1.0);
    nan[3][0] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(tangent::lod_pixels_per_unit(nan, glm::dvec3(0.0), 1.0, cam, 720), 0.0);
    // Orthographic: the same at any distance.
    tangent::CameraDesc ortho = cam;
    ortho.projection = glm::ortho(-8.0, 8.0, -4.5, 4.5, 0.1, 100.0);
    EXPECT_NEAR(tangent::lod_pixels_per_unit(glm::dmat4(1.0), glm::dvec3(0.0), 1.0, ortho, 720),
                720.0 / 9.0, 1e-9);
}

TEST(MeshLodTest, TheCoarsestLevelWithinThePixelBoundIsChosen) {
    std::vector<tangent::MeshLod> lods(3);
    lods[0].error = 0.01;
    lods[1].error = 0.05;
    lods[2].error = 0.2;
    EXPECT_EQ(tangent::select_lod(lods, 1000.0, 0.5), 0);  // 10 px even at the finest
    EXPECT_EQ(tangent::select_lod(lods, 50.0, 0.5), 1);    // 0.5 px: just within
    EXPECT_EQ(tangent::select_lod(lods, 9.0, 0.5), 2);     // 0.45 px
    EXPECT_EQ(tangent::select_lod(lods, 2.0, 0.5), 3);     // 0.4 px at the coarsest
    EXPECT_EQ(tangent::select_lod(lods, 2.0, 0.0), 0);     // levels off
    EXPECT_EQ(tangent::select_lod(lods, 0.0, 0.5), 0);     // no pixel scale: full mesh
    EXPECT_EQ(tangent::select_lod({}, 2.0, 0.5), 0);
}

// dot3's rule for levels: the eye and every point light reaching the item at least 10 bounding
// radii away, and no spot reaching it; a light that does not reach the item does not count.
TEST(MeshLodTest, VertexLightingAllowsALevelOnlyWhereTheLightsAndTheEyeAreFar) {
    using tangent::LightDesc;
    const glm::dvec3 centre(1.0, 2.0, 3.0), far_eye = centre + glm::dvec3(0.0, 0.0, 10.0);
    const double r = 1.0;
    LightDesc point;
    point.position = centre + glm::dvec3(10.0, 0.0, 0.0);
    LightDesc near_point = point;
    near_point.position = centre + glm::dvec3(9.9, 0.0, 0.0);
    LightDesc directional;
    directional.kind = tangent::LightKind::Directional;
    directional.position = centre;  // not read
    LightDesc spot = point;
    spot.position = centre + glm::dvec3(0.0, 1000.0, 0.0);
    spot.spot = tangent::SpotCone{};
    const std::uint32_t every[] = {0, 1, 2};
    const std::span<const std::uint32_t> all(every);
    const auto allows = [&](std::vector<LightDesc> lights, std::span<const std::uint32_t> reaching,
                            glm::dvec3 eye, double radius) {
        return tangent::vertex_lighting_allows_lod(
            centre, radius, eye, lights, reaching.first(std::min(reaching.size(), lights.size())));
    };
    EXPECT_TRUE(allows({}, all, far_eye, r));
    EXPECT_TRUE(allows({point, directional}, all, far_eye, r));
    EXPECT_FALSE(allows({point}, all, centre + glm::dvec3(0.0, 0.0, 9.9), r));  // the eye
    EXPECT_FALSE(allows({point, near_point}, all, far_eye, r));
    EXPECT_TRUE(allows({point, near_point}, all, far_eye, 0.98));
    EXPECT_FALSE(allows({spot}, all, far_eye, r));
    EXPECT_FALSE(allows({point}, all, far_eye, std::numeric_limits<double>::infinity()));
    // Only the lights that reach it: not the near one, nor the spot.
    const std::uint32_t first_only[] = {0};
    const std::span<const std::uint32_t> some(first_only);
    EXPECT_TRUE(allows({point, near_point, spot}, some, far_eye, r));
    EXPECT_FALSE(allows({near_point, point}, some, far_eye, r));
    // An index past the lights names none.
    const std::uint32_t past[] = {5};
    EXPECT_TRUE(tangent::vertex_lighting_allows_lod(centre, r, far_eye,
                                                    std::vector<LightDesc>{near_point}, past));
}

// Authored levels (prepare_mesh_with_lods): each level's vertices after the full mesh's, its
// triangles offset to them, the light vectors' vertices covering them; build_lods measures them as
// it measures simplified ones and keeps those that are coarser than the one before.
TEST(MeshLodTest, AuthoredLevelsAreAppendedAndMeasured) {
    const tangent::Mesh full = tangent::make_uv_sphere(1.0f, 24, 12);
    std::vector<tangent::Mesh> levels = {tangent::make_uv_sphere(1.0f, 12, 6),
                                         tangent::make_uv_sphere(1.0f, 12, 6),  // not coarser
                                         tangent::make_uv_sphere(1.0f, 6, 3)};
    const auto p = tangent::prepare_mesh_with_lods(full, levels, "sphere");
    const tangent::Mesh& m = p->mesh;
    EXPECT_TRUE(p->warnings.empty());
    ASSERT_EQ(m.lods.size(), 3u);
    std::size_t at = full.positions.size();
    for (std::size_t k = 0; k < levels.size(); ++k) {
        const tangent::Mesh alone = tangent::prepare_mesh(levels[k])->mesh;  // as it is prepared
        ASSERT_EQ(m.lods[k].size(), levels[k].indices.size());
        for (std::size_t i = 0; i < m.lods[k].size(); ++i) {
            ASSERT_EQ(m.lods[k][i], at + levels[k].indices[i]);
        }
        for (std::size_t v = 0; v < levels[k].positions.size(); ++v) {
            ASSERT_EQ(m.positions[at + v], levels[k].positions[v]);
            ASSERT_EQ(m.uvs[at + v], levels[k].uvs[v]);
            ASSERT_EQ(m.normals[at + v], alone.normals[v]);
            ASSERT_EQ(m.tangents[at + v], alone.tangents[v]);
        }
        at += levels[k].positions.size();
    }
    EXPECT_EQ(m.positions.size(), at);
    EXPECT_EQ(m.normals.size(), at);
    EXPECT_EQ(m.indices, full.indices);
    // The light vectors' vertices: those the full mesh's triangles and the levels' use.
    std::vector<std::uint32_t> used = m.indices;
    for (const auto& l : m.lods) {
        used.insert(used.end(), l.begin(), l.end());
    }
    EXPECT_EQ(p->referenced, tangent::referenced_ranges(used, m.positions.size()));
    EXPECT_NE(p->referenced, tangent::referenced_ranges(m.indices, m.positions.size()));
    EXPECT_GT(p->referenced.back().end, full.positions.size() + levels[0].positions.size());
    const std::vector<tangent::MeshLod> lods = tangent::build_lods(m);
    ASSERT_EQ(lods.size(), 2u);  // the second 12-segment sphere is no coarser than the first
    EXPECT_EQ(lods[0].indices, m.lods[0]);
    EXPECT_EQ(lods[1].indices, m.lods[2]);
    for (const tangent::MeshLod& l : lods) {
        EXPECT_EQ(l.error, tangent::sampled_hausdorff(m.positions, m.indices, l.indices, 0.5));
    }
    EXPECT_NEAR(lods[0].error, 0.065, 0.001);  // the 12-segment sphere's flat faces
    EXPECT_GT(lods[1].error, lods[0].error);
    // The levels are the author's even with colours (simplified ones are not made then).
    tangent::Mesh coloured = full;
    coloured.colors.assign(coloured.positions.size(), glm::vec4(0.5f));
    const auto c = tangent::prepare_mesh_with_lods(coloured, {levels[0]}, "coloured");
    EXPECT_EQ(tangent::build_lods(c->mesh).size(), 1u);
}

// What the full mesh has and a level lacks is filled, what only the level has is dropped; a bad
// level says what was wrong with it; levels over vertices that flat normals split are dropped.
TEST(MeshLodTest, AuthoredLevelsKeepTheFullMeshsAttributesAndSayWhatWasWrong) {
    tangent::Mesh full = tangent::make_uv_sphere(1.0f, 24, 12);
    full.uvs1 = full.uvs;
    full.colors.assign(full.positions.size(), glm::vec4(0.25f));
    tangent::Mesh level = tangent::make_uv_sphere(1.0f, 12, 6);
    tangent::Mesh broken = tangent::make_uv_sphere(1.0f, 6, 3);
    broken.indices[3] = 100000;  // one triangle out of range
    tangent::Mesh empty;
    const auto p = tangent::prepare_mesh_with_lods(full, {level, broken, empty}, "asset");
    const tangent::Mesh& m = p->mesh;
    const std::size_t n = m.positions.size();
    EXPECT_EQ(m.uvs1.size(), n);
    EXPECT_EQ(m.colors.size(), n);
    EXPECT_EQ(m.uvs1[full.positions.size()], glm::vec2(0.0f));
    EXPECT_EQ(m.colors[full.positions.size()], glm::vec4(1.0f));
    ASSERT_EQ(m.lods.size(), 2u);
    EXPECT_EQ(m.lods[1].size(), broken.indices.size() - 3);
    ASSERT_EQ(p->warnings.size(), 2u);
    EXPECT_EQ(p->warnings[0],
              "asset level of detail 2: dropped 1 triangle(s) with out-of-range "
              "indices");
    EXPECT_EQ(p->warnings[1], "asset level of detail 3: no triangle, left out");
    // Only the level has colours: dropped, the mesh stays without.
    tangent::Mesh bare = tangent::make_uv_sphere(1.0f, 24, 12);
    level.colors.assign(level.positions.size(), glm::vec4(1.0f));
    EXPECT_TRUE(tangent::prepare_mesh_with_lods(bare, {level}, "bare")->mesh.colors.empty());
    // A mesh handed to prepare_mesh with levels but no normals (flat ones split its vertices) or
    // no tangents (generated ones split them at mirrored seams): the levels go, said.
    const std::pair<void (*)(tangent::Mesh&), const char*> missing[] = {
        {[](tangent::Mesh& m) { m.normals.clear(); }, "dropped: it has no normals"},
        {[](tangent::Mesh& m) { m.tangents.clear(); }, "dropped: it has no tangents"}};
    for (const auto& [strip, why] : missing) {
        tangent::Mesh stripped = tangent::prepare_mesh_with_lods(bare, {level}, "x")->mesh;
        strip(stripped);
        const auto q = tangent::prepare_mesh(stripped, "stripped");
        EXPECT_TRUE(q->mesh.lods.empty()) << why;
        ASSERT_EQ(q->warnings.size(), 1u) << why;
        EXPECT_NE(q->warnings[0].find(std::string("levels of detail were ") + why),
                  std::string::npos)
            << q->warnings[0];
    }
    // With both, a prepared mesh prepared again keeps its levels.
    const auto again = tangent::prepare_mesh(tangent::prepare_mesh_with_lods(bare, {level})->mesh);
    EXPECT_EQ(again->mesh.lods.size(), 1u);
    EXPECT_TRUE(again->warnings.empty());
}

// Midpoint subdivision: four triangles for one per level, each edge split once (a quad's shared
// diagonal gives one midpoint), the attributes interpolated, the original vertices first.
TEST(SubdivideTest, EachLevelSplitsEveryTriangleInFourSharingEdgeMidpoints) {
    const tangent::Mesh quad = tangent::make_plane(2.0f, 1);
    ASSERT_EQ(quad.triangle_count(), 2u);
    const tangent::Mesh one = tangent::subdivide_mesh(quad, 1);
    EXPECT_EQ(one.triangle_count(), 8u);
    EXPECT_EQ(one.vertex_count(), 4u + 5u);  // 4 sides and the diagonal
    for (std::size_t v = 0; v < quad.vertex_count(); ++v) {
        EXPECT_EQ(one.positions[v], quad.positions[v]);
    }
    for (std::size_t v = 4; v < one.vertex_count(); ++v) {
        EXPECT_NEAR(glm::length(one.normals[v]), 1.0f, 1e-6f);
        EXPECT_NEAR(one.positions[v].x * 0.5f + 0.5f, one.uvs[v].x, 1e-6f);  // u = +X
    }
    EXPECT_EQ(tangent::subdivide_mesh(quad, 3).triangle_count(), 2u * 64u);
    EXPECT_NEAR(tangent::longest_edge(quad), 2.0 * std::sqrt(2.0), 1e-6);
    EXPECT_NEAR(tangent::longest_edge(one), std::sqrt(2.0), 1e-6);
    // The bound: far lights and eyes need nothing; a near one halves the spread per level.
    EXPECT_EQ(tangent::subdivision_levels(tangent::half_vector_spread(0.1, 100.0, 100.0), 2), 0);
    EXPECT_EQ(tangent::subdivision_levels(0.35, 2), 1);
    EXPECT_EQ(tangent::subdivision_levels(3.0, 2), tangent::kMaxSubdivisionLevels);
    EXPECT_EQ(tangent::subdivision_levels(3.0, 60000), 0);  // over the triangle budget
}
