# ferro — build, test and benchmark. One flat Makefile; objects in $(BUILD)/ with dependency files.
# Targets: all demo test bench asan fuzz clean deps

CC      ?= cc
BUILD   ?= build
SAN     ?=
OPT     ?= -O2
WARN    := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wdouble-promotion \
           -Wpointer-arith -Wvla -Wformat=2 -Wno-format-nonliteral
LUA_CFLAGS := $(shell pkg-config --cflags lua5.4 2>/dev/null || echo -I/usr/include/lua5.4)
LUA_LIBS   := $(shell pkg-config --libs lua5.4 2>/dev/null || echo -llua5.4)
CFLAGS  := -std=c11 $(OPT) -g $(WARN) -fPIC -D_DEFAULT_SOURCE -D_POSIX_C_SOURCE=200809L $(SAN) $(EXTRA_CFLAGS)
LDFLAGS := $(SAN)
LDLIBS  := -lm

# Debian packages the build and the tests need (installed by `make deps` when run as root).
PKGS := gcc make pkg-config liblua5.4-dev lua5.4 libreadline-dev liblapack-dev gnuplot-nox

HOST_SRC  := src/main.c src/repl.c
BIND_SRC  := $(wildcard src/lua_*.c)
CORE_SRC  := $(filter-out $(HOST_SRC) $(BIND_SRC),$(wildcard src/*.c))
LUA_FILES := $(sort $(wildcard lua/ferro/*.lua))

CORE_OBJ  := $(CORE_SRC:src/%.c=$(BUILD)/%.o)
BIND_OBJ  := $(BIND_SRC:src/%.c=$(BUILD)/%.o) $(BUILD)/lua_embed.o
HOST_OBJ  := $(HOST_SRC:src/%.c=$(BUILD)/%.o)
CTESTS    := $(patsubst tests/c/%.c,$(BUILD)/tests/%,$(wildcard tests/c/test_*.c))

ifeq ($(BUILD),build)
FERRO    := ./ferro
MODULE   := ./ferro.so
else
FERRO    := $(BUILD)/ferro
MODULE   := $(BUILD)/ferro.so
endif

Q := @
.PHONY: all demo test bench asan fuzz fuzzers clean deps ctests
all: $(FERRO) $(MODULE)

$(BUILD)/%.o: src/%.c | $(BUILD)
	@echo "CC $<"
	$(Q)$(CC) $(CFLAGS) $(LUA_CFLAGS) -MMD -MP -c $< -o $@

# the embedded library: each file's source and (EMBED=bytecode, the default) its bytecode, made by a
# small program linked with the same liblua5.4 (EMBED=source: the sources alone, compiled at each start;
# the stamp $(BUILD)/embed-$(EMBED) remakes the file when EMBED changes)
EMBED   ?= bytecode
HOSTCC  ?= $(CC)
ifeq ($(EMBED),bytecode)
EMBED_TOOL := $(BUILD)/lua_bytecode
endif
$(BUILD)/lua_bytecode: scripts/lua_bytecode.c | $(BUILD)
	@echo "CC $<"
	$(Q)$(HOSTCC) -O1 -Wall -Wextra $(LUA_CFLAGS) $< -o $@ $(LUA_LIBS)

$(BUILD)/embed-$(EMBED): | $(BUILD)
	$(Q)rm -f $(BUILD)/embed-*; touch $@

$(BUILD)/lua_embed.c: $(LUA_FILES) scripts/embed_lua.sh $(EMBED_TOOL) $(BUILD)/embed-$(EMBED) | $(BUILD)
	@echo "EMBED lua/ferro ($(EMBED))"
	$(Q)sh scripts/embed_lua.sh $(if $(EMBED_TOOL),-b $(EMBED_TOOL)) $(LUA_FILES) > $@.tmp && mv $@.tmp $@

$(BUILD)/lua_embed.o: $(BUILD)/lua_embed.c
	@echo "CC $<"
	$(Q)$(CC) $(CFLAGS) -Wno-overlength-strings -c $< -o $@

$(FERRO): $(HOST_OBJ) $(BIND_OBJ) $(CORE_OBJ)
	@echo "LD $@"
	$(Q)$(CC) $(LDFLAGS) -rdynamic $^ -o $@ $(LUA_LIBS) -lreadline -lutil $(LDLIBS) -llapack

$(MODULE): $(BIND_OBJ) $(CORE_OBJ)
	@echo "LD $@"
	$(Q)$(CC) $(LDFLAGS) -shared $^ -o $@ $(LDLIBS) -llapack

$(BUILD)/tests/%: tests/c/%.c $(CORE_OBJ) tests/c/t.h | $(BUILD)
	@mkdir -p $(BUILD)/tests
	@echo "CC $<"
	$(Q)$(CC) $(CFLAGS) -Isrc -MMD -MP $< $(CORE_OBJ) -o $@ $(LDLIBS) -llapack -lutil

$(BUILD):
	@mkdir -p $(BUILD)

ctests: $(CTESTS)

deps:
	@missing=""; for p in $(PKGS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then echo "installing:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else echo "missing packages; run: sudo apt-get install -y$$missing"; exit 1; fi; fi

demo: deps
	$(Q)$(MAKE) --no-print-directory all
	$(FERRO) scripts/demo.lua

test: deps
	$(Q)$(MAKE) --no-print-directory all ctests
	$(Q)FERRO=$(FERRO) MODULE=$(MODULE) BUILD=$(BUILD) sh tests/run.sh

bench: deps
	$(Q)$(MAKE) --no-print-directory all
	$(FERRO) scripts/bench.lua

asan: deps
	$(Q)FERRO_SKIP_STOCK_LUA=1 FERRO_TEST_TIMEOUT=$${FERRO_TEST_TIMEOUT:-2400} ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
	  $(MAKE) --no-print-directory BUILD=build-asan OPT=-O1 \
	  SAN="-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=undefined,float-cast-overflow" test

# libFuzzer harnesses (tests/fuzz) of the file readers, built with clang under ASan and UBSan, each
# run FUZZ_TIME seconds from the committed seed corpus (tests/fuzz/corpus/<name>); new inputs go to
# build-fuzz/corpus/<name>, a crash to build-fuzz/crash-<name>-* and fails the target.
FUZZ_TIME ?= 60
FUZZERS   := profile irregularity track_table
FUZZ_SAN  := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
fuzz:
	$(Q)command -v clang >/dev/null || { echo "make fuzz needs clang (apt-get install clang)"; exit 1; }
	$(Q)$(MAKE) --no-print-directory BUILD=build-fuzz CC=clang OPT=-O1 \
	  SAN="$(FUZZ_SAN) -fsanitize=fuzzer-no-link" fuzzers
	$(Q)for f in $(FUZZERS); do mkdir -p build-fuzz/corpus/$$f; \
	  echo "FUZZ $$f for $(FUZZ_TIME) s"; \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
	  build-fuzz/fuzz/fuzz_$$f -max_total_time=$(FUZZ_TIME) -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
	    -print_final_stats=1 -artifact_prefix=build-fuzz/crash-$$f- \
	    build-fuzz/corpus/$$f tests/fuzz/corpus/$$f > build-fuzz/fuzz_$$f.log 2>&1 \
	    || { tail -60 build-fuzz/fuzz_$$f.log; exit 1; }; \
	  grep -E "stat::number_of_executed_units|cov:" build-fuzz/fuzz_$$f.log | tail -2; done

FUZZERS   += model
fuzzers: $(FUZZERS:%=$(BUILD)/fuzz/fuzz_%)

$(BUILD)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_util.h $(CORE_OBJ) | $(BUILD)
	@mkdir -p $(BUILD)/fuzz
	@echo "CC $<"
	$(Q)$(CC) $(CFLAGS) -fsanitize=fuzzer -Isrc $< $(CORE_OBJ) -o $@ $(LDLIBS) -llapack

# the model-file loader runs in Lua: this harness links the binding and Lua as the ferro binary does
$(BUILD)/fuzz/fuzz_model: tests/fuzz/fuzz_model.c tests/fuzz/fuzz_util.h $(BIND_OBJ) $(CORE_OBJ) | $(BUILD)
	@mkdir -p $(BUILD)/fuzz
	@echo "CC $<"
	$(Q)$(CC) $(CFLAGS) $(LUA_CFLAGS) -fsanitize=fuzzer -Isrc $< $(BIND_OBJ) $(CORE_OBJ) -o $@ $(LUA_LIBS) $(LDLIBS) -llapack

clean:
	rm -rf build build-asan build-fuzz ferro ferro.so

-include $(wildcard $(BUILD)/*.d $(BUILD)/tests/*.d)

# make install PREFIX=/usr/local: the binary in $(BINDIR), the module ferro.so in $(LIBDIR) (a folder
# of Lua C modules), lua/ferro/*.lua and models/*.lua in $(LUADIR)/ferro; ferro.model finds the models
# from the binary's or the module's place, so both work from any folder. luarocks make (ferro-*.rockspec)
# runs the same target with its own folders.
PREFIX ?= /usr/local
BINDIR ?= $(PREFIX)/bin
LIBDIR ?= $(PREFIX)/lib/lua/5.4
LUADIR ?= $(PREFIX)/share/lua/5.4
.PHONY: install
install: all
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(LUADIR)/ferro/models
	install -m 755 $(FERRO) $(DESTDIR)$(BINDIR)/ferro
	install -m 755 $(MODULE) $(DESTDIR)$(LIBDIR)/ferro.so
	install -m 644 $(LUA_FILES) $(DESTDIR)$(LUADIR)/ferro/
	install -m 644 $(wildcard models/*.lua) $(DESTDIR)$(LUADIR)/ferro/models/
