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

# No -march=native and no -ffast-math: results must be byte-identical across machines.
add_compile_options(-Wall -Wextra -Wpedantic)
if(UAVNAV_SANITIZE)
  # -O1: cheaper to compile than -O3 on a 2-core CI machine; fast enough to run the suite.
  add_compile_options(-O1 -fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
if(UAVNAV_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

# The simulator and agents: one library that the command, tests and benchmarks link.
file(GLOB_RECURSE UAVNAV_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(uavnav_lib STATIC ${UAVNAV_SOURCES})
# Its vector kernels must give the bits of its scalar one: no fused multiply-add.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/rl/simd_kernels.cpp PROPERTIES
                            COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(uavnav_lib PUBLIC ${PROJECT_SOURCE_DIR}/include
                                      PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(uavnav_lib PUBLIC tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                                        Eigen3::Eigen Threads::Threads)
# The version is typed once, in project() above.
target_compile_definitions(uavnav_lib PUBLIC EIGEN_MPL2_ONLY UAVNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             UAVNAV_VERSION="${PROJECT_VERSION}")
if(MPI_CXX_FOUND)
  target_link_libraries(uavnav_lib PUBLIC MPI::MPI_CXX)
  target_compile_definitions(uavnav_lib PUBLIC UAVNAV_HAVE_MPI=1)
endif()

file(GLOB UAVNAV_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
add_executable(uavnav ${UAVNAV_APP_SOURCES})
target_link_libraries(uavnav PRIVATE uavnav_lib CLI11::CLI11)

enable_testing()
add_subdirectory(tests)
if(UAVNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
