# rigmap: the two commands (`make demo`, `make test`) and a few helpers.
# Each target first installs the Debian packages that are missing (dpkg-query decides; apt-get
# installs only what is missing, so a second run needs no network), then configures and builds.

BUILD      ?= build
BUILD_TYPE ?= Release
WERROR     ?= OFF
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=
# The Python the module is built and tested for: Debian's, whose python3-numpy, python3-pytest
# and pybind11-dev the packages below install (a pyenv `python3` on PATH has none of them).
PYTHON     ?= /usr/bin/python3

# npm for the glTF-Validator; a node that brings its own npm (NodeSource's) provides it already.
NPM_PACKAGE := $(if $(wildcard /usr/bin/npm),,npm)

# Debian 12 package names. What `make demo` needs: the compilers and the libraries that the
# `rigmap` target builds and links (and the font its captions use).
DEMO_PACKAGES := cmake g++ make pkg-config \
  libeigen3-dev libopenmesh-dev libosmesa6-dev libegl-dev libegl-mesa0 \
  libopenimageio-dev libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libswresample-dev libx264-dev \
  libcli11-dev nlohmann-json3-dev libtinygltf-dev libxxhash-dev libcairo2-dev fonts-dejavu-core
# What the tests and benchmarks need on top (`make build`, `make test`): GoogleTest and Google
# Benchmark, the Python module's build and tests (pybind11, numpy, pytest; scikit-learn is the SVR
# reference, jsonschema checks job files), the tools the tests check outputs with (ffmpeg/ffprobe,
# oiiotool, pdftoppm, a headless Chromium for the diff report), node/npm for the glTF-Validator
# and Blender (tests/bench/workbench_compare.py renders its Workbench beside rigmap's looks).
TEST_PACKAGES := libgtest-dev libgmock-dev libbenchmark-dev \
  python3 python3-dev pybind11-dev python3-numpy python3-pytest python3-sklearn python3-jsonschema \
  ffmpeg openimageio-tools poppler-utils chromium nodejs $(NPM_PACKAGE) blender
# `make test-farm` adds a one-node Slurm.
FARM_PACKAGES := slurm-wlm munge

PACKAGES := $(DEMO_PACKAGES) $(TEST_PACKAGES)

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps configure build demo actor character gltf-validator test install-python bench bench-fidelity format format-check clean fuzz test-asan test-farm

# ccache, when the machine has it, for every build (a CI machine without it builds as before).
CCACHE := $(shell command -v ccache 2>/dev/null)
LAUNCHER := $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE))

all: build

deps:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "rigmap: installing missing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "rigmap: all Debian packages present"; fi

# TESTS=ON: the tests and benchmarks are configured too (what `make build` and `make test`
# build); `make demo` configures without them, so that it needs none of their packages.
TESTS ?= ON
# UNITY=ON: the libraries and the CLI compile in unity batches (CMakeLists.txt), about half the
# CPU time of a clean build; `make demo` uses it, a development build does not.
UNITY ?= OFF
configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DRIGMAP_WERROR=$(WERROR) \
	  -DRIGMAP_BUILD_TESTS=$(TESTS) -DRIGMAP_BUILD_BENCH=$(TESTS) -DRIGMAP_UNITY_BUILD=$(UNITY) \
	  -DPython3_EXECUTABLE=$(PYTHON) $(LAUNCHER) $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The demo's packages only, and only the `rigmap` target (with rigmap-render, which it runs for
# the commands that render): no test, benchmark or Python module is built.
demo: PACKAGES = $(DEMO_PACKAGES)
demo: TESTS = OFF
demo: UNITY = ON
demo: configure
	cmake --build $(BUILD) -j $(JOBS) --target rigmap
	./$(BUILD)/cli/rigmap demo -o $(BUILD)/demo

# The built-in compact ICT actor (rig/data/ict-actor) made again from ../shared/data/ict-facekit;
# the tests check that the checked-in files are what this writes, byte for byte.
ICT_FACEKIT ?= ../shared/data/ict-facekit
actor: build
	./$(BUILD)/cli/rigmap rig actor $(ICT_FACEKIT) -o rig/data/ict-actor
	cp $(ICT_FACEKIT)/LICENSE rig/data/ict-actor/LICENSE

# The built-in stylised character (rig/data/ict-character, builtin:ict-character, the default
# character) made again from the same folder; checked byte for byte by the tests too.
character: build
	./$(BUILD)/cli/rigmap rig character $(ICT_FACEKIT) -o rig/data/ict-character
	cp $(ICT_FACEKIT)/LICENSE rig/data/ict-character/LICENSE

# The Khronos glTF-Validator that the glTF export tests run (with Debian's node, /usr/bin/node):
# installed into the build folder by npm when it is missing or another version; the tests of
# `make test` fail, not skip, without it (RIGMAP_REQUIRE_GLTF_VALIDATOR).
GLTF_VALIDATOR_VERSION := 2.0.0-dev.3.10
GLTF_VALIDATOR_DIR = $(CURDIR)/$(BUILD)/gltf-validator
VALIDATOR_ARGS = -DRIGMAP_GLTF_VALIDATOR_DIR=$(GLTF_VALIDATOR_DIR) -DRIGMAP_REQUIRE_GLTF_VALIDATOR=ON

gltf-validator: deps
	@if grep -qs '"version": "$(GLTF_VALIDATOR_VERSION)"' $(GLTF_VALIDATOR_DIR)/node_modules/gltf-validator/package.json; then \
	  echo "rigmap: gltf-validator $(GLTF_VALIDATOR_VERSION) present"; \
	else \
	  mkdir -p $(GLTF_VALIDATOR_DIR) && \
	  /usr/bin/node /usr/bin/npm install --prefix $(GLTF_VALIDATOR_DIR) --no-save --no-audit --no-fund \
	    gltf-validator@$(GLTF_VALIDATOR_VERSION); \
	fi

test: CMAKE_ARGS += $(VALIDATOR_ARGS)
test: gltf-validator build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The Python module into $(PYTHON)'s site-packages (/usr/local/lib/python3.11/dist-packages on
# Debian 12), so that `import rigmap` works without PYTHONPATH. DESTDIR=... stages it elsewhere.
install-python: build
	cmake --install $(BUILD) --component python

# Benchmarks print their figures (and ratios against baselines run in the same process).
bench: build
	@for b in $(BUILD)/tests/bench_*; do [ "$${b##*/}" = bench_fidelity ] && continue; echo "== $$b"; ./$$b || exit 1; done

# The fidelity benchmark of the suggest -> pose -> fit loop on the Live Link Face takes x generated
# artist rigs (tests/bench/bench_fidelity.cpp); prints the tuning and held-out tables.
# FIDELITY_ARGS=--ablations adds auto's variants.
FIDELITY_ARGS ?=
bench-fidelity: configure
	cmake --build $(BUILD) -j $(JOBS) --target bench_fidelity
	./$(BUILD)/tests/bench_fidelity $(FIDELITY_ARGS)

# Reliability: libFuzzer targets (clang) for every reader, FUZZ_SECONDS each (tests/fuzz/run_fuzz.sh),
# and the whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (any report fails).
FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_JOBS    ?= 1
ASAN_BUILD   ?= build-asan

fuzz: PACKAGES += clang libclang-rt-14-dev
fuzz: deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" -DRIGMAP_FUZZ=ON -DRIGMAP_BUILD_BENCH=OFF $(LAUNCHER) $(CMAKE_ARGS)
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzzers
	FUZZ_JOBS=$(FUZZ_JOBS) tests/fuzz/run_fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

# The sanitizers' settings, shared by test-asan.
SANITIZE_ENV = ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/asan/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1

test-asan: deps gltf-validator
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
	  -DRIGMAP_SANITIZE=ON -DRIGMAP_BUILD_BENCH=OFF -DRIGMAP_UNITY_BUILD=ON -DRIGMAP_WERROR=$(WERROR) \
	  $(LAUNCHER) $(CMAKE_ARGS) \
	  $(VALIDATOR_ARGS)
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS)

# The farm recipe on a real Slurm: one node (munged, slurmctld, slurmd) on localhost with its
# configuration, key, ports and logs in a temporary folder (tests/farm/cluster.sh); the generated
# scripts run a 4-shard job, a cancelled and requeued task, and a failing job (tests/farm/test_farm.sh).
# Needs root (slurmd starts jobs as their user). Everything it started is stopped at the end.
test-farm: PACKAGES += $(FARM_PACKAGES)
test-farm: build
	tests/farm/test_farm.sh $(BUILD)

# Formatting (.clang-format): `make format` rewrites, `make format-check` (CI) fails naming each
# file that `make format` would change.
FORMAT_FILES = $(shell find retarget rig render cli python tests -name '*.cpp' -o -name '*.h' | sort)

format format-check: PACKAGES = clang-format

format: deps
	clang-format -i $(FORMAT_FILES)

format-check: deps
	clang-format --dry-run --Werror $(FORMAT_FILES)

clean:
	rm -rf $(BUILD)
