# The README's two commands: `make demo` and `make test`. Both install what they need first.
BUILD      ?= build
ASAN_BUILD ?= build-asan
JOBS       ?= 2
CMAKE_ARGS ?=

FORMAT_FILES = $(shell git ls-files '*.hpp' '*.cpp' 2>/dev/null)

.PHONY: deps configure build test unit-tests sanitize format-check consumer demo demo-optimize clean

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DLCL_WERROR=ON $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

unit-tests: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# core, factors, backend, io and frontends tests again under AddressSanitizer + UBSan.
sanitize: deps
	@cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLCL_WERROR=ON \
	  -DLCL_SANITIZE=ON -DLCL_SANITIZER_SUBSET=ON >/dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	@ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS)

format-check: deps
	@clang-format --dry-run --Werror $(FORMAT_FILES) && echo "format-check: $(words $(FORMAT_FILES)) files formatted"

# Installs the package and builds a tiny project that uses find_package(lcl), with the default
# flags and with -march=native (lcl pins Eigen's alignment for its users: core/CMakeLists.txt).
consumer: build
	@cmake --install $(BUILD) --prefix $(BUILD)/install >/dev/null
	@for flags in "" "-march=native"; do \
	  dir=$(BUILD)/consumer$${flags:+-native}; \
	  cmake -S tests/consumer -B $$dir -G Ninja -DCMAKE_PREFIX_PATH=$(CURDIR)/$(BUILD)/install \
	    -DCMAKE_CXX_FLAGS="$$flags" >/dev/null && cmake --build $$dir >/dev/null && \
	  echo "consumer built with CXXFLAGS='$$flags':" && $$dir/lcl_consumer data/cases/demo || exit 1; \
	done

test: format-check unit-tests consumer sanitize

# The fusion demo: KITTI 05 excerpt (2000 frames) with real LiDAR odometry and SGLoc-like SCR
# poses (data/cases/demo), dense strategy, world frame estimated without ground truth.
demo: build
	@$(BUILD)/bin/lcl fuse --slam data/cases/demo/slam.tum --scr data/cases/demo/scr.tum \
	  --gt data/cases/demo/gt.tum --out out/demo
	@echo "demo: wrote out/demo/{fused.tum,fused.kitti,metrics.json,trajectory.png}"

# Pose-graph optimization of the bundled sphere2500 graph.
demo-optimize: build
	@$(BUILD)/bin/lcl optimize --input data/posegraph/sphere2500.g2o --solver lm

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
