# The two commands a new user runs: `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
DEMO_DIR ?= demo_out

.PHONY: all deps configure build cli python demo test test-release bench fuzz clean

all: build

deps:
	@bash scripts/install_deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The demo needs the command only, not the test suite.
cli: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target spatialpin_cli

# The Python module alone (`make build` and `make test` build it too):
# import it with PYTHONPATH=$(BUILD_DIR)/python.
python: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target spatialpin_python

demo: cli
	@bash scripts/demo.sh $(BUILD_DIR)/spatialpin $(DEMO_DIR)

# The whole suite, built once with AddressSanitizer + UndefinedBehaviorSanitizer
# (build type Sanitize: -O1 -g1; README "Hardening"). CI runs exactly this.
SANITIZE_DIR ?= build-sanitize
test: deps
	@cmake -S . -B $(SANITIZE_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Sanitize -DSPATIALPIN_SANITIZE=ON >/dev/null
	@cmake --build $(SANITIZE_DIR) -j $(JOBS)
	@cd $(SANITIZE_DIR) && ctest --output-on-failure -j $(JOBS)

# The same suite in the Release build the commands run from.
test-release: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: cli
	@$(BUILD_DIR)/spatialpin bench

# Each libFuzzer target for FUZZ_SECONDS (default 60) from fuzz/corpus/ (clang-14).
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60
fuzz:
	@SPATIALPIN_FUZZ=1 bash scripts/install_deps.sh
	@cmake -S . -B $(FUZZ_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
	  -DSPATIALPIN_FUZZ=ON -DSPATIALPIN_BUILD_TESTS=OFF >/dev/null
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target $$(cd fuzz && ls *_fuzz.cc | sed 's/\.cc$$//')
	@FUZZ_SECONDS=$(FUZZ_SECONDS) bash scripts/run_fuzz.sh $(FUZZ_DIR)

clean:
	@rm -rf $(BUILD_DIR) $(DEMO_DIR) $(SANITIZE_DIR) $(FUZZ_DIR)
