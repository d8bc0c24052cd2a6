# Renders every scad/X.scad to stl/X.stl; written by sherd, runs without it:
#   make -C <this folder> -j2            all pieces
#   make stl/piece_01.stl                one piece after editing scad/piece_01.scad
#   make OPENSCAD=openscad               another engine (any OpenSCAD command line)
# Each STL is written to a temporary file and renamed, so an interrupted or
# failed render never leaves a half-written STL; logs/X.log keeps the output.

OPENSCAD ?= openscad
# Node parses every certificate NODE_EXTRA_CA_CERTS names when it starts; the engine needs none.
unexport NODE_EXTRA_CA_CERTS

TARGETS := piece_01 piece_02 core
SHARED := mesh/shell.stl scad/puzzle.scad scad/params.scad

.PHONY: all clean
.DELETE_ON_ERROR:

all: $(TARGETS:%=stl/%.stl)

stl/%.stl: scad/%.scad $(SHARED) | stl logs
	@echo "render $*"
	@$(OPENSCAD) -o stl/$*.tmp.stl scad/$*.scad > logs/$*.log 2>&1 && mv -f stl/$*.tmp.stl $@ \
	  || { rm -f stl/$*.tmp.stl; echo "failed: $* (see logs/$*.log)" >&2; exit 1; }

stl logs:
	mkdir -p $@

clean:
	rm -f $(TARGETS:%=stl/%.stl) $(TARGETS:%=stl/%.tmp.stl)
