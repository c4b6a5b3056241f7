add_executable(tangent-glinfo glinfo.cpp)
target_link_libraries(tangent-glinfo PRIVATE Tangent::engine nlohmann_json::nlohmann_json tangent_warnings)

add_executable(tangent-bench bench.cpp)
target_link_libraries(tangent-bench PRIVATE Tangent::engine benchmark::benchmark tangent_warnings)

add_executable(tangent-normalmap normalmap.cpp)
target_link_libraries(tangent-normalmap PRIVATE Tangent::engine tangent_warnings)
add_executable(tangent-cubemap cubemap.cpp)
target_link_libraries(tangent-cubemap PRIVATE Tangent::engine tangent_warnings)

add_executable(tangent-shots shots.cpp)
target_link_libraries(tangent-shots PRIVATE Tangent::engine nlohmann_json::nlohmann_json tangent_warnings)

add_executable(tangent-tangents tangents.cpp)
target_link_libraries(tangent-tangents PRIVATE Tangent::engine tangent_warnings)

add_executable(tangent-accuracy accuracy.cpp)
target_link_libraries(tangent-accuracy PRIVATE Tangent::engine Tangent::dep_oiio tangent_warnings)

add_executable(tangent-matrix matrix.cpp)
target_link_libraries(tangent-matrix PRIVATE Tangent::engine Tangent::dep_oiio nlohmann_json::nlohmann_json
                                             tangent_warnings)
add_dependencies(tangent-matrix tangent-demo)

add_executable(tangent-bricks bricks.cpp)
target_link_libraries(tangent-bricks PRIVATE Tangent::dep_oiio tangent_warnings)

add_executable(tangent-make-asset make_asset.cpp)
target_link_libraries(tangent-make-asset PRIVATE Tangent::engine nlohmann_json::nlohmann_json tangent_warnings)

add_executable(tangent-make-test-assets make_test_assets.cpp)
target_link_libraries(tangent-make-test-assets PRIVATE Tangent::engine Tangent::dep_oiio nlohmann_json::nlohmann_json
                                                       tangent_warnings)

# The renderer alone (no io, ui or window): what it costs a host in memory (tools/bench-memory).
add_executable(tangent-lean-host lean_host.cpp)
target_link_libraries(tangent-lean-host PRIVATE Tangent::gl Tangent::scenes tangent_warnings)
