/* Memory map of the TI Stellaris LM3S6965 (QEMU's `lm3s6965evb` board):
 * 256 KiB of flash at 0x00000000 and 64 KiB of SRAM at 0x20000000.
 * The vector table must be the first thing in flash: the core reads the
 * initial stack pointer and the reset handler's address from 0x0 and 0x4. */

ENTRY(reset_handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
    SRAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}

/* The stack grows down from the top of SRAM; keep at least this much of it
 * free of .data and .bss, or the link fails (see the ASSERT below). */
__stack_size = 8K;
__stack_top = ORIGIN(SRAM) + LENGTH(SRAM);

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    /* Exception-unwinding tables that libgcc's division helpers may bring. */
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

    /* Initialised data: stored in flash (its load address), copied to SRAM
     * by the reset handler before main runs. */
    .data : ALIGN(4)
    {
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > SRAM AT > FLASH
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(4)
    {
        __bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > SRAM

    ASSERT(__bss_end + __stack_size <= __stack_top, "pnc firmware: .data + .bss leave less than __stack_size of SRAM for the stack")

    /DISCARD/ : { *(.comment) *(.ARM.attributes) }
}
