# The AVR toolchain and its emulators, for firmware/Makefile.
#
# The firmware is the same main.c as on the Cortex-M3, with console_avr.c
# (USART0).  Its options: no completion callback (the firmware uses none), and
# the command queues share a pool of AVR_POOL cells instead of one per
# possible token (a script needing more stops with "queue overflow").  The
# compiler, its flags, the clock and the memory come from the targets registry
# (targets.mk) for the MCU AVR_MCU names by its make prefix.
#
# The humanoid's firmware runs on an ATmega2560 (an Arduino Mega 2560): its
# closed loop (an encoder per joint, a deadline per command: docs/firmware.md,
# "Which AVR") leaves one controller state of 1 996 B with 16 command cells,
# which the ATmega328P's 2 KiB cannot hold with a stack.  `make AVR_MCU=ATMEGA328P`
# builds for the Uno all the same (the link fails: flash and RAM).

include $(FIRMWARE)/targets.mk

AVR_MCU ?= ATMEGA2560
AVR_CC ?= $($(AVR_MCU)_CC)
AVR_SIZE ?= $($(AVR_MCU)_SIZE)
# The lean firmware (AVR_LEAN=1, the Uno's by default): no trace (its flash), 12 command cells and an
# inbox of 2 letters (its RAM); it drives the servos and writes where the clock stands (main.c).
AVR_LEAN ?= $(if $(filter ATMEGA328P,$(AVR_MCU)),1,0)
ifeq ($(AVR_LEAN),1)
AVR_POOL ?= 12
AVR_LEAN_FLAGS := -DPNC_TRACE=0 -DHUMANOID_INBOX=2u
# the lean firmware's deepest stack, measured under simavr (make run-servos AVR_MCU=ATMEGA328P), is
# 228 B on the ATmega328P: the link keeps 340 B for it
AVR_STACK ?= 340
# the bench (bench-avr) on it: 16 command cells, not 24; its deepest stack, measured, is 291 B
BENCH_POOL ?= 16
BENCH_STACK ?= 320
endif
AVR_POOL ?= 16
AVR_CFLAGS := $($(AVR_MCU)_FLAGS) -DF_CPU=$($(AVR_MCU)_CPU_HZ)UL -std=c99 \
              -Wall -Wextra -pedantic -Wconversion -Wshadow -Werror \
              -ffunction-sections -fdata-sections \
              -DPNC_CALLBACKS=0 -DHUMANOID_POOL_Command=$(AVR_POOL) $(AVR_LEAN_FLAGS)
# RAM kept for the stack: the link fails with less (avr_ram.ld).  The firmware's deepest stack,
# measured under both emulators (avr_run.py's report), is 397 B on the ATmega2560 (3-byte return
# addresses), 377 B on the ATmega328P with the open loop.
AVR_STACK ?= 1024
AVR_LDFLAGS = -Wl,--gc-sections -Wl,--defsym=__pnc_stack_reserve=$(AVR_STACK) \
              -Wl,--defsym=__pnc_ram_end=0x800000+$($(AVR_MCU)_RAM_START)+$($(AVR_MCU)_RAM) $(FIRMWARE)/avr_ram.ld
# build/avr for the Mega, build/avr-atmega328p for the Uno: the objects of two MCUs never mix
AVR_BUILD := $(BUILD)/avr$(if $(filter ATMEGA2560,$(AVR_MCU)),,-$($(AVR_MCU)_NAME))
# firmware/avr_run.py: qemu-system-avr (exact bytes) or simavr; the trace on
# stdout, the measured stack on stderr
AVR_EMULATOR ?= qemu
AVR_RUN_ON = $(PYTHON) $(FIRMWARE)/avr_run.py --mcu $($(AVR_MCU)_NAME) --board $($(AVR_MCU)_BOARD)
AVR_RUN = $(AVR_RUN_ON) --emulator $(AVR_EMULATOR)

$(AVR_BUILD)/%.o: %.c | $(AVR_BUILD)
	$(AVR_CC) $(AVR_CFLAGS) $(INCLUDES) -c $< -o $@

$(AVR_BUILD)/%.o: $(FIRMWARE)/%.c | $(AVR_BUILD)
	$(AVR_CC) $(AVR_CFLAGS) $(INCLUDES) -c $< -o $@

$(AVR_BUILD):
	mkdir -p $@
