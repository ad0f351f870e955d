# examples/Makefile - batch-render every scene here into out/.
#   make -C examples                 all scenes, PNG series out/NAME.NNNNN.png
#   make -C examples out/box.done    one scene
#   make -C examples SIZE="-x 320 -y 240"
# Each scene goes through real pipes: px-parse | px-raster | px-encode.
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
.DELETE_ON_ERROR:
PX_BIN ?= ../bin
SIZE ?= -x 640 -y 480
SCENES := $(wildcard *.list)
DONE := $(patsubst %.list,out/%.done,$(SCENES))

all: $(DONE)
	@echo "rendered $(words $(SCENES)) scenes into $(CURDIR)/out/"

out/%.done: %.list $(wildcard *.spg *.sp *.ilm) $(PX_BIN)/px-raster
	@mkdir -p out
	$(PX_BIN)/px-parse $< | $(PX_BIN)/px-raster $(SIZE) | $(PX_BIN)/px-encode -png out/$*
	@touch $@

clean:
	rm -rf out
.PHONY: all clean
