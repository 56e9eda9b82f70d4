# SPDX-License-Identifier: MIT
# bench: deploysim's solvers against GSL odeiv2 and SUNDIALS CVODE on the paper family.
#   make -C bench        build bench_solvers (needs libgsl-dev, libsundials-dev,
#                        libconfig-dev) and bench_keys
#   make -C bench run    build and run it (about a minute; see README.md)
#   make -C bench clean
# From the top: `make bench` installs libgsl-dev and libsundials-dev if missing, builds and runs.
CC       ?= cc
PKG      ?= pkg-config
WARN      = -std=c11 -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Werror
OPT       = -O2
BENCH_CPPFLAGS = -I../include -D_POSIX_C_SOURCE=200809L -DDEPLOYSIM_VERSION='"bench"' \
                 -DDEPLOYSIM_SHAREDIR='"/usr/local/share/deploysim"'
DEPS_CFLAGS := $(shell $(PKG) --cflags gsl libconfig)
DEPS_LIBS   := $(shell $(PKG) --libs gsl libconfig)
# bench_window needs no GSL
CONFIG_CFLAGS := $(shell $(PKG) --cflags libconfig)
CONFIG_LIBS   := $(shell $(PKG) --libs libconfig)
# SUNDIALS (Debian libsundials-dev) ships no pkg-config file
CVODE_LIBS   = -lsundials_cvode -lsundials_sunlinsoldense -lsundials_sunmatrixdense \
               -lsundials_nvecserial

# The core, as the program links it (no main.c, no UI files).
CORE_SRC  = $(filter-out ../src/main.c $(wildcard ../src/ui*.c),$(wildcard ../src/*.c))

.PHONY: all run clean

all: bench_solvers bench_keys bench_sweep bench_mc bench_window bench_exact bench_exact_quick bench_select bench_worst

bench_solvers: bench_solvers.c $(CORE_SRC) $(wildcard ../include/*.h)
	$(CC) $(BENCH_CPPFLAGS) $(WARN) $(OPT) $(DEPS_CFLAGS) -o $@ bench_solvers.c $(CORE_SRC) \
	    $(DEPS_LIBS) $(CVODE_LIBS) -lm

bench_sweep: bench_sweep.c gsl_peer.h bench_time.h bench_batch.h $(CORE_SRC) $(wildcard ../include/*.h)
	$(CC) $(BENCH_CPPFLAGS) $(WARN) $(OPT) $(DEPS_CFLAGS) -o $@ bench_sweep.c $(CORE_SRC) \
	    $(DEPS_LIBS) -lm

bench_select: bench_select.c bench_time.h $(CORE_SRC) $(wildcard ../include/*.h)
	$(CC) $(BENCH_CPPFLAGS) $(WARN) $(OPT) -pthread $(CONFIG_CFLAGS) -o $@ bench_select.c $(CORE_SRC) \
	    $(CONFIG_LIBS) -lm -pthread

bench_mc: bench_mc.c gsl_peer.h bench_time.h bench_batch.h $(CORE_SRC) $(wildcard ../include/*.h)
	$(CC) $(BENCH_CPPFLAGS) $(WARN) $(OPT) -pthread $(DEPS_CFLAGS) -o $@ bench_mc.c $(CORE_SRC) \
	    $(DEPS_LIBS) -lm -pthread

bench_exact: bench_exact.c gsl_peer.h bench_time.h bench_batch.h bench_run.h $(CORE_SRC) $(wildcard ../include/*.h)
	$(CC) $(BENCH_CPPFLAGS) $(WARN) $(OPT) -pthread $(DEPS_CFLAGS) -o $@ bench_exact.c $(CORE_SRC) \
	    $(DEPS_LIBS) -lm -pthread

bench_exact_quick: bench_exact_quick.c gsl_peer.h bench_time.h bench_run.h $(CORE_SRC) $(wildcard ../include/*.h)
	$(CC) $(BENCH_CPPFLAGS) $(WARN) $(OPT) -g -pthread $(DEPS_CFLAGS) -o $@ bench_exact_quick.c $(CORE_SRC) \
	    $(DEPS_LIBS) -lm -pthread

bench_worst: bench_worst.c bench_time.h $(CORE_SRC) $(wildcard ../include/*.h)
	$(CC) $(BENCH_CPPFLAGS) $(WARN) $(OPT) -pthread $(CONFIG_CFLAGS) -o $@ bench_worst.c $(CORE_SRC) \
	    $(CONFIG_LIBS) -lm -pthread

bench_window: bench_window.c bench_time.h $(CORE_SRC) $(wildcard ../include/*.h)
	$(CC) $(BENCH_CPPFLAGS) $(WARN) $(OPT) -pthread $(CONFIG_CFLAGS) -o $@ bench_window.c $(CORE_SRC) \
	    $(CONFIG_LIBS) -lm -pthread

bench_keys: bench_keys.c
	$(CC) $(WARN) $(OPT) -o $@ bench_keys.c -lutil

run: bench_solvers bench_keys bench_sweep bench_mc bench_window bench_exact bench_select
	./bench_exact ../configs
	./bench_solvers
	./bench_window ../configs/default.cfg
	./bench_sweep ../configs/default.cfg
	./bench_mc ../configs/default.cfg
	./bench_select ../configs/default.cfg
	$(MAKE) -C .. all
	./bench_keys ../deploysim ../configs/default.cfg 200
	./bench_keys -k s ../deploysim ../configs/default.cfg 200
	for d in ../configs/default.cfg ../configs/paper-table1.cfg; do \
	    ./bench_keys ../deploysim $$d 100 -- --set simulation.model=full || exit 1; done

clean:
	rm -f bench_solvers bench_keys bench_sweep bench_mc bench_window bench_exact bench_exact_quick bench_select bench_worst
