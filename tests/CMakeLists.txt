find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_library(taut_testlib STATIC reference.cpp enumerate.cpp)
target_link_libraries(taut_testlib PUBLIC taut)
target_include_directories(taut_testlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

set(TAUT_TESTS
  test_grid
  test_geometry
  test_tangent_graph
  test_graph_update
  test_movingai
  test_graph_file
  test_answer_io
  test_search
  test_server
  test_constraints
  test_homotopy
  test_verify
  test_search_reference
  test_baselines
  test_inflate
  test_ros_map
  test_map_loader
  test_limits
  test_trajectory
  test_query
  test_parallel
)
foreach(t IN LISTS TAUT_TESTS)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE taut_testlib GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE
    TAUT_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    TAUT_TEST_MAPS="${CMAKE_CURRENT_SOURCE_DIR}/maps")
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# The library's private thread helpers (src/parallel.hpp).
target_include_directories(test_parallel PRIVATE ${PROJECT_SOURCE_DIR}/src)

# The paper's baselines (taut_baselines, not part of libtaut).
target_link_libraries(test_baselines PRIVATE taut_baselines)

# ---- the viewer: its API through an HTTP client, and the page in headless Chromium ----
target_link_libraries(test_server PRIVATE taut_viewer PkgConfig::HTTPLIB)
find_program(TAUT_NODE node)
if(TAUT_NODE)
  # Exit 77 (skipped) only when Chromium is not installed; scripts/setup.sh installs it and runs
  # `npm ci` in tests/e2e for playwright-core.
  add_test(NAME viewer_e2e
    COMMAND ${TAUT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e/viewer.test.mjs
            --taut $<TARGET_FILE:taut_cli> --map ${PROJECT_SOURCE_DIR}/data/maps/Berlin_1_256.map
            --start 59,72 --goal 109,214 --k 12 --screenshot ${CMAKE_BINARY_DIR}/viewer.png
            --ros-map ${CMAKE_CURRENT_SOURCE_DIR}/maps/ros/office.yaml)
else()
  add_test(NAME viewer_e2e
    COMMAND sh -c "echo 'SKIPPED: node is not installed (scripts/setup.sh installs it)'; exit 77")
endif()
set_tests_properties(viewer_e2e PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)

# taut-bench's pieces and the program itself (needs the bench/ targets).
if(TAUT_BUILD_BENCH)
  add_executable(test_bench test_bench.cpp)
  target_link_libraries(test_bench PRIVATE taut_benchlib GTest::gtest_main)
  target_compile_definitions(test_bench PRIVATE
    TAUT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    TAUT_BENCH_EXE="$<TARGET_FILE:taut_bench>")
  add_dependencies(test_bench taut_bench)
  gtest_discover_tests(test_bench DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

# The fuzz targets replayed on their seeds and on the inputs fuzzing found bugs with (fuzz/).
set(TAUT_FUZZ_SOURCES fuzz_map fuzz_scenario fuzz_graph_file fuzz_answer fuzz_ros_yaml fuzz_image
                      fuzz_graph_diff fuzz_graph_update fuzz_server
                      fuzz_trajectory)
set(TAUT_FUZZ_REPLAY_SOURCES test_fuzz_replay.cpp)
foreach(f IN LISTS TAUT_FUZZ_SOURCES)
  set(src ${PROJECT_SOURCE_DIR}/fuzz/${f}.cpp)
  set_source_files_properties(${src} PROPERTIES COMPILE_DEFINITIONS
                              "LLVMFuzzerTestOneInput=${f}_input;TAUT_FUZZ_REPLAY")
  list(APPEND TAUT_FUZZ_REPLAY_SOURCES ${src})
endforeach()
add_executable(test_fuzz_replay ${TAUT_FUZZ_REPLAY_SOURCES})
target_link_libraries(test_fuzz_replay PRIVATE taut_testlib taut_viewer GTest::gtest_main)
target_compile_definitions(test_fuzz_replay PRIVATE
  TAUT_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz"
  TAUT_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz_regressions")
gtest_discover_tests(test_fuzz_replay DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The installed package works for a downstream project (install, find_package, build, run).
# A sanitized libtaut.a needs the sanitizer runtimes in the consumer's link too.
set(TAUT_CONSUMER_FLAGS "")
if(TAUT_SANITIZE)
  set(TAUT_CONSUMER_FLAGS "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
add_test(NAME consumer_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
    ${TAUT_CONSUMER_FLAGS})
set_tests_properties(consumer_package PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

if(TAUT_BUILD_EXAMPLES)
  add_test(NAME cpp_example COMMAND example_paths)
endif()

# The taut program itself, one ctest entry per group of cases (tests/test_cli.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  foreach(group IN ITEMS Basics Graph Cache Paths Batch Check Constraints Ros Replay)
    add_test(NAME cli_${group}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py
                     $<TARGET_FILE:taut_cli> ${PROJECT_SOURCE_DIR} ${group})
    set_tests_properties(cli_${group} PROPERTIES TIMEOUT 600)
  endforeach()
  # Every bad input of docs/errors.md, and the table there (tests/test_errors.py).
  foreach(group IN ITEMS Map Scenario Graph Answer Ros Query Usage Changes Sweep Docs)
    add_test(NAME errors_${group}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_errors.py
                     $<TARGET_FILE:taut_cli> ${PROJECT_SOURCE_DIR} ${group})
    set_tests_properties(errors_${group} PROPERTIES TIMEOUT 600)
  endforeach()
  # Byte-identical answers whatever the build threads, built or loaded (test_determinism.py).
  add_test(NAME determinism
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_determinism.py
                   $<TARGET_FILE:taut_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(determinism PROPERTIES TIMEOUT 600)
  # taut-bench --shard and --resume, and scripts/merge_runs.py --shards (a few seconds).
  if(TAUT_BUILD_BENCH)
    add_test(NAME bench_shards
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_shards.py
                     $<TARGET_FILE:taut_bench> ${PROJECT_SOURCE_DIR}/scripts/merge_runs.py
                     ${PROJECT_SOURCE_DIR})
    set_tests_properties(bench_shards PROPERTIES TIMEOUT 300)
  endif()
endif()
