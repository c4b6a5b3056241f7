cmake_minimum_required(VERSION 3.25)
project(Tangent VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Bump-mapped per-pixel lighting in tangent space (OpenGL 1.1 + ARB DOT3 and up)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TANGENT_BUILD_TESTS "Build the unit and GL tests" ON)
option(TANGENT_BUILD_TOOLS "Build the command-line tools and benchmarks" ON)
option(TANGENT_BUILD_GAME "Build the demo game" ON)
option(TANGENT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TANGENT_FUZZ "Build the libFuzzer targets (clang; see the fuzz preset and tools/fuzz)" OFF)
set(TANGENT_BIN_DIR "${CMAKE_BINARY_DIR}/bin" CACHE PATH "Where executables land")

if(PROJECT_IS_TOP_LEVEL)
    set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${TANGENT_BIN_DIR}")
endif()

if(TANGENT_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "TANGENT_FUZZ needs clang (libFuzzer): use the fuzz preset")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()

if(TANGENT_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

# Warnings are an error on our own targets only (third-party headers come in as SYSTEM).
add_library(tangent_warnings INTERFACE)
target_compile_options(tangent_warnings INTERFACE -Wall -Wextra -Werror)

include(cmake/Dependencies.cmake)

add_subdirectory(engine)
if(TANGENT_BUILD_GAME)
    add_subdirectory(game)
endif()
if(TANGENT_BUILD_TOOLS)
    add_subdirectory(tools)
endif()
if(TANGENT_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(TANGENT_FUZZ)
    add_subdirectory(tests/fuzz)
endif()
