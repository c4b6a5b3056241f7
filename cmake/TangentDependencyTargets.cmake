# The dependencies without a usable CMake package on Debian 12 (libepoxy, OpenImageIO - whose
# CMake config is broken there, see "debian-oiio-cmake-config" - Dear ImGui, and Embree, whose
# config defines unprefixed targets (embree, sys, math, simd, lexers) a game's project would see)
# as Tangent::dep_epoxy, Tangent::dep_oiio, Tangent::dep_imgui and Tangent::dep_embree: INTERFACE
# IMPORTED targets found
# with find_path/find_library into Tangent_* cache variables. Used by the build and by the
# installed TangentConfig.cmake alike, so the exported link interfaces name only Tangent:: targets
# and a game's find_package(Tangent) defines no PkgConfig:: targets and no variables of ours
# outside Tangent_*.
function(_tangent_dependency target header header_suffix)
    if(TARGET Tangent::${target})
        return()
    endif()
    cmake_parse_arguments(PARSE_ARGV 3 arg "" "" "LIBRARIES;LINK")
    string(TOUPPER ${target} upper)
    find_path(Tangent_${upper}_INCLUDE_DIR ${header} PATH_SUFFIXES ${header_suffix})
    set(libraries)
    foreach(lib IN LISTS arg_LIBRARIES)
        find_library(Tangent_${upper}_${lib}_LIBRARY NAMES ${lib})
        if(NOT Tangent_${upper}_${lib}_LIBRARY)
            message(FATAL_ERROR "Tangent needs ${lib} (Debian 12: tools/setup-deps installs it)")
        endif()
        list(APPEND libraries ${Tangent_${upper}_${lib}_LIBRARY})
    endforeach()
    if(NOT Tangent_${upper}_INCLUDE_DIR)
        message(FATAL_ERROR "Tangent needs ${header} (Debian 12: tools/setup-deps installs it)")
    endif()
    add_library(Tangent::${target} INTERFACE IMPORTED)
    set_target_properties(Tangent::${target} PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${Tangent_${upper}_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES "${libraries};${arg_LINK}")
endfunction()

function(tangent_dependency_targets)
    foreach(component IN LISTS ARGN)
        if(component STREQUAL "epoxy")
            _tangent_dependency(dep_epoxy epoxy/gl.h "" LIBRARIES epoxy)
        elseif(component STREQUAL "embree")
            _tangent_dependency(dep_embree embree3/rtcore.h "" LIBRARIES embree3)
        elseif(component STREQUAL "oiio")
            _tangent_dependency(dep_oiio OpenImageIO/imageio.h ""
                                LIBRARIES OpenImageIO OpenImageIO_Util)
        elseif(component STREQUAL "draco")
            # libtangent_draco.a: libdraco.a less its members that bundle tinygltf (made by
            # cmake/Dependencies.cmake, installed beside Tangent's libraries).
            _tangent_dependency(dep_draco draco/compression/decode.h "" LIBRARIES tangent_draco)
        elseif(component STREQUAL "imgui")
            # libimgui.a holds the GLFW and OpenGL backends: GLFW and libGL come after it, and
            # imgui.pc "Requires: stb" (its include directory and -lstb).
            _tangent_dependency(dep_stb stb_image.h stb LIBRARIES stb)
            _tangent_dependency(dep_imgui imgui.h imgui LIBRARIES libimgui.a
                                LINK Tangent::dep_stb glfw OpenGL::GL m)
        endif()
    endforeach()
endfunction()
