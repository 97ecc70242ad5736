# The MCU targets, written by `python -m pnc.backends.targets --mk` from
# pnc/backends/targets.py (the one registry): edit that file, then run the command.
# A `?=` variable may be overridden (`make CORTEX_M3_CC=...`).
ifndef PNC_TARGETS_MK
PNC_TARGETS_MK := 1

# cortex-m3
CORTEX_M3_NAME := cortex-m3
CORTEX_M3_CC ?= arm-none-eabi-gcc
CORTEX_M3_SIZE ?= arm-none-eabi-size
CORTEX_M3_NM ?= arm-none-eabi-nm
CORTEX_M3_FLAGS := -mcpu=cortex-m3 -mthumb -Os -ffreestanding
CORTEX_M3_EMULATOR ?= qemu-system-arm
CORTEX_M3_BOARD := lm3s6965evb
CORTEX_M3_CPU_HZ := 50000000
CORTEX_M3_FLASH := 262144
CORTEX_M3_RAM := 65536
CORTEX_M3_RAM_START := 0x0

# atmega328p
ATMEGA328P_NAME := atmega328p
ATMEGA328P_CC ?= avr-gcc
ATMEGA328P_SIZE ?= avr-size
ATMEGA328P_NM ?= avr-nm
ATMEGA328P_FLAGS := -mmcu=atmega328p -Os
ATMEGA328P_EMULATOR ?= qemu-system-avr
ATMEGA328P_BOARD := uno
ATMEGA328P_CPU_HZ := 16000000
ATMEGA328P_FLASH := 32768
ATMEGA328P_RAM := 2048
ATMEGA328P_RAM_START := 0x100

# atmega2560
ATMEGA2560_NAME := atmega2560
ATMEGA2560_CC ?= avr-gcc
ATMEGA2560_SIZE ?= avr-size
ATMEGA2560_NM ?= avr-nm
ATMEGA2560_FLAGS := -mmcu=atmega2560 -Os
ATMEGA2560_EMULATOR ?= qemu-system-avr
ATMEGA2560_BOARD := mega2560
ATMEGA2560_CPU_HZ := 16000000
ATMEGA2560_FLASH := 262144
ATMEGA2560_RAM := 8192
ATMEGA2560_RAM_START := 0x200

endif
