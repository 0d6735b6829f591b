# The two commands of a fresh clone: `make demo` and `make test`.
# Each installs what is missing (Debian 12, apt), configures a Release build in build/,
# builds with -j2 and runs.

BUILD_DIR ?= build
JOBS ?= 2
CMAKE_FLAGS ?=

.PHONY: all deps test-deps configure build test demo bench format clean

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

demo: build
	@scripts/demo.sh $(BUILD_DIR)

bench: build
	@$(BUILD_DIR)/bench/bench_core
	@$(BUILD_DIR)/bench/bench_vro

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	@rm -rf $(BUILD_DIR)
