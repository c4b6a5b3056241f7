# Every dependency comes from Debian 12's packages (tools/setup-deps installs them); nothing is vendored.
find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
# pkg-config checks the versions here; the targets the libraries link are Tangent::dep_* (the same
# the installed config defines), so the exported link interfaces name no PkgConfig:: target.
pkg_check_modules(EPOXY REQUIRED epoxy)
# Workaround "debian-oiio-cmake-config": Debian 12's OpenImageIOConfig.cmake names /usr/bin/iconvert
# and /usr/include/opencv4, which exist only with openimageio-tools and libopencv-dev installed; its
# pkg-config file carries the same libraries without them. Triggered by any configure on a clean
# Debian 12 (tools/test's first step).
pkg_check_modules(OIIO REQUIRED OpenImageIO>=2.4)
pkg_check_modules(IMGUI REQUIRED imgui>=1.86)
include(${CMAKE_CURRENT_LIST_DIR}/TangentDependencyTargets.cmake)
tangent_dependency_targets(epoxy oiio imgui embree)
find_package(Threads REQUIRED)
find_package(meshoptimizer 0.18 REQUIRED)  # levels of detail (core: tangent/mesh_lod.hpp)
# KHR_draco_mesh_compression (io), linked statically: Debian's shared libdraco exports its own
# older tinygltf symbols, which clash with libtinygltf's. Its static archive bundles that tinygltf
# too (and stb): a link whose libtinygltf.so references an stbi_* symbol pulls that member, and its
# tinygltf takes the place of libtinygltf's (a double free). So the archive is trimmed, here at
# configure time, into libtangent_draco.a without its glTF and file-I/O members (a decoder needs
# neither), which the build links and the install ships (Tangent::dep_draco; DracoLinkTest).
find_package(draco 1.5 REQUIRED)
get_target_property(_tangent_draco_archive draco::draco_static IMPORTED_LOCATION_NONE)
if(NOT _tangent_draco_archive)
    get_target_property(_tangent_draco_archive draco::draco_static IMPORTED_LOCATION)
endif()
set(_tangent_draco_trimmed "${CMAKE_BINARY_DIR}/draco/libtangent_draco.a")
file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/draco")
file(COPY_FILE "${_tangent_draco_archive}" "${_tangent_draco_trimmed}" ONLY_IF_DIFFERENT)
execute_process(COMMAND "${CMAKE_AR}" d "${_tangent_draco_trimmed}" tiny_gltf_utils.cc.o
                        gltf_decoder.cc.o gltf_encoder.cc.o gltf_utils.cc.o mesh_io.cc.o
                        scene_io.cc.o
                RESULT_VARIABLE _tangent_draco_rc)
if(NOT _tangent_draco_rc EQUAL 0)
    message(FATAL_ERROR "Tangent: cannot trim ${_tangent_draco_archive} into ${_tangent_draco_trimmed}")
endif()
set(Tangent_DEP_DRACO_tangent_draco_LIBRARY "${_tangent_draco_trimmed}" CACHE FILEPATH
    "libdraco.a without its glTF members (cmake/Dependencies.cmake)" FORCE)
tangent_dependency_targets(draco)
if(TANGENT_BUILD_TESTS)
    find_package(GTest REQUIRED)
endif()
if(TANGENT_BUILD_TOOLS)
    find_package(benchmark REQUIRED)
endif()
