/* Added to avr-ld's own linker script (an implicit script: firmware/avr.mk passes it as an input file).
 * The link fails unless .data, .bss and .noinit leave AVR_STACK bytes (the --defsym) below the end of
 * the ATmega328P's 2 KiB of SRAM for the stack, which grows down from RAMEND (0x8FF; data addresses
 * are 0x800000 + the SRAM address in avr-ld). */
ASSERT(__heap_start + __pnc_stack_reserve <= 0x800900,
       "avr_ram.ld: .data + .bss leave less RAM for the stack than AVR_STACK (firmware/avr.mk)")
