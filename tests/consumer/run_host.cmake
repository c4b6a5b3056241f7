# examples/host, built as a game builds it: against the installed package (WORK_DIR/prefix), with
# its own GLFW, ImGui and GL loader. Then run under Xvfb in a compatibility and a core-profile
# context; it exits 1 naming the first broken promise of the host contract (DESIGN §13).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
    message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/host -B ${WORK_DIR}/host
                        -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                        -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc)
if(rc)
    message(FATAL_ERROR "configuring examples/host against the installed package failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/host RESULT_VARIABLE rc)
if(rc)
    message(FATAL_ERROR "building examples/host failed: ${rc}")
endif()
foreach(profile compat core)
    set(flag)
    if(profile STREQUAL "core")
        set(flag --core)
    endif()
    execute_process(COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" ${WORK_DIR}/host/host
                            ${SOURCE_DIR}/assets/scenes/mirrored_quads/scene.gltf ${flag}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    message(STATUS "host (${profile}): ${out}${err}")
    if(rc OR NOT out MATCHES "host: [a-z]+ profile, 200 frames, 3 level changes.*: ok")
        message(FATAL_ERROR "examples/host (${profile} profile) failed (${rc}): ${err}")
    endif()
endforeach()
