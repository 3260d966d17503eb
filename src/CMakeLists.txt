# One static library per module; dependencies point one way:
#   cli -> pipeline -> io -> {identify, design} -> analysis -> model -> core
# Each module lists exactly what it may link, and the build enforces it: a module's include path
# holds only its own headers and those of the modules it links (below), so an include against
# the direction is "file not found" (tests/checks/layering.cmake proves it for every pair).
# Sources are globbed per folder, so adding a file needs no edit here.
#
# How: headers are included as "module/file.hpp". Each module gets an include root in the build
# tree, build/include/<module>/ (JOINTDYN_INCLUDE_ROOTS), holding one symlink <module> -> src/<module>; that root is the
# module's only PUBLIC include directory. src/ itself is on no include path.
# DEPS propagate (PUBLIC); PRIVATE_DEPS are for third-party libraries whose headers must stay in
# the module's .cpp files (Ceres, NLopt): linked, but not part of the module's interface.
#
# Installed (`cmake --install`, the CMake package of README "Using jointdyn from C++"): each module
# is exported as jointdyn::<module> (static library, lib/), its headers go to
# include/jointdyn/<module>/, and include/jointdyn is the installed include directory, so
# "module/file.hpp" resolves the same way in both trees. The build-tree roots stay BUILD_INTERFACE
# only (the layering above is a property of this build, not of the installed package).

# The include root of one module (also used by the executable and by the layering check).
function(jointdyn_include_root name out_var)
  set(root ${JOINTDYN_INCLUDE_ROOTS}/${name})
  file(MAKE_DIRECTORY ${root})
  # A folder that does not exist yet (a module being added) gets a dangling link that resolves
  # as soon as the folder appears; its first .cpp reconfigures (CONFIGURE_DEPENDS below) and
  # turns the INTERFACE target into a library.
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${name} ${root}/${name} SYMBOLIC)
  set(${out_var} ${root} PARENT_SCOPE)
endfunction()

function(jointdyn_module name)
  # SUBFOLDERS: the module keeps its files in sub-folders (io/: config/, data/, writers/, render/,
  # text/); without it only the module's own folder is globbed (identify/ceres_plugin/ is a plugin
  # of its own, below).
  cmake_parse_arguments(M "SUBFOLDERS" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  set(pattern ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(M_SUBFOLDERS)
    list(APPEND pattern ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*/*.cpp)
  endif()
  jointdyn_include_root(${name} root)
  file(GLOB srcs CONFIGURE_DEPENDS ${pattern})
  if(srcs)
    add_library(jointdyn_${name} STATIC ${srcs})
    target_include_directories(jointdyn_${name} PUBLIC $<BUILD_INTERFACE:${root}>)
    target_compile_features(jointdyn_${name} PUBLIC cxx_std_17)
    target_compile_options(jointdyn_${name} PRIVATE -Wall -Wextra -Wpedantic)
    target_link_libraries(jointdyn_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  else()  # header-only so far (or not there yet)
    add_library(jointdyn_${name} INTERFACE)
    target_include_directories(jointdyn_${name} INTERFACE $<BUILD_INTERFACE:${root}>)
    target_compile_features(jointdyn_${name} INTERFACE cxx_std_17)
    target_link_libraries(jointdyn_${name} INTERFACE ${M_DEPS} ${M_PRIVATE_DEPS})
  endif()
  add_library(jointdyn::${name} ALIAS jointdyn_${name})
  jointdyn_install_module(${name})
endfunction()

include(GNUInstallDirs)
set(JOINTDYN_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/jointdyn)
function(jointdyn_install_module name)
  get_target_property(type jointdyn_${name} TYPE)
  set(scope PUBLIC)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  endif()
  # The include path in the installed tree (the build tree's root above is BUILD_INTERFACE).
  target_include_directories(jointdyn_${name} ${scope} $<INSTALL_INTERFACE:${JOINTDYN_INSTALL_INCLUDEDIR}>)
  set_target_properties(jointdyn_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS jointdyn_${name} EXPORT jointdynTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  # A header whose first line says "INTERNAL to <module>" is the module's own business (it includes
  # a third-party library's headers, or internals nothing outside may rely on): not installed. No
  # public header includes one (tests/checks/includes.cmake checks it).
  # Sub-folders are kept: src/io/config/x.hpp installs as include/jointdyn/io/config/x.hpp.
  file(GLOB headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${name} CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*/*.hpp)
  foreach(h ${headers})
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/${h} first LIMIT_COUNT 1)
    if(NOT first MATCHES "INTERNAL")
      get_filename_component(sub ${h} DIRECTORY)
      install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/${name}/${h} DESTINATION ${JOINTDYN_INSTALL_INCLUDEDIR}/${name}/${sub})
    endif()
  endforeach()
endfunction()

jointdyn_module(core     DEPS Eigen3::Eigen)
jointdyn_module(model    DEPS jointdyn::core PRIVATE_DEPS ${orocos_kdl_LIBRARIES})
jointdyn_module(analysis DEPS jointdyn::model PRIVATE_DEPS Boost::headers)
# identify reaches Ceres' solver through its plugin (identify/least_squares.hpp): the static
# library needs Ceres' headers (ceres/jet.h, header-only) and dlopen, not Ceres' libraries.
jointdyn_module(identify DEPS jointdyn::analysis Threads::Threads PRIVATE_DEPS ${CMAKE_DL_LIBS})
target_include_directories(jointdyn_identify PRIVATE $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
# The Ceres plugin libjointdyn_ceres.so, loaded on the first fit (identify/solver_plugin.cpp): in
# build/lib/jointdyn/ (the build tree's programs find it from their own folder), installed to
# <libdir>/jointdyn/ (bin/../<libdir>/jointdyn/) and beside the installed Python module.
add_library(jointdyn_ceres MODULE ${CMAKE_CURRENT_SOURCE_DIR}/identify/ceres_plugin/ceres_backend.cpp)
target_include_directories(jointdyn_ceres PRIVATE ${JOINTDYN_INCLUDE_ROOTS}/identify)
target_link_libraries(jointdyn_ceres PRIVATE Ceres::ceres)
target_compile_features(jointdyn_ceres PRIVATE cxx_std_17)
target_compile_options(jointdyn_ceres PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(jointdyn_ceres PROPERTIES OUTPUT_NAME jointdyn_ceres PREFIX lib
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/jointdyn
                      CXX_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON)
add_dependencies(jointdyn_identify jointdyn_ceres)
# On the one source file that uses them (not the target: tests/checks/layering.cmake replays the
# targets' definitions on its own command lines).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/identify/solver_plugin.cpp PROPERTIES COMPILE_DEFINITIONS
  "JOINTDYN_PLUGIN_INSTALL_DIR=\"${CMAKE_INSTALL_FULL_LIBDIR}/jointdyn\";JOINTDYN_PLUGIN_LIBDIR=\"${CMAKE_INSTALL_LIBDIR}\"")
install(TARGETS jointdyn_ceres LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/jointdyn)
jointdyn_module(design   DEPS jointdyn::analysis PRIVATE_DEPS NLopt::nlopt)
jointdyn_module(io       SUBFOLDERS DEPS jointdyn::identify jointdyn::design yaml-cpp::yaml-cpp nlohmann_json::nlohmann_json
                         PRIVATE_DEPS urdfdom::urdfdom_model)
jointdyn_module(pipeline DEPS jointdyn::io)

# A sanitized build installs instrumented libraries: their users must compile and link with the
# same runtime (and Eigen's allocator choice, see the top-level CMakeLists.txt). Installed
# interface only: in this tree the flags are set for every target already.
if(JOINTDYN_SANITIZE)
  target_compile_options(jointdyn_core INTERFACE
    "$<INSTALL_INTERFACE:-fsanitize=address,undefined;-fno-omit-frame-pointer;-fno-sanitize-recover=undefined>")
  target_compile_definitions(jointdyn_core INTERFACE $<INSTALL_INTERFACE:EIGEN_MALLOC_ALREADY_ALIGNED=1>)
  target_link_options(jointdyn_core INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
endif()

jointdyn_include_root(cli cli_root)
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(jointdyn ${cli_srcs})
target_include_directories(jointdyn PRIVATE ${cli_root})
target_link_libraries(jointdyn PRIVATE jointdyn::pipeline CLI11::CLI11 Threads::Threads)
target_compile_options(jointdyn PRIVATE -Wall -Wextra)
# The version `jointdyn report` writes into its page (the project's VERSION).
target_compile_definitions(jointdyn PRIVATE JOINTDYN_VERSION=${PROJECT_VERSION})  # unquoted: stringified in the code

# The Python module (pybind11): build/python/jointdyn, skipped with a message without pybind11.
add_subdirectory(python)
