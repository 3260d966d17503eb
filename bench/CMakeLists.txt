# Google Benchmark programs, one per bench/bm_<topic>.cpp (globbed). Built with
# -DJOINTDYN_BUILD_BENCH=ON; run them all with scripts/bench.
find_package(benchmark REQUIRED)
file(GLOB bms CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bm_*.cpp)
foreach(src ${bms})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # The top library (everything below comes with it): bm_suite runs the suite runner, which
  # lives in pipeline (issue 10).
  target_link_libraries(${name} PRIVATE jointdyn::pipeline benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE JOINTDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Closed-form test arms (tests/two_link_closed_form.hpp) for the arm benchmarks.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endforeach()
# MuJoCo as an optional peer of bm_arm only (Debian's libmujoco-dev): compared side by side in one
# run when found; jointdyn itself never links it, and the bench builds without it. Found by header
# and library, not by its package config (Debian 12's names a missing qhull include folder).
find_path(JOINTDYN_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(JOINTDYN_MUJOCO_LIBRARY mujoco)
if(JOINTDYN_MUJOCO_INCLUDE_DIR AND JOINTDYN_MUJOCO_LIBRARY AND TARGET bm_arm)
  target_include_directories(bm_arm SYSTEM PRIVATE ${JOINTDYN_MUJOCO_INCLUDE_DIR})
  target_link_libraries(bm_arm PRIVATE ${JOINTDYN_MUJOCO_LIBRARY})
  target_compile_definitions(bm_arm PRIVATE JOINTDYN_HAVE_MUJOCO=1)
  message(STATUS "bm_arm: MuJoCo found (${JOINTDYN_MUJOCO_LIBRARY}), compared side by side")
endif()
