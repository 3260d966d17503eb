# tests/checks/includes.cmake (cmake -DSRC=<src> -P): issue 10 item 7, the part the include
# path cannot enforce (Ceres and NLopt install their headers in /usr/include, visible to all):
# - <ceres/...> only in src/identify/*.cpp, <nlopt...> only in src/design/*.cpp, never in a header;
# - <boost/numeric/odeint...> only in src/analysis/ode_integrator.cpp (issue 12: one boundary file);
# - <kdl/...> (Orocos KDL) only in src/model/kdl_backend.cpp, <urdf*> / <console_bridge/...>
#   (urdfdom) only in src/io/urdf_reader.cpp (issue 12);
# - <yaml-cpp/...> only in src/io/, <CLI/...> (CLI11) only in src/cli/ (the README's layout);
# - project includes are "module/file.hpp", never "../x.hpp" (a relative path would walk around
#   the per-module include roots that tests/checks/layering.cmake checks);
# - YAML::Load* only in io/yaml_reader.cpp, so every YAML file goes through load_yaml_file and
#   its duplicate-key check (issue 10 item 6).
# Prints every offender and fails.
if(NOT SRC)
  message(FATAL_ERROR "usage: cmake -DSRC=<src dir> -P includes.cmake")
endif()
file(GLOB_RECURSE files RELATIVE ${SRC} ${SRC}/*.cpp ${SRC}/*.hpp ${SRC}/*.h)
list(SORT files)
set(offenders "")
set(count 0)
foreach(f ${files})
  math(EXPR count "${count} + 1")
  if(NOT f STREQUAL "io/yaml_reader.cpp")
    file(STRINGS ${SRC}/${f} loads REGEX "YAML::Load")
    foreach(l ${loads})
      string(REPLACE ";" "" l "${l}")  # a list separator to CMake
      string(STRIP "${l}" l)
      list(APPEND offenders "src/${f}: ${l}  (read YAML with io::load_yaml_file, which rejects duplicate keys)")
    endforeach()
  endif()
  file(STRINGS ${SRC}/${f} lines REGEX "^[ \t]*#[ \t]*include")
  foreach(l ${lines})
    string(STRIP "${l}" l)
    if(l MATCHES "<(ceres/[^>]*)>")
      if(NOT f MATCHES "^identify/([^/]*|ceres_plugin/[^/]*)\\.cpp$")
        list(APPEND offenders "src/${f}: ${l}  (Ceres belongs in identify/*.cpp only)")
      endif()
    elseif(l MATCHES "<(nlopt[^>]*)>")
      if(NOT f MATCHES "^design/[^/]*\\.cpp$")
        list(APPEND offenders "src/${f}: ${l}  (NLopt belongs in design/*.cpp only)")
      endif()
    elseif(l MATCHES "<(boost/numeric/odeint[^>]*)>")
      if(NOT f STREQUAL "analysis/ode_integrator.cpp")
        list(APPEND offenders "src/${f}: ${l}  (Boost.Odeint belongs in analysis/ode_integrator.cpp only)")
      endif()
    elseif(l MATCHES "<(kdl/[^>]*)>")
      if(NOT f STREQUAL "model/kdl_backend.cpp")
        list(APPEND offenders "src/${f}: ${l}  (Orocos KDL belongs in model/kdl_backend.cpp only)")
      endif()
    elseif(l MATCHES "<(urdf[^>]*|console_bridge/[^>]*)>")
      if(NOT f STREQUAL "io/urdf_reader.cpp")
        list(APPEND offenders "src/${f}: ${l}  (urdfdom belongs in io/urdf_reader.cpp only)")
      endif()
    elseif(l MATCHES "<(yaml-cpp/[^>]*)>")
      if(NOT f MATCHES "^io/")
        list(APPEND offenders "src/${f}: ${l}  (yaml-cpp belongs in io/ only)")
      endif()
    elseif(l MATCHES "<(CLI/[^>]*)>")
      if(NOT f MATCHES "^cli/")
        list(APPEND offenders "src/${f}: ${l}  (CLI11 belongs in cli/ only)")
      endif()
    elseif(l MATCHES "\"([^\"]*)\"")
      set(inc "${CMAKE_MATCH_1}")
      if(inc MATCHES "(^|/)\\.\\.(/|$)" OR NOT inc MATCHES "^[a-z_]+/[^/]")
        list(APPEND offenders "src/${f}: ${l}  (write \"module/file.hpp\", relative to src/)")
      endif()
    endif()
  endforeach()
endforeach()
list(LENGTH offenders n)
message("check_includes: ${count} files under src/")
foreach(o ${offenders})
  message("  ${o}")
endforeach()
if(n GREATER 0)
  message(FATAL_ERROR "check_includes: ${n} offending include(s)")
endif()
message("check_includes: Ceres only in identify/*.cpp, NLopt only in design/*.cpp, KDL only in model/kdl_backend.cpp, "
        "urdfdom only in io/urdf_reader.cpp, Odeint only in analysis/ode_integrator.cpp, yaml-cpp only in io/, "
        "CLI11 only in cli/, every include module/file.hpp, YAML parsed only by load_yaml_file")
