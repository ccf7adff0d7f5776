# Thin wrapper over CMake. The README's two commands:
#   make demo   installs what is missing (apt), builds, renders the bundled demo scene
#   make test   builds and runs the whole test suite (CTest)
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps configure build demo test test-asan fuzz bench bench-gpu clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: $(BUILD)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@$(BUILD)/mock3d demo -o $(BUILD)/demo.png --data $(BUILD)/examples

test: build
	cd $(BUILD) && OMP_WAIT_POLICY=passive ctest --output-on-failure -j $(JOBS) --timeout 600

# The suite again with AddressSanitizer + UndefinedBehaviorSanitizer, in its own build folder.
test-asan: deps
	cmake -S . -B $(BUILD)-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOCK3D_SANITIZE=ON -DMOCK3D_BUILD_BENCH=OFF
	cmake --build $(BUILD)-asan -j $(JOBS)
	cd $(BUILD)-asan && ASAN_OPTIONS=detect_leaks=0 OMP_WAIT_POLICY=passive ctest --output-on-failure -j $(JOBS) --timeout 1200

# The libFuzzer harnesses (clang, ASan + UBSan, in their own build folder), each run for RUNS
# executions from its seed corpus; the figures go to docs/reliability.md (scripts/fuzz.sh).
RUNS ?= 1000000
fuzz:
	@bash scripts/install-deps.sh --fuzz
	CC=clang CXX=clang++ cmake -S . -B $(BUILD)-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOCK3D_FUZZ=ON \
	  -DMOCK3D_BUILD_TESTS=OFF -DMOCK3D_BUILD_BENCH=OFF -DMOCK3D_BUILD_STUDIO=OFF
	cmake --build $(BUILD)-fuzz -j $(JOBS) --target mock3d-fuzzers
	bash scripts/fuzz.sh $(BUILD)-fuzz $(RUNS) $(FUZZERS)

bench: build
	@for b in $(BUILD)/bench/mock3d-bench-*; do echo "== $$b"; OMP_WAIT_POLICY=passive $$b --out docs || exit 1; done

# The rendering benchmarks on a GPU: MOCK3D_REQUIRE_GPU refuses a software device, and the figures
# go to docs/gpu/performance.md, apart from llvmpipe's (each table names its device).
bench-gpu: build
	@mkdir -p docs/gpu
	@for b in render billboard bake pipeline; do echo "== $$b (GPU)"; MOCK3D_REQUIRE_GPU=1 OMP_WAIT_POLICY=passive $(BUILD)/bench/mock3d-bench-$$b --out docs/gpu || exit 1; done

clean:
	rm -rf $(BUILD) $(BUILD)-asan $(BUILD)-fuzz
