# The Cortex-M3 toolchain, the start-up objects and the QEMU command line,
# shared by firmware/Makefile and examples/c/Makefile (include it after
# setting FIRMWARE, the directory of this file, and BUILD).  The compiler,
# its flags and the emulator come from the targets registry (targets.mk).

include $(FIRMWARE)/targets.mk

QEMU ?= $(CORTEX_M3_EMULATOR)
QEMU_TIMEOUT ?= 60

ARM_CC := $(CORTEX_M3_CC)
ARM_SIZE := $(CORTEX_M3_SIZE)
ARM_CFLAGS := $(CORTEX_M3_FLAGS) -std=c99 \
              -Wall -Wextra -pedantic -Wconversion -Wshadow -Werror \
              -ffunction-sections -fdata-sections
# No C library and no crt0: startup.c is the entry point, libc_min.c gives
# the four memory functions GCC may call; libgcc supplies the helpers the
# compiler itself needs (64-bit division), and only the ones used are linked.
ARM_LDFLAGS := -nostartfiles -nostdlib -T $(FIRMWARE)/lm3s6965.ld -Wl,--gc-sections
ARM_LIBS := -lgcc

# Link: objects first, then libgcc.
ARM_LINK = $(ARM_CC) $(ARM_CFLAGS) $(ARM_LDFLAGS) $(filter %.o,$^) $(ARM_LIBS) -o $@

ARM_BUILD := $(BUILD)/cortex-m
ARM_RUNTIME := $(addprefix $(ARM_BUILD)/,startup.o semihost.o console_semihost.o libc_min.o)

# Semihosting output goes to its own chardev on stdout, so the program's text
# is not mixed with QEMU's own messages (which stay on stderr); the serial
# port and the monitor are off.  `timeout` guards against a hung program.
QEMU_RUN := timeout $(QEMU_TIMEOUT) $(QEMU) -M $(CORTEX_M3_BOARD) -nographic -serial null -monitor none \
            -chardev stdio,id=semihost -semihosting-config enable=on,target=native,chardev=semihost \
            -kernel

# Otherwise GCC may compile memset's own loop into a call to memset.
$(ARM_BUILD)/libc_min.o: ARM_EXTRA := -fno-tree-loop-distribute-patterns

$(ARM_BUILD)/%.o: %.c | $(ARM_BUILD)
	$(ARM_CC) $(ARM_CFLAGS) $(ARM_EXTRA) $(INCLUDES) -c $< -o $@

$(ARM_BUILD)/%.o: $(FIRMWARE)/%.c | $(ARM_BUILD)
	$(ARM_CC) $(ARM_CFLAGS) $(ARM_EXTRA) $(INCLUDES) -c $< -o $@

$(ARM_BUILD):
	mkdir -p $@
