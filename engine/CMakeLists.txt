# Tangent::engine — the library a game links. Public headers in include/tangent (GLM is the only
# third-party header they use); everything else stays private.
add_library(tangent_engine STATIC
    src/core/capabilities.cpp
    src/core/mask.cpp
    src/core/tier.cpp
    src/gl/gl_util.cpp
    src/gl/headless_context.cpp
    src/core/light_vectors.cpp
    src/core/light_vectors_kernel.cpp
    src/core/frame_prep.cpp
    src/core/frame_reference.cpp
    src/core/lighting.cpp
    src/core/mesh_shapes.cpp
    src/core/tangent_frames.cpp
    src/core/texture_math.cpp
    src/core/three_spheres.cpp
    src/core/scene.cpp
    src/core/material.cpp
    src/core/transform.cpp
    src/core/orbit_camera.cpp
    src/gl/renderer.cpp
    src/gl/tiers.cpp
    src/gl/three_spheres_draw.cpp
    src/gl/window.cpp
    src/gl/imgui_gl.cpp
    src/io/image_io.cpp
    src/io/report.cpp
    src/io/texture_io.cpp
    src/io/gltf.cpp
    src/io/material_file.cpp
    src/io/material_library.cpp
    src/ui/panel.cpp
)
add_library(Tangent::engine ALIAS tangent_engine)
set_target_properties(tangent_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME tangent
                                                POSITION_INDEPENDENT_CODE ON)
target_compile_features(tangent_engine PUBLIC cxx_std_20)
target_include_directories(tangent_engine
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tangent_engine
    PUBLIC glm::glm
    PRIVATE $<BUILD_INTERFACE:tangent_warnings>
            PkgConfig::OIIO TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
            PkgConfig::EPOXY PkgConfig::IMGUI glfw Threads::Threads
            # libimgui.a's OpenGL2 backend calls GL 1.1 through libGL (GLVND dispatch).
            OpenGL::GL)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS tangent_engine EXPORT TangentTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/tangent DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT TangentTargets NAMESPACE Tangent:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Tangent)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/TangentConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/TangentConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Tangent)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/TangentConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/TangentConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/TangentConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Tangent)

# The light-vector kernel's hot loop (and nothing else) is built with -ffast-math: see the file's
# header for why and what it assumes. Linking does not use it, so no FTZ/DAZ start-up code is added.
set_source_files_properties(src/core/light_vectors_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math")
