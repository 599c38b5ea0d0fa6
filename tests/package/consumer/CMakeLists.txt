# A project outside auvgrav that uses its installed CMake package (tests/package/consumer_test.sh).
cmake_minimum_required(VERSION 3.16)
project(auvgrav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(auvgrav 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE auvgrav::models auvgrav::engine auvgrav::io)
