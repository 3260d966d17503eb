# One static library per module; dependencies point one way:
#   cli -> io -> {identify, design} -> analysis -> model -> core
# Each module lists exactly what it may link, so a wrong include fails the build.
# Sources are globbed per folder, so adding a file needs no edit here.

function(jointdyn_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(srcs)
    add_library(jointdyn_${name} STATIC ${srcs})
    target_include_directories(jointdyn_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_features(jointdyn_${name} PUBLIC cxx_std_17)
    target_compile_options(jointdyn_${name} PRIVATE -Wall -Wextra -Wpedantic)
    target_link_libraries(jointdyn_${name} PUBLIC ${M_DEPS})
  else()  # header-only so far
    add_library(jointdyn_${name} INTERFACE)
    target_include_directories(jointdyn_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_features(jointdyn_${name} INTERFACE cxx_std_17)
    target_link_libraries(jointdyn_${name} INTERFACE ${M_DEPS})
  endif()
  add_library(jointdyn::${name} ALIAS jointdyn_${name})
endfunction()

jointdyn_module(core     DEPS Eigen3::Eigen)
jointdyn_module(model    DEPS jointdyn::core)
jointdyn_module(analysis DEPS jointdyn::model)
jointdyn_module(identify DEPS jointdyn::analysis Ceres::ceres Threads::Threads)
jointdyn_module(design   DEPS jointdyn::analysis NLopt::nlopt)
jointdyn_module(io       DEPS jointdyn::identify jointdyn::design yaml-cpp::yaml-cpp nlohmann_json::nlohmann_json)
jointdyn_module(pipeline DEPS jointdyn::io)

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(jointdyn ${cli_srcs})
target_link_libraries(jointdyn PRIVATE jointdyn::pipeline CLI11::CLI11 Threads::Threads)
target_compile_options(jointdyn PRIVATE -Wall -Wextra)
