# The humanoid controller as Cortex-M3 firmware (QEMU lm3s6965evb), as
# AVR firmware (an ATmega2560, Arduino Mega 2560: qemu-system-avr or simavr) and as a
# host program, all printing the trace of the sample commands.
#
#   make cortex-m     build $(BUILD)/cortex-m/fw.elf
#   make run          build it and run it under QEMU (trace on stdout);
#                     `make run ELF=x.elf` runs another program built here
#   make avr          build $(BUILD)/avr/fw.elf
#   make run-avr      build it and run it (AVR_EMULATOR=qemu|simavr; the
#                     trace on stdout, the measured stack on stderr)
#   make run-servos   the AVR firmware's servo pulses (two PCA9685 boards on I2C) under simavr,
#                     checked against the commanded angles (needs libsimavr-dev)
#   make bench-avr    the worst call of tick on the AVR at 16 MHz (simavr), three scenarios
#   make profile-avr  where the cycles of those calls go, by function and call site (needs libsimavr-dev)
#   make size         flash/RAM footprints, Cortex-M3 and the AVR side by side
#   make stack        its worst-case stack depth (and proof of no recursion)
#   make run-stress   the inbox under 10 000 posts from random interrupts, under QEMU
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
include avr.mk

INCLUDES := -I$(GEN) -I$(BUILD) -I$(FIRMWARE)
HEADER := $(GEN)/humanoid.h
HOST_BUILD := $(BUILD)/host
HOST_CFLAGS := -std=c99 -O2 -Wall -Wextra -pedantic -Wconversion -Wshadow -Werror

.PHONY: all cortex-m run run-stress size stack host run-host avr run-avr run-servos bench-avr profile-avr clean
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

avr: $(AVR_BUILD)/fw.elf

$(AVR_BUILD)/main.o: $(BUILD)/commands.inc $(HEADER) console.h servo.h
$(AVR_BUILD)/controller.o: $(HEADER) servo.h
$(AVR_BUILD)/console_avr.o: console.h
$(AVR_BUILD)/servo_pca9685.o: $(HEADER) servo.h
# the firmware drives the joints' servos (servo.h); the lean objects and the bench do not
$(AVR_BUILD)/main.o $(AVR_BUILD)/controller.o $(AVR_BUILD)/servo_pca9685.o: AVR_CFLAGS += -DFIRMWARE_SERVOS

$(AVR_BUILD)/fw.elf: $(AVR_BUILD)/main.o $(AVR_BUILD)/controller.o $(AVR_BUILD)/servo_pca9685.o \
                     $(AVR_BUILD)/console_avr.o avr_ram.ld
	$(AVR_CC) $(AVR_CFLAGS) $(AVR_LDFLAGS) $(filter %.o,$^) -o $@

run-avr: $(AVR_BUILD)/fw.elf
	$(AVR_RUN) $<

# The servos' signals: the firmware under simavr with two PCA9685 boards on its I2C bus
# (servo_sim.c, on Debian's libsimavr), every joint's pulse checked against the angle the
# controller commands in `pnc simulate` (servo_check.py: at every instant, and so at the end of each command).
SIMAVR_FLAGS = $(shell pkg-config --cflags --libs simavr 2>/dev/null || echo -I/usr/include/simavr -lsimavr)
$(BUILD)/servo_sim: servo_sim.c sim_start.h
	mkdir -p $(BUILD)
	$(HOSTCC) -std=gnu99 -O2 -Wall -Wextra -Werror $< $(SIMAVR_FLAGS) -o $@

run-servos: $(AVR_BUILD)/fw.elf $(BUILD)/servo_sim
	$(PYTHON) $(FIRMWARE)/servo_check.py $(MODEL) $(COMMANDS) --until $(UNTIL) --sim $(BUILD)/servo_sim \
	    --mcu $($(AVR_MCU)_NAME) $<

# The work per call on the AVR at 16 MHz (bench_avr.c, under simavr): the worst tick of
# figure 5, of 22 axes moving, of a burst of 24 commands, with the lean controller.
# 24 command cells, for the burst, and an inbox of 2 (the bench posts nothing); the lean build's stack is smaller than the firmware's (measured:
# the report line), so the link keeps 600 B for it.
BENCH_POOL ?= 24
BENCH_STACK ?= 600
BENCH_FLAGS := -g -DPNC_TRACE=0 -UHUMANOID_POOL_Command -DHUMANOID_POOL_Command=$(BENCH_POOL) -DHUMANOID_INBOX=2u $(BENCH_EXTRA)
$(AVR_BUILD)/bench.elf: AVR_STACK := $(BENCH_STACK)
$(AVR_BUILD)/bench_avr.o: bench_avr.c $(HEADER) console.h | $(AVR_BUILD)
	$(AVR_CC) $(AVR_CFLAGS) $(BENCH_FLAGS) $(INCLUDES) -c $< -o $@

$(AVR_BUILD)/bench_controller.o: controller.c $(HEADER) | $(AVR_BUILD)
	$(AVR_CC) $(AVR_CFLAGS) $(BENCH_FLAGS) $(INCLUDES) -c $< -o $@

$(AVR_BUILD)/bench.elf: $(AVR_BUILD)/bench_avr.o $(AVR_BUILD)/bench_controller.o $(AVR_BUILD)/console_avr.o avr_ram.ld
	$(AVR_CC) $(AVR_CFLAGS) $(AVR_LDFLAGS) $(filter %.o,$^) -o $@

bench-avr: $(AVR_BUILD)/bench.elf
	$(AVR_RUN_ON) --emulator simavr --timeout 900 $<

# Any other one-file program on the same start-up code, from SOURCES (the
# tests build small probes this way: exit status, fault handling).
vpath %.c $(SOURCES)
$(ARM_BUILD)/%.elf: $(ARM_BUILD)/%.o $(ARM_RUNTIME) lm3s6965.ld
	$(ARM_LINK)

ELF ?= $(ARM_BUILD)/fw.elf
run: $(ELF)
	$(QEMU_RUN) $<

# The inbox under random interrupts (inbox_stress.c): 10 000 posts from SysTick at random
# intervals while the main loop ticks, the queues checked after every tick.
$(ARM_BUILD)/inbox_stress.o: $(HEADER) console.h
run-stress: $(ARM_BUILD)/inbox_stress.elf
	$(QEMU_RUN) $<

# The footprints side by side: the controller object alone for each target,
# with the trace (the default) and lean (-DPNC_TRACE=0 -DPNC_CALLBACKS=0),
# then the whole firmware images (.bss is mostly the static controller state).
size: $(ARM_BUILD)/controller.o $(ARM_BUILD)/controller_lean.o $(ARM_BUILD)/fw.elf \
      $(AVR_BUILD)/controller.o $(AVR_BUILD)/controller_lean.o $(AVR_BUILD)/fw.elf
	$(ARM_SIZE) $(ARM_BUILD)/controller.o $(ARM_BUILD)/controller_lean.o $(ARM_BUILD)/fw.elf
	$(AVR_SIZE) $(AVR_BUILD)/controller.o $(AVR_BUILD)/controller_lean.o $(AVR_BUILD)/fw.elf

$(ARM_BUILD)/controller_lean.o: controller.c $(HEADER) | $(ARM_BUILD)
	$(ARM_CC) $(ARM_CFLAGS) -DPNC_TRACE=0 -DPNC_CALLBACKS=0 $(INCLUDES) -c $< -o $@

$(AVR_BUILD)/controller_lean.o: controller.c $(HEADER) | $(AVR_BUILD)
	$(AVR_CC) $(AVR_CFLAGS) -DPNC_TRACE=0 $(INCLUDES) -c $< -o $@

# Worst-case stack of the controller's entry points, from GCC's own call
# graph of the same code (-fno-ipa-icf keeps a node for every function).
STACK_ROOTS ?= humanoid_tick humanoid_run_until humanoid_finish humanoid_push_pCommandsBuffer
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

# Where the cycles of the bench's calls of tick go (profile_sim.c on Debian's libsimavr, every
# instruction counted by its address and its call sites; profile_avr.py maps them to functions and lines).
$(BUILD)/profile_sim: profile_sim.c sim_start.h
	mkdir -p $(BUILD)
	$(HOSTCC) -std=gnu99 -O2 -Wall -Wextra -Werror $< $(SIMAVR_FLAGS) -o $@

profile-avr: $(AVR_BUILD)/bench.elf $(BUILD)/profile_sim
	$(PYTHON) $(FIRMWARE)/profile_avr.py --sim $(BUILD)/profile_sim --mcu $($(AVR_MCU)_NAME) $(PROFILE_FLAGS) $<
