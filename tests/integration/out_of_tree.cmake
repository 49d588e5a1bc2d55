# cmake -DMAVEX_BUILD_DIR=... -DEXAMPLE_DIR=... -DWORK_DIR=... -DEXAMPLE_CXX=... [-DEXAMPLE_FLAGS=...]
#       -P out_of_tree.cmake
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
run(${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_CXX_COMPILER=${EXAMPLE_CXX} "-DCMAKE_CXX_FLAGS=${EXAMPLE_FLAGS}")
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${CMAKE_COMMAND} --install ${WORK_DIR}/build)

# The installed mavex lists the example by name and validates the example config: no variable.
set(ENV{MAVEX_PLUGIN_PATH} "")
run(${prefix}/bin/mavex plugins --json)
if(NOT run_output MATCHES "\"name\": \"acme/straight_line\"")
  message(FATAL_ERROR "installed mavex does not list acme/straight_line:\n${run_output}")
endif()
run(${prefix}/bin/mavex validate ${EXAMPLE_DIR}/example.yaml)

# The example runs mavex's PathPlanner contract suite from the installed package.
if(NOT EXISTS ${WORK_DIR}/build/acme_conformance_tests)
  message(FATAL_ERROR "the example built no acme_conformance_tests: mavex::conformance not found in the install")
endif()
run(${WORK_DIR}/build/acme_conformance_tests)
if(NOT run_output MATCHES "PASSED")
  message(FATAL_ERROR "the contract suite did not pass:\n${run_output}")
endif()
string(REGEX MATCH "[0-9]+ tests? from [0-9]+ test suites? ran" ran "${run_output}")
message(STATUS "out-of-tree example built, installed, found by name, and passed the PathPlanner contract suite (${ran})")
