# The two commands of the README:
#   make demo   install what is missing, build, and run a demo measurement
#   make test   install what is missing, build, and run the whole test suite
BUILD ?= build
JOBS  ?= $(shell nproc)
BUILD_TYPE ?= Release

.PHONY: demo test build deps bench fuzz sanitize clean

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
# (scripts/sanitized-build): the unit tests, the command-line tests, then a fixed, repeatable
# fuzzing run of each reader of untrusted input (scripts/fuzz --check).
sanitize: deps
	./scripts/sanitized-build
	cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ctest --output-on-failure -j $(JOBS) --timeout 1500
	./scripts/fuzz --check

# The readers of untrusted input under libFuzzer with ASan and UBSan, exploring (build-asan/).
fuzz: deps
	./scripts/fuzz $(or $(SECONDS),60)

bench: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DMONOSL_BENCH=ON
	cmake --build $(BUILD) -j $(JOBS)

clean:
	rm -rf $(BUILD) build-asan
