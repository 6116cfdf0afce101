# fuzz/: libFuzzer targets (clang only), built with -DTAUT_BUILD_FUZZ=ON; run by scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TAUT_BUILD_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()

# The references the differential target compares against (tests/reference.hpp, enumerate.hpp).
add_library(taut_fuzz_ref STATIC ${PROJECT_SOURCE_DIR}/tests/reference.cpp
                                 ${PROJECT_SOURCE_DIR}/tests/enumerate.cpp)
target_link_libraries(taut_fuzz_ref PUBLIC taut)
target_include_directories(taut_fuzz_ref PUBLIC ${PROJECT_SOURCE_DIR}/tests)

set(TAUT_FUZZ_TARGETS fuzz_map fuzz_scenario fuzz_graph_file fuzz_answer fuzz_ros_yaml fuzz_image
                      fuzz_graph_diff fuzz_graph_update
                      fuzz_trajectory)
foreach(t IN LISTS TAUT_FUZZ_TARGETS)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE taut_fuzz_ref)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
# The viewer server's request handler, without sockets.
add_executable(fuzz_server fuzz_server.cpp)
target_link_libraries(fuzz_server PRIVATE taut_fuzz_ref taut_viewer)
target_link_options(fuzz_server PRIVATE -fsanitize=fuzzer)
list(APPEND TAUT_FUZZ_TARGETS fuzz_server)
add_custom_target(fuzz_all DEPENDS ${TAUT_FUZZ_TARGETS})
