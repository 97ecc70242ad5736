/* Where a program's text output goes, and how it ends: semihosting on the
 * Cortex-M target (console_semihost.c), stdio on the host (console_host.c).
 * The firmware and the C example are written against this, so the same
 * main.c runs on both. */
#ifndef PNC_CONSOLE_H
#define PNC_CONSOLE_H

#include <stdint.h>

/* Write a NUL-terminated string, byte for byte (no newline translation). */
void console_write(const char *text);

/* Write `length` bytes of text (no NUL needed): a piece of a controller's trace. */
void console_write_n(const char *text, uint32_t length);

/* Write `value` in decimal, at least `min_digits` digits (zeros in front): the programs built on
 * this console print numbers without stdio, which the boards do not have. */
static inline void console_write_decimal(uint32_t value, int min_digits)
{
    char text[12];
    int n = (int)sizeof text - 1;
    text[n] = '\0';
    do {
        text[--n] = (char)('0' + value % 10u);
        value /= 10u;
    } while (value != 0u || (int)sizeof text - 1 - n < min_digits);
    console_write(&text[n]);
}

/* End the program with this exit status.  Never returns. */
void console_exit(int status) __attribute__((noreturn));

#endif
