# emaref - build, test, install.  See README.md.
#
#   make            the emaref program and libemaref.a
#   make check      the Check suite (every tests/test_*.c)
#   make memcheck   the memcheck-tagged subset of every test under Valgrind
#   make sanitize   the suite built with ASan + UBSan
#   make sanitize-regress  the crash regressions built with ASan + UBSan
#   make fuzz       every libFuzzer harness of tests/fuzz/ for FUZZ_SECONDS
#   make bench      the speed benchmark (scripts/bench/bench.sh)
#   make report     the paper-case validation report, in build/report/
#   make layers     each folder compiled with only the include paths it may use;
#                   no library object writes to stdout/stderr
#   make layers-test   these checks fail on injected wrong arrows
#   make installcheck  install into a temporary prefix, run the installed
#                   program's jobs from outside the tree, build a C, a C++
#                   and a Python ctypes program against it with the
#                   documented pkg-config line, run them; check the
#                   exported symbols against include/emaref/API.txt
#   make reports    the reports of record in reports/ (full settings, PDFs)
#   make operating-map  the FC maps over speed, spall width, preload (MPI)
#   make install    PREFIX (/usr/local) and DESTDIR honoured; the data
#                   files go to PREFIX/share/emaref, where the installed
#                   program finds them by its own location (common/ema_data.h)
#
# Every output stays under build/ (BUILD, build/san, build/fuzz).

PREFIX  ?= /usr/local
DESTDIR ?=
BUILD   ?= build
CC      ?= cc
PKGS     = gsl mpfr jansson inih
# MPI, for the program only (libemaref is serial and links no MPI):
# MPI_CFLAGS and MPI_LIBS as stated, else pkg-config's $(MPI_PC), else the
# wrapper compiler $(MPICC) (Open MPI: --showme:compile/--showme:link;
# MPICH and Intel MPI: -show, its -I/-D and -L/-l/-Wl/-pthread words).
MPI_PC  ?= ompi-c
MPICC   ?= mpicc
MPI_SHOW = $(MPICC) -show 2>/dev/null | tr ' ' '\n'
ifeq ($(origin MPI_CFLAGS),undefined)
MPI_CFLAGS := $(shell pkg-config --cflags $(MPI_PC) 2>/dev/null || \
	$(MPICC) --showme:compile 2>/dev/null || \
	{ $(MPI_SHOW) | grep -E '^-(I|D|pthread)' | tr '\n' ' '; })
endif
ifeq ($(origin MPI_LIBS),undefined)
MPI_LIBS := $(shell pkg-config --libs $(MPI_PC) 2>/dev/null || \
	$(MPICC) --showme:link 2>/dev/null || \
	{ $(MPI_SHOW) | grep -E '^-(L|l|Wl|pthread)' | tr '\n' ' '; })
endif
WERROR  ?= -Werror

WARN     = -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes $(WERROR)
# -fno-math-errno: lets gcc emit vector sqrt in the ball loop; changes no
# IEEE result.  -ffp-contract=off: no FMA contraction, so results do not
# depend on the instruction set chosen at run time.
OPT     ?= -O2 -g
CFLAGS_ALL = -std=c11 -D_POSIX_C_SOURCE=200809L $(OPT) $(WARN) \
	-fno-math-errno -ffp-contract=off -fopenmp-simd \
	$(addprefix -I,$(SRC_DIRS)) -Iinclude/emaref \
	$(shell pkg-config --cflags $(PKGS)) $(CFLAGS)
LIBS_ALL = $(shell pkg-config --libs $(PKGS)) -lm $(LDLIBS)
CHECK_LIBS = $(shell pkg-config --libs check)
# The program links MPFR and GMP statically where their archives are
# installed (MPFR_STATIC=no: shared): in an executable MPFR's thread-local
# flags and exponent range are reached without __tls_get_addr, which was
# 17 % of an MPFR reference run (solvers/README.md, Speed of the MPFR
# integrator).
MPFR_STATIC ?= $(if $(wildcard $(shell pkg-config --variable=libdir mpfr)/libmpfr.a),yes,no)
ifeq ($(MPFR_STATIC),yes)
PROG_LIBS = $(filter-out -lmpfr -lgmp,$(LIBS_ALL)) -Wl,-Bstatic -lmpfr -lgmp -Wl,-Bdynamic
else
PROG_LIBS = $(LIBS_ALL)
endif

# The layout (README, "Architecture"): common <- reference <- solvers <-
# validation/<job>/ <- validation/cli.
VAL_DIRS = $(filter-out validation/cli,$(patsubst %/,%,$(wildcard validation/*/)))
SRC_DIRS = common reference solvers $(VAL_DIRS) validation/cli
LIB_SRC  = $(wildcard common/*.c reference/*.c solvers/*.c $(addsuffix /*.c,$(VAL_DIRS)))
CLI_SRC  = $(wildcard validation/cli/*.c)
TEST_SRC = $(wildcard tests/test_*.c)
TEST_AUX = $(filter-out $(TEST_SRC),$(wildcard tests/*.c))
BENCH_SRC = $(wildcard scripts/bench/bench-*.c)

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

# The library's objects export only what the public headers mark EMAREF_API
# (include/emaref/ema_export.h; the list is include/emaref/API.txt); only
# the program's front end sees MPI.
$(LIB_OBJ) $(PIC_OBJ): CFLAGS_ALL += -fvisibility=hidden
$(CLI_OBJ): CFLAGS_ALL += $(MPI_CFLAGS)

# The public headers: exactly include/emaref/ (report, verify, plot and doc
# internals stay private, beside their sources).
PUBLIC_HEADERS = $(wildcard include/emaref/*.h)

.PHONY: all vectorcheck layers installcheck readmecheck check memcheck sanitize bench report install uninstall clean reports browsertest operating-map sanitize-regress fuzz fuzz-lib fuzz-build fuzz-replay
.SECONDARY:

all: $(PROG) $(LIB) $(SHLIB)

# Header dependencies: each compile writes its .d beside its output (-MMD,
# the headers it included; -MP, a phony target per header so a removed
# header does not stop the build), read back at the end of this file.
DEPFLAGS = -MMD -MP

$(BUILD)/%.o: %.c Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(DEPFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/pic/%.o: %.c Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(DEPFLAGS) -fPIC -c $< -o $@

$(SHLIB): $(PIC_OBJ)
	$(CC) -shared -Wl,-soname,$(SONAME) -Wl,--no-undefined -o $@ $^ $(LIBS_ALL)
	ln -sf $(notdir $@) $(BUILD)/$(SONAME)
	ln -sf $(SONAME) $(BUILD)/libemaref.so

$(PROG): $(CLI_OBJ) $(LIB)
	$(CC) $(CFLAGS_ALL) -o $@ $(CLI_OBJ) $(LIB) $(PROG_LIBS) $(MPI_LIBS)

$(BUILD)/tests/%: tests/%.c $(TEST_AUX_OBJ) $(LIB) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(DEPFLAGS) -Itests -o $@ $< $(TEST_AUX_OBJ) $(TEST_OBJ) $(LIB) $(CHECK_LIBS) $(LIBS_ALL) $(TEST_LIBS)

# test_cli reads the command-line table itself (cli_command_get): it links
# the front end's objects but main.o
$(BUILD)/tests/test_cli: TEST_OBJ = $(filter-out %/main.o,$(CLI_OBJ))
$(BUILD)/tests/test_cli: TEST_LIBS = $(MPI_LIBS)
$(BUILD)/tests/test_cli: $(filter-out %/main.o,$(CLI_OBJ))

# Tests find the program and the source tree (its data) through these variables.
TEST_ENV = EMAREF_BIN=$(abspath $(PROG)) EMAREF_SRC=$(CURDIR)

# the ball loop must stay vectorised (production flags, whatever BUILD)
vectorcheck:
	bash scripts/check/check-vectorized.sh $(CC) -std=c11 -D_POSIX_C_SOURCE=200809L -O2 \
		-fno-math-errno -ffp-contract=off -fopenmp-simd -Icommon -Ireference -Isolvers \
		-Iinclude/emaref $(shell pkg-config --cflags gsl)

# The dependency arrows of the layout (scripts/check/check-layers.sh states
# them), library code that prints nothing (scripts/check/check-quiet.sh), and
# the proof that both checks fail on a wrong arrow (tests/layers/).
LAYERS_FLAGS = $(filter-out $(addprefix -I,$(SRC_DIRS)) -Iinclude/emaref,$(CFLAGS_ALL)) $(MPI_CFLAGS)
layers: $(LIB)
	@bash scripts/check/check-layers.sh $(CC) $(LAYERS_FLAGS)
	@bash scripts/check/check-quiet.sh $(LIB)
.PHONY: layers-test
layers-test:
	@bash tests/layers/check.sh $(CC) $(LAYERS_FLAGS)

# A user's view (tests/install/check.sh): install into a temporary prefix,
# run report, verify, uq and spectrum from outside the tree, build a C
# program with exactly the line include/emaref/emaref.h documents.
installcheck: all
	bash tests/install/check.sh

# every shell example of README.md run as pasted, its findings against the
# reports of record (tests/readme/check.sh)
readmecheck: $(PROG)
	bash tests/readme/check.sh $(PROG)

check: $(PROG) $(TEST_BIN) vectorcheck layers layers-test installcheck readmecheck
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
SAN_BUILD = $(BUILD)/san
sanitize:
	$(MAKE) BUILD=$(SAN_BUILD) OPT="$(SAN_OPT)" check

# The regression tests of the issue-15 crashes (and the fuzz replays) with
# the program and the tests built with ASan + UBSan (part of scripts/run
# check; the whole suite under sanitizers is `make sanitize`).
SAN_REGRESS = test_run_limits test_inputs test_fuzz_replay
sanitize-regress:
	$(MAKE) BUILD=$(SAN_BUILD) OPT="$(SAN_OPT)" $(SAN_BUILD)/emaref \
		$(SAN_REGRESS:%=$(SAN_BUILD)/tests/%)
	@fail=0; for t in $(SAN_REGRESS); do echo "== sanitized $$t"; \
		EMAREF_BIN=$(abspath $(SAN_BUILD)/emaref) EMAREF_SRC=$(CURDIR) \
		$(SAN_BUILD)/tests/$$t || fail=1; \
	done; test $$fail = 0

# libFuzzer harnesses (tests/fuzz/fuzz_<name>.c, README "Fuzzing"): the
# library rebuilt with clang, ASan, UBSan and fuzzer instrumentation in
# $(FUZZ_BUILD); `make fuzz` runs each harness for FUZZ_SECONDS on a work
# corpus seeded from tests/fuzz/corpus/<name> (new inputs stay in
# $(FUZZ_BUILD)/corpus), after replaying tests/fuzz/crashes/<name>.
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_BUILD   ?= $(BUILD)/fuzz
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
	$(FUZZ_CC) $(subst $(OPT),$(FUZZ_OPT),$(CFLAGS_ALL)) $(DEPFLAGS) -fsanitize=fuzzer -Itests/fuzz \
		-o $@ $< $(FUZZ_BUILD)/lib/libemaref.a $(LIBS_ALL)

fuzz-build: $(FUZZ_BIN)

# every crash input found so far, once each (regression; also in check's
# test_fuzz_replay without sanitizers)
fuzz-replay: $(FUZZ_BIN)
	@mkdir -p $(FUZZ_BUILD)/artifacts
	@for n in $(FUZZ_NAMES); do \
		set -- tests/fuzz/crashes/$$n/*; [ -e "$$1" ] || continue; \
		echo "== replay $$n ($$# inputs)"; \
		EMAREF_SRC=$(CURDIR) $(FUZZ_BUILD)/fuzz_$$n \
			-artifact_prefix=$(FUZZ_BUILD)/artifacts/$$n- "$$@" >/dev/null 2>&1 || \
		{ EMAREF_SRC=$(CURDIR) $(FUZZ_BUILD)/fuzz_$$n \
			-artifact_prefix=$(FUZZ_BUILD)/artifacts/$$n- "$$@" 2>&1 | tail -30; exit 1; }; \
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
BENCH_OBJ = $(BENCH_SRC:%.c=$(BUILD)/%.o)
$(BUILD)/bench-emaref: $(BENCH_OBJ) $(LIB)
	$(CC) $(CFLAGS_ALL) -o $@ $(BENCH_OBJ) $(LIB) $(BENCH_LIBS) $(LIBS_ALL)

bench: $(PROG) $(BUILD)/bench-emaref $(BUILD)/perf-sweep
	bash scripts/bench/bench.sh $(PROG)
	bash scripts/bench/bench-sweep.sh $(PROG)

# the sweep's per-point cost (scripts/bench/bench-sweep.sh)
$(BUILD)/perf-sweep: scripts/bench/perf-sweep.c $(LIB) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(DEPFLAGS) -o $@ scripts/bench/perf-sweep.c $(LIB) $(LIBS_ALL)

# (into $(BUILD)/report: the committed reports of record are make reports')
report: $(PROG)
	$(PROG) report --out $(BUILD)/report --uq reports/uncertainty/uq.json

# the reports of record (reports/README.md); scripts/reports/reports.sh says what
reports: $(PROG)
	bash scripts/reports/reports.sh $(PROG)

# the reports opened in headless Chromium (tests/browser/README.md)
browsertest: $(PROG)
	bash tests/browser/run.sh $(PROG)

# the operating map of record (reports/operating-map/, emaref sweep over MPI)
operating-map: $(PROG)
	bash scripts/reports/operating-map.sh $(PROG)

# The data every command reads, installed in the source tree's layout under
# DATADIR (common/ema_data.h finds it from PREFIX/bin/emaref): the paper's
# numbers, the assumed ranges and the measured records; the parameter file,
# the model definition, the reference solutions and, when it exists, the
# conformance suite (reference/suite/).
DATADIR    = $(PREFIX)/share/emaref
DATA_FILES = $(wildcard experimental_data/*.json experimental_data/*.ini \
	experimental_data/README.md experimental_data/records/*/*.csv \
	experimental_data/records/*/README.md) \
	reference/paper.ini reference/MODEL_SPEC.md $(wildcard reference/solutions/*) \
	$(if $(wildcard reference/suite),$(shell find reference/suite -type f))

install: $(PROG) $(LIB) $(SHLIB)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig \
		$(DESTDIR)$(PREFIX)/include/emaref
	install -m 755 $(PROG) $(DESTDIR)$(PREFIX)/bin/emaref
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/libemaref.a
	install -m 755 $(SHLIB) $(DESTDIR)$(PREFIX)/lib/
	ln -sf $(notdir $(SHLIB)) $(DESTDIR)$(PREFIX)/lib/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(PREFIX)/lib/libemaref.so
	install -m 644 $(PUBLIC_HEADERS) $(DESTDIR)$(PREFIX)/include/emaref/
	rm -rf $(DESTDIR)$(DATADIR)
	for f in $(DATA_FILES); do install -D -m 644 $$f $(DESTDIR)$(DATADIR)/$$f || exit 1; done
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' scripts/install/emaref.pc.in \
		> $(DESTDIR)$(PREFIX)/lib/pkgconfig/emaref.pc

uninstall:
	rm -rf $(DESTDIR)$(PREFIX)/bin/emaref $(DESTDIR)$(PREFIX)/lib/libemaref.a \
		$(DESTDIR)$(PREFIX)/lib/libemaref.so* \
		$(DESTDIR)$(PREFIX)/include/emaref $(DESTDIR)$(PREFIX)/lib/pkgconfig/emaref.pc \
		$(DESTDIR)$(PREFIX)/share/emaref

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD)

# the header dependencies of every output (DEPFLAGS above)
-include $(LIB_OBJ:.o=.d) $(PIC_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(TEST_AUX_OBJ:.o=.d) \
	$(TEST_BIN:=.d) $(BENCH_OBJ:.o=.d) $(BUILD)/perf-sweep.d $(FUZZ_BIN:=.d)

# ---- the conformance suite (issue 23; reference/suite/README.md) ----
# make suite: every case of reference/suite/suite.def, its references and
# the manifest, regenerated (prints its wall time; not in CI): the double
# references serially, the MPFR samples under mpirun -np $(SUITE_NP).
# make suite-quick: the 600 rpm cases regenerated into build/suite-quick and
# compared with the committed references (CI).
# make conformance: emaref itself (radau5, the repository's adapter)
# through the suite, into reports/conformance.
.PHONY: suite suite-quick conformance
SUITE_NP ?= 2
suite: $(PROG)
	SUITE_NP=$(SUITE_NP) sh reference/suite/make-suite.sh $(abspath $(PROG)) \
		reference/suite "$$(git describe --always --dirty 2>/dev/null || echo unknown)"
suite-quick: $(PROG)
	SUITE_NP=$(SUITE_NP) sh reference/suite/suite-quick.sh $(abspath $(PROG)) $(CURDIR) \
		$(abspath $(BUILD))/suite-quick
conformance: $(PROG)
	EMAREF=$(abspath $(PROG)) $(PROG) conformance --suite reference/suite \
		--candidate-cmd 'sh reference/suite/adapters/emaref-adapter.sh {case} {out}' \
		--out reports/conformance --junit reports/conformance/junit.xml
# make conformance-mutants: the mutation study (reference/suite/mutants.sh)
# over every case into build/mutants/, its result reference/suite/mutants.json
# and the tables of reference/suite/README.md (MUTANT_CASES=id,...
# MUTANT_NAMES=name,...: a subset, build/mutants/ only)
.PHONY: conformance-mutants
conformance-mutants: $(PROG)
	sh reference/suite/mutants.sh $(abspath $(PROG)) $(CURDIR) $(abspath $(BUILD))/mutants
