/* The host side of console.h, for running the same main.c on a PC. */
#include "console.h"

#include <stdio.h>
#include <stdlib.h>

void console_write(const char *text)
{
    fputs(text, stdout);
}

void console_write_n(const char *text, uint32_t length)
{
    fwrite(text, 1, length, stdout);
}

void console_exit(int status)
{
    fflush(stdout);
    exit(status);
}
