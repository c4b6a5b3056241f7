# Installs the build tree into WORK_DIR/prefix, then configures, builds and runs each consumer
# against it: consumer (Tangent::engine, everything) and consumer_gl (COMPONENTS core gl only).
# The renderer-only binary must not need ImGui, GLFW, OpenImageIO or tinygltf: neither on its link
# line nor among its DT_NEEDED entries.
include(${CMAKE_CURRENT_LIST_DIR}/package.cmake)
install_package()

function(build_and_run name source binary)
    configure_and_build(${name} ${source})
    execute_process(COMMAND ${WORK_DIR}/${name}/${binary} RESULT_VARIABLE rc)
    if(rc)
        message(FATAL_ERROR "${name}'s frame failed: ${rc}")
    endif()
endfunction()

build_and_run(consumer ${SOURCE_DIR}/consumer consumer)
build_and_run(consumer_gl ${SOURCE_DIR}/consumer_gl renderer_consumer)

set(unwanted "imgui|glfw|OpenImageIO|tinygltf")
file(READ ${WORK_DIR}/consumer_gl/build.ninja ninja)
string(REGEX MATCH "[^\n]*(${unwanted})[^\n]*" hit "${ninja}")
if(hit)
    message(FATAL_ERROR "the renderer-only consumer's build names a UI/IO library: ${hit}")
endif()
find_program(READELF readelf REQUIRED)
execute_process(COMMAND ${READELF} -d ${WORK_DIR}/consumer_gl/renderer_consumer
                OUTPUT_VARIABLE dynamic RESULT_VARIABLE rc)
string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*" needed "${dynamic}")
message(STATUS "renderer-only consumer DT_NEEDED: ${needed}")
if(rc OR NOT needed MATCHES "libepoxy")
    message(FATAL_ERROR "readelf -d found no DT_NEEDED libepoxy in the renderer consumer (${rc})")
endif()
if(needed MATCHES "${unwanted}")
    message(FATAL_ERROR "the renderer-only consumer needs a UI/IO library: ${needed}")
endif()
