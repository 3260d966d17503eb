# libFuzzer targets for the readers (issue 4): the measurement CSV reader, the YAML config
# loader and the coefficient-list parser. Built with -DJOINTDYN_BUILD_FUZZ=ON and clang only;
# scripts/fuzz configures build-fuzz and runs every target for a bounded time.
# ASan and UBSan are on in the targets and in the reader libraries they exercise.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR
    "JOINTDYN_BUILD_FUZZ=ON needs clang (libFuzzer), but CMAKE_CXX_COMPILER is "
    "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a separate build folder with "
    "  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DJOINTDYN_BUILD_FUZZ=ON -DJOINTDYN_BUILD_TESTS=OFF "
    "or simply run scripts/fuzz.")
endif()

set(JOINTDYN_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
# Instrument the code under test (coverage feedback + sanitizers), not only the harnesses.
foreach(lib jointdyn_core jointdyn_model jointdyn_analysis jointdyn_io)
  target_compile_options(${lib} PRIVATE ${JOINTDYN_FUZZ_FLAGS})
endforeach()

file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer -g -Wall -Wextra)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE jointdyn::io)
endforeach()
