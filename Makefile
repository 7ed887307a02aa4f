# uwb-autocal: the two commands a newcomer runs are `make demo` and `make test`.
# Each does all set-up on a fresh Debian 12 machine (missing packages, CMake configure, build).

JOBS ?= $(shell nproc)
CMAKE ?= cmake
BUILD := build

.PHONY: all setup setup-demo configure configure-demo build build-demo demo test test-faults-kill test-sanitize test-tsan test-containers bench fuzz clean soak

all: build

setup:
	@bash scripts/setup.sh

setup-demo:
	@bash scripts/setup.sh demo

configure: setup
	@$(CMAKE) --preset default -DUWB_BUILD_TESTS=ON -DUWB_BUILD_BENCH=ON >/dev/null

# The same build folder without the tests and benchmarks (nor their packages: GoogleTest, Cyclone
# DDS, clang, Google Benchmark); `make test` turns them back on and builds them.
configure-demo: setup-demo
	@$(CMAKE) --preset default -DUWB_BUILD_TESTS=OFF -DUWB_BUILD_BENCH=OFF >/dev/null

build: configure
	@$(CMAKE) --build --preset default -j $(JOBS)

# Only what the demo runs: the executables and the libraries they link (target uwb_demo), no
# tests, benchmarks or fuzzers. `make test` builds the rest in the same build folder.
build-demo: configure-demo
	@$(CMAKE) --build --preset default -j $(JOBS) --target uwb_demo

# A simulated deployment (DWM1001 emulators on pseudo-terminals) through the real bridge,
# calibrator and localizer processes; ends with a report and plots under build/demo/.
demo: build-demo
	@$(BUILD)/bin/uwb_launch deploy/demo.yaml --report $(BUILD)/demo

# Every test: unit, integration over loopback DDS, interop with Cyclone DDS, fuzz smoke runs.
# The default test preset runs a failed test once more (repeat until-pass:2) and ctest lists it:
# a few multi-process tests depend on timing that a loaded 2-core machine does not always give
# (Fast DDS 2.9's security handshake between two participants now and then never completes: one
# of 613 in a fresh-clone run, 0 of 6 alone); a test that fails both times fails the run.
test: build
	@bash scripts/fuzz_smoke.sh
	@ctest --preset default

# The soak: the simulated deployment with 3 localizer shards under a seeded schedule of faults
# (kill -9 of each participant in turn, devices vanishing, garbage and truncated lines, operator
# START/ABORT) for SOAK_MINUTES (default 10); writes build/soak/report.json (docs/reliability.md).
# Builds only the executables (uwb_demo), in build/ as it is configured (or as make demo would);
# the full package set: fastdds-tools and iproute2 give the network-namespace hosts.
soak: setup
	@test -f $(BUILD)/CMakeCache.txt || $(CMAKE) --preset default -DUWB_BUILD_TESTS=OFF -DUWB_BUILD_BENCH=OFF >/dev/null
	@$(CMAKE) --build --preset default -j $(JOBS) --target uwb_demo
	@bash scripts/soak.sh

# kill -9 of every participant under uwb_launch, 10 times each (part of `make test` too).
test-faults-kill: build
	@ctest --test-dir $(BUILD) -R FaultsKill --output-on-failure

# The sanitize test preset runs a failed test once more (repeat until-pass:2): under ASan every
# process is several times slower, and with two tests at once a few multi-process runs miss their
# timing (a round not measured within its 10 s, 46 of 50 live fixes); a sanitizer report aborts the
# test (abort_on_error) and fails it both times.
# new_delete_type_mismatch=0: Fast DDS 2.9's own StatisticsReaderImpl is deleted through its base
# (reported inside libfastrtps at every participant deletion); leaks are not checked (LSan under
# the DDS threads' static pools gives only library noise).
test-sanitize: setup
	@$(CMAKE) --preset sanitize >/dev/null
	@$(CMAKE) --build --preset sanitize -j $(JOBS)
	@ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:new_delete_type_mismatch=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --preset sanitize

# The threaded parts without DDS (serial ports, device runners, the emulator's pseudo-terminals,
# the poll loop). Not the nodes' tests (label faults_threads): Debian's Fast DDS is not built with
# TSan, and its timed mutexes (pthread_mutex_clocklock, not intercepted by GCC 12's TSan) and the
# hand-over of our listeners to its threads show up as errors inside and around libfastrtps.
test-tsan: setup
	@$(CMAKE) --preset tsan >/dev/null
	@$(CMAKE) --build --preset tsan -j $(JOBS)
	@TSAN_OPTIONS=halt_on_error=1 ctest --preset tsan -L threads -LE faults

# The image of deploy/Dockerfile built with podman (base image by debootstrap, no registry) and the
# deployment of deploy/compose.yaml run with podman-compose, tested through the containers
# (scripts/test_containers.sh, as root; installs podman & co. when missing). Not part of `make test`:
# the image build alone takes minutes. ARGS=--no-build tests the image as it is.
test-containers:
	@bash scripts/test_containers.sh $(ARGS)

# Benchmarks; writes docs/performance.md.
bench: build
	@bash scripts/bench.sh

# The 10-minute load run: 1000 tags at 10 Hz, 64 anchors; writes docs/performance/load.md and its plot.
.PHONY: bench-load
bench-load: build
	@mkdir -p $(BUILD)/bench docs/performance
	@$(BUILD)/bin/bench_scale --anchors 64 --tags 1000 --rate-hz 10 --duration-s 600 --json $(BUILD)/bench/load.json \
	  --markdown docs/performance/load.md --plot-dir docs/performance --plot-name scale_load_rss.png --link-base docs/performance

clean:
	rm -rf build build-sanitize build-tsan build-fuzz build-containers
