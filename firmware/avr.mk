# The ATmega328P (Arduino Uno) toolchain and its emulators, for firmware/Makefile.
#
# The firmware is the same main.c as on the Cortex-M3, with console_avr.c
# (USART0).  Its options: no completion callback (the firmware uses none), and
# the command queues share a pool of AVR_POOL cells instead of one per
# possible token (a script needing more stops with "queue overflow").  The
# compiler, its flags and the clock come from the targets registry (targets.mk).

include $(FIRMWARE)/targets.mk

AVR_CC ?= $(ATMEGA328P_CC)
AVR_SIZE ?= $(ATMEGA328P_SIZE)
AVR_POOL ?= 16
AVR_CFLAGS := $(ATMEGA328P_FLAGS) -DF_CPU=$(ATMEGA328P_CPU_HZ)UL -std=c99 \
              -Wall -Wextra -pedantic -Wconversion -Wshadow -Werror \
              -ffunction-sections -fdata-sections \
              -DPNC_CALLBACKS=0 -DHUMANOID_POOL_Command=$(AVR_POOL)
# RAM kept for the stack: the link fails with less (avr_ram.ld).  The firmware's deepest stack,
# measured under both emulators (avr_run.py's report), is 377 B.
AVR_STACK ?= 400
AVR_LDFLAGS = -Wl,--gc-sections -Wl,--defsym=__pnc_stack_reserve=$(AVR_STACK) \
              -Wl,--defsym=__pnc_ram_end=0x800100+$(ATMEGA328P_RAM) $(FIRMWARE)/avr_ram.ld
AVR_BUILD := $(BUILD)/avr
# firmware/avr_run.py: qemu-system-avr (exact bytes) or simavr; the trace on
# stdout, the measured stack on stderr
AVR_EMULATOR ?= qemu
AVR_RUN = $(PYTHON) $(FIRMWARE)/avr_run.py --emulator $(AVR_EMULATOR)

$(AVR_BUILD)/%.o: %.c | $(AVR_BUILD)
	$(AVR_CC) $(AVR_CFLAGS) $(INCLUDES) -c $< -o $@

$(AVR_BUILD)/%.o: $(FIRMWARE)/%.c | $(AVR_BUILD)
	$(AVR_CC) $(AVR_CFLAGS) $(INCLUDES) -c $< -o $@

$(AVR_BUILD):
	mkdir -p $@
