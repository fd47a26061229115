# A tiny project that uses an installed uavnav through find_package (tests/package/).
cmake_minimum_required(VERSION 3.25)
project(uavnav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(uavnav 0.2 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE uavnav::uavnav)
