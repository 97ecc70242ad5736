#include "semihost.h"

#include <stdint.h>

enum {
    SYS_WRITEC = 0x03,
    SYS_WRITE0 = 0x04,
    SYS_EXIT = 0x18,
    SYS_EXIT_EXTENDED = 0x20,
    ADP_STOPPED_APPLICATION_EXIT = 0x20026,
};

/* The call itself: r0 = operation, r1 = argument (a pointer or a value);
 * the debugger writes its result back into r0.  "memory" tells the compiler
 * the host may read (and for some operations write) memory behind r1. */
static uintptr_t semihost_call(uintptr_t operation, uintptr_t argument)
{
    register uintptr_t r0 __asm__("r0") = operation;
    register uintptr_t r1 __asm__("r1") = argument;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihost_write0(const char *text)
{
    semihost_call(SYS_WRITE0, (uintptr_t)text);
}

void semihost_writec(char c)
{
    semihost_call(SYS_WRITEC, (uintptr_t)&c);
}

void semihost_exit(int status)
{
    if (status == 0) {
        /* On 32-bit ARM the argument of SYS_EXIT is the reason code itself. */
        semihost_call(SYS_EXIT, ADP_STOPPED_APPLICATION_EXIT);
    } else {
        /* SYS_EXIT_EXTENDED takes a block {reason, subcode}: QEMU exits
         * with the subcode as its own status. */
        const uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
        semihost_call(SYS_EXIT_EXTENDED, (uintptr_t)block);
    }
    for (;;) {
        /* Not reached under a debugger that implements SYS_EXIT. */
    }
}
