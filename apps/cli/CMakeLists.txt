find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
file(GLOB NMC_CLI_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(nmc_cli ${NMC_CLI_SOURCES})
set_target_properties(nmc_cli PROPERTIES OUTPUT_NAME nmc)
target_link_libraries(nmc_cli PRIVATE nmc::nmc CLI11::CLI11 nlohmann_json::nlohmann_json)
nmc_set_warnings(nmc_cli)
# Unity build: CLI11 2.1 is header-only with namespace-scope validator
# objects, so every file that includes it compiled ~18 s of CLI11 under ASan
# (a whole command file ~40 s, a third of make test's build). Built as two
# units (five files each, one per core) it is compiled twice. Helpers private
# to a command file must therefore have distinct names; shared ones are in
# cli_common.
set_target_properties(nmc_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)
install(TARGETS nmc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
