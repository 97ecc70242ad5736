#include "console.h"
#include "semihost.h"

void console_write(const char *text)
{
    semihost_write0(text);
}

/* SYS_WRITE0 wants a NUL-terminated string: the text goes in pieces of 63 */
void console_write_n(const char *text, uint32_t length)
{
    char piece[64];
    while (length > 0u) {
        uint32_t n = length < sizeof piece - 1u ? length : (uint32_t)sizeof piece - 1u;
        for (uint32_t i = 0; i < n; ++i) {
            piece[i] = text[i];
        }
        piece[n] = '\0';
        semihost_write0(piece);
        text += n;
        length -= n;
    }
}

void console_exit(int status)
{
    semihost_exit(status);
}
