# sherd: the two commands a user needs.
#   make demo   build sherd, then the paper's Saltdean puzzle in out/saltdean-urn: the bundled urn's
#               open outer wall solidified to a 10 mm shell, a core with a 20 mm spindle hole in
#               4 pinned sections (2 tiers each, to fit a 250 x 210 x 210 mm bed), 16 Voronoi
#               pieces (the lowest 7 a base), magnets, numbers, guide lines, assembly sheet
#               (then `build/src/app/sherd print out/saltdean-urn` plans and slices its print)
#   make test   build sherd and run the whole test suite
#   make scan-corpus   sherd on the real scans of tests/corpus (table in build/scan-corpus/table.md)
#   make paper  the paper's Table 2 and figures beside what sherd measures: out/paper/index.html
# Both install what is missing first (scripts/bootstrap.sh).

BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
SHERD := $(BUILD)/src/app/sherd

.PHONY: all bootstrap build demo test bench paper paper-patterns scan-corpus format format-check clean

all: build

bootstrap:
	@bash scripts/bootstrap.sh

$(BUILD)/CMakeCache.txt: | bootstrap
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: bootstrap $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(SHERD) build examples/saltdean-urn/puzzle.json

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	bash scripts/bench/run.sh

paper-patterns: build
	bash scripts/paper-patterns.sh

# The paper reproduced beside sherd's measurements: Table 2 with OpenSCAD 2021 (CGAL) stopped
# at PAPER_LIMIT seconds a piece, Fig. 6, 8 and 10 as pictures of the rendered pieces, the
# parts list, the departures: out/paper/index.html. On the shared 2-core machine (load 10-19)
# Table 2 took 21 min and each of the 19 other builds 3-7 min: 2 h or more in all. Parts of it:
# make paper PAPER_ARGS="--only table2,parts" (or --seeds 4 for fewer Fig. 10 seeds).
PAPER_LIMIT ?= 120
PAPER_ARGS ?=
paper: build
	python3 scripts/paper/make_paper.py --out out/paper --sherd $(SHERD) --limit $(PAPER_LIMIT) $(PAPER_ARGS)

# sherd on every real scan of tests/corpus/corpus.json (SMALL=1: only the small ones):
# build/scan-corpus/table.md and table.json.
scan-corpus: build
	bash scripts/scan-corpus/run.sh SMALL=$(or $(SMALL),0) SHERD=$(SHERD) WORK=$(BUILD)/scan-corpus

# The C++ sources against .clang-format: format-check fails on any difference, format rewrites them.
FORMAT_FILES = $(shell find src tests scripts/bench -name '*.cpp' -o -name '*.h' | sort)
format-check: bootstrap
	@clang-format --dry-run --Werror $(FORMAT_FILES) && echo "format-check: $(words $(FORMAT_FILES)) files follow .clang-format"

format: bootstrap
	@clang-format -i $(FORMAT_FILES) && echo "format: $(words $(FORMAT_FILES)) files formatted"

clean:
	rm -rf $(BUILD)
