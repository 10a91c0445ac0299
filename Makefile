# aotrack: the two quick-start targets (demo, test) and their helpers.
# Everything installs its own dependencies first (scripts/install-deps, a no-op when present).

BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
# Tests run one at a time: several write fixed names under the shared temp directory.
TEST_JOBS ?= 1
CMAKE_FLAGS ?=

.PHONY: all deps build demo test bench asan tsan fuzz format tidy clean

all: build

deps:
	@./scripts/install-deps

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The demo (scripts/demo): a simulated head-on encounter with lens flares, rendered once into
# out/demo/, replayed through the daemon at real-time speed with its live page on
# http://127.0.0.1:8078/, then scored; builds quietly first (the log goes to out/demo/build.log).
demo: deps
	@MAKE="$(MAKE)" BUILD_DIR=$(BUILD_DIR) ./scripts/demo

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(TEST_JOBS) --timeout 900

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

# libFuzzer targets (fuzz/: CSV, YAML, ULog readers, live meta datagrams, frame files) in a clang tree, FUZZ_SECONDS each from the
# seeds in fuzz/corpus (read-only); found inputs go to build-fuzz/fuzz-corpus, crashes to
# build-fuzz/fuzz-artifacts. Fails on the first crash, leak, sanitizer report or timeout.
FUZZ_SECONDS ?= 25
FUZZ_TARGETS ?= csv yaml ulog meta frame
fuzz: deps
	cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DAOTRACK_FUZZ=ON -DAOTRACK_BUILD_TESTS=OFF -DAOTRACK_BUILD_BENCH=OFF
	cmake --build build-fuzz -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	mkdir -p build-fuzz/fuzz-artifacts
	for t in $(FUZZ_TARGETS); do \
	  mkdir -p build-fuzz/fuzz-corpus/$$t && \
	  ./build-fuzz/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -print_final_stats=1 -artifact_prefix=build-fuzz/fuzz-artifacts/$$t- \
	    build-fuzz/fuzz-corpus/$$t fuzz/corpus/$$t || exit 1; \
	done

format:
	git ls-files '*.cpp' '*.h' | xargs clang-format -i

tidy: build
	git ls-files '*.cpp' | grep -v '^tests/' | xargs clang-tidy -p $(BUILD_DIR) --quiet

clean:
	rm -rf $(BUILD_DIR) build-asan build-tsan build-fuzz build-tsan-deps
