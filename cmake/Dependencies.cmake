# Every dependency comes from Debian 12's packages (tools/setup-deps installs them); nothing is vendored.
find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
# Workaround "debian-oiio-cmake-config": Debian 12's OpenImageIOConfig.cmake names /usr/bin/iconvert
# and /usr/include/opencv4, which exist only with openimageio-tools and libopencv-dev installed; its
# pkg-config file carries the same libraries without them. Triggered by any configure on a clean
# Debian 12 (tools/test's first step).
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.4)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
# libimgui.a holds the GLFW and OpenGL2 backends: whatever links it needs GLFW and libGL after it.
set_property(TARGET PkgConfig::IMGUI APPEND PROPERTY INTERFACE_LINK_LIBRARIES glfw OpenGL::GL)
find_package(Threads REQUIRED)
if(TANGENT_BUILD_TESTS)
    find_package(GTest REQUIRED)
endif()
if(TANGENT_BUILD_TOOLS)
    find_package(benchmark REQUIRED)
endif()
