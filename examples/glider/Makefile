# Makefile - the same example without CMake: pkg-config aerolin for the runtime, `aerolin gen` for
# the model C, make for the rest. `make AEROLIN=/prefix/bin/aerolin` with
# PKG_CONFIG_PATH=/prefix/lib/pkgconfig when aerolin is not installed under /usr or /usr/local.
AEROLIN ?= aerolin
PKG_CONFIG ?= pkg-config
CC ?= cc
CFLAGS ?= -O2 -Wall -Wextra
# Absolute, as the paths in aerolin's depfiles are, so make sees their targets as its own.
OUT ?= $(CURDIR)/generated
BUILD ?= $(CURDIR)

AEROLIN_CFLAGS := $(shell $(PKG_CONFIG) --cflags aerolin)
AEROLIN_LIBS := $(shell $(PKG_CONFIG) --libs aerolin)
# The runtime's directory, so glide finds libaerolin_rt.so wherever the prefix is.
AEROLIN_LIBDIR := $(shell $(PKG_CONFIG) --variable=libdir aerolin)
ifeq ($(AEROLIN_LIBS),)
$(error pkg-config finds no aerolin: set PKG_CONFIG_PATH=<aerolin prefix>/lib/pkgconfig in the environment)
endif

MODELS := glider glider_tab

all: $(BUILD)/glide

# One rule per model; --depfile records the model, its CSV table and the templates, and
# `-include` reads them back, so a change to any of them regenerates.
$(OUT)/%.c $(OUT)/%.h: %.aero
	$(AEROLIN) gen $< -o $(OUT) --depfile $(OUT)/$*.d
	@touch $(OUT)/$*.c $(OUT)/$*.h

-include $(MODELS:%=$(OUT)/%.d)

$(BUILD)/%.o: $(OUT)/%.c
	$(CC) -std=c99 $(CFLAGS) -I$(OUT) -c $< -o $@

$(BUILD)/glide.o: glide.c $(MODELS:%=$(OUT)/%.h)
	$(CC) $(CFLAGS) -I$(OUT) $(AEROLIN_CFLAGS) -c $< -o $@

$(BUILD)/glide: $(BUILD)/glide.o $(MODELS:%=$(BUILD)/%.o)
	$(CC) $^ -o $@ $(AEROLIN_LIBS) -Wl,-rpath,$(AEROLIN_LIBDIR)

clean:
	rm -rf $(OUT) $(BUILD)/glide $(BUILD)/glide.o $(MODELS:%=$(BUILD)/%.o)

.PHONY: all clean
