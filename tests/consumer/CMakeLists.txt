# A game project that uses an installed Tangent through find_package, as a user's would. The
# package may define Tangent:: targets and Tangent_* variables, plus the targets of the dependency
# packages it finds (glm, Threads, glfw3, TinyGLTF, nlohmann_json, meshoptimizer, OpenGL): nothing else, and no
# empty generator expression in its exported link interfaces.
cmake_minimum_required(VERSION 3.25)
project(TangentConsumer LANGUAGES C CXX)
get_cmake_property(before VARIABLES)
get_property(targets_before DIRECTORY PROPERTY IMPORTED_TARGETS)
find_package(Tangent 0.1 REQUIRED)
get_cmake_property(after VARIABLES)
get_property(targets_after DIRECTORY PROPERTY IMPORTED_TARGETS)
list(REMOVE_ITEM after ${before} before targets_before)
# CMake's own: the dependencies' <Package>_DIR cache entries, the cache of its FindOpenGL and
# FindThreads modules, configure_package_config_file's PACKAGE_PREFIX_DIR.
set(allowed "^(Tangent_.*|(glm|glfw3|TinyGLTF|nlohmann_json|meshoptimizer)_DIR|FIND_PACKAGE_MESSAGE_DETAILS_.*"
            "|OPENGL_[A-Za-z_]+_(LIBRARY|INCLUDE_DIR)|OPENGL_INCLUDE_DIR|CMAKE_HAVE_LIBC_PTHREAD"
            "|PACKAGE_PREFIX_DIR)$")
string(JOIN "" allowed ${allowed})
foreach(v IN LISTS after)
    if(NOT v MATCHES "${allowed}")
        list(APPEND leaked ${v})
    endif()
endforeach()
if(leaked)
    message(FATAL_ERROR "find_package(Tangent) defined the variables ${leaked}")
endif()
list(REMOVE_ITEM targets_after ${targets_before})
foreach(t IN LISTS targets_after)
    if(NOT t MATCHES "^(Tangent|glm|glfw|TinyGLTF|nlohmann_json|meshoptimizer|Threads|OpenGL)::|^(glfw|nlohmann_json)$")
        message(FATAL_ERROR "find_package(Tangent) defined the target ${t}")
    endif()
endforeach()
file(READ ${PACKAGE_PREFIX_DIR}/lib/cmake/Tangent/Tangent_engine.cmake exported)
if(exported MATCHES "LINK_ONLY:>")
    message(FATAL_ERROR "the installed package has an empty $<LINK_ONLY:>")
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE Tangent::engine)
