cmake_minimum_required(VERSION 3.25)
project(uavnav VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UAVNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UAVNAV_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(UAVNAV_WITH_MPI "Use MPI for cluster runs when it is found" ON)
option(UAVNAV_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(BUILD_TESTING "Build the test suite" ON)
option(UAVNAV_BUILD_PYTHON "Build the Python module (python/, needs pybind11 and numpy)" ON)
if(UAVNAV_BUILD_PYTHON)
  # The layer libraries are linked into the Python extension module, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
if(UAVNAV_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

# Flags every uavnav target gets, through a target rather than global add_compile_options.
# No -march=native and no -ffast-math: results must be byte-identical across machines.
add_library(uavnav_build_flags INTERFACE)
target_compile_options(uavnav_build_flags INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${UAVNAV_WERROR}>:-Werror>)
if(UAVNAV_SANITIZE)
  # -Wmaybe-uninitialized: GCC's analysis gives false positives under -fsanitize (std::regex,
  # std::function internals), so with UAVNAV_WERROR it would fail on library code we do not own.
  target_compile_options(uavnav_build_flags INTERFACE -O0 -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=all
                         -Wno-maybe-uninitialized)
  target_link_options(uavnav_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# Optimisation by role, for the compile time of a 2-core CI machine; results do not depend on
# the level (strict IEEE arithmetic, no fused multiply-add; the goldens check it).
# - The hot paths (channel, energy, env, rl: the step, the planner, the update) keep the
#   build type's level; under the sanitizers they get -O1, and everything else -O0, since the
#   instrumented -O1 takes about three times as long to compile as -O0.
# - Glue (the command's argument parsing, the test programs) gets -O1 in a release build.
add_library(uavnav_hot_path_flags INTERFACE)
if(UAVNAV_SANITIZE)
  target_compile_options(uavnav_hot_path_flags INTERFACE -O1)
endif()
add_library(uavnav_glue_flags INTERFACE)
if(NOT UAVNAV_SANITIZE AND CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
  target_compile_options(uavnav_glue_flags INTERFACE -O1)
endif()

# One static library per layer, each linking only the layers below it (docs/architecture.md):
#   core <- channel, energy, scenario <- env <- rl <- experiments <- the command.
# tests/layers_test.cpp checks that no source includes a layer above its own.
function(uavnav_layer name)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(uavnav_${name} STATIC ${sources})
  add_library(uavnav::${name} ALIAS uavnav_${name})
  set_target_properties(uavnav_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(uavnav_${name} PUBLIC
                             $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                             $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
                             $<INSTALL_INTERFACE:include>
                             PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(uavnav_${name} PRIVATE $<BUILD_INTERFACE:uavnav_build_flags>)
endfunction()

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/include/uavnav/core/version.hpp
               @ONLY)

uavnav_layer(core)
target_link_libraries(uavnav_core PUBLIC nlohmann_json::nlohmann_json Threads::Threads
                                  PRIVATE tomlplusplus::tomlplusplus)

uavnav_layer(channel)
target_link_libraries(uavnav_channel PRIVATE $<BUILD_INTERFACE:uavnav_hot_path_flags>)
target_link_libraries(uavnav_channel PUBLIC uavnav_core)
uavnav_layer(energy)
target_link_libraries(uavnav_energy PRIVATE $<BUILD_INTERFACE:uavnav_hot_path_flags>)
target_link_libraries(uavnav_energy PUBLIC uavnav_core)
uavnav_layer(scenario)
target_link_libraries(uavnav_scenario PUBLIC uavnav_core)
uavnav_layer(env)
target_link_libraries(uavnav_env PRIVATE $<BUILD_INTERFACE:uavnav_hot_path_flags>)
# The episode gain table's kernels (src/env/simd/gain_table.hpp) give the same bits at every
# level: no fused multiply-add in them nor in the step; the AVX-512F one runs only on such CPUs.
set(uavnav_env_dir ${PROJECT_SOURCE_DIR}/src/env)
set_source_files_properties(${uavnav_env_dir}/uav_env.cpp
                            ${uavnav_env_dir}/simd/gain_table_scalar.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(${uavnav_env_dir}/simd/gain_table_avx512.cpp PROPERTIES
                              COMPILE_OPTIONS "-ffp-contract=off;-mavx512f")
endif()
target_link_libraries(uavnav_env PUBLIC uavnav_scenario PRIVATE uavnav_channel uavnav_energy)

uavnav_layer(rl)
target_link_libraries(uavnav_rl PRIVATE $<BUILD_INTERFACE:uavnav_hot_path_flags>)
# Public: rl's headers hold Eigen matrices (the networks and the replay memory).
target_link_libraries(uavnav_rl PUBLIC uavnav_env Eigen3::Eigen)
target_compile_definitions(uavnav_rl PUBLIC EIGEN_MPL2_ONLY)
# Its vector kernels must give the bits of its scalar one: no fused multiply-add. One
# translation unit per instruction set (src/rl/simd/kernels.hpp); the wider ones are compiled
# for their instruction set and only called on a CPU that has it.
set(uavnav_simd_dir ${PROJECT_SOURCE_DIR}/src/rl/simd)
set_source_files_properties(${uavnav_simd_dir}/scalar.cpp ${uavnav_simd_dir}/sse2.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(${uavnav_simd_dir}/avx.cpp PROPERTIES
                              COMPILE_OPTIONS "-ffp-contract=off;-mavx")
  set_source_files_properties(${uavnav_simd_dir}/avx512.cpp PROPERTIES
                              COMPILE_OPTIONS "-ffp-contract=off;-mavx512f")
endif()

uavnav_layer(experiments)
target_link_libraries(uavnav_experiments PUBLIC uavnav_rl
                      PRIVATE tomlplusplus::tomlplusplus Threads::Threads)
target_compile_definitions(uavnav_experiments PRIVATE UAVNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_precompile_headers(uavnav_experiments PRIVATE <nlohmann/json.hpp> <string> <vector>)
if(MPI_CXX_FOUND)
  target_link_libraries(uavnav_experiments PRIVATE MPI::MPI_CXX)
  target_compile_definitions(uavnav_experiments PRIVATE UAVNAV_HAVE_MPI=1)
endif()

# Everything, for the command, the tests and the benchmarks.
add_library(uavnav_lib INTERFACE)
add_library(uavnav::uavnav ALIAS uavnav_lib)
set_target_properties(uavnav_lib PROPERTIES EXPORT_NAME uavnav)
target_link_libraries(uavnav_lib INTERFACE uavnav_experiments uavnav_rl uavnav_env
                      uavnav_scenario uavnav_channel uavnav_energy uavnav_core
                      $<BUILD_INTERFACE:uavnav_build_flags>)

file(GLOB UAVNAV_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
add_executable(uavnav ${UAVNAV_APP_SOURCES})
target_link_libraries(uavnav PRIVATE uavnav_lib CLI11::CLI11 uavnav_glue_flags)
target_precompile_headers(uavnav PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <string> <vector>)

# Install: the libraries and headers as a CMake package (find_package(uavnav)), the command,
# and its data (experiment files, plotting script) in share/uavnav, where the command finds
# them relative to itself, so that the installed tree can be moved.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS uavnav_core uavnav_channel uavnav_energy uavnav_scenario uavnav_env uavnav_rl
                uavnav_experiments uavnav_lib
        EXPORT uavnavTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS uavnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/uavnav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/include/uavnav/core/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/uavnav/core)
install(DIRECTORY configs/experiments DESTINATION ${CMAKE_INSTALL_DATADIR}/uavnav/configs)
install(PROGRAMS scripts/plot_results.py DESTINATION ${CMAKE_INSTALL_DATADIR}/uavnav/scripts)
install(EXPORT uavnavTargets NAMESPACE uavnav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uavnav)
configure_package_config_file(cmake/uavnavConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/uavnavConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uavnav)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/uavnavConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/uavnavConfig.cmake ${PROJECT_BINARY_DIR}/uavnavConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uavnav)

if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UAVNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(UAVNAV_BUILD_PYTHON)
  add_subdirectory(python)
endif()
