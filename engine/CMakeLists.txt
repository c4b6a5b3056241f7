# Tangent's libraries (docs/architecture.md). Each links only what it uses, so a game that wants the
# renderer alone does not find or link ImGui, GLFW, OpenImageIO or tinygltf:
#   Tangent::core    pure CPU (GLM, meshoptimizer for levels of detail): capabilities, masks, tier
#                    choice, meshes, frames, kernels, scene
#   Tangent::reference  core + Embree 3: the CPU reference of any frame, and picking
#   Tangent::gl      core + libepoxy/EGL: probe, headless contexts, the renderer and its tiers
#   Tangent::io      core + reference + tinygltf + OpenImageIO + nlohmann-json: files in, CPU data
#                    out, and the accuracy report (which measures against the reference)
#   Tangent::window  gl + GLFW: a window for hosts that do not bring one
#   Tangent::ui      gl + io + window + Dear ImGui: the live panel
#   Tangent::scenes  core + gl: the paper's three-sphere scene (sample content, not engine API)
#   Tangent::engine  the umbrella: all of the above plus the scene assembly (glTF into renderer)
# Public headers are in include/tangent (GLM is the only third-party header they use); the
# three-sphere scene's in scenes/include.
include(GNUInstallDirs)

function(tangent_library name export_name)
    add_library(${name} STATIC ${ARGN})
    add_library(Tangent::${export_name} ALIAS ${name})
    set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name}
                                             OUTPUT_NAME tangent_${export_name}
                                             POSITION_INDEPENDENT_CODE ON)
    target_compile_features(${name} PUBLIC cxx_std_20)
    target_include_directories(${name}
        PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    # The warning flags, not the tangent_warnings target: a private link of a build-only target
    # exports as an empty $<LINK_ONLY:> in the installed package.
    target_compile_options(${name} PRIVATE $<TARGET_PROPERTY:tangent_warnings,INTERFACE_COMPILE_OPTIONS>)
endfunction()

tangent_library(tangent_core core
    src/core/capabilities.cpp
    src/core/mask.cpp
    src/core/tier.cpp
    src/core/light_vectors.cpp
    src/core/light_vectors_kernel.cpp
    src/core/frame_prep.cpp
    src/core/lighting.cpp
    src/core/mesh_shapes.cpp
    src/core/mesh_lod.cpp
    src/core/surface_distance.cpp
    src/core/tangent_frames.cpp
    src/core/texture_math.cpp
    src/core/scene.cpp
    src/core/material.cpp
    src/core/map_image.cpp
    src/core/color.cpp
    src/core/pbr.cpp
    src/core/environment.cpp
    src/core/environment_vertices.cpp
    src/core/subdivide.cpp
    src/core/animation.cpp
    src/core/transform.cpp
    src/core/orbit_camera.cpp
    src/core/workarounds.cpp
    src/core/process_memory.cpp
)
target_link_libraries(tangent_core PUBLIC glm::glm PRIVATE Threads::Threads meshoptimizer::meshoptimizer)

tangent_library(tangent_reference reference src/reference/frame_reference.cpp)
target_include_directories(tangent_reference PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/core)
target_link_libraries(tangent_reference PUBLIC tangent_core PRIVATE Tangent::dep_embree)

tangent_library(tangent_gl gl
    src/gl/gl_util.cpp
    src/gl/headless_context.cpp
    src/gl/renderer.cpp
    src/gl/environment_gl.cpp
    src/gl/environment_passes.cpp
    src/gl/tier_context.cpp
    src/gl/gl_state.cpp
    src/gl/gouraud.cpp
    src/gl/dot3.cpp
    src/gl/perpixel.cpp
    src/gl/mesh_buffers.cpp
    src/gl/host_state.cpp
)
target_link_libraries(tangent_gl PUBLIC tangent_core PRIVATE Tangent::dep_epoxy)

tangent_library(tangent_io io
    src/io/image_io.cpp
    src/io/report.cpp
    src/io/texture_io.cpp
    src/io/gltf.cpp
    src/io/gltf_bytes.cpp
    src/io/gltf_images.cpp
    src/io/gltf_files.cpp
    src/io/gltf_lod.cpp
    src/io/gltf_json_pass.cpp
    src/io/gltf_meshopt.cpp
    src/io/gltf_draco.cpp
    src/io/material_file.cpp
    src/io/material_library.cpp
    src/io/accuracy.cpp
)
target_link_libraries(tangent_io PUBLIC tangent_reference tangent_core
    PRIVATE Tangent::dep_oiio TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
            meshoptimizer::meshoptimizer Tangent::dep_draco)

tangent_library(tangent_window window src/gl/window.cpp)
target_link_libraries(tangent_window PUBLIC tangent_gl PRIVATE Tangent::dep_epoxy glfw)

tangent_library(tangent_ui ui src/ui/panel.cpp src/ui/accuracy_tab.cpp src/gl/imgui_gl.cpp)
target_link_libraries(tangent_ui PUBLIC tangent_gl tangent_io
    # libimgui.a's OpenGL2 backend calls GL 1.1 through libGL (GLVND dispatch).
    PRIVATE Tangent::dep_epoxy Tangent::dep_imgui)

tangent_library(tangent_scenes scenes scenes/three_spheres.cpp scenes/three_spheres_draw.cpp
                scenes/crowd.cpp)
target_include_directories(tangent_scenes
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/scenes/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/core)
target_link_libraries(tangent_scenes PUBLIC tangent_gl)

tangent_library(tangent_engine engine src/assembly/scene_assembly.cpp)
set_target_properties(tangent_engine PROPERTIES OUTPUT_NAME tangent)
# ui before window: libimgui.a's GLFW backend must come before libglfw on the link line.
target_link_libraries(tangent_engine PUBLIC tangent_ui tangent_window tangent_scenes tangent_io
                                            tangent_reference tangent_gl tangent_core)

# The light-vector kernel's hot loop (and nothing else) is built with -ffast-math: see the file's
# header for why and what it assumes. Linking does not use it, so no FTZ/DAZ start-up code is added.
set_source_files_properties(src/core/light_vectors_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math")

# Installed package: one export set per component, so find_package(Tangent COMPONENTS core gl)
# loads (and finds the dependencies of) only those (cmake/TangentConfig.cmake.in).
include(CMakePackageConfigHelpers)
foreach(component core reference gl io window ui scenes engine)
    install(TARGETS tangent_${component} EXPORT Tangent_${component}
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    install(EXPORT Tangent_${component} NAMESPACE Tangent:: FILE Tangent_${component}.cmake
            DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Tangent)
endforeach()
install(DIRECTORY include/tangent scenes/include/tangent DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/TangentConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/TangentConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Tangent)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/TangentConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
# io's Draco decoder (libdraco.a trimmed: cmake/Dependencies.cmake), found by TangentConfig.cmake.
install(FILES ${Tangent_DEP_DRACO_tangent_draco_LIBRARY} DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/TangentConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/TangentConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/TangentDependencyTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Tangent)
