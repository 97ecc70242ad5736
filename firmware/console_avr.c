/* The ATmega328P side of console.h: text out of USART0 (8N1, 115200 baud at
 * 16 MHz, double speed), and an exit that reports how much of the RAM the
 * stack used, then sleeps with interrupts off (simavr ends the run there;
 * qemu-system-avr idles: firmware/avr_run.py stops it at the report line).
 *
 * The stack is measured by painting: before main, every byte between the end
 * of the static data and the stack pointer is set to a pattern; at exit, the
 * lowest byte that no longer holds it is as deep as the stack ever went. */
#include "console.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

#define PAINT 0xA5u

extern uint8_t __heap_start; /* the end of .data and .bss (avr-libc's linker script) */

/* runs before main, once the stack pointer and the zero register are set up (.init2) */
void paint_stack(void) __attribute__((naked, used, section(".init3")));
void paint_stack(void)
{
    uint8_t *p = &__heap_start;
    while (p < (uint8_t *)SP) {
        *p++ = PAINT;
    }
}

static void uart_start(void)
{
    static uint8_t started = 0;
    if (!started) {
        UCSR0A = (uint8_t)(1u << U2X0);
        UBRR0H = 0;
        UBRR0L = 16; /* 16 MHz / (8 * (16 + 1)) = 117647 baud */
        UCSR0B = (uint8_t)(1u << TXEN0);
        UCSR0C = (uint8_t)((1u << UCSZ01) | (1u << UCSZ00));
        started = 1;
    }
}

static void uart_put(char c)
{
    uart_start();
    while ((UCSR0A & (1u << UDRE0)) == 0u) {
    }
    UDR0 = (uint8_t)c;
}

void console_write(const char *text)
{
    while (*text != '\0') {
        uart_put(*text++);
    }
}

void console_write_n(const char *text, uint32_t length)
{
    while (length-- > 0u) {
        uart_put(*text++);
    }
}

static void write_number(uint16_t value)
{
    char digits[6];
    uint8_t n = 0;
    do {
        digits[n++] = (char)('0' + value % 10u);
        value /= 10u;
    } while (value != 0u);
    while (n > 0u) {
        uart_put(digits[--n]);
    }
}

/* After the program's text (which ends its lines with '\n'), one more line:
 * `##avr stack=<bytes> status=<n>` (firmware/avr_run.py takes it off). */
void console_exit(int status)
{
    const uint8_t *p = &__heap_start;
    while (p <= (const uint8_t *)RAMEND && *p == PAINT) {
        p++;
    }
    console_write("##avr stack=");
    write_number((uint16_t)((const uint8_t *)RAMEND - p + 1));
    console_write(" status=");
    write_number((uint16_t)status);
    uart_put('\n');
    while ((UCSR0A & (1u << TXC0)) == 0u) {
    }
    cli();
    sleep_enable();
    for (;;) {
        sleep_cpu();
    }
}
