# nmc — top-level entry points (see README.md).
#   make demo   install deps, Release build, run the main job on the generated molecule
#   make test   install deps, ASan+UBSan build with warnings as errors, all tests via CTest
#               (-g1: line tables are all ASan reports need, and the build is ~1 min shorter)
#   make bench  install deps, Release build, benchmarks
#   make fuzz   clang libFuzzer build, run each fuzzer FUZZ_SECONDS (default 300)
#   make format rewrite the C++ sources in the house format (.clang-format; `make test` checks it)
# After any of them the CLI is at build/bin/nmc.
JOBS ?= $(shell nproc)
FUZZ_SECONDS ?= 300
BUILD := build
RELEASE_DIR := $(BUILD)/release
ASAN_DIR := $(BUILD)/asan
FUZZ_DIR := $(BUILD)/fuzz
DEMO_DIR := $(BUILD)/demo

.PHONY: all deps release asan demo test bench fuzz fuzz-build format clean

all: release

deps:
	@scripts/install-deps.sh

release: deps
	@cmake -S . -B $(RELEASE_DIR) -DCMAKE_BUILD_TYPE=Release -DNMC_BUILD_TESTS=OFF >/dev/null
	@cmake --build $(RELEASE_DIR) -j $(JOBS)
	@mkdir -p $(BUILD)/bin && ln -sf ../release/bin/nmc $(BUILD)/bin/nmc

asan: deps
	@cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=Debug -DNMC_WERROR=ON -DNMC_SANITIZE=ON \
	  -DNMC_BUILD_BENCH=OFF -DCMAKE_CXX_FLAGS="-O1" -DCMAKE_CXX_FLAGS_DEBUG="-g1" >/dev/null
	@cmake --build $(ASAN_DIR) -j $(JOBS)
	@mkdir -p $(BUILD)/bin && ln -sf ../asan/bin/nmc $(BUILD)/bin/nmc

fuzz-build: deps
	@cmake -S . -B $(FUZZ_DIR) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DNMC_BUILD_FUZZ=ON -DNMC_SANITIZE=ON -DNMC_BUILD_TESTS=OFF -DNMC_BUILD_BENCH=OFF >/dev/null
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target nmc_fuzzers

demo: release
	@scripts/demo.sh $(RELEASE_DIR)/bin/nmc $(DEMO_DIR)

test: asan fuzz-build
	@cd $(ASAN_DIR) && ctest --output-on-failure -j $(JOBS)
	@scripts/run-fuzzers.sh $(FUZZ_DIR)/bin 20

bench: release
	@scripts/bench.sh $(RELEASE_DIR)/bin

fuzz: fuzz-build
	@scripts/run-fuzzers.sh $(FUZZ_DIR)/bin $(FUZZ_SECONDS)

format: deps
	@scripts/check-format.sh --fix

clean:
	rm -rf $(BUILD)
