add_executable(tangent-glinfo glinfo.cpp)
target_link_libraries(tangent-glinfo PRIVATE Tangent::engine nlohmann_json::nlohmann_json tangent_warnings)
