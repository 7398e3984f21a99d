cmake_minimum_required(VERSION 3.22)
project(nmc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(NMC_WERROR "Treat warnings as errors" OFF)
option(NMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NMC_BUILD_TESTS "Build the tests" ON)
option(NMC_BUILD_BENCH "Build the benchmarks" ON)
option(NMC_BUILD_FUZZ "Build the libFuzzer targets (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(nmc_warnings)
include(GNUInstallDirs)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(NMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Fuzz builds instrument the library too, so libFuzzer sees its coverage.
if(NMC_BUILD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Threads REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(src)
add_subdirectory(apps/cli)

if(NMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NMC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(NMC_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Install: headers, libraries and a CMake package (find_package(nmc) -> nmc::nmc).
include(CMakePackageConfigHelpers)
install(DIRECTORY include/nmc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT nmcTargets NAMESPACE nmc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nmc)
configure_package_config_file(cmake/nmcConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/nmcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nmc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/nmcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nmcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/nmcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nmc)
