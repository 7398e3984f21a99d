# One GoogleTest executable per module: tests/<module>/*_test.cpp.
# Tests that read ../shared/data/meshes skip with a message when it is absent.
find_package(GTest REQUIRED)
include(GoogleTest)

get_filename_component(NMC_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

add_library(nmc_test_support STATIC support/test_support.cpp)
target_include_directories(nmc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nmc_test_support PUBLIC nmc::nmc GTest::gtest)
target_compile_definitions(nmc_test_support PUBLIC
  NMC_SHARED_DIR="${NMC_SHARED_DIR}"
  NMC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  NMC_CLI_PATH="$<TARGET_FILE:nmc_cli>")
nmc_set_warnings(nmc_test_support)

foreach(module core io mesh metric wavelet remesh coding cli)
  file(GLOB sources CONFIGURE_DEPENDS ${module}/*_test.cpp)
  if(sources)
    add_executable(${module}_test ${sources})
    target_link_libraries(${module}_test PRIVATE nmc_test_support GTest::gtest_main)
    nmc_set_warnings(${module}_test)
    # Unity build: GoogleTest (and, for the CLI tests, nlohmann/json's
    # parser) is compiled once per test executable, not once per file.
    set_target_properties(${module}_test PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
    if(module STREQUAL "cli")
      add_dependencies(${module}_test nmc_cli)
    endif()
    # Tests whose name contains "Slow" get the label "<module>-slow" (one
    # label: gtest_discover_tests cannot pass a list), which ctest -L slow and
    # -L <module> both select, as regular expressions; all run in make test.
    gtest_discover_tests(${module}_test DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow*"
      PROPERTIES LABELS ${module} TIMEOUT 600)
    gtest_discover_tests(${module}_test DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow*"
      PROPERTIES LABELS ${module}-slow TIMEOUT 600)
  endif()
endforeach()

# A tiny consumer project built against the installed package (find_package(nmc)).
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND} -DNMC_BUILD_DIR=${PROJECT_BINARY_DIR}
          -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_consumer
          -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -DNMC_SANITIZE=${NMC_SANITIZE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer_test.cmake)
set_tests_properties(package_consumer PROPERTIES LABELS "package;slow" TIMEOUT 600)

# The house format (.clang-format): fails when a source differs from what
# clang-format 14 makes of it (`make format` rewrites them); skipped where
# clang-format-14 is missing (exit 2; scripts/install-deps.sh installs it).
add_test(NAME format_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(format_check PROPERTIES LABELS "style" TIMEOUT 300 SKIP_RETURN_CODE 2)
