# libFuzzer targets (clang): fuzz/<name>_fuzz.cpp -> bin/<name>_fuzz.
# Corpora live in fuzz/corpus/<name>/ and are committed.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NMC_BUILD_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++)")
endif()
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
# `make fuzz-build` builds only this target: the fuzzers and the libraries
# they link (not the CLI, the remesher or the encoder), to keep make test short.
add_custom_target(nmc_fuzzers)
foreach(source ${fuzz_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  if(name STREQUAL "decode_fuzz")
    # The decoder path must not pull in encoder, remesher or metric code.
    target_link_libraries(${name} PRIVATE nmc::nmc_coding_decoder)
  else()
    target_link_libraries(${name} PRIVATE nmc::nmc_io)  # the mesh readers and writers
  endif()
  add_dependencies(nmc_fuzzers ${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
