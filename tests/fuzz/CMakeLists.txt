# libFuzzer targets (TANGENT_FUZZ, clang only; the "fuzz" preset). tools/fuzz builds and runs them.
foreach(target gltf mask flags image tangents material environment)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE Tangent::engine tangent_warnings)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_flags PRIVATE tangent_demo_options)
