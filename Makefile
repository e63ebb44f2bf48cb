# libreissner — top-level build.  See README.md.
#   make            static + shared libraries (libreissner, libreissner-analysis) and the tools
#   make check      install missing packages, then check-boundaries and the Check test suite
#   make check-boundaries  the tools and fuzz targets use public headers only; the shared
#                   libraries export exactly the functions their public headers declare
#   make sanitize   the same suite under AddressSanitizer + UBSan
#   make valgrind   the suite under valgrind (no fork)
#   make check-long the long extremes and reference runs (REISSNER_LONG=1: tests/test_extremes.c,
#                   tests/test_reference.c)
#   make fuzz       libFuzzer (clang, installed if missing) on every fuzz/fuzz_*.c, FUZZ_TIME s each
#   make demo       install missing packages, build, render the default scene
#   make bench      benchmarks
#   make pd         the Pure Data external pd_external/reissner~.pd_linux
#   make install PREFIX=/usr/local
#   make clean

PREFIX  ?= /usr/local
BUILD   ?= build
CC      ?= gcc
OPT     ?= -O3
SAN     ?=
VERSION := 0.1.0

# the library's packages: GSL (modal.c, kernel.c), FFTW (fieldgrid.c), inih (scene.c scene files);
# libsndfile (sound files) and cairo (plots) are the tools' and the tests' only
PKGS    := gsl fftw3 inih
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   := $(shell pkg-config --libs $(PKGS) 2>/dev/null)
TOOL_PKGS  := sndfile cairo
TOOL_PKG_CFLAGS := $(shell pkg-config --cflags $(TOOL_PKGS) 2>/dev/null)
TOOL_PKG_LIBS   := $(shell pkg-config --libs $(TOOL_PKGS) 2>/dev/null)
CHECK_CFLAGS := $(shell pkg-config --cflags check 2>/dev/null)
CHECK_LIBS   := $(shell pkg-config --libs check 2>/dev/null)

WARN    := -std=c99 -Wall -Wextra -Wpedantic -Werror
ifeq ($(SAN),1)
SANFLAGS := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
OPT      := -O1 -g
endif
CFLAGS  += $(WARN) $(OPT) -fPIC -Ilibreissner/include $(PKG_CFLAGS) $(SANFLAGS)
# the library's private headers: its own sources and the unit tests of internals only (the tools
# and fuzz targets compile without them: check-boundaries)
PRIVATE_CFLAGS := -Ilibreissner/src
# the library objects (both libraries): only what the public headers mark REISSNER_API is
# exported (common.h)
LIB_CFLAGS := -fvisibility=hidden -DREISSNER_BUILD
LDLIBS  := $(PKG_LIBS) -lm -pthread
# libreissner-analysis (libreissner/analysis/: signal estimation) uses GSL fitting, FFTW spectra
# and the public API of libreissner, never its private headers
ANA_PKGS   := gsl fftw3
ANA_CFLAGS := $(shell pkg-config --cflags $(ANA_PKGS) 2>/dev/null)
ANA_LIBS   := $(shell pkg-config --libs $(ANA_PKGS) 2>/dev/null) -lm
LDFLAGS += $(SANFLAGS)
# tools and tests: libsndfile, cairo (reissner-bench --plot, tests/test_analyze.c reads PNGs back);
# the tools also get the flags the bench prints
TOOL_CFLAGS = $(TOOL_PKG_CFLAGS) -DREISSNER_BUILD_FLAGS='"$(CC) $(filter-out -I%,$(CFLAGS))"'
TOOL_LIBS := $(TOOL_PKG_LIBS)

LIB_SRC := $(wildcard libreissner/src/*.c)
LIB_OBJ := $(patsubst libreissner/src/%.c,$(BUILD)/obj/%.o,$(LIB_SRC))
LIB_A   := $(BUILD)/lib/libreissner.a
LIB_SO  := $(BUILD)/lib/libreissner.so
HEADERS := $(wildcard libreissner/include/reissner/*.h)
ANA_HEADERS := libreissner/include/reissner/partials.h
LIB_HEADERS := $(filter-out $(ANA_HEADERS),$(HEADERS))
ANA_SRC := $(wildcard libreissner/analysis/*.c)
ANA_OBJ := $(patsubst libreissner/analysis/%.c,$(BUILD)/obj-analysis/%.o,$(ANA_SRC))
ANA_A   := $(BUILD)/lib/libreissner-analysis.a
ANA_SO  := $(BUILD)/lib/libreissner-analysis.so

TOOL_SRC := $(wildcard tools/reissner-*.c)
TOOLS    := $(patsubst tools/%.c,$(BUILD)/bin/%,$(TOOL_SRC))

TEST_SRC := $(wildcard tests/test_*.c)
TEST_OBJ := $(patsubst tests/%.c,$(BUILD)/tests/%.o,$(TEST_SRC))
TEST_BIN := $(BUILD)/tests/run_tests
SUITES   := $(patsubst tests/test_%.c,%,$(TEST_SRC))

.PHONY: all lib tools check check-boundaries run-check check-long sanitize valgrind fuzz fuzz-build demo bench install clean deps pd

all: lib tools

lib: $(LIB_A) $(LIB_SO) $(ANA_A) $(ANA_SO)
tools: $(TOOLS)

# Missing Debian packages are installed first (fast when all are present; skipped without dpkg).
deps:
	@if command -v dpkg-query >/dev/null 2>&1; then bash scripts/install-deps.sh; \
	else echo "deps: no dpkg-query: install the packages of scripts/install-deps.sh by hand"; fi

$(BUILD)/obj/%.o: libreissner/src/%.c $(HEADERS) $(wildcard libreissner/src/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(PRIVATE_CFLAGS) $(LIB_CFLAGS) -c $< -o $@

$(LIB_A): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	ar rcs $@ $^

$(LIB_SO): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	$(CC) -shared $(LDFLAGS) -Wl,-soname,libreissner.so.0 -o $@ $^ $(LDLIBS)

$(BUILD)/obj-analysis/%.o: libreissner/analysis/%.c $(HEADERS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(ANA_CFLAGS) $(LIB_CFLAGS) -c $< -o $@

$(ANA_A): $(ANA_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	ar rcs $@ $^

$(ANA_SO): $(ANA_OBJ) $(LIB_SO)
	@mkdir -p $(dir $@)
	$(CC) -shared $(LDFLAGS) -Wl,-soname,libreissner-analysis.so.0 -o $@ $(ANA_OBJ) $(LIB_SO) $(ANA_LIBS)

# every tool links the analysis library (static: only what it calls is pulled in)
$(BUILD)/bin/%: tools/%.c $(wildcard tools/*.h) $(wildcard tools/common_*.c) $(ANA_A) $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(TOOL_CFLAGS) $(LDFLAGS) -o $@ $< $(filter-out $<,$(wildcard tools/common_*.c)) $(ANA_A) $(LIB_A) $(LDLIBS) $(ANA_LIBS) $(TOOL_LIBS)

# --- the Pure Data external (pd-lib-builder, linked against the static library) ---------------
# Not under SAN=1: a sanitized external cannot load into the uninstrumented pd (tests/test_pd.c
# skips there and says so).
PD_EXT := pd_external/reissner~.pd_linux
pd: $(LIB_A)
	$(MAKE) -C pd_external LIBREISSNER=$(abspath $(LIB_A)) REISSNER_INCLUDE=$(abspath libreissner/include)

# --- tests -------------------------------------------------------------------------------------
$(BUILD)/tests/suites.inc: $(TEST_SRC)
	@mkdir -p $(dir $@)
	@printf '%s\n' $(foreach s,$(SUITES),"SUITE($(s))") > $@.tmp
	@cmp -s $@.tmp $@ || mv $@.tmp $@; rm -f $@.tmp

# (the tests include the library's internal headers too: a change there rebuilds them)
$(BUILD)/tests/%.o: tests/%.c $(HEADERS) $(wildcard libreissner/src/*.h) tests/testutil.h
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(PRIVATE_CFLAGS) $(ANA_CFLAGS) $(CHECK_CFLAGS) $(TOOL_PKG_CFLAGS) -c $< -o $@

# test_pdmsg.c compiles the external's message parser (no Pd dependency) into the suite
$(BUILD)/tests/test_pdmsg.o: pd_external/reissner_msg.c pd_external/reissner_msg.h

$(BUILD)/tests/main.o: tests/main.c $(BUILD)/tests/suites.inc tests/testutil.h
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(CHECK_CFLAGS) -I$(BUILD)/tests -c $< -o $@

$(TEST_BIN): $(BUILD)/tests/main.o $(TEST_OBJ) $(ANA_A) $(LIB_A)
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS) $(ANA_LIBS) $(CHECK_LIBS) $(TOOL_LIBS)

# pkg-config flags are read when make starts, so the suite is built by a fresh make after `deps`.
check: deps
	@$(MAKE) --no-print-directory run-check

ifeq ($(SAN),1)
PD_FOR_TESTS :=
else
PD_FOR_TESTS := pd
endif
# tests/noalloc.c interposes the allocator to count heap calls inside reissner_synth_process: its
# own executable, not built under SAN=1 (AddressSanitizer replaces the same symbols)
NOALLOC_BIN := $(BUILD)/tests/noalloc
$(NOALLOC_BIN): tests/noalloc.c $(HEADERS) $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -D_GNU_SOURCE $(CHECK_CFLAGS) -o $@ $< $(LIB_A) $(LDLIBS) $(CHECK_LIBS)

ifeq ($(SAN),1)
NOALLOC_RUN :=
else
NOALLOC_RUN := $(NOALLOC_BIN)
endif
run-check: check-boundaries $(TEST_BIN) $(TOOLS) $(PD_FOR_TESTS) $(NOALLOC_RUN)
	REISSNER_BIN=$(BUILD)/bin REISSNER_PD_EXTERNAL=pd_external REISSNER_PD_TESTS=tests/pd $(TEST_BIN)
	$(if $(NOALLOC_RUN),$(NOALLOC_BIN))
	bash scripts/check-readme.sh $(BUILD)/bin $(if $(filter 1,$(SAN)),--no-pd)

# The boundaries (scripts/check-boundaries.sh): every tools/*.c and fuzz/fuzz_*.c compiles without
# -Ilibreissner/src and includes nothing from it; libreissner.so and libreissner-analysis.so
# export only reissner_* symbols, exactly the functions their public headers declare; every
# equation tag and section the code cites is defined in docs/MATH.md (docs/ARCHITECTURE.md).
check-boundaries: $(LIB_SO) $(ANA_SO)
	@CC='$(CC)' CFLAGS='$(CFLAGS) $(ANA_CFLAGS) $(TOOL_PKG_CFLAGS)' sh scripts/check-boundaries.sh \
	  --syntax $(wildcard tools/*.c) $(FUZZ_SRC) \
	  --exports $(LIB_SO) $(LIB_HEADERS) --exports $(ANA_SO) $(ANA_HEADERS)
	@bash scripts/check-math-tags.sh

sanitize:
	$(MAKE) BUILD=build/san SAN=1 check

# The long cases of the extremes table (orders 2-3 on the full mode set, ...): minutes.
check-long: $(TEST_BIN) $(TOOLS)
	REISSNER_LONG=1 REISSNER_VERBOSE=1 REISSNER_BIN=$(BUILD)/bin $(TEST_BIN) extremes
	REISSNER_LONG=1 REISSNER_VERBOSE=1 $(TEST_BIN) reference

valgrind: $(TEST_BIN) $(TOOLS)
	CK_FORK=no REISSNER_VALGRIND=1 REISSNER_BIN=$(BUILD)/bin REISSNER_QUICK=1 valgrind --error-exitcode=1 --leak-check=full \
	  --errors-for-leak-kinds=definite $(TEST_BIN)

# --- fuzzing (libFuzzer) ------------------------------------------------------------------------
# Every fuzz/fuzz_NAME.c defines LLVMFuzzerTestOneInput and is built with clang against the
# library sources (plus the files listed in fuzz/fuzz_NAME.sources, one path a line, if that
# exists: e.g. a Pd message parser), then run for FUZZ_TIME seconds on a working copy of its seed
# corpus fuzz/corpus/fuzz_NAME/ (with fuzz/fuzz_NAME.dict if present).  Findings are written to
# build/fuzz/artifacts/fuzz_NAME/ and make fails; keep each one in fuzz/regressions/fuzz_NAME/
# (tests/test_fuzzregress.c replays them in make check).
FUZZ_TIME ?= 60
FUZZ_CC   ?= clang
FUZZ_SRC  := $(wildcard fuzz/fuzz_*.c)
FUZZ_BIN  := $(patsubst fuzz/%.c,build/fuzz/%,$(FUZZ_SRC))
FUZZ_FLAGS := -std=c99 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
              -Ilibreissner/include -Ilibreissner/src -Ifuzz -Ipd_external $(addprefix -I,$(wildcard /usr/include/pd)) \
              $(PKG_CFLAGS)

fuzz:
	@command -v $(FUZZ_CC) >/dev/null 2>&1 || { echo "fuzz: installing clang"; \
	  apt-get update -qq && apt-get install -y -qq clang; }
	@$(MAKE) --no-print-directory fuzz-build
	@set -e; for b in $(FUZZ_BIN); do n=$$(basename $$b); \
	  mkdir -p build/fuzz/corpus/$$n build/fuzz/artifacts/$$n fuzz/corpus/$$n; \
	  d=; [ -f fuzz/$$n.dict ] && d=-dict=fuzz/$$n.dict; \
	  echo "fuzz: $$n for $(FUZZ_TIME) s"; \
	  $$b -max_total_time=$(FUZZ_TIME) -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
	    -artifact_prefix=build/fuzz/artifacts/$$n/ $$d build/fuzz/corpus/$$n fuzz/corpus/$$n \
	    2> build/fuzz/$$n.log || { tail -40 build/fuzz/$$n.log; \
	    echo "fuzz: $$n found a problem: see build/fuzz/artifacts/$$n/"; exit 1; }; \
	  grep -E "^stat::(number_of_executed_units|peak_rss_mb)|^Done" build/fuzz/$$n.log || true; \
	done

fuzz-build: $(FUZZ_BIN)

build/fuzz/%: fuzz/%.c $(wildcard fuzz/*.h) $(LIB_SRC) $(HEADERS) $(wildcard libreissner/src/*.h)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_FLAGS) -o $@ $< $(LIB_SRC) $(shell cat fuzz/$*.sources 2>/dev/null) $(LDLIBS)

# --- user-facing ------------------------------------------------------------------------------
demo: deps
	$(MAKE) all
	@mkdir -p out
	$(BUILD)/bin/reissner-render --preset steel-e2 -o out/demo.wav

bench: all
	$(BUILD)/bin/reissner-bench --csv $(BUILD)/bench.csv --plot $(BUILD)/bench.png
	$(BUILD)/bin/reissner-bench --orders --csv $(BUILD)/bench-orders.csv
	$(BUILD)/bin/reissner-bench --accuracy --cache $(BUILD)/ref-cache --csv $(BUILD)/bench-accuracy.csv \
	  --plot $(BUILD)/bench-accuracy
	$(BUILD)/bin/reissner-bench --domain --cache $(BUILD)/ref-cache --csv $(BUILD)/bench-domain.csv

install: all
	install -d $(DESTDIR)$(PREFIX)/include/reissner $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/bin
	install -m 644 $(HEADERS) $(DESTDIR)$(PREFIX)/include/reissner/
	install -m 644 $(LIB_A) $(ANA_A) $(DESTDIR)$(PREFIX)/lib/
	install -m 755 $(LIB_SO) $(DESTDIR)$(PREFIX)/lib/libreissner.so.$(VERSION)
	ln -sf libreissner.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libreissner.so.0
	ln -sf libreissner.so.0 $(DESTDIR)$(PREFIX)/lib/libreissner.so
	install -m 755 $(ANA_SO) $(DESTDIR)$(PREFIX)/lib/libreissner-analysis.so.$(VERSION)
	ln -sf libreissner-analysis.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libreissner-analysis.so.0
	ln -sf libreissner-analysis.so.0 $(DESTDIR)$(PREFIX)/lib/libreissner-analysis.so
	install -m 755 $(TOOLS) $(DESTDIR)$(PREFIX)/bin/
	for pc in reissner reissner-analysis; do \
	  sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' $$pc.pc.in \
	    > $(DESTDIR)$(PREFIX)/lib/pkgconfig/$$pc.pc; done

clean:
	rm -rf build out
	-$(MAKE) -C pd_external clean

# the fuzz replay test compiles the fuzzers' sources in
$(BUILD)/tests/test_fuzzregress.o: $(wildcard fuzz/*.c fuzz/*.h)
