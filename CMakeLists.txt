cmake_minimum_required(VERSION 3.25)
project(taut VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Many topologically distinct any-angle paths on grid maps")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)  # compile_commands.json for clang-tidy and editors
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TAUT_BUILD_TESTS "Build the tests" ON)
option(TAUT_BUILD_BENCH "Build the benchmarks" ON)
option(TAUT_BUILD_EXAMPLES "Build the C++ example in examples/" ON)
option(TAUT_BUILD_PYTHON "Build the Python module when pybind11 is found" ON)
option(TAUT_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(TAUT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TAUT_WERROR "Treat compiler warnings as errors (CI: .ci/run)" OFF)
# taut-bench reads its maps from this source tree (the path is compiled in): installed on request.
option(TAUT_INSTALL_BENCH "Install taut-bench (it reads data/ of this source tree)" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)  # Findspng.cmake

if(TAUT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(TAUT_BUILD_FUZZ)
  # Everything instrumented for libFuzzer's coverage and checked by ASan and UBSan; the fuzz
  # targets add -fsanitize=fuzzer (libFuzzer's main) at link time (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for every target of the project (library, program, viewer, tests, benchmarks, fuzz
# targets, Python module); errors only when asked (CI), so a newer compiler does not break a
# user's build.
add_compile_options(-Wall -Wextra)
if(TAUT_WERROR)
  add_compile_options(-Werror)
  # GCC 12 reports -Wrestrict on `const char* + std::string&&` once inlined (a false positive
  # of that compiler): it stays a warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-error=restrict)
  endif()
endif()

find_package(Threads REQUIRED)

# ---- the library: core (no I/O) plus io/ readers and writers ----
add_library(taut
  src/grid.cpp
  src/geometry.cpp
  src/visibility.cpp
  src/tangent_graph.cpp
  src/graph_update.cpp
  src/search/find_paths.cpp
  src/search/connect.cpp
  src/search/heuristic.cpp
  src/search/partial_paths.cpp
  src/search/constraints.cpp
  src/search/bound.cpp
  src/search/best_first.cpp
  src/search/paper.cpp
  src/homotopy.cpp
  src/verify.cpp
  src/query.cpp
  src/inflate.cpp
  src/trajectory.cpp
  src/world_frame.cpp
  src/large_vector.cpp
  src/io/input_file.cpp
  src/io/movingai.cpp
  src/io/image.cpp
  src/io/ros_map.cpp
  src/io/graph_file.cpp
  src/io/map_loader.cpp
  src/io/json.cpp
  src/io/svg.cpp
  src/io/replay.cpp
  src/io/trajectory_json.cpp
)
add_library(taut::taut ALIAS taut)
target_include_directories(taut PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The search's private headers: src/search/*.hpp, included as "search/NAME.hpp".
target_include_directories(taut PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(taut PUBLIC cxx_std_20)
target_link_libraries(taut PUBLIC Threads::Threads)
find_package(nlohmann_json CONFIG REQUIRED)
target_link_libraries(taut PUBLIC nlohmann_json::nlohmann_json)  # io/json.hpp

# The graph file's checksum: xxHash (Debian libxxhash-dev), header only (XXH_INLINE_ALL), so
# nothing is linked and the exported package needs nothing.
include(CheckIncludeFileCXX)
check_include_file_cxx(xxhash.h TAUT_HAVE_XXHASH_H)
if(NOT TAUT_HAVE_XXHASH_H)
  message(FATAL_ERROR "xxhash.h not found: install libxxhash-dev (scripts/setup.sh)")
endif()

# ROS map_server maps: YAML metadata and PNG images (Debian libyaml-cpp-dev, libspng-dev).
# Imported targets only, so that the exported package names no path of this machine.
find_package(yaml-cpp CONFIG REQUIRED)
find_package(spng REQUIRED)  # cmake/Findspng.cmake: spng::spng
target_link_libraries(taut PRIVATE yaml-cpp spng::spng)

# ---- the paper's baselines (HA*, HTheta*, RHCF): for the tests and the benchmarks only ----
# Neither installed nor part of the public headers: their headers are next to their sources and
# included as "baselines/NAME.hpp".
if(TAUT_BUILD_TESTS OR TAUT_BUILD_BENCH)
  add_library(taut_baselines STATIC src/baselines/hastar.cpp src/baselines/rhcf.cpp
              src/baselines/voronoi.cpp)
  target_include_directories(taut_baselines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(taut_baselines PUBLIC taut)
endif()

# ---- the command-line program ----
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
add_executable(taut_cli apps/taut.cpp)
set_target_properties(taut_cli PROPERTIES OUTPUT_NAME taut)
target_link_libraries(taut_cli PRIVATE taut CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(taut_cli PRIVATE TAUT_VERSION="${PROJECT_VERSION}")

# ---- the viewer: an HTTP server with its page embedded at build time (docs/viewer.md) ----
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # Debian's build: with its flags
set(TAUT_WEB_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/web/app.js
  ${CMAKE_CURRENT_SOURCE_DIR}/web/style.css)
set(TAUT_WEB_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/taut_web_assets.hpp)
list(JOIN TAUT_WEB_FILES "|" taut_web_inputs)
add_custom_command(OUTPUT ${TAUT_WEB_HEADER}
  COMMAND ${CMAKE_COMMAND} -DINPUTS=${taut_web_inputs} -DOUTPUT=${TAUT_WEB_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${TAUT_WEB_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding web/ into the viewer" VERBATIM)
find_package(ZLIB REQUIRED)
# Not installed: its headers are private, next to its sources in src/viewer/ (namespace
# taut::viewer), included as "viewer/NAME.hpp" by the program, its tests and its fuzz target.
add_library(taut_viewer STATIC src/viewer/server.cpp src/viewer/request.cpp src/viewer/responses.cpp
            src/viewer/transport.cpp src/viewer/server_http.cpp ${TAUT_WEB_HEADER})
target_include_directories(taut_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(taut_viewer PUBLIC taut PRIVATE ZLIB::ZLIB)
target_sources(taut_cli PRIVATE apps/serve.cpp)
target_link_libraries(taut_cli PRIVATE taut_viewer)

if(TAUT_BUILD_EXAMPLES)
  add_executable(example_paths examples/paths.cpp)
  target_link_libraries(example_paths PRIVATE taut)
  target_compile_definitions(example_paths PRIVATE
    TAUT_EXAMPLE_MAP="${CMAKE_CURRENT_SOURCE_DIR}/tests/maps/ros/office.yaml")
endif()

if(TAUT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TAUT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TAUT_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(TAUT_BUILD_PYTHON AND TAUT_SANITIZE)
  # An instrumented extension cannot be loaded by an uninstrumented python3.
  message(STATUS "TAUT_SANITIZE: the Python module is not built")
elseif(TAUT_BUILD_PYTHON)
  # Debian's interpreter is the one python3-numpy and python3-pytest install into; a python3
  # found first on PATH (pyenv, a virtualenv) may lack them. -DPython_EXECUTABLE=... overrides.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python COMPONENTS Interpreter Development.Module QUIET)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "pybind11 not found: the Python module is not built")
  endif()
endif()

# ---- install: headers, library, program, and a CMake package (find_package(taut CONFIG)) ----
# Relocatable: tests/consumer/run.sh builds against a moved copy of the installed prefix.
include(CMakePackageConfigHelpers)
install(TARGETS taut EXPORT tautTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})  # its include directory: INSTALL_INTERFACE above
install(TARGETS taut_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY include/taut DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})  # the public headers
set(TAUT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/taut)
install(EXPORT tautTargets NAMESPACE taut:: DESTINATION ${TAUT_CMAKE_DIR})
configure_package_config_file(cmake/tautConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tautConfig.cmake INSTALL_DESTINATION ${TAUT_CMAKE_DIR})
# 0.x: a minor version may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tautConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tautConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/tautConfigVersion.cmake cmake/Findspng.cmake
  DESTINATION ${TAUT_CMAKE_DIR})
