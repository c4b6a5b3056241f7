# examples/host, built as a game builds it: against the installed package (WORK_DIR/prefix), with
# its own GLFW, ImGui and GL loader. Then run under Xvfb in a compatibility and a core-profile
# context; it exits 1 naming the first broken promise of the host contract (DESIGN §13).
include(${CMAKE_CURRENT_LIST_DIR}/package.cmake)
install_package()
configure_and_build(host ${SOURCE_DIR}/examples/host)
foreach(profile compat core)
    set(flag)
    if(profile STREQUAL "core")
        set(flag --core)
    endif()
    execute_process(COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24 -noreset" ${WORK_DIR}/host/host
                            ${SOURCE_DIR}/assets/scenes/mirrored_quads/scene.gltf ${flag}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    message(STATUS "host (${profile}): ${out}${err}")
    if(rc OR NOT out MATCHES "host: [a-z]+ profile, 200 frames, 3 level changes.*: ok")
        message(FATAL_ERROR "examples/host (${profile} profile) failed (${rc}): ${err}")
    endif()
endforeach()
