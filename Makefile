# The two commands of a fresh clone: `make demo` and `make test`.
# Each installs what is missing (Debian 12, apt), configures a Release build in build/,
# builds with -j2 and runs.

BUILD_DIR ?= build
JOBS ?= 2
CMAKE_FLAGS ?=
ASAN_BUILD_DIR ?= build-asan
FUZZ_BUILD_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60

# A sanitizer finding exits with 86, so that no test mistakes it for an expected exit code.
SANITIZER_ENV = ASAN_OPTIONS=exitcode=86:detect_leaks=1:check_initialization_order=1:strict_init_order=1 \
                LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan.supp \
                UBSAN_OPTIONS=exitcode=86:print_stacktrace=1

.PHONY: all deps test-deps configure build test test-asan fuzz demo bench format clean

all: build

deps:
	@scripts/install-deps.sh

# The tests also need headless chromium (the HTML report's browser test); the demo does not.
test-deps:
	@scripts/install-deps.sh --test

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release --log-level=WARNING $(CMAKE_FLAGS)

build: configure
	@cmake --build $(BUILD_DIR) -j$(JOBS)

test: test-deps build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS)

# Every test under AddressSanitizer + UndefinedBehaviorSanitizer, in its own build folder:
# -O1 with assertions on (Eigen's bounds checks included), without the benchmarks; -g1 (line
# tables: the reports keep file:line): with -g an object is 4.5x larger and CI's disk ran out
# linking them (build-asan/ holds 1.9 GB with -g1).
test-asan: deps
	@cmake -S . -B $(ASAN_BUILD_DIR) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
	  -DEKFSLAM_SANITIZE=ON -DEKFSLAM_BUILD_BENCH=OFF --log-level=WARNING $(CMAKE_FLAGS)
	@cmake --build $(ASAN_BUILD_DIR) -j$(JOBS)
	@cd $(ASAN_BUILD_DIR) && $(SANITIZER_ENV) ctest --output-on-failure -j$(JOBS)

# The libFuzzer parser targets (clang), each run FUZZ_SECONDS from its corpus in fuzz/corpus/.
fuzz:
	@scripts/install-deps.sh fuzz
	@scripts/fuzz.sh $(FUZZ_BUILD_DIR) $(FUZZ_SECONDS)

demo: build
	@scripts/demo.sh $(BUILD_DIR)

bench: build
	@$(BUILD_DIR)/bench/bench_core
	@$(BUILD_DIR)/bench/bench_vro
	@$(BUILD_DIR)/bench/bench_estimators
	@$(BUILD_DIR)/bench/bench_viz
	@$(BUILD_DIR)/bench/bench_sim
	@$(BUILD_DIR)/bench/bench_loop

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	@rm -rf $(BUILD_DIR) $(ASAN_BUILD_DIR) $(FUZZ_BUILD_DIR)
