# The two commands a new user runs: `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
DEMO_DIR ?= demo_out

.PHONY: all deps configure build cli python demo test test-sanitized bench sanitize fuzz clean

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

# The suite, then its sanitized part (test-sanitized).
test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)
	@$(MAKE) --no-print-directory test-sanitized

bench: cli
	@$(BUILD_DIR)/spatialpin bench

# AddressSanitizer + UndefinedBehaviorSanitizer builds (-O1 -g1, no Python
# module): test-sanitized is the part of the suite CI runs (the tests
# labelled "sanitized", CMakeLists.txt's SP_SANITIZED_DOMAINS and the fuzz
# corpus replays); sanitize is the whole suite.
SANITIZE_DIR ?= build-sanitize
SANITIZE_CONFIGURE = cmake -S . -B $(SANITIZE_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Sanitize -DSPATIALPIN_SANITIZE=ON \
	-DSPATIALPIN_BUILD_PYTHON=OFF >/dev/null
test-sanitized: deps
	@$(SANITIZE_CONFIGURE)
	@cmake --build $(SANITIZE_DIR) -j $(JOBS) --target sanitized_suite
	@cd $(SANITIZE_DIR) && ctest -L sanitized --output-on-failure -j $(JOBS)

sanitize: deps
	@$(SANITIZE_CONFIGURE)
	@cmake --build $(SANITIZE_DIR) -j $(JOBS)
	@cd $(SANITIZE_DIR) && ctest --output-on-failure -j $(JOBS)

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
