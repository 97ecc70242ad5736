# The MCU targets, written by `python -m pnc.backends.targets --mk` from
# pnc/backends/targets.py (the one registry): edit that file, then run the command.
# A `?=` variable may be overridden (`make CORTEX_M3_CC=...`).
ifndef PNC_TARGETS_MK
PNC_TARGETS_MK := 1

# cortex-m3
CORTEX_M3_CC ?= arm-none-eabi-gcc
CORTEX_M3_SIZE ?= arm-none-eabi-size
CORTEX_M3_NM ?= arm-none-eabi-nm
CORTEX_M3_FLAGS := -mcpu=cortex-m3 -mthumb -Os -ffreestanding
CORTEX_M3_EMULATOR ?= qemu-system-arm
CORTEX_M3_BOARD := lm3s6965evb
CORTEX_M3_CPU_HZ := 50000000
CORTEX_M3_FLASH := 262144
CORTEX_M3_RAM := 65536

# atmega328p
ATMEGA328P_CC ?= avr-gcc
ATMEGA328P_SIZE ?= avr-size
ATMEGA328P_NM ?= avr-nm
ATMEGA328P_FLAGS := -mmcu=atmega328p -Os
ATMEGA328P_EMULATOR ?= qemu-system-avr
ATMEGA328P_BOARD := uno
ATMEGA328P_CPU_HZ := 16000000
ATMEGA328P_FLASH := 32768
ATMEGA328P_RAM := 2048

endif
