# The demo game links only Tangent::engine's public API (plus nlohmann-json for its report).
add_library(tangent_demo_options STATIC demo_options.cpp)
target_include_directories(tangent_demo_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tangent_demo_options PUBLIC Tangent::engine PRIVATE tangent_warnings)

add_executable(tangent-demo main.cpp content.cpp)
target_link_libraries(tangent-demo PRIVATE tangent_demo_options Tangent::engine
                                           nlohmann_json::nlohmann_json tangent_warnings)
# The shipped material files when the demo runs from outside the source tree.
target_compile_definitions(tangent-demo PRIVATE TANGENT_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
