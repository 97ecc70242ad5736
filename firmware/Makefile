# The humanoid controller as Cortex-M3 firmware (QEMU lm3s6965evb) and as a
# host program, both printing the trace of the sample commands.
#
#   make cortex-m     build $(BUILD)/cortex-m/fw.elf
#   make run          build it and run it under QEMU (trace on stdout);
#                     `make run ELF=x.elf` runs another program built here
#   make size         flash/RAM footprint of the controller object alone
#   make stack        its worst-case stack depth (and proof of no recursion)
#   make host         build $(BUILD)/host/fw with the host compiler
#   make run-host     build and run that
#
# GEN is the directory holding the generated humanoid.h (`pnc compile
# models/humanoid -o DIR`); COMMANDS is the command CSV, UNTIL the end time.

FIRMWARE := .
GEN ?= ../generated
MODEL ?= ../models/humanoid
COMMANDS ?= $(MODEL)/commands/figure5.csv
UNTIL ?= 440
BUILD ?= build
SOURCES ?=
# the quick start's .venv when it is there (csv2c.py imports pnc), else python3
PYTHON ?= $(if $(wildcard ../.venv/bin/python),../.venv/bin/python,python3)
HOSTCC ?= cc

include cortex-m.mk

INCLUDES := -I$(GEN) -I$(BUILD) -I$(FIRMWARE)
HEADER := $(GEN)/humanoid.h
HOST_BUILD := $(BUILD)/host
HOST_CFLAGS := -std=c99 -O2 -Wall -Wextra -pedantic -Wconversion -Wshadow -Werror

.PHONY: all cortex-m run size stack host run-host clean
all: cortex-m

cortex-m: $(ARM_BUILD)/fw.elf

$(BUILD)/commands.inc: $(COMMANDS) $(wildcard $(MODEL)/*.pn) csv2c.py
	mkdir -p $(BUILD)
	$(PYTHON) csv2c.py $(MODEL) $(COMMANDS) --until $(UNTIL) -o $@

$(ARM_BUILD)/main.o: $(BUILD)/commands.inc $(HEADER) console.h
$(ARM_BUILD)/controller.o: $(HEADER)
$(ARM_RUNTIME): console.h semihost.h

$(ARM_BUILD)/fw.elf: $(ARM_BUILD)/main.o $(ARM_BUILD)/controller.o $(ARM_RUNTIME) lm3s6965.ld
	$(ARM_LINK)

# Any other one-file program on the same start-up code, from SOURCES (the
# tests build small probes this way: exit status, fault handling).
vpath %.c $(SOURCES)
$(ARM_BUILD)/%.elf: $(ARM_BUILD)/%.o $(ARM_RUNTIME) lm3s6965.ld
	$(ARM_LINK)

ELF ?= $(ARM_BUILD)/fw.elf
run: $(ELF)
	$(QEMU_RUN) $<

size: $(ARM_BUILD)/controller.o
	$(ARM_SIZE) $<

# Worst-case stack of the controller's entry points, from GCC's own call
# graph of the same code (-fno-ipa-icf keeps a node for every function).
STACK_ROOTS ?= humanoid_run_until humanoid_finish humanoid_push_pCommandsBuffer
stack: $(ARM_BUILD)/stack/controller.ci stack_usage.py
	$(PYTHON) stack_usage.py $< $(STACK_ROOTS)

$(ARM_BUILD)/stack/controller.ci: controller.c $(HEADER)
	mkdir -p $(@D)
	$(ARM_CC) $(ARM_CFLAGS) -fno-ipa-icf -fcallgraph-info=su $(INCLUDES) -c $< -o $(@D)/controller.o

host: $(HOST_BUILD)/fw

$(HOST_BUILD)/fw: main.c controller.c console_host.c console.h $(BUILD)/commands.inc $(HEADER)
	mkdir -p $(HOST_BUILD)
	$(HOSTCC) $(HOST_CFLAGS) $(INCLUDES) $(filter %.c,$^) -o $@

run-host: $(HOST_BUILD)/fw
	$<

clean:
	rm -rf $(BUILD)
