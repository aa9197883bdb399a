# Phong Editor — the two commands of the README, plus helpers.
#   make run    install what is missing, build, open the editor on the default scene
#   make test   install what is missing, build, run the whole test suite (ctest; Xvfb if no DISPLAY)
#   make build  build only            make bench   run the benchmarks of docs/performance.md
#                                     (installs blender and povray for its peer anchors)
#   make bench-compare BEFORE=DIR AFTER=DIR   two builds' pictures and frame times (bin/ dirs)
#   make bench-tradeoff                the trade-off figures of docs/tradeoff.md
#   make bench-glmark2-grab            glmark2's first frame as PNG (build/bench/)
#   make asan   build and test under AddressSanitizer + UBSan (build-asan/)
#   make format apply .clang-format to every C++ file git knows; format-check only reports
# Options: WERROR=1 turns warnings into errors (CI sets it). BUILD_DIR=... changes build/.

BUILD_DIR ?= build
WERROR ?= 0
CMAKE_FLAGS ?=
# -noreset: an X server resets when its last client leaves; a test process connecting during
# the reset is the suspected cause of the rare "could not connect to display" (not proven).
# -e keeps the server's own messages in /tmp/phong-editor-xvfb.log for the next flake hunt.
XVFB := xvfb-run -a -e /tmp/phong-editor-xvfb.log -s "-screen 0 1920x1080x24 -noreset"

# Debian 12 packages the build, the tests and the benchmarks need.
PACKAGES := g++ cmake ninja-build pkg-config libopenexr-dev \
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev qt6-charts-dev \
  libglm-dev zlib1g-dev libassimp-dev assimp-utils nlohmann-json3-dev libstb-dev libcli11-dev \
  libembree-dev libtbb-dev googletest libgtest-dev librapidcheck-dev \
  xvfb xauth libgl1-mesa-dri mesa-utils fonts-dejavu-core glmark2-data glmark2-x11 hyperfine time

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

ifeq ($(WERROR),1)
  WERROR_FLAG := -DPHONG_WERROR=ON
else
  WERROR_FLAG := -DPHONG_WERROR=OFF
endif

# make fuzz: each libFuzzer target of fuzz/ for FUZZ_SECONDS (clang; build-fuzz/). New inputs
# go to build-fuzz/corpus/<target>; `make fuzz-merge` folds them into fuzz/corpus (minimised).
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := scene mtl material_preset light_preset model_precheck model_import texture
FUZZ_PACKAGES := clang-14 libclang-rt-14-dev
# The harnesses write each input to a scratch file (model_import: the file Assimp opens), and
# fork mode keeps its jobs' files in TMPDIR: on a disk next to busy builds every create and
# unlink waits on the journal (250 against 4 400 exec/s measured), so TMPDIR is a tmpfs here.
# make fuzz-coverage: line/branch coverage of each target's sources from replaying its corpus
# (clang source-based coverage; llvm-14 has llvm-profdata and llvm-cov).
COVERAGE_DIR ?= build-fuzz-coverage
COVERAGE_FLAGS := -fprofile-instr-generate -fcoverage-mapping
FUZZ_TMPDIR ?= $(if $(wildcard /dev/shm/.),/dev/shm,/tmp)
# make bench only: the peer renderers of docs/performance.md's anchors (Blender 3.4 Cycles,
# POV-Ray 3.7), valgrind (instructions per frame, section 8 of run-benchmarks.sh) and libpng-dev
# (bench-glmark2-grab's shim), installed like PACKAGES; make test never needs them.
BENCH_PACKAGES := python3 blender povray valgrind parallel libpng-dev

.PHONY: all deps configure build run test bench bench-compare bench-tradeoff bench-glmark2-grab asan fuzz fuzz-build fuzz-merge fuzz-coverage format format-check clean

all: build

# Installs only what is missing (dpkg-query), so a prepared machine touches nothing.
deps:
	@missing=$$(for p in $(PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; \
	  done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing missing Debian packages:" $$missing; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	fi

configure: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release $(WERROR_FLAG) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j$$(nproc)

run: build
	@if [ -n "$$DISPLAY" ]; then $(BUILD_DIR)/bin/phong-editor; \
	else echo "No DISPLAY: running the editor under Xvfb (invisible)"; $(XVFB) $(BUILD_DIR)/bin/phong-editor; fi

# A failing test is run again, up to three runs in all: under a parallel run Xvfb has now and
# then refused one client's connection ("could not connect to display", 2 of about 1,000 GL test
# processes), which is the X server, not the test. A real failure fails all three runs.
CTEST := ctest --output-on-failure -j2 --repeat until-pass:3

test: build
	@if [ -n "$$DISPLAY" ]; then cd $(BUILD_DIR) && $(CTEST); \
	else cd $(BUILD_DIR) && $(XVFB) $(CTEST); fi

# The frame-time benchmarks, the CPU renderer against its floor, the shadows' cost, the peer
# anchors (Cycles and POV-Ray radiosity against the path tracer, POV-Ray area_light against the
# exact CPU shadows), the cost against occluders that cannot matter, Embree's mesh shadow rays,
# import against `assimp info`, and the peak memory of global renders.
# app/bench/README.md says what each script measures and prints.
bench: build
	@$(MAKE) --no-print-directory deps PACKAGES="$(PACKAGES) $(BENCH_PACKAGES)"
	bash app/bench/scripts/run-benchmarks.sh $(BUILD_DIR)
	python3 app/bench/scripts/cpu-floor-bench.py $(BUILD_DIR)
	python3 app/bench/scripts/shadows-cost.py $(BUILD_DIR)
	python3 app/bench/scripts/gi-anchors.py $(BUILD_DIR)
	python3 app/bench/scripts/shadow-anchor.py $(BUILD_DIR)
	python3 app/bench/scripts/shadow-occluders.py $(BUILD_DIR)
	python3 app/bench/scripts/mesh-shadow-rays.py $(BUILD_DIR)
	python3 app/bench/scripts/import-bench.py $(BUILD_DIR)
	python3 app/bench/scripts/memory-bench.py $(BUILD_DIR)

# Before/after a change: BEFORE and AFTER are two builds' bin/ folders (e.g. main's and yours).
bench-compare:
	@test -n "$(BEFORE)" -a -n "$(AFTER)" || { echo "make bench-compare BEFORE=DIR/bin AFTER=DIR/bin"; exit 2; }
	$(XVFB) bash app/bench/scripts/compare-images.sh $(BEFORE) $(AFTER)
	$(XVFB) bash app/bench/scripts/compare-frames.sh $(BEFORE) $(AFTER)

bench-tradeoff: build
	@mkdir -p $(BUILD_DIR)/bench
	$(XVFB) $(BUILD_DIR)/bin/phong-bench tradeoff :default --out $(BUILD_DIR)/bench/default --size 800x600
	$(XVFB) $(BUILD_DIR)/bin/phong-bench tradeoff app/bench/configs/tradeoff-metal.json --out $(BUILD_DIR)/bench/metal --size 800x600
	$(XVFB) $(BUILD_DIR)/bin/phong-bench tradeoff app/bench/configs/tradeoff-plastic.json --out $(BUILD_DIR)/bench/plastic --size 800x600
	$(XVFB) python3 app/bench/scripts/tradeoff-highlight.py $(BUILD_DIR)/bin/phong-render 100 800x600

bench-glmark2-grab:
	@$(MAKE) --no-print-directory deps PACKAGES="$(PACKAGES) $(BENCH_PACKAGES)"
	@mkdir -p $(BUILD_DIR)/bench
	cc -shared -fPIC -O1 -o $(BUILD_DIR)/bench/glmark2-grab.so app/bench/scripts/glmark2-grab.c -ldl -lpng
	cd $(BUILD_DIR)/bench && GRAB_FRAMES=1 GRAB_SIZE=800x600 LD_PRELOAD=$(abspath $(BUILD_DIR))/bench/glmark2-grab.so \
	  $(XVFB) glmark2 --size 800x600 -b shading:shading=phong:duration=1

# Core and CLI tests run with LeakSanitizer on. GL tests run with it off: Qt's D-Bus connection
# and Mesa's dlopen()ed driver keep allocations until exit that are not the project's (seen as
# leaks from libdbus and an unloaded module); ASan and UBSan still check every access there.
asan:
	$(MAKE) build BUILD_DIR=build-asan CMAKE_FLAGS="-DPHONG_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo"
	cd build-asan && $(CTEST) -LE gl
	@if [ -n "$$DISPLAY" ]; then cd build-asan && ASAN_OPTIONS=detect_leaks=0 $(CTEST) -L gl; \
	else cd build-asan && ASAN_OPTIONS=detect_leaks=0 $(XVFB) $(CTEST) -L gl; fi

fuzz-build:
	@$(MAKE) --no-print-directory deps PACKAGES="$(PACKAGES) $(FUZZ_PACKAGES)"
	cmake -S . -B $(FUZZ_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPHONG_FUZZ=ON \
	  -DPHONG_BUILD_UI=OFF -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 $(CMAKE_FLAGS)
	cmake --build $(FUZZ_DIR) -j$$(nproc) --target $(addprefix fuzz_,$(FUZZ_TARGETS))

fuzz: fuzz-build
	@mkdir -p $(FUZZ_DIR)/artifacts
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_DIR)/corpus/$$t; \
	  echo "== fuzz_$$t for $(FUZZ_SECONDS) s"; \
	  TMPDIR=$(FUZZ_TMPDIR) LSAN_OPTIONS=suppressions=$(CURDIR)/fuzz/lsan.supp \
	    $(FUZZ_DIR)/bin/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -dict=fuzz/dict/$$t.dict -print_final_stats=1 \
	    -artifact_prefix=$(FUZZ_DIR)/artifacts/$$t- $(FUZZ_DIR)/corpus/$$t fuzz/corpus/$$t || exit 1; \
	done

fuzz-merge: fuzz-build
	@for t in $(FUZZ_TARGETS); do \
	  $(FUZZ_DIR)/bin/fuzz_$$t -merge=1 -timeout=10 fuzz/corpus/$$t $(FUZZ_DIR)/corpus/$$t || exit 1; \
	done

fuzz-coverage:
	@$(MAKE) --no-print-directory deps PACKAGES="$(PACKAGES) $(FUZZ_PACKAGES) llvm-14"
	cmake -S . -B $(COVERAGE_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release -DPHONG_BUILD_UI=OFF \
	  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS="$(COVERAGE_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS=-fprofile-instr-generate -DCMAKE_MODULE_LINKER_FLAGS=-fprofile-instr-generate \
	  -DCMAKE_SHARED_LINKER_FLAGS=-fprofile-instr-generate $(CMAKE_FLAGS)
	cmake --build $(COVERAGE_DIR) -j$$(nproc) --target $(addprefix fuzz_replay_,$(FUZZ_TARGETS))
	fuzz/coverage.sh $(COVERAGE_DIR)

# clang-format (Debian clang-format) over the C and C++ sources git tracks; GLSL is left alone.
CLANG_FORMAT ?= clang-format
FORMAT_FILES = $$(git ls-files '*.cpp' '*.h' '*.c')

format:
	@command -v $(CLANG_FORMAT) >/dev/null || { echo "make format: $(CLANG_FORMAT) not found (apt-get install clang-format)"; exit 2; }
	$(CLANG_FORMAT) -i --style=file $(FORMAT_FILES)

format-check:
	@command -v $(CLANG_FORMAT) >/dev/null || { echo "make format-check: $(CLANG_FORMAT) not found (apt-get install clang-format)"; exit 2; }
	$(CLANG_FORMAT) --dry-run --Werror --style=file $(FORMAT_FILES)

clean:
	rm -rf $(BUILD_DIR) build-asan $(FUZZ_DIR)
