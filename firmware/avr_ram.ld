/* Added to avr-ld's own linker script (an implicit script: firmware/avr.mk passes it as an input file).
 * The link fails unless .data, .bss and .noinit leave AVR_STACK bytes (--defsym __pnc_stack_reserve)
 * below the end of the SRAM for the stack, which grows down from its top: __pnc_ram_end, 0x800100 plus
 * the RAM of the targets registry (targets.mk; data addresses are 0x800000 + the SRAM address in avr-ld,
 * and the ATmega328P's SRAM starts at 0x100). */
ASSERT(__heap_start + __pnc_stack_reserve <= __pnc_ram_end,
       "avr_ram.ld: .data + .bss leave less RAM for the stack than AVR_STACK (firmware/avr.mk)")
