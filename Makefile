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

# The suite again, built with AddressSanitizer (leaks included) and UndefinedBehaviorSanitizer in build-asan/
# (scripts/sanitized-build): the unit tests (the station's included), each command-line test once, the
# station's access test (malformed and hostile requests to the running program), then a fixed, repeatable
# fuzzing run of each reader of untrusted input (scripts/fuzz --check). Left to the release build:
# the installation and packaging tests (they check files and build folders, not memory), the
# station's other end-to-end suites (API, MQTT, durability, inspections, shared database: their code
# runs sanitized in the station's unit tests and the access test, and under ASan they alone would take
# about 12 minutes of the machine), the Chromium page tests (the page's requests are the API tests'
# own) and the demo (the command-line tests run its commands).
SANITIZE_EXCLUDED_LABELS ?= install|package|configure
SANITIZE_EXCLUDED_TESTS ?= ^cli_test_station_(api|browser|durability|inspection_browser|inspections|mqtt|shared_db)$$|^demo$$
# The command-line tests make their simulated frames with the release build's program when it is built
# (MONOSL_TEST_SIMULATOR; apps/monosl/tests/lib.sh): the same frames, in a fraction of the time.
SANITIZE_SIMULATOR = $(if $(wildcard $(BUILD)/apps/monosl/monosl),$(abspath $(BUILD)/apps/monosl/monosl))
sanitize: deps
	./scripts/sanitized-build
	cd build-asan && MONOSL_TEST_SIMULATOR=$(SANITIZE_SIMULATOR) ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ctest --output-on-failure -j $(JOBS) --timeout 1500 \
	  -LE "$(SANITIZE_EXCLUDED_LABELS)" -E "$(SANITIZE_EXCLUDED_TESTS)"
	./scripts/fuzz --check

# The readers of untrusted input under libFuzzer with ASan and UBSan, exploring (build-asan/).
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
# MINIMAL_LABELS runs only the tests with those ctest labels (a regex), and
# MINIMAL_TARGETS builds only those targets (what the installation holds is
# built with the program). CI builds and runs the tests of the code that
# differs from the full build's, whose other objects are the very same: the
# frame sources and sinks (the camera and MQTT stand-ins), the program's
# answers without its parts, and the install with find_package and pkg-config.
MINIMAL_OPTIONS = -DMONOSL_WITH_STATION=OFF -DMONOSL_WITH_ARAVIS=OFF -DMONOSL_WITH_POSTGRES=OFF \
                  -DMONOSL_WITH_MQTT=OFF -DMONOSL_WITH_PYTHON=OFF -DMONOSL_BENCH=OFF
MINIMAL_LABELS ?=
MINIMAL_TARGETS ?=
minimal: deps
	cmake -S . -B build-minimal -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(MINIMAL_OPTIONS)
	cmake --build build-minimal -j $(JOBS) $(if $(MINIMAL_TARGETS),--target $(MINIMAL_TARGETS))
	cd build-minimal && ctest --output-on-failure -j $(JOBS) $(if $(MINIMAL_LABELS),-L '$(MINIMAL_LABELS)')

clean:
	rm -rf $(BUILD) build-asan build-minimal build-pip
