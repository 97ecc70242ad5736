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
AVR_POOL ?= 16
AVR_CFLAGS := $($(AVR_MCU)_FLAGS) -DF_CPU=$($(AVR_MCU)_CPU_HZ)UL -std=c99 \
              -Wall -Wextra -pedantic -Wconversion -Wshadow -Werror \
              -ffunction-sections -fdata-sections \
              -DPNC_CALLBACKS=0 -DHUMANOID_POOL_Command=$(AVR_POOL)
# RAM kept for the stack: the link fails with less (avr_ram.ld).  The firmware's deepest stack,
# measured under both emulators (avr_run.py's report), is 397 B on the ATmega2560 (3-byte return
# addresses), 377 B on the ATmega328P with the open loop.
AVR_STACK ?= 1024
AVR_LDFLAGS = -Wl,--gc-sections -Wl,--defsym=__pnc_stack_reserve=$(AVR_STACK) \
              -Wl,--defsym=__pnc_ram_end=0x800000+$($(AVR_MCU)_RAM_START)+$($(AVR_MCU)_RAM) $(FIRMWARE)/avr_ram.ld
AVR_BUILD := $(BUILD)/avr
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
