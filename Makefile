# The two commands of the README:
#   make demo   install what is missing, build, and run a demo measurement
#   make test   install what is missing, build, and run the whole test suite
BUILD ?= build
JOBS  ?= $(shell nproc)
BUILD_TYPE ?= Release

.PHONY: demo test build deps bench fuzz sanitize clean package minimal

deps:
	@./scripts/install-deps

$(BUILD)/CMakeCache.txt: CMakeLists.txt | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	./scripts/demo $(BUILD)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	./scripts/fuzz --check

# The whole test suite built with AddressSanitizer (leaks included) and UndefinedBehaviorSanitizer (build-asan/).
# Optimised (-O2), with line tables only (-g1): reports keep their files and lines, and the build is quicker than with full debug information.
sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -g1 -DNDEBUG" -DMONOSL_SANITIZE=ON -DMONOSL_BENCH=OFF
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ctest --output-on-failure -j $(JOBS) --timeout 1500

# The readers of untrusted input under libFuzzer with ASan and UBSan (build-fuzz/).
fuzz: deps
	./scripts/fuzz $(or $(SECONDS),60)

bench: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DMONOSL_BENCH=ON
	cmake --build $(BUILD) -j $(JOBS)

# The Debian packages in $(BUILD)/: monosl_<version>_amd64.deb (the program, the
# libraries, the station's service), monosl-dev_… and python3-monosl_…;
# then `dpkg -i build/monosl_*.deb` (README "Installing").
package: build
	cmake --build $(BUILD) --target package

# The minimal build in build-minimal/: every optional part off, so that only
# OpenCV, Eigen, Ceres, yaml-cpp, nlohmann-json and CLI11 are needed, and its
# part of the test suite. Its objects come from ccache, shared with build/
# (CMakeLists.txt makes the two folders' compile commands the same).
# MINIMAL_LABELS runs only the tests with those ctest labels (a regex). CI
# builds everything and runs the tests of the code that differs from the full
# build's, whose other objects are the very same: the frame sources and sinks
# (the camera and MQTT stand-ins), the program's answers without its parts,
# and the install with find_package and pkg-config.
MINIMAL_OPTIONS = -DMONOSL_WITH_STATION=OFF -DMONOSL_WITH_ARAVIS=OFF -DMONOSL_WITH_POSTGRES=OFF \
                  -DMONOSL_WITH_MQTT=OFF -DMONOSL_WITH_PYTHON=OFF -DMONOSL_BENCH=OFF
MINIMAL_LABELS ?=
minimal: deps
	cmake -S . -B build-minimal -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(MINIMAL_OPTIONS)
	cmake --build build-minimal -j $(JOBS)
	cd build-minimal && ctest --output-on-failure -j $(JOBS) $(if $(MINIMAL_LABELS),-L '$(MINIMAL_LABELS)')

clean:
	rm -rf $(BUILD) build-fuzz build-asan build-minimal build-pip
