include(GoogleTest)

# Unit tests: pure CPU, no GL context ("FooTest").
add_executable(tangent-unit-tests
    unit/capabilities_test.cpp
    unit/mesh_lod_test.cpp
    unit/screen_rect_test.cpp
    unit/mask_test.cpp
    unit/tier_test.cpp
    unit/accuracy_test.cpp
    unit/demo_options_test.cpp
    unit/mesh_test.cpp
    unit/tangent_frames_test.cpp
    unit/lighting_test.cpp
    unit/light_vectors_test.cpp
    unit/pbr_test.cpp
    unit/map_image_test.cpp
    unit/frame_reference_test.cpp
    unit/animation_test.cpp
    unit/texture_math_test.cpp
    unit/transform_test.cpp
    unit/property_test.cpp
    unit/scene_test.cpp
    unit/gltf_test.cpp
    unit/bad_input_test.cpp
    unit/untrusted_gltf_test.cpp
    unit/environment_test.cpp
    unit/material_file_test.cpp
    unit/orbit_camera_test.cpp
    unit/workarounds_test.cpp
)
target_link_libraries(tangent-unit-tests PRIVATE Tangent::engine tangent_demo_options Tangent::dep_oiio
                                                 TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
                                                 GTest::gtest_main tangent_warnings)
target_include_directories(tangent-unit-tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_compile_definitions(tangent-unit-tests PRIVATE TANGENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tangent-unit-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

if(NOT TANGENT_SANITIZE)
    # GL tests: a headless EGL context on Mesa llvmpipe ("FooGLTest"). Never skipped: a missing
    # context is a failure.
    add_executable(tangent-gl-tests
        gl/probe_gl_test.cpp
        gl/demo_gl_test.cpp
        gl/renderer_gl_test.cpp
        gl/fallback_matrix_gl_test.cpp
        gl/gltf_gl_test.cpp
        gl/accuracy_gl_test.cpp
        gl/soak_gl_test.cpp
        gl/panel_gl_test.cpp
        gl/lifetime_gl_test.cpp
        gl/host_gl_test.cpp
        gl/matrix_gl_test.cpp
        gl/scale_gl_test.cpp
        gl/pbr_gl_test.cpp
        gl/texture_mapping_gl_test.cpp
        gl/alpha_blend_gl_test.cpp
        gl/test_assets_gl_test.cpp
        gl/environment_gl_test.cpp
        gl/tier_parity_gl_test.cpp
        gl/colour_gl_test.cpp
        gl/packed_gltf_gl_test.cpp
    )
    target_link_libraries(tangent-gl-tests PRIVATE Tangent::engine GTest::gtest_main Tangent::dep_epoxy Tangent::dep_oiio Tangent::dep_imgui
                                                   nlohmann_json::nlohmann_json tangent_warnings)
    target_compile_definitions(tangent-gl-tests PRIVATE
        TANGENT_BIN_DIR="${TANGENT_BIN_DIR}" TANGENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(tangent-gl-tests tangent-glinfo tangent-demo tangent-shots tangent-accuracy tangent-matrix
                     tangent-make-asset tangent-make-test-assets tangent-lean-host)
    gtest_discover_tests(tangent-gl-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl)

    # Window tests need an X server: ctest runs them inside xvfb-run.
    add_executable(tangent-window-tests gl/window_gl_test.cpp)
    target_link_libraries(tangent-window-tests PRIVATE Tangent::engine GTest::gtest_main Tangent::dep_epoxy nlohmann_json::nlohmann_json
                                                       tangent_warnings)
    target_compile_definitions(tangent-window-tests PRIVATE TANGENT_BIN_DIR="${TANGENT_BIN_DIR}")
    add_dependencies(tangent-window-tests tangent-demo)
    find_program(XVFB_RUN xvfb-run REQUIRED)
    # -noreset: by default Xvfb resets when its last client disconnects, and a client that
    # connects during the reset gets "Failed to open display" (xorg/xserver#1102); a test that
    # opens a window right after the demo subprocess closed its own lost its display that way.
    add_test(NAME WindowGLTest COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24 -noreset"
                                       $<TARGET_FILE:tangent-window-tests>)
    # xvfb-run -a picks a free display number racily: two started at once can take the same one
    # and one test loses its X server. The tests that start one never run together.
    set_tests_properties(WindowGLTest PROPERTIES LABELS gl TIMEOUT 120 RESOURCE_LOCK xvfb)

    # Packaging: install into a scratch prefix, build a consumer with find_package(Tangent), run it.
    add_test(NAME PackageConsumerGLTest
             COMMAND ${CMAKE_COMMAND}
                     -DBUILD_DIR=${CMAKE_BINARY_DIR}
                     -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
                     -DGENERATOR=${CMAKE_GENERATOR}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
    set_tests_properties(PackageConsumerGLTest PROPERTIES LABELS gl TIMEOUT 600)

    # examples/host: a game's host against the installed package, under Xvfb, both profiles.
    add_test(NAME HostExampleGLTest
             COMMAND ${CMAKE_COMMAND}
                     -DBUILD_DIR=${CMAKE_BINARY_DIR}
                     -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/host-work
                     -DGENERATOR=${CMAKE_GENERATOR}
                     -DXVFB_RUN=${XVFB_RUN}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_host.cmake)
    set_tests_properties(HostExampleGLTest PROPERTIES LABELS gl TIMEOUT 600 RESOURCE_LOCK xvfb)
endif()

if(TANGENT_BUILD_TOOLS AND NOT TANGENT_SANITIZE)
    # The shipped demo textures are what tools/make-demo-textures makes (tangent-bricks, then
    # tangent-normalmap): byte for byte.
    add_test(NAME DemoTexturesTest
             COMMAND bash -c "set -e; d=$(mktemp -d); trap 'rm -rf $d' EXIT; \
                 ${PROJECT_SOURCE_DIR}/tools/make-demo-textures ${TANGENT_BIN_DIR} $d; \
                 for f in bricks_diffuse.png bricks_normal.png; do \
                     cmp $d/$f ${PROJECT_SOURCE_DIR}/assets/textures/$f; done")
    set_tests_properties(DemoTexturesTest PROPERTIES LABELS unit)
    # The showcase glTF in assets/scenes/panels is what tangent-make-asset makes at 256^2.
    add_test(NAME ShowcaseAssetTest
             COMMAND bash -c "set -e; d=$(mktemp -d); trap 'rm -rf $d' EXIT; \
                 ${TANGENT_BIN_DIR}/tangent-make-asset $d --size 256 --segments 64 >/dev/null; \
                 for f in asset.gltf asset.bin base_color.png metal_rough.png normal.png \
                          occlusion.png emissive.png; do \
                     cmp $d/$f ${PROJECT_SOURCE_DIR}/assets/scenes/panels/$f; done")
    set_tests_properties(ShowcaseAssetTest PROPERTIES LABELS unit)
    # tangent-tangents writes valid glTF (Khronos glTF-Validator, installed by tools/setup-deps)
    # for images as files, data URIs and bufferViews, to .gltf and .glb.
    add_test(NAME GltfValidatorTest
             COMMAND ${PROJECT_SOURCE_DIR}/tools/validate-written-gltf ${TANGENT_BIN_DIR})
    set_tests_properties(GltfValidatorTest PROPERTIES LABELS unit)
    # The glTF fuzz seeds (tests/fuzz/corpus/gltf/made-*) are what tools/make-fuzz-corpus makes
    # (tangent-make-test-assets, tools/gltf-variants, gltfpack, draco_transcoder): byte for byte.
    add_test(NAME FuzzCorpusTest COMMAND ${PROJECT_SOURCE_DIR}/tools/make-fuzz-corpus --check)
    set_tests_properties(FuzzCorpusTest PROPERTIES LABELS unit ENVIRONMENT
                         "TANGENT_MAKE_TEST_ASSETS=${TANGENT_BIN_DIR}/tangent-make-test-assets")
endif()

# libdraco.a bundles an older tinygltf; linked statically for KHR_draco_mesh_compression, none of
# its tinygltf may end up in a binary in place of libtinygltf's (a double free, found so).
add_test(NAME DracoLinkTest
         COMMAND bash -c "for b in ${TANGENT_BIN_DIR}/tangent-demo ${TANGENT_BIN_DIR}/tangent-unit-tests; do \
             if nm -C $b | grep -q ' T tinygltf::'; then echo \"$b defines tinygltf symbols\"; exit 1; fi; done")
set_tests_properties(DracoLinkTest PROPERTIES LABELS unit)

# No function in engine/, game/ or tools/ over 120 lines (DESIGN §3).
add_test(NAME FunctionLengthTest COMMAND ${PROJECT_SOURCE_DIR}/tools/check-function-length 120)
set_tests_properties(FunctionLengthTest PROPERTIES LABELS unit)

find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
    add_test(NAME FormatTest COMMAND ${PROJECT_SOURCE_DIR}/tools/check-format)
    set_tests_properties(FormatTest PROPERTIES LABELS unit)
endif()
