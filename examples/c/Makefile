# The compiled humanoid controller used from C, on this machine and on a
# Cortex-M3 under QEMU.  Both print the same angles.
#
#   make host       build with the host compiler and run
#   make cortex-m   build for Cortex-M3 (lm3s6965evb) and run under QEMU
#
# GEN is where `pnc compile models/humanoid -o DIR` put humanoid.h.  The
# Cortex-M start-up code, semihosting console and linker script come from
# firmware/ (FIRMWARE).

FIRMWARE ?= ../../firmware
GEN ?= ../../generated
BUILD ?= build
HOSTCC ?= cc

include $(FIRMWARE)/cortex-m.mk

INCLUDES := -I$(GEN) -I$(FIRMWARE)
HEADER := $(GEN)/humanoid.h
HOST_BUILD := $(BUILD)/host
HOST_CFLAGS := -std=c99 -O2 -Wall -Wextra -pedantic -Wconversion -Wshadow -Werror

.PHONY: host cortex-m clean

host: $(HOST_BUILD)/example
	$<

$(HOST_BUILD)/example: main.c $(FIRMWARE)/controller.c $(FIRMWARE)/console_host.c $(HEADER)
	mkdir -p $(HOST_BUILD)
	$(HOSTCC) $(HOST_CFLAGS) $(INCLUDES) $(filter %.c,$^) -o $@

cortex-m: $(ARM_BUILD)/example.elf
	$(QEMU_RUN) $<

$(ARM_BUILD)/main.o $(ARM_BUILD)/controller.o: $(HEADER)

$(ARM_BUILD)/example.elf: $(ARM_BUILD)/main.o $(ARM_BUILD)/controller.o $(ARM_RUNTIME)
	$(ARM_LINK)

clean:
	rm -rf $(BUILD)
