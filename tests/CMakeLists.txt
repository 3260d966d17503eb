# One GoogleTest executable per module (tests/<module>_*_test.cpp), discovered test by test so
# `ctest -j` runs them in parallel. Adding a test file needs no edit here.
find_package(GTest REQUIRED)
include(GoogleTest)

set(JOINTDYN_REAL_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/real" CACHE PATH
    "Folder with the real recordings (emps/, undcmotor/); tests skip when it is absent")

foreach(module core model analysis io pipeline identify design cli)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}_*_test.cpp)
  if(NOT srcs)
    continue()
  endif()
  add_executable(test_${module} ${srcs})
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Tests may use any module (the library targets enforce the direction among themselves).
  target_link_libraries(test_${module} PRIVATE jointdyn::io GTest::gtest GTest::gtest_main)
  if(module STREQUAL "pipeline")
    target_link_libraries(test_pipeline PRIVATE jointdyn::pipeline)
  endif()
  target_compile_definitions(test_${module} PRIVATE
    JOINTDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    JOINTDYN_BIN="$<TARGET_FILE:jointdyn>"
    JOINTDYN_REAL_DATA_DIR="${JOINTDYN_REAL_DATA_DIR}")
  if(module STREQUAL "cli")
    add_dependencies(test_cli jointdyn)
  endif()
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES TIMEOUT 600)
endforeach()
