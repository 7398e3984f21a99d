# libFuzzer targets (clang): fuzz/<name>_fuzz.cpp -> bin/<name>_fuzz.
# Corpora live in fuzz/corpus/<name>/ and are committed.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NMC_BUILD_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++)")
endif()
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(source ${fuzz_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  if(name STREQUAL "decode_fuzz")
    # The decoder path must not pull in encoder, remesher or metric code.
    target_link_libraries(${name} PRIVATE nmc::nmc_coding_decoder)
  else()
    target_link_libraries(${name} PRIVATE nmc::nmc)
  endif()
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
