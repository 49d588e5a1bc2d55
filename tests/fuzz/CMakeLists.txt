# Fuzz targets, one per parser (README.md). Every build makes <name>_replay, which ctest runs over
# the target's seeds (files of the tree, seeds/<name>/ and the crashers kept there); MAVEX_FUZZ=ON
# also makes <name>_fuzz, libFuzzer's program, which `ctest -L fuzz` runs for MAVEX_FUZZ_SECONDS.
set(MAVEX_FUZZ_SECONDS 60 CACHE STRING "Seconds of each fuzz target's campaign under ctest -L fuzz")

function(mavex_fuzz_target name)
  cmake_parse_arguments(F "" "" "LIBS;SEEDS" ${ARGN})
  set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name})
  file(REMOVE_RECURSE ${seeds})
  file(MAKE_DIRECTORY ${seeds})
  file(GLOB own ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name}/*)
  file(COPY ${F_SEEDS} ${own} DESTINATION ${seeds})
  add_executable(${name}_replay ${name}_fuzz.cpp replay_main.cpp)
  set(programs ${name}_replay)
  add_test(NAME fuzz_replay_${name} COMMAND ${name}_replay ${seeds})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS unit)
  if(MAVEX_FUZZ)
    set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})  # what the campaigns keep, grown run by run
    file(MAKE_DIRECTORY ${corpus} ${CMAKE_CURRENT_BINARY_DIR}/findings)
    add_executable(${name}_fuzz ${name}_fuzz.cpp)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    list(APPEND programs ${name}_fuzz)
    add_test(NAME fuzz_${name}
      COMMAND ${name}_fuzz -max_total_time=${MAVEX_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -max_len=8192
              -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/findings/${name}- ${corpus} ${seeds})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 0)
  endif()
  foreach(program ${programs})
    target_link_libraries(${program} PRIVATE ${F_LIBS})
    target_compile_definitions(${program} PRIVATE
      MAVEX_FUZZ_BASE_CONFIG="${PROJECT_SOURCE_DIR}/tests/data/configs/two_rooms_run.yaml")
  endforeach()
endfunction()

set(root ${PROJECT_SOURCE_DIR})
mavex_fuzz_target(config LIBS mavex_sim
  SEEDS ${root}/configs/default.yaml ${root}/configs/missions/apartment.yaml ${root}/configs/examples/lattice_coverage.yaml
        ${root}/tests/data/configs/two_rooms_run.yaml)
mavex_fuzz_target(set LIBS mavex_sim)
mavex_fuzz_target(world LIBS mavex_sim
  SEEDS ${root}/tests/data/worlds/two_rooms.yaml ${root}/tests/data/worlds/pillar_room.yaml
        ${root}/configs/worlds/apartment/apartment.yaml)
mavex_fuzz_target(sweep LIBS mavex_experiments mavex_sim
  SEEDS ${root}/configs/sweeps/dai2020.yaml ${root}/configs/sweeps/large_worlds.yaml ${root}/tests/data/sweeps/two_worlds.yaml)
mavex_fuzz_target(octomap LIBS mavex_core octomap)
