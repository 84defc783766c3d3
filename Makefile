# The two commands a new user runs: `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
DEMO_DIR ?= demo_out

.PHONY: all deps configure build cli python demo test bench clean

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

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: cli
	@$(BUILD_DIR)/spatialpin bench

clean:
	@rm -rf $(BUILD_DIR) $(DEMO_DIR)
