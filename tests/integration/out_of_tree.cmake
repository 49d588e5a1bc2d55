# cmake -DMAVEX_BUILD_DIR=... -DEXAMPLE_DIR=... -DWORK_DIR=... -P out_of_tree.cmake
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "failed (${code}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${MAVEX_BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${CMAKE_COMMAND} --install ${WORK_DIR}/build)

# The installed mavex lists the example by name and validates the example config: no variable.
set(ENV{MAVEX_PLUGIN_PATH} "")
run(${prefix}/bin/mavex plugins --json)
if(NOT run_output MATCHES "\"name\": \"acme/straight_line\"")
  message(FATAL_ERROR "installed mavex does not list acme/straight_line:\n${run_output}")
endif()
run(${prefix}/bin/mavex validate ${EXAMPLE_DIR}/example.yaml)
message(STATUS "out-of-tree example built, installed and found by name")
