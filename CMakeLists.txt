cmake_minimum_required(VERSION 3.16)
project(jointdyn VERSION 0.1.0 LANGUAGES CXX)

option(JOINTDYN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(JOINTDYN_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(JOINTDYN_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(JOINTDYN_SANITIZE "Build with -fsanitize=address,undefined" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(JOINTDYN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(JOINTDYN_SANITIZE OR JOINTDYN_BUILD_FUZZ)
  # Under ASan, Eigen stops assuming malloc is 16-byte aligned and switches to its handmade
  # aligned allocator; Debian's libceres (not instrumented) frees and allocates with plain malloc,
  # so a matrix crossing the library boundary is freed the wrong way (heap-buffer-overflow in
  # handmade_aligned_free). glibc's malloc is 16-byte aligned on x86_64: say so.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# Boost.Odeint (header-only; used by analysis/ode_integrator.cpp alone).
find_package(Boost 1.74 REQUIRED)
# Rigid-body dynamics of the arm (model/kdl_backend.cpp) and its URDF reader (io/config/urdf_reader.cpp).
# Debian's orocos_kdl config gives a plain library name (orocos_kdl_LIBRARIES = orocos-kdl, headers
# in /usr/include), which the installed package passes on as -lorocos-kdl; urdfdom gives imported
# targets (urdfdom::urdfdom_model), so cmake/jointdynConfig.cmake.in finds it again.
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
if(NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
endif()

# Per-module include roots (src/CMakeLists.txt): build/include/<module>/<module> -> src/<module>.
set(JOINTDYN_INCLUDE_ROOTS ${PROJECT_BINARY_DIR}/include)
add_subdirectory(src)

if(JOINTDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(JOINTDYN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(JOINTDYN_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Installed tree: bin/jointdyn, share/jointdyn/configs/, and the CMake package (src/CMakeLists.txt
# installs the libraries and headers): lib/cmake/jointdyn/jointdyn{Config,ConfigVersion,Targets}.cmake.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(JOINTDYN_INSTALL_CONFIGSDIR share/jointdyn/configs)
set(JOINTDYN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/jointdyn)
install(TARGETS jointdyn RUNTIME DESTINATION bin)
install(DIRECTORY configs/ DESTINATION ${JOINTDYN_INSTALL_CONFIGSDIR} FILES_MATCHING PATTERN "*.yaml" PATTERN "*.urdf" PATTERN "*.md")
install(EXPORT jointdynTargets NAMESPACE jointdyn:: DESTINATION ${JOINTDYN_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/jointdynConfig.cmake.in ${PROJECT_BINARY_DIR}/jointdynConfig.cmake
                              INSTALL_DESTINATION ${JOINTDYN_INSTALL_CMAKEDIR}
                              PATH_VARS JOINTDYN_INSTALL_CONFIGSDIR)
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/jointdynConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/jointdynConfig.cmake ${PROJECT_BINARY_DIR}/jointdynConfigVersion.cmake
        DESTINATION ${JOINTDYN_INSTALL_CMAKEDIR})
