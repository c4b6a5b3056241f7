# Shared by run_consumer.cmake and run_host.cmake: install the build tree into WORK_DIR/prefix, and
# configure and build a project against it the way a game would.
function(install_package)
    file(REMOVE_RECURSE ${WORK_DIR})
    execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                    RESULT_VARIABLE rc OUTPUT_QUIET)
    if(rc)
        message(FATAL_ERROR "cmake --install failed: ${rc}")
    endif()
endfunction()

function(configure_and_build name source)
    execute_process(COMMAND ${CMAKE_COMMAND} -S ${source} -B ${WORK_DIR}/${name} -G ${GENERATOR}
                            -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                    RESULT_VARIABLE rc)
    if(rc)
        message(FATAL_ERROR "configuring ${name} against the installed package failed: ${rc}")
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/${name} RESULT_VARIABLE rc)
    if(rc)
        message(FATAL_ERROR "building ${name} failed: ${rc}")
    endif()
endfunction()
