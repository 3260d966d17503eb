# A project outside jointdyn that uses its installed CMake package, as README "Using jointdyn
# from C++" shows. Built and run by the package_consumer ctest (tests/package_consumer_test.sh)
# against a fresh `cmake --install` of the build under test.
cmake_minimum_required(VERSION 3.16)
project(jointdyn_consumer LANGUAGES CXX)

find_package(jointdyn 0.1 REQUIRED)

add_executable(paper_margins main.cpp)
# io brings identify, design, analysis, model and core (and their third-party libraries).
target_link_libraries(paper_margins PRIVATE jointdyn::io)
target_compile_definitions(paper_margins PRIVATE CONSUMER_CONFIGS_DIR="${jointdyn_CONFIGS_DIR}")
