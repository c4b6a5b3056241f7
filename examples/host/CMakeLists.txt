# A game's host built against the installed package (tests/consumer/run_consumer.cmake builds and
# runs it under Xvfb, compatibility and core profile). The host brings its own GLFW, ImGui and GL
# loader, as a game does; Tangent's package supplies only Tangent:: targets.
cmake_minimum_required(VERSION 3.25)
project(TangentHostExample LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Tangent 0.1 REQUIRED)
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HOST_GL REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(HOST_IMGUI REQUIRED IMPORTED_TARGET imgui)
# Debian's libimgui.a holds the GLFW and OpenGL backends: GLFW and libGL must come after it.
set_property(TARGET PkgConfig::HOST_IMGUI APPEND PROPERTY INTERFACE_LINK_LIBRARIES glfw OpenGL::GL)
add_executable(host main.cpp)
target_link_libraries(host PRIVATE Tangent::engine PkgConfig::HOST_IMGUI PkgConfig::HOST_GL)
