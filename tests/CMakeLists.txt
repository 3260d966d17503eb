# One GoogleTest executable per module (tests/<module>_*_test.cpp), discovered test by test so
# `ctest -j` runs them in parallel. Adding a test file needs no edit here.
# Each test executable links only its own module (and so sees only the headers of that module
# and of those below it); test_cli runs the binary and links what the binary links.
# Plus the source checks of issue 10 under tests/checks/ (layering, third-party includes, sizes).
find_package(GTest REQUIRED)
include(GoogleTest)

set(JOINTDYN_REAL_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/real" CACHE PATH
    "Folder with the real recordings (emps/, undcmotor/); tests skip when it is absent")

# Per-test timeouts live here, and only here (scripts/test passes no --timeout: ctest's flag
# is ignored for a test with a TIMEOUT property anyway). In Release on the 2-core VM the slowest
# gtest takes under a second and check_layering (one compiler run per module pair) about 25 s,
# so 300 s only catches a hang, even on a loaded machine; sanitizer builds run ~3x slower: 900 s.
set(JOINTDYN_TEST_TIMEOUT "" CACHE STRING
    "Seconds before ctest kills one test (empty: 300, or 900 with JOINTDYN_SANITIZE)")
set(test_timeout ${JOINTDYN_TEST_TIMEOUT})
if(NOT test_timeout AND (JOINTDYN_SANITIZE OR JOINTDYN_BUILD_FUZZ))
  set(test_timeout 900)
elseif(NOT test_timeout)
  set(test_timeout 300)
endif()

foreach(module core model analysis identify design io pipeline cli)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}_*_test.cpp)
  if(NOT srcs)
    continue()
  endif()
  if(module STREQUAL "cli")
    set(under_test jointdyn::pipeline)  # the libraries the jointdyn binary links
  else()
    set(under_test jointdyn::${module})
  endif()
  add_executable(test_${module} ${srcs})
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_${module} PRIVATE ${under_test} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${module} PRIVATE
    JOINTDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    JOINTDYN_BIN="$<TARGET_FILE:jointdyn>"
    JOINTDYN_REAL_DATA_DIR="${JOINTDYN_REAL_DATA_DIR}")
  if(module STREQUAL "cli")
    add_dependencies(test_cli jointdyn)
  endif()
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES TIMEOUT ${test_timeout})
endforeach()

# Every example a reader can copy (README.md, configs/, datasets/, bench/README.md and each
# subcommand's --help "Examples:") runs from a clean copy of the repository: tests/examples/.
# These (and the page in Chromium below) check the docs and the page, which are the same in both
# builds, so they run in the Release build only: under ASan the docs' commands (several
# `jointdyn bench datasets/` runs) took ~280 s on both cores (15 s in Release), the longest test of
# that stage, and the code paths they take are the Cli*/Bench*/Report* suites', which run there.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND JOINTDYN_SANITIZE)
  message(STATUS "docs_examples, report_browser: run in the Release build, not under JOINTDYN_SANITIZE")
elseif(Python3_Interpreter_FOUND)
  set(JOINTDYN_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
      "The folder that the docs' ../shared means (real recordings)")
  set(examples_runner ${CMAKE_CURRENT_SOURCE_DIR}/examples/run_examples.py)
  set(python_examples "")  # ```python blocks run with the module's python3 (listed as illustrative without it)
  if(TARGET jointdyn_python)
    set(python_examples --python ${JOINTDYN_PYTHON_EXECUTABLE} --pythonpath ${JOINTDYN_PYTHON_DIR})
  endif()
  add_test(NAME docs_examples
           COMMAND ${Python3_EXECUTABLE} ${examples_runner} --bin $<TARGET_FILE:jointdyn>
                   --source ${PROJECT_SOURCE_DIR} --shared ${JOINTDYN_SHARED_DIR} --jobs 2 ${python_examples})
  # Several `jointdyn bench datasets/` runs: about 2 cores' worth of work for a minute or more.
  set_tests_properties(docs_examples PROPERTIES TIMEOUT 900 PROCESSORS 2)
  foreach(case broken passing)
    add_test(NAME docs_examples_selftest_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/self_test.py ${case}
                     --bin $<TARGET_FILE:jointdyn> --source ${PROJECT_SOURCE_DIR})
    set_tests_properties(docs_examples_selftest_${case} PROPERTIES TIMEOUT 300)
  endforeach()
  # `jointdyn report`'s page in headless Chromium (clean console, sections, non-blank screenshot).
  # Fails, not skips, when chromium is missing: scripts/setup installs it.
  add_test(NAME report_browser
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_browser_test.py
                   --bin $<TARGET_FILE:jointdyn> --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(report_browser PROPERTIES TIMEOUT ${test_timeout})
else()
  message(STATUS "python3 not found: the docs_examples tests are not added")
endif()

# The Python module's tests (tests/python/, pytest) against the module in build/python and the CLI,
# under the python3 the module was built for (src/python/CMakeLists.txt; not under ASan).
if(TARGET jointdyn_python)
  add_test(NAME python_module
           COMMAND ${JOINTDYN_PYTHON_EXECUTABLE} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/python -q -p no:cacheprovider
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_module PROPERTIES TIMEOUT ${test_timeout} ENVIRONMENT
    "PYTHONPATH=${JOINTDYN_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;JOINTDYN_BIN=$<TARGET_FILE:jointdyn>;JOINTDYN_SOURCE_DIR=${PROJECT_SOURCE_DIR};JOINTDYN_BUILD_DIR=${PROJECT_BINARY_DIR}")
endif()

# --- Source checks (tests/checks/) ---------------------------------------------------------
set(checks ${CMAKE_CURRENT_SOURCE_DIR}/checks)

# Layering: for every module, a file compiled with exactly that target's include path and
# definitions can include the headers of the modules below it and cannot include any other.
set(layering_targets "")
foreach(m core model analysis identify design io pipeline cli)
  if(m STREQUAL "cli")
    set(tgt jointdyn)
  else()
    set(tgt jointdyn_${m})
  endif()
  get_target_property(type ${tgt} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")  # a module with no .cpp yet: what its users would get
    set(inc "$<TARGET_PROPERTY:${tgt},INTERFACE_INCLUDE_DIRECTORIES>")
    set(def "$<TARGET_PROPERTY:${tgt},INTERFACE_COMPILE_DEFINITIONS>")
  else()
    set(inc "$<TARGET_PROPERTY:${tgt},INCLUDE_DIRECTORIES>")
    set(def "$<TARGET_PROPERTY:${tgt},COMPILE_DEFINITIONS>")
  endif()
  string(APPEND layering_targets "set(INCLUDES_${m} \"${inc}\")\nset(DEFINES_${m} \"${def}\")\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/checks/layering_targets.cmake CONTENT "${layering_targets}")
add_test(NAME check_layering
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DSRC=${PROJECT_SOURCE_DIR}/src
                 -DTARGETS=${CMAKE_CURRENT_BINARY_DIR}/checks/layering_targets.cmake
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/checks/layering -DROOTS=${JOINTDYN_INCLUDE_ROOTS}
                 "-DIMPLICIT=${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES}" -P ${checks}/layering.cmake)

# Ceres and NLopt headers only in identify/design .cpp files; includes are "module/file.hpp".
add_test(NAME check_includes COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/src -P ${checks}/includes.cmake)

# No file under src/ over 600 lines, no function over 150 (as universal-ctags reports them).
# Missing tools make the check fail (with the reason), not vanish.
find_package(Python3 COMPONENTS Interpreter)
find_program(JOINTDYN_CTAGS NAMES ctags-universal universal-ctags ctags)
if(NOT JOINTDYN_CTAGS)
  set(JOINTDYN_CTAGS ctags)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME check_sizes COMMAND ${Python3_EXECUTABLE} ${checks}/sizes.py --ctags ${JOINTDYN_CTAGS}
                                    --max-file-lines 600 --max-function-lines 150 ${PROJECT_SOURCE_DIR}/src)
else()
  add_test(NAME check_sizes COMMAND ${CMAKE_COMMAND} -E echo "check_sizes needs python3 (scripts/setup)")
  set_tests_properties(check_sizes PROPERTIES WILL_FAIL TRUE)
endif()
set_tests_properties(check_layering check_includes check_sizes PROPERTIES TIMEOUT ${test_timeout} LABELS checks)

# --- Issue 14: the CMake package and the GNU parallel recipe (h-package) -----------------------
if(Python3_Interpreter_FOUND)
  # Installs this build into a temporary prefix, builds tests/package_consumer/ against it with
  # find_package(jointdyn) and checks its output. Under JOINTDYN_SANITIZE the installed package
  # carries the sanitizer flags in its interface, so the consumer is built with them too.
  add_test(NAME package_consumer
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer_test.py
                   --build ${PROJECT_BINARY_DIR} --source ${PROJECT_SOURCE_DIR} --cmake ${CMAKE_COMMAND}
                   --cxx ${CMAKE_CXX_COMPILER} --build-type ${CMAKE_BUILD_TYPE})
  # README's recipe: 4 shards of `jointdyn bench datasets/` through GNU parallel, merged, equal one run.
  add_test(NAME bench_parallel_shards
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_parallel_shards_test.py
                   --bin $<TARGET_FILE:jointdyn> --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(package_consumer PROPERTIES TIMEOUT ${test_timeout} LABELS package)
  set_tests_properties(bench_parallel_shards PROPERTIES TIMEOUT ${test_timeout} PROCESSORS 2)
else()
  message(STATUS "python3 not found: the package_consumer and bench_parallel_shards tests are not added")
endif()
