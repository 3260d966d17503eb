# The Python module (issue 14 item 2): build/python/jointdyn/ holds __init__.py and the compiled
# _jointdyn extension, so `PYTHONPATH=build/python python3 -c "import jointdyn"` works; `cmake
# --install` puts the same folder under JOINTDYN_PYTHON_INSTALL_DIR. Built for Debian's python3
# (/usr/bin/python3, where python3-pybind11, python3-numpy and python3-pytest install) unless
# Python3_EXECUTABLE names another; a pyenv python3 earlier on PATH is not used.
if(JOINTDYN_SANITIZE OR JOINTDYN_BUILD_FUZZ)
  message(STATUS "jointdyn Python module: not built with JOINTDYN_SANITIZE or JOINTDYN_BUILD_FUZZ (an "
                 "ASan-instrumented extension cannot be loaded by an uninstrumented python3)")
  return()
endif()
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "python3 the jointdyn module is built for and tested with (Debian's: python3-numpy, python3-pytest)")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "jointdyn Python module: not built (needs python3-dev and pybind11-dev: scripts/setup)")
  return()
endif()
message(STATUS "jointdyn Python module: for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

# The module's libraries go into a shared object: compile them position-independent.
foreach(m core model analysis identify design io pipeline)
  get_target_property(type jointdyn_${m} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    set_target_properties(jointdyn_${m} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endforeach()

set(JOINTDYN_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "Folder to put on sys.path for `import jointdyn`")
set(JOINTDYN_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "python3 the module is built for (tests/python runs under it)")
# NO_EXTRAS: no LTO (a link of minutes on this machine for no measurable gain) and no strip.
pybind11_add_module(jointdyn_python MODULE NO_EXTRAS ${CMAKE_CURRENT_SOURCE_DIR}/jointdyn_module.cpp
                    ${CMAKE_CURRENT_SOURCE_DIR}/arm_module.cpp ${CMAKE_CURRENT_SOURCE_DIR}/arm_identify_module.cpp)
# Its own headers as "python/file.hpp", as every module's: an include root holding python -> src/python.
set(python_root ${JOINTDYN_INCLUDE_ROOTS}/python)
file(MAKE_DIRECTORY ${python_root})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${python_root}/python SYMBOLIC)
target_include_directories(jointdyn_python PRIVATE ${python_root})
target_link_libraries(jointdyn_python PRIVATE jointdyn::pipeline)
target_compile_options(jointdyn_python PRIVATE -Wall -Wextra)
set_target_properties(jointdyn_python PROPERTIES OUTPUT_NAME _jointdyn
                      LIBRARY_OUTPUT_DIRECTORY ${JOINTDYN_PYTHON_DIR}/jointdyn)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/jointdyn/__init__.py ${JOINTDYN_PYTHON_DIR}/jointdyn/__init__.py COPYONLY)

set(JOINTDYN_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages" CACHE STRING
    "Where `cmake --install` puts the jointdyn Python package (relative to the prefix)")
install(TARGETS jointdyn_python LIBRARY DESTINATION ${JOINTDYN_PYTHON_INSTALL_DIR}/jointdyn)
# Its copy of the Ceres plugin (identify/solver_plugin.cpp looks beside the module first), so an
# installed or moved module fits without the build tree.
install(TARGETS jointdyn_ceres LIBRARY DESTINATION ${JOINTDYN_PYTHON_INSTALL_DIR}/jointdyn)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/jointdyn/__init__.py DESTINATION ${JOINTDYN_PYTHON_INSTALL_DIR}/jointdyn)
