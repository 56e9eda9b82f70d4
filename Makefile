# SPDX-License-Identifier: MIT
# deploysim: build, test and install.
#   make            build ./deploysim
#   make deps       install the Debian packages the build and the tests need
#   make run        build and open the default design (installs packages first
#                   when some are missing, unless DEB_BUILD_OPTIONS is set)
#   make check      build and run every test (the same about packages)
#   make check SAN=1  the same under AddressSanitizer + UBSan (in build-san/)
#   make check SAN=thread  the same under ThreadSanitizer (in build-tsan/);
#                   make check-threads: the tests that start threads, so
#   make bench      build and run the benchmarks (needs libgsl-dev, libsundials-dev)
#   make fuzz       run each libFuzzer target FUZZ_SECONDS (60) s, then the mutation
#                   test of the command line as long (needs clang)
#   make install PREFIX=/usr/local DESTDIR=
#   make dist       deploysim-VERSION.tar.gz from git (git archive HEAD)
#   make docs-update  rewrite the outputs shown in README.md and docs/*.md
#
# Conventions (GNU and Debian): CFLAGS, CPPFLAGS and LDFLAGS are the user's;
# the project's own flags (-std, warnings, pkg-config's flags, -pthread) are
# appended to them, so `make CFLAGS=-O0` keeps them.  CFLAGS defaults to
# -O2 -g, or -O0 -g when DEB_BUILD_OPTIONS holds noopt.  -Werror only with
# WERROR=1 (CI sets it).  PKG_CONFIG names pkg-config.
VERSION   = 0.2.0
PREFIX   ?= /usr/local
DESTDIR  ?=
BINDIR    = $(PREFIX)/bin
DATADIR   = $(PREFIX)/share
SHAREDIR  = $(DATADIR)/deploysim
MANDIR    = $(DATADIR)/man/man1
BASHCOMPDIR ?= $(DATADIR)/bash-completion/completions
# zsh: site-functions as zsh installs itself; Debian's package uses vendor-completions
ZSHCOMPDIR ?= $(DATADIR)/zsh/site-functions
# where --help tells users to report bugs
BUG_REPORT ?= the deploysim issue tracker

CC         ?= cc
PKG_CONFIG ?= pkg-config
WARN        = -std=c11 -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes
ifeq ($(WERROR),1)
WARN       += -Werror
endif
ifneq (,$(filter noopt,$(DEB_BUILD_OPTIONS)))
CFLAGS     ?= -O0 -g
else
CFLAGS     ?= -O2 -g
endif
SAN      ?=
ifeq ($(SAN),1)
BUILD    ?= build-san
SAN_FLAGS = -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
else ifeq ($(SAN),thread)
BUILD    ?= build-tsan
SAN_FLAGS = -O1 -g -fno-omit-frame-pointer -fsanitize=thread
else
BUILD    ?= build
SAN_FLAGS =
endif
DEPS_CFLAGS := $(shell $(PKG_CONFIG) --cflags libconfig ncursesw 2>/dev/null)
DEPS_LIBS   := $(shell $(PKG_CONFIG) --libs libconfig ncursesw 2>/dev/null)
CMOCKA_CFLAGS := $(shell $(PKG_CONFIG) --cflags cmocka 2>/dev/null)
CMOCKA_LIBS   := $(shell $(PKG_CONFIG) --libs cmocka 2>/dev/null)
# -iquote: the project's headers win over any -I of the user's for
# #include "x.h", wherever the flags stand
ALL_CPPFLAGS = $(CPPFLAGS) -iquote include -D_POSIX_C_SOURCE=200809L \
               -DDEPLOYSIM_VERSION='"$(VERSION)"' -DDEPLOYSIM_SHAREDIR='"$(SHAREDIR)"' \
               -DDEPLOYSIM_BUG_REPORT='"$(BUG_REPORT)"'
ALL_CFLAGS   = $(CFLAGS) $(WARN) $(SAN_FLAGS) $(DEPS_CFLAGS) -pthread
ALL_LDFLAGS  = $(LDFLAGS) $(SAN_FLAGS) -pthread
LDLIBS      += $(DEPS_LIBS) -lm

# The core knows nothing about curses: only src/ui*.c include it.
MAIN_SRC = src/main.c
UI_SRC   = $(wildcard src/ui*.c)
CORE_SRC = $(filter-out $(MAIN_SRC) $(UI_SRC),$(wildcard src/*.c))
CORE_OBJ = $(CORE_SRC:src/%.c=$(BUILD)/%.o)
UI_OBJ   = $(UI_SRC:src/%.c=$(BUILD)/%.o)
MAIN_OBJ = $(MAIN_SRC:src/%.c=$(BUILD)/%.o)

# The tests: the C programs (tests/test_*.c) and the shell tests
# (tests/test_*.sh).  make check TESTS="test_latch.sh test_model" runs those
# only.  The slowest come first, so that make -j2 check ends sooner.
CTESTS   = $(patsubst tests/%.c,%,$(wildcard tests/test_*.c))
SHTESTS  = $(notdir $(wildcard tests/test_*.sh))
SLOW_TESTS = test_e2e_tolerance.sh test_install.sh test_latch test_exact test_hardening2.sh \
             test_row_texts.sh test_e2e.sh test_man.sh test_hardening3.sh
TESTS   ?= $(filter $(CTESTS) $(SHTESTS),$(SLOW_TESTS)) $(filter-out $(SLOW_TESTS),$(CTESTS) $(SHTESTS))
TEST_BIN = $(CTESTS:%=$(BUILD)/tests/%)
# The tests whose code starts threads (the Monte Carlo, the worst case's
# corners and grid, the screen's jobs and W, the studies stopped mid-way):
# make check-threads runs them under ThreadSanitizer (CI does).  The rest
# of the suite runs no second thread; and ThreadSanitizer's runtime cannot
# live under the ulimit -f and -v some checks set (they say SKIP there).
THREAD_TESTS = test_run test_sheet_study test_tolerance test_worst_goals test_mcrank test_tolerance.sh \
               test_scaleout.sh test_sensitivity.sh test_e2e_tolerance.sh test_e2e_study.sh test_e2e_live.sh \
               test_hardening3.sh test_select.sh test_e2e_tornado.sh test_select_files.sh

ifeq ($(SAN),1)
PROG ?= deploysim-san
else ifeq ($(SAN),thread)
PROG ?= deploysim-tsan
else
PROG ?= deploysim
endif

# Debian packages each target needs (checked with dpkg, installed when root).
PKGS_BUILD = gcc make pkg-config libconfig-dev libncurses-dev
PKGS_CHECK = $(PKGS_BUILD) libcmocka-dev tmux python3 procps parallel zsh man-db git
PKGS_BENCH = $(PKGS_BUILD) libgsl-dev libsundials-dev
# libFuzzer's runtime is libclang-rt-N-dev for the installed clang N (found
# once clang is there: deps-fuzz asks a second make)
PKGS_FUZZ  = $(PKGS_BUILD) clang
CLANG_MAJOR = $(shell clang --version 2>/dev/null | sed -n 's/.*clang version \([0-9]*\).*/\1/p' | head -n 1)

SHELL = /bin/sh
.PHONY: FORCE all run check check-threads test-bin deps deps-build deps-check deps-bench deps-fuzz deps-fuzz-rt install uninstall clean bench man fuzz completion dist docs-update

all: $(PROG)

$(PROG): $(MAIN_OBJ) $(CORE_OBJ) $(UI_OBJ)
	$(CC) $(ALL_CFLAGS) $(ALL_LDFLAGS) -o $@ $^ $(LDLIBS)

$(BUILD)/%.o: src/%.c $(wildcard include/*.h) $(BUILD)/config.stamp | $(BUILD)
	$(CC) $(ALL_CPPFLAGS) $(ALL_CFLAGS) -c -o $@ $<

# Rebuild when the configuration compiled in (the share directory, the
# flags) changes, e.g. make install PREFIX=/usr after a plain make.
$(BUILD)/config.stamp: FORCE | $(BUILD)
	@echo '$(SHAREDIR) $(CC) $(ALL_CFLAGS) $(ALL_CPPFLAGS) $(ALL_LDFLAGS)' > $@.new
	@if cmp -s $@.new $@; then rm -f $@.new; else mv $@.new $@; fi

FORCE:

$(BUILD) $(BUILD)/tests:
	mkdir -p $@

# ---- fuzzing (tests/fuzz/) --------------------------------------------------
# Each target is built twice: by make check with $(CC) and tests/fuzz/driver.c
# (a main that feeds it the kept regression inputs and the seeds), and by
# make fuzz with clang's libFuzzer, ASan and UBSan.  configs/ next to the
# binaries makes the shipped presets findable, as next to ./deploysim.
FUZZ_TARGETS  = units design set cli range samples trajectory measured
FUZZ_SECONDS ?= 60
FUZZ_CC      ?= clang
FUZZ_BUILD    = build-fuzz
FUZZ_FLAGS    = -g -O1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_OBJ      = $(CORE_SRC:src/%.c=$(FUZZ_BUILD)/%.o)
FUZZ_HDRS     = tests/fuzz/fuzz.h $(wildcard include/*.h)
FUZZ_DRIVERS  = $(FUZZ_TARGETS:%=$(BUILD)/fuzz/fuzz_%)
# the whole program under the same sanitizers, for the mutation test of the
# command line (tests/fuzz/cmdline.py: FUZZ_SECONDS s too, a case at most
# FUZZ_CMDLINE_LIMIT s of CPU; what it flags is kept in
# tests/fuzz/regressions/cmdline, which make check replays)
FUZZ_PROG_OBJ = $(FUZZ_OBJ) $(MAIN_SRC:src/%.c=$(FUZZ_BUILD)/%.o) $(UI_SRC:src/%.c=$(FUZZ_BUILD)/%.o)
FUZZ_CMDLINE_LIMIT ?= 20
FUZZ_CMDLINE_SEED  ?= 1
.SECONDARY: $(FUZZ_PROG_OBJ)

$(BUILD)/fuzz $(FUZZ_BUILD):
	mkdir -p $@
	ln -sfn $(CURDIR)/configs $@/configs

# (the driver and the common part compiled once, not once a target)
$(BUILD)/fuzz/driver.o $(BUILD)/fuzz/fuzz_common.o: $(BUILD)/fuzz/%.o: tests/fuzz/%.c $(FUZZ_HDRS) | $(BUILD)/fuzz
	$(CC) $(ALL_CPPFLAGS) -Itests/fuzz $(ALL_CFLAGS) -c -o $@ $<

$(BUILD)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c $(BUILD)/fuzz/driver.o $(BUILD)/fuzz/fuzz_common.o $(FUZZ_HDRS) $(CORE_OBJ) | $(BUILD)/fuzz
	$(CC) $(ALL_CPPFLAGS) -Itests/fuzz $(ALL_CFLAGS) $(ALL_LDFLAGS) -o $@ $< $(BUILD)/fuzz/driver.o $(BUILD)/fuzz/fuzz_common.o $(CORE_OBJ) $(LDLIBS)

$(FUZZ_BUILD)/%.o: src/%.c $(wildcard include/*.h) | $(FUZZ_BUILD)
	$(FUZZ_CC) $(ALL_CPPFLAGS) $(WARN) $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link $(DEPS_CFLAGS) -c -o $@ $<

$(FUZZ_BUILD)/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_common.c $(FUZZ_HDRS) $(FUZZ_OBJ) | $(FUZZ_BUILD)
	$(FUZZ_CC) $(ALL_CPPFLAGS) -Itests/fuzz $(WARN) $(FUZZ_FLAGS) -fsanitize=fuzzer $(DEPS_CFLAGS) -o $@ $< \
	    tests/fuzz/fuzz_common.c $(FUZZ_OBJ) $(LDLIBS)

$(FUZZ_BUILD)/deploysim: $(FUZZ_PROG_OBJ) | $(FUZZ_BUILD)
	$(FUZZ_CC) $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link -pthread -o $@ $(FUZZ_PROG_OBJ) $(LDLIBS)

# the dictionary: syntax and units, and every group and key of the table
$(FUZZ_BUILD)/deploysim.dict: tests/fuzz/keys-syntax.dict include/settings.h | $(FUZZ_BUILD)
	{ cat tests/fuzz/keys-syntax.dict; \
	  sed -n 's/^ *X([A-Z_0-9]*, *"\([a-z]*\)", *"\([a-z_0-9]*\)".*/"\1"\n"\2"/p' include/settings.h | sort -u; } >$@

deps-fuzz:
	$(call need_pkgs,$(PKGS_FUZZ))
	@$(MAKE) --no-print-directory deps-fuzz-rt
deps-fuzz-rt:
	$(call need_pkgs,libclang-rt-$(CLANG_MAJOR)-dev)

fuzz: deps-fuzz
	@$(MAKE) --no-print-directory $(FUZZ_TARGETS:%=$(FUZZ_BUILD)/fuzz_%) $(FUZZ_BUILD)/deploysim.dict \
	    $(FUZZ_BUILD)/deploysim
	@rc=0; sh tests/fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS) || rc=1; \
	echo "== cmdline (mutated command lines) for $(FUZZ_SECONDS) s"; \
	/usr/bin/python3 tests/fuzz/cmdline.py --seconds $(FUZZ_SECONDS) --cases 1000000 \
	    --seed $(FUZZ_CMDLINE_SEED) --limit $(FUZZ_CMDLINE_LIMIT) --quiet \
	    --replay tests/fuzz/regressions/cmdline --keep tests/fuzz/regressions/cmdline \
	    $(FUZZ_BUILD)/deploysim || rc=1; \
	exit $$rc

# the test programs link what they use of an archive of the objects (a
# test of one module does not link the screen)
$(BUILD)/libdeploysim.a: $(CORE_OBJ) $(UI_OBJ)
	rm -f $@ && $(AR) rcs $@ $^

$(BUILD)/tests/%: tests/%.c tests/testutil.h tests/paper.h tests/expm.h $(BUILD)/libdeploysim.a | $(BUILD)/tests
	$(CC) $(ALL_CPPFLAGS) -Itests $(ALL_CFLAGS) $(CMOCKA_CFLAGS) $(ALL_LDFLAGS) -o $@ $< $(BUILD)/libdeploysim.a $(LDLIBS) $(CMOCKA_LIBS)

# Install what a target needs: apt-get as root, else print the command.
define need_pkgs
	@command -v dpkg >/dev/null 2>&1 || exit 0; \
	missing=""; for p in $(1); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing:$$missing"; \
	    (apt-get update -qq || true) && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else \
	    echo "missing Debian packages; run: sudo apt-get install$$missing"; exit 1; \
	  fi; \
	fi
endef

# make run and make check install missing packages first (make deps), but
# never inside a package build (DEB_BUILD_OPTIONS set, even empty) nor with
# NODEPS=1; without dpkg they leave packages alone.
ifeq ($(origin DEB_BUILD_OPTIONS)$(NODEPS),undefined)
AUTO_DEPS_BUILD = deps-build
AUTO_DEPS_CHECK = deps-check
endif

deps: deps-check
deps-build:
	$(call need_pkgs,$(PKGS_BUILD))
deps-check:
	$(call need_pkgs,$(PKGS_CHECK))
deps-bench:
	$(call need_pkgs,$(PKGS_BENCH))

run: $(AUTO_DEPS_BUILD)
	@$(MAKE) --no-print-directory all
	./$(PROG) configs/default.cfg

# make check: one target a test, as many at once as -j says, each printing
# its lines when it ends; then the summary: the failing tests with the lines
# that explain them, and "N passed, N failed".  A test waits for what it
# runs (a C test its program, a shell test ./deploysim, test_fuzz.sh the
# fuzz drivers), not for the rest of the build: the shell tests run while
# the test programs compile.  Every test runs anew each time (FORCE).
check: $(AUTO_DEPS_CHECK)
	@rm -rf $(BUILD)/check
	@$(MAKE) --no-print-directory --output-sync=target $(TESTS:%=$(BUILD)/check/%.res)
	@sh tests/run.sh summary $(BUILD) $(TESTS)

$(CTESTS:%=$(BUILD)/check/%.res): $(BUILD)/check/%.res: $(BUILD)/tests/% FORCE
	@sh tests/run.sh one $(BUILD) $(PROG) $*
$(SHTESTS:%=$(BUILD)/check/%.res): $(BUILD)/check/%.res: $(PROG) FORCE
	@sh tests/run.sh one $(BUILD) $(PROG) $*
$(BUILD)/check/test_fuzz.sh.res: $(FUZZ_DRIVERS)
# C tests that run the program too (its batch faces) wait for it as well
$(BUILD)/check/test_run.res: $(PROG)
# a name that is no test: its run says so (and the summary counts it failed)
$(BUILD)/check/%.res: FORCE
	@sh tests/run.sh one $(BUILD) $(PROG) $*

check-threads:
	@TSAN_OPTIONS="halt_on_error=1 $${TSAN_OPTIONS:-}" $(MAKE) --no-print-directory check SAN=thread TESTS="$(THREAD_TESTS)"

test-bin: $(PROG) $(TEST_BIN) $(FUZZ_DRIVERS)

bench: deps-bench
	@$(MAKE) --no-print-directory -C bench
	@$(MAKE) --no-print-directory -C bench run

# man/deploysim.1 is generated from the key and settings tables (and kept
# in the repository; tests/test_man.sh checks it is up to date).
man: $(PROG)
	sh man/gen.sh ./$(PROG) $(VERSION) /usr/local/share/deploysim > man/deploysim.1.tmp
	mv man/deploysim.1.tmp man/deploysim.1

# bash and zsh completion, generated from the program's --help and settings
# table (completion/gen.sh; tests/test_completion.sh)
COMPLETION = $(BUILD)/completion/deploysim $(BUILD)/completion/_deploysim
completion: $(COMPLETION)
$(BUILD)/completion:
	mkdir -p $@
$(BUILD)/completion/deploysim: $(PROG) completion/gen.sh | $(BUILD)/completion
	sh completion/gen.sh $(abspath $(PROG)) bash > $@.tmp && mv $@.tmp $@
$(BUILD)/completion/_deploysim: $(PROG) completion/gen.sh | $(BUILD)/completion
	sh completion/gen.sh $(abspath $(PROG)) zsh > $@.tmp && mv $@.tmp $@

install: $(PROG) $(COMPLETION)
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(SHAREDIR) $(DESTDIR)$(MANDIR) \
	    $(DESTDIR)$(BASHCOMPDIR) $(DESTDIR)$(ZSHCOMPDIR)
	install -m 755 $(PROG) $(DESTDIR)$(BINDIR)/deploysim
	sed 's|/usr/local/share/deploysim|$(SHAREDIR)|g' man/deploysim.1 > $(DESTDIR)$(MANDIR)/deploysim.1
	chmod 644 $(DESTDIR)$(MANDIR)/deploysim.1
	install -m 644 $(BUILD)/completion/deploysim $(DESTDIR)$(BASHCOMPDIR)/deploysim
	install -m 644 $(BUILD)/completion/_deploysim $(DESTDIR)$(ZSHCOMPDIR)/_deploysim
	cp -R configs/. $(DESTDIR)$(SHAREDIR)/
	find $(DESTDIR)$(SHAREDIR) -type d -exec chmod 755 {} +
	find $(DESTDIR)$(SHAREDIR) -type f -exec chmod 644 {} +

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/deploysim $(DESTDIR)$(MANDIR)/deploysim.1
	rm -f $(DESTDIR)$(BASHCOMPDIR)/deploysim $(DESTDIR)$(ZSHCOMPDIR)/_deploysim
	rm -rf $(DESTDIR)$(SHAREDIR)

# a versioned tarball of the committed tree (uncommitted changes are not in it)
DIST = deploysim-$(VERSION)
dist:
	@git diff --quiet HEAD 2>/dev/null || echo "make dist: uncommitted changes are left out (git archive HEAD)" >&2
	git archive --format=tar --prefix=$(DIST)/ HEAD | gzip -n9 > $(DIST).tar.gz.tmp
	mv $(DIST).tar.gz.tmp $(DIST).tar.gz
	@echo "$(DIST).tar.gz"

# rewrite the outputs README.md and docs/*.md show from what the program
# prints now (tests/test_docs.sh compares them in make check)
docs-update: $(PROG)
	sh tests/test_docs.sh --update

clean:
	rm -rf build build-san build-tsan build-fuzz deploysim deploysim-san deploysim-tsan deploysim-*.tar.gz
	-@$(MAKE) --no-print-directory -C bench clean 2>/dev/null || true
