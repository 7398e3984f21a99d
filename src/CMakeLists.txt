# One library per pipeline stage; dependencies point downstream only:
#   core <- io, mesh <- metric, mesh <- wavelet. The umbrella target nmc::nmc links them all.
function(nmc_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(nmc::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  nmc_set_warnings(${name})
  install(TARGETS ${name} EXPORT nmcTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

file(GLOB NMC_CORE_SOURCES CONFIGURE_DEPENDS core/*.cpp)
file(GLOB NMC_IO_SOURCES CONFIGURE_DEPENDS io/*.cpp)
file(GLOB NMC_MESH_SOURCES CONFIGURE_DEPENDS mesh/*.cpp)
file(GLOB NMC_METRIC_SOURCES CONFIGURE_DEPENDS metric/*.cpp)
# The decoder path links nmc_wavelet (stencils, inverse) but not
# nmc_wavelet_forward (the analysis, with its sparse solves).
set(NMC_WAVELET_SOURCES wavelet/stencil.cpp wavelet/wavelet.cpp)
set(NMC_WAVELET_FORWARD_SOURCES wavelet/wavelet_forward.cpp)

nmc_add_library(nmc_core SOURCES ${NMC_CORE_SOURCES})
nmc_add_library(nmc_mesh SOURCES ${NMC_MESH_SOURCES} DEPS nmc_core)
nmc_add_library(nmc_io SOURCES ${NMC_IO_SOURCES} DEPS nmc_core)
nmc_add_library(nmc_metric SOURCES ${NMC_METRIC_SOURCES} DEPS nmc_mesh Threads::Threads
  PRIVATE_DEPS embree)
nmc_add_library(nmc_wavelet SOURCES ${NMC_WAVELET_SOURCES} DEPS nmc_mesh)
file(GLOB NMC_REMESH_SOURCES CONFIGURE_DEPENDS remesh/*.cpp)
nmc_add_library(nmc_wavelet_forward SOURCES ${NMC_WAVELET_FORWARD_SOURCES} DEPS nmc_wavelet PRIVATE_DEPS Eigen3::Eigen)
# The coder: the decoder side (range decoder, connectivity and zerotree
# decoders, container reader, reconstruction, decode()/inspect()) links only
# nmc_wavelet (inverse) and nmc_mesh; the encoder side adds the forward
# transform.
set(NMC_CODING_DECODER_SOURCES coding/arith_shared.cpp coding/codec_decode.cpp coding/connectivity_decoder.cpp
  coding/connectivity_shared.cpp coding/container_reader.cpp coding/edge_tree.cpp coding/reconstruct.cpp
  coding/zerotree_decoder.cpp)
set(NMC_CODING_ENCODER_SOURCES coding/arith_encoder.cpp coding/codec_encode.cpp coding/connectivity_encoder.cpp
  coding/container_writer.cpp coding/zerotree_encoder.cpp)
nmc_add_library(nmc_coding_decoder SOURCES ${NMC_CODING_DECODER_SOURCES} DEPS nmc_wavelet)
nmc_add_library(nmc_coding_encoder SOURCES ${NMC_CODING_ENCODER_SOURCES} DEPS nmc_coding_decoder nmc_wavelet_forward)
nmc_add_library(nmc_remesh SOURCES ${NMC_REMESH_SOURCES} DEPS nmc_wavelet nmc_metric PRIVATE_DEPS embree Eigen3::Eigen)

add_library(nmc INTERFACE)
add_library(nmc::nmc ALIAS nmc)
target_link_libraries(nmc INTERFACE nmc_core nmc_io nmc_mesh nmc_metric nmc_wavelet nmc_wavelet_forward nmc_remesh
  nmc_coding_decoder nmc_coding_encoder)
install(TARGETS nmc EXPORT nmcTargets)
