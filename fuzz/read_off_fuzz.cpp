// SPDX-License-Identifier: MIT
// read_off_fuzz.cpp — libFuzzer target for the OFF reader (see reader_fuzz.h
// for what it checks).
#include <cstddef>
#include <cstdint>

#include "reader_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nmc::fuzz::fuzz_reader(data, size, nmc::MeshFormat::Off);
}
