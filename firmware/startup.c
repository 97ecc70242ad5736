/* Start-up code for a Cortex-M3 (QEMU's lm3s6965evb), in C: the vector
 * table, the reset handler that prepares memory and calls main, and a fault
 * handler that reports instead of hanging, so a crash fails the test run
 * rather than timing it out. */

#include <stdint.h>

#include "console.h"

int main(void);

/* Provided by lm3s6965.ld. */
extern uint32_t __stack_top;
extern uint32_t __data_start, __data_end, __data_load;
extern uint32_t __bss_start, __bss_end;

void reset_handler(void) __attribute__((noreturn));
static void fault_handler(void) __attribute__((noreturn));
/* A program that runs the SysTick timer defines its handler (firmware/inbox_stress.c); without one,
 * a SysTick interrupt is unexpected and reported as a fault. */
void systick_handler(void) __attribute__((weak, alias("unexpected_interrupt")));

void reset_handler(void)
{
    /* Word loops rather than memcpy/memset: nothing may be called before
     * .data and .bss are in place. */
    const uint32_t *from = &__data_load;
    for (uint32_t *to = &__data_start; to < &__data_end; ++to, ++from) {
        *to = *from;
    }
    for (uint32_t *word = &__bss_start; word < &__bss_end; ++word) {
        *word = 0;
    }
    console_exit(main());
}

static void fault_handler(void)
{
    console_write("firmware: fault (hard fault, bus fault, usage fault or unexpected interrupt)\n");
    console_exit(70);
}

void unexpected_interrupt(void);
void unexpected_interrupt(void)
{
    fault_handler();
}

/* The ARMv7-M vector table: the initial stack pointer, then the handlers of
 * the 15 system exceptions (reset first, SysTick last).  A struct, so the stack address and
 * the function pointers keep their own types; the peripheral interrupts are
 * never enabled, so their entries are not needed. */
struct vector_table {
    uint32_t *initial_stack_pointer;
    void (*system_handlers[15])(void);
};

__attribute__((section(".vectors"), used))
static const struct vector_table vectors = {
    &__stack_top,
    {
        reset_handler,
        fault_handler, /* NMI */
        fault_handler, /* HardFault */
        fault_handler, /* MemManage */
        fault_handler, /* BusFault */
        fault_handler, /* UsageFault */
        0, 0, 0, 0,    /* reserved */
        fault_handler, /* SVCall */
        fault_handler, /* DebugMonitor */
        0,             /* reserved */
        fault_handler, /* PendSV */
        systick_handler,
    },
};
