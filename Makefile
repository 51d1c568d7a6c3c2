# sbrm top-level driver. The two commands of the README:
#   make demo   install what is missing, build, run the main job (sbrm run) on the paper's model
#   make test   install what is missing, build, run every test (ctest)
# Both are idempotent. Variables: BUILD (build folder), JOBS (parallel jobs), OUT (demo output).

BUILD ?= build
JOBS  ?= $(shell nproc 2>/dev/null || echo 2)
OUT   ?= out/paper
CMAKE_FLAGS ?=

.PHONY: all deps configure build demo test bench bench-plc clean format check-format

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/apps/sbrm run data/paper/model.yaml -o $(OUT)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: configure
	cmake --build $(BUILD) -j $(JOBS) --target sbrm_bench
	$(BUILD)/test/bench/sbrm_bench

clean:
	rm -rf $(BUILD) out

# Our exact PLC check against `tetgen -d` on a generated ~190k-triangle layered PLC.
bench-plc: build
	bash test/bench/plc_check_vs_tetgen.sh $(BUILD)

# Applies .clang-format to every C++ file of ours; check-format is what .ci/run checks.
format:
	git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i

check-format:
	@bash scripts/check-format.sh
