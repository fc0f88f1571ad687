# Thin wrapper over CMake. `make` builds build/hexi; `make test` runs every test;
# `make demo` runs the embedded default study into out/demo/.
# `make fuzz FUZZ_SECONDS=N [FUZZERS="osim motion"]` builds the libFuzzer harnesses (clang, in
# build-fuzz/) and runs each reader's for N seconds (docs/reliability.md).
# SANITIZE=1 builds with AddressSanitizer and UndefinedBehaviorSanitizer (in build-san/).

MAKEFLAGS += --no-print-directory
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
ifeq ($(SANITIZE),1)
BUILD    ?= build-san
CMAKEOPT := -DHEXI_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug
else
BUILD    ?= build
CMAKEOPT := -DCMAKE_BUILD_TYPE=Release
endif

.PHONY: all deps configure build test test-san demo bench fuzz clean

all: build

deps:
	@scripts/install-deps

$(BUILD)/CMakeCache.txt: | deps
	@cmake -S . -B $(BUILD) $(CMAKEOPT) >/dev/null

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKEOPT) >/dev/null

build: deps $(BUILD)/CMakeCache.txt
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Every test again under AddressSanitizer and UndefinedBehaviorSanitizer (build-san/, Debug);
# CI runs it after `make test`.
test-san:
	@$(MAKE) test SANITIZE=1

demo: build
	@$(BUILD)/hexi demo -o out/demo

bench: build
	@$(BUILD)/hexi bench frames --json
	@$(BUILD)/hexi bench recruit --json
	@$(BUILD)/hexi bench interface --json

FUZZ_SECONDS ?= 60
FUZZ_BUILD   ?= build-fuzz
FUZZ_JOBS    ?= 2
fuzz: deps
	@[ -f $(FUZZ_BUILD)/CMakeCache.txt ] || CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DHEXI_FUZZ=ON \
		-DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
	@cmake --build $(FUZZ_BUILD) --target fuzzers -j $(FUZZ_JOBS)
	@scripts/fuzz $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZERS)

clean:
	rm -rf build build-san build-fuzz
