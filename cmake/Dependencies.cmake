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
if(TANGENT_BUILD_TESTS)
    find_package(GTest REQUIRED)
endif()
if(TANGENT_BUILD_TOOLS)
    find_package(benchmark REQUIRED)
endif()
