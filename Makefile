# aotrack: the two quick-start targets (demo, test) and their helpers.
# Everything installs its own dependencies first (scripts/install-deps, a no-op when present).

BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps build demo test bench asan tsan format tidy clean

all: build

deps:
	./scripts/install-deps

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	./$(BUILD_DIR)/bin/aotrack demo

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 900

bench: build
	for b in $(BUILD_DIR)/bin/bench_*; do $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true; done

# Sanitizer builds in their own trees.
asan: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAOTRACK_SANITIZE=address -DAOTRACK_BUILD_BENCH=OFF
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ctest --output-on-failure -j $(JOBS)

# TSan needs an instrumented oneTBB (scripts/build-tsan-tbb builds Debian's source package).
# It runs the tests labelled `tsan` (the pipeline runtime and the daemon's threaded tests).
tsan: deps
	./scripts/build-tsan-tbb
	cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAOTRACK_SANITIZE=thread -DAOTRACK_BUILD_BENCH=OFF -DCMAKE_PREFIX_PATH=$(CURDIR)/build-tsan-deps/prefix
	cmake --build build-tsan -j $(JOBS) --target aotrack_tsan_tests
	cd build-tsan && TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 ctest --output-on-failure -j $(JOBS) -L tsan

format:
	git ls-files '*.cpp' '*.h' | xargs clang-format -i

tidy: build
	git ls-files '*.cpp' | grep -v '^tests/' | xargs clang-tidy -p $(BUILD_DIR) --quiet

clean:
	rm -rf $(BUILD_DIR) build-asan build-tsan build-tsan-deps
