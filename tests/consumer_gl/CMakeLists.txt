# A game that links only Tangent's renderer: find_package(Tangent COMPONENTS core gl) must not look
# for (or link) ImGui, GLFW, OpenImageIO, tinygltf or nlohmann-json.
cmake_minimum_required(VERSION 3.25)
project(TangentRendererConsumer LANGUAGES C CXX)
find_package(Tangent 0.1 REQUIRED COMPONENTS core gl)
foreach(unwanted glfw Tangent::dep_imgui Tangent::dep_oiio TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
                 Tangent::io Tangent::ui Tangent::window Tangent::engine)
    if(TARGET ${unwanted})
        message(FATAL_ERROR "find_package(Tangent COMPONENTS core gl) defined ${unwanted}")
    endif()
endforeach()
add_executable(renderer_consumer main.cpp)
target_link_libraries(renderer_consumer PRIVATE Tangent::gl)
