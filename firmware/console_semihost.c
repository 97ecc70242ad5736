#include "console.h"
#include "semihost.h"

void console_write(const char *text)
{
    semihost_write0(text);
}

void console_exit(int status)
{
    semihost_exit(status);
}
