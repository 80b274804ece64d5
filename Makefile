# emaref - build, test, install.  See README.md.
#
#   make            the emaref program and libemaref.a
#   make check      the Check suite (every tests/test_*.c)
#   make memcheck   the memcheck-tagged subset of every test under Valgrind
#   make sanitize   the suite built with ASan + UBSan
#   make sanitize-regress  the crash regressions built with ASan + UBSan
#   make fuzz       every libFuzzer harness of tests/fuzz/ for FUZZ_SECONDS
#   make bench      the speed benchmark (scripts/bench.sh)
#   make report     the paper-case validation report
#   make layers     each folder compiled with only the include paths it may use
#   make installcheck  install into a temporary DESTDIR, build a C program
#                   against it with the documented pkg-config line, run it
#   make reports    the reports of record in reports/ (full settings, PDFs)
#   make operating-map  the FC maps over speed, spall width, preload (MPI)
#   make install    PREFIX (/usr/local) and DESTDIR honoured

PREFIX  ?= /usr/local
DESTDIR ?=
BUILD   ?= build
CC      ?= cc
PKGS     = gsl mpfr jansson inih ompi-c
WERROR  ?= -Werror

WARN     = -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes $(WERROR)
# -fno-math-errno: lets gcc emit vector sqrt in the ball loop; changes no
# IEEE result.  -ffp-contract=off: no FMA contraction, so results do not
# depend on the instruction set chosen at run time.
OPT     ?= -O2 -g
CFLAGS_ALL = -std=c11 -D_POSIX_C_SOURCE=200809L $(OPT) $(WARN) \
	-fno-math-errno -ffp-contract=off -fopenmp-simd \
	$(addprefix -I,$(SRC_DIRS)) -Iinclude/emaref \
	-DEMAREF_DATADIR='"$(PREFIX)/share/emaref"' \
	$(shell pkg-config --cflags $(PKGS)) $(CFLAGS)
LIBS_ALL = $(shell pkg-config --libs $(PKGS)) -lm $(LDLIBS)
CHECK_LIBS = $(shell pkg-config --libs check)

# The layout (README, "Architecture"): common <- reference <- solvers <-
# validation/<job>/ <- validation/cli.
VAL_DIRS = $(filter-out validation/cli,$(patsubst %/,%,$(wildcard validation/*/)))
SRC_DIRS = common reference solvers $(VAL_DIRS) validation/cli
LIB_SRC  = $(wildcard common/*.c reference/*.c solvers/*.c $(addsuffix /*.c,$(VAL_DIRS)))
CLI_SRC  = $(wildcard validation/cli/*.c)
TEST_SRC = $(wildcard tests/test_*.c)
TEST_AUX = $(filter-out $(TEST_SRC),$(wildcard tests/*.c))
BENCH_SRC = $(wildcard scripts/bench_*.c)
HEADERS  = $(wildcard $(addsuffix /*.h,$(SRC_DIRS)) include/emaref/*.h)

LIB_OBJ  = $(LIB_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ  = $(CLI_SRC:%.c=$(BUILD)/%.o)
TEST_AUX_OBJ = $(TEST_AUX:%.c=$(BUILD)/%.o)
TEST_BIN = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
LIB      = $(BUILD)/libemaref.a
PROG     = $(BUILD)/emaref

# The shared library: the same sources compiled position-independent into
# their own objects (the program and the tests keep the static objects).
VERSION := $(shell sed -n 's/^\#define EMAREF_VERSION "\(.*\)"/\1/p' include/emaref/emaref.h)
SOMAJOR  = $(firstword $(subst ., ,$(VERSION)))
SONAME   = libemaref.so.$(SOMAJOR)
SHLIB    = $(BUILD)/libemaref.so.$(VERSION)
PIC_OBJ  = $(LIB_SRC:%.c=$(BUILD)/pic/%.o)

# The public headers: exactly include/emaref/ (report, verify, plot and doc
# internals stay private, beside their sources).
PUBLIC_HEADERS = $(wildcard include/emaref/*.h)

.PHONY: all vectorcheck layers installcheck check memcheck sanitize bench report install uninstall clean reports browsertest operating-map sanitize-regress fuzz fuzz-lib fuzz-build fuzz-replay
.SECONDARY:

all: $(PROG) $(LIB) $(SHLIB)

$(BUILD)/%.o: %.c $(HEADERS) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/pic/%.o: %.c $(HEADERS) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -fPIC -c $< -o $@

$(SHLIB): $(PIC_OBJ)
	$(CC) -shared -Wl,-soname,$(SONAME) -Wl,--no-undefined -o $@ $^ $(LIBS_ALL)
	ln -sf $(notdir $@) $(BUILD)/$(SONAME)
	ln -sf $(SONAME) $(BUILD)/libemaref.so

$(PROG): $(CLI_OBJ) $(LIB)
	$(CC) $(CFLAGS_ALL) -o $@ $(CLI_OBJ) $(LIB) $(LIBS_ALL)

$(BUILD)/tests/%: tests/%.c $(TEST_AUX_OBJ) $(LIB) $(HEADERS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Itests -o $@ $< $(TEST_AUX_OBJ) $(LIB) $(CHECK_LIBS) $(LIBS_ALL)

# Tests find the program and the shared data through these variables.
TEST_ENV = EMAREF_BIN=$(abspath $(PROG)) EMAREF_SRC=$(CURDIR) \
	EMAREF_SHARED=$(abspath ../shared)

# the ball loop must stay vectorised (production flags, whatever BUILD)
vectorcheck:
	bash scripts/check-vectorized.sh $(CC) -std=c11 -D_POSIX_C_SOURCE=200809L -O2 \
		-fno-math-errno -ffp-contract=off -fopenmp-simd -Icommon -Ireference -Isolvers \
		$(shell pkg-config --cflags gsl)

# The dependency arrows of the layout (scripts/check-layers.sh states them).
layers:
	@bash scripts/check-layers.sh $(CC) $(filter-out $(addprefix -I,$(SRC_DIRS)) -Iinclude/emaref,$(CFLAGS_ALL))

# A C user's view: install into a temporary DESTDIR and build a program with
# exactly the line include/emaref/emaref.h documents.
installcheck: all
	bash tests/install/check.sh

check: $(PROG) $(TEST_BIN) vectorcheck layers installcheck
	@fail=0; for t in $(TEST_BIN); do \
		echo "== $$t"; $(TEST_ENV) $$t || fail=1; \
	done; test $$fail = 0

VALGRIND = valgrind -q --error-exitcode=1 --leak-check=full \
	--errors-for-leak-kinds=definite,indirect
memcheck: $(PROG) $(TEST_BIN)
	@fail=0; for t in $(TEST_BIN); do \
		echo "== memcheck $$t"; \
		$(TEST_ENV) CK_FORK=no CK_INCLUDE_TAGS=memcheck EMAREF_VALGRIND=1 \
			$(VALGRIND) $$t || fail=1; \
	done; test $$fail = 0

SAN_OPT = -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
sanitize:
	$(MAKE) BUILD=build-san OPT="$(SAN_OPT)" check

# The regression tests of the issue-15 crashes (and the fuzz replays) with
# the program and the tests built with ASan + UBSan (part of scripts/run
# check; the whole suite under sanitizers is `make sanitize`).
SAN_REGRESS = test_run_limits test_inputs test_fuzz_replay
sanitize-regress:
	$(MAKE) BUILD=build-san OPT="$(SAN_OPT)" build-san/emaref \
		$(SAN_REGRESS:%=build-san/tests/%)
	@fail=0; for t in $(SAN_REGRESS); do echo "== sanitized $$t"; \
		EMAREF_BIN=$(abspath build-san/emaref) EMAREF_SRC=$(CURDIR) \
		EMAREF_SHARED=$(abspath ../shared) build-san/tests/$$t || fail=1; \
	done; test $$fail = 0

# libFuzzer harnesses (tests/fuzz/fuzz_<name>.c, README "Fuzzing"): the
# library rebuilt with clang, ASan, UBSan and fuzzer instrumentation in
# $(FUZZ_BUILD); `make fuzz` runs each harness for FUZZ_SECONDS on a work
# corpus seeded from tests/fuzz/corpus/<name> (new inputs stay in
# $(FUZZ_BUILD)/corpus), after replaying tests/fuzz/crashes/<name>.
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_BUILD   ?= build-fuzz
FUZZ_SAN      = -fsanitize=address,undefined -fno-sanitize-recover=all \
	-fno-omit-frame-pointer
FUZZ_OPT      = -O1 -g $(FUZZ_SAN)
FUZZ_NAMES    = $(patsubst tests/fuzz/fuzz_%.c,%,$(wildcard tests/fuzz/fuzz_*.c))
FUZZ_BIN      = $(FUZZ_NAMES:%=$(FUZZ_BUILD)/fuzz_%)
FUZZ_FLAGS   ?= -timeout=20 -rss_limit_mb=2048 -print_final_stats=1

# (the sub-make rebuilds what changed; the harnesses are relinked each time)
fuzz-lib:
	$(MAKE) BUILD=$(FUZZ_BUILD)/lib CC=$(FUZZ_CC) WERROR= \
		OPT="$(FUZZ_OPT) -fsanitize=fuzzer-no-link" $(FUZZ_BUILD)/lib/libemaref.a

$(FUZZ_BUILD)/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_common.h fuzz-lib
	$(FUZZ_CC) $(subst $(OPT),$(FUZZ_OPT),$(CFLAGS_ALL)) -fsanitize=fuzzer -Itests/fuzz \
		-o $@ $< $(FUZZ_BUILD)/lib/libemaref.a $(LIBS_ALL)

fuzz-build: $(FUZZ_BIN)

# every crash input found so far, once each (regression; also in check's
# test_fuzz_replay without sanitizers)
fuzz-replay: $(FUZZ_BIN)
	@for n in $(FUZZ_NAMES); do \
		set -- tests/fuzz/crashes/$$n/*; [ -e "$$1" ] || continue; \
		echo "== replay $$n ($$# inputs)"; \
		EMAREF_SRC=$(CURDIR) $(FUZZ_BUILD)/fuzz_$$n "$$@" >/dev/null 2>&1 || \
		{ EMAREF_SRC=$(CURDIR) $(FUZZ_BUILD)/fuzz_$$n "$$@" 2>&1 | tail -30; exit 1; }; \
	done

fuzz: fuzz-replay
	@mkdir -p $(FUZZ_BUILD)/artifacts
	@for n in $(FUZZ_NAMES); do \
		mkdir -p $(FUZZ_BUILD)/corpus/$$n; \
		echo "== fuzz $$n for $(FUZZ_SECONDS) s"; \
		EMAREF_SRC=$(CURDIR) $(FUZZ_BUILD)/fuzz_$$n $(FUZZ_FLAGS) \
			-max_total_time=$(FUZZ_SECONDS) \
			-artifact_prefix=$(FUZZ_BUILD)/artifacts/$$n- \
			$(FUZZ_BUILD)/corpus/$$n tests/fuzz/corpus/$$n \
			> $(FUZZ_BUILD)/fuzz-$$n.log 2>&1; rc=$$?; \
		grep -E 'stat::number_of_executed_units|Done [0-9]+ runs|SUMMARY|Test unit written' \
			$(FUZZ_BUILD)/fuzz-$$n.log; \
		test $$rc = 0 || { tail -40 $(FUZZ_BUILD)/fuzz-$$n.log; exit 1; }; \
	done

# The benchmark links the two third-party integrators it compares against
# (Debian's libsundials-dev ships no pkg-config file).
BENCH_LIBS = -lsundials_arkode -lsundials_nvecserial
$(BUILD)/bench_emaref: $(BENCH_SRC) $(LIB) $(HEADERS) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -o $@ $(BENCH_SRC) $(LIB) $(BENCH_LIBS) $(LIBS_ALL)

bench: $(PROG) $(BUILD)/bench_emaref $(BUILD)/perf_sweep
	bash scripts/bench.sh $(PROG)
	bash scripts/bench_sweep.sh $(PROG)

# the sweep's per-point cost (scripts/bench_sweep.sh)
$(BUILD)/perf_sweep: scripts/perf_sweep.c $(LIB) $(HEADERS) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -o $@ scripts/perf_sweep.c $(LIB) $(LIBS_ALL)

report: $(PROG)
	$(PROG) report

# the reports of record (reports/README.md); scripts/reports.sh says what
reports: $(PROG)
	bash scripts/reports.sh $(PROG)

# the reports opened in headless Chromium (tests/browser/README.md)
browsertest: $(PROG)
	bash tests/browser/run.sh $(PROG)

# the operating map of record (reports/operating-map/, emaref sweep over MPI)
operating-map: $(PROG)
	bash scripts/operating-map.sh $(PROG)

install: $(PROG) $(LIB) $(SHLIB)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig \
		$(DESTDIR)$(PREFIX)/include/emaref
	install -m 755 $(PROG) $(DESTDIR)$(PREFIX)/bin/emaref
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/libemaref.a
	install -m 755 $(SHLIB) $(DESTDIR)$(PREFIX)/lib/
	ln -sf $(notdir $(SHLIB)) $(DESTDIR)$(PREFIX)/lib/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(PREFIX)/lib/libemaref.so
	install -m 644 $(PUBLIC_HEADERS) $(DESTDIR)$(PREFIX)/include/emaref/
	install -d $(DESTDIR)$(PREFIX)/share/emaref/experimental_data
	install -m 644 experimental_data/*.json experimental_data/README.md \
		$(DESTDIR)$(PREFIX)/share/emaref/experimental_data/
	install -m 644 reference/paper.ini $(DESTDIR)$(PREFIX)/share/emaref/
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' scripts/emaref.pc.in \
		> $(DESTDIR)$(PREFIX)/lib/pkgconfig/emaref.pc

uninstall:
	rm -rf $(DESTDIR)$(PREFIX)/bin/emaref $(DESTDIR)$(PREFIX)/lib/libemaref.a \
		$(DESTDIR)$(PREFIX)/lib/libemaref.so* \
		$(DESTDIR)$(PREFIX)/include/emaref $(DESTDIR)$(PREFIX)/lib/pkgconfig/emaref.pc \
		$(DESTDIR)$(PREFIX)/share/emaref

clean:
	rm -rf $(BUILD) build-san $(FUZZ_BUILD)

# ---- the conformance suite (issue 23; reference/suite/README.md) ----
# make suite: every case of reference/suite/suite.def, its references and
# the manifest, regenerated (prints its wall time; minutes, not in CI).
# make conformance: emaref itself (radau5, the repository's adapter)
# through the suite, into reports/conformance.
.PHONY: suite conformance
suite: $(PROG)
	sh reference/suite/make-suite.sh $(abspath $(PROG)) reference/suite \
		"$$(git describe --always --dirty 2>/dev/null || echo unknown)"
conformance: $(PROG)
	EMAREF=$(abspath $(PROG)) $(PROG) conformance --suite reference/suite \
		--candidate-cmd 'sh reference/suite/adapters/emaref-adapter.sh {case} {out}' \
		--out reports/conformance --junit reports/conformance/junit.xml
# make conformance-mutants: the mutation study (reference/suite/mutants.sh;
# MUTANT_CASES=id,id,... a subset) into build/mutants/mutants.md
.PHONY: conformance-mutants
conformance-mutants: $(PROG)
	sh reference/suite/mutants.sh $(abspath $(PROG)) $(CURDIR) $(abspath $(BUILD))/mutants \
		$(MUTANT_CASES)
