/* An AVR firmware under simavr with two PCA9685 PWM boards on its I2C bus: the bench on which
 * `make run-servos` (servo_check.py) and tests/test_servos.py check the servo signals.
 *
 *     servo_sim [-m MCU] [-f HZ] [-o UART] [-l LOG] FW.ELF
 *
 * UART (default stdout): what the firmware wrote to USART0, byte for byte (its trace and the ##avr
 * report line).
 * LOG (default stderr): one line each time the pulse a board puts out on a channel changes,
 *
 *     pca9685 0x40 channel 3 width_ns 1498160 period_ns 19988480 uart 1234 cycle 567890
 *
 * `uart` is how many bytes the firmware had written to the UART by then, which places the change in
 * its trace; width 0 is no pulse.  The boards answer at 0x40 and 0x41 and follow the NXP PCA9685
 * datasheet (rev. 4) where the firmware can tell: they ACK their address and every byte written,
 * keep the register pointer (auto-increment with MODE1's AI, LED15_OFF_H wrapping to MODE1), take
 * PRE_SCALE only while asleep (MODE1's SLEEP), put nothing out while asleep, and change their
 * outputs at the STOP; full-on and full-off (bit 4 of LEDn_ON_H / LEDn_OFF_H, full-off at power-up)
 * and the ALL_LED registers are honoured.  Reads are not answered (NACK): the firmware does not read.
 *
 * Linked with Debian's libsimavr (libsimavr-dev, GPL-3), built here from source by firmware/Makefile. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "avr_twi.h"
#include "sim_start.h"

#define BOARDS 2
#define CHANNELS 16
#define REG_MODE1 0x00u
#define REG_LED0 0x06u
#define REG_LED15_OFF_H 0x45u
#define REG_ALL_LED 0xFAu
#define REG_PRE_SCALE 0xFEu
#define MODE1_AI 0x20u
#define MODE1_SLEEP 0x10u
#define OSC_NS 40u /* one cycle of the 25 MHz oscillator */

typedef struct {
    avr_t *avr;
    avr_irq_t *irq;
    uint8_t address; /* 7-bit */
    uint8_t selected, index, pointer;
    uint8_t regs[256];
    uint32_t width_ns[CHANNELS], period_ns[CHANNELS]; /* as last logged */
} pca9685;

static FILE *log_file, *uart_file;
static unsigned long uart_bytes;

static void pca9685_reset(pca9685 *p)
{
    memset(p->regs, 0, sizeof p->regs);
    p->regs[REG_MODE1] = 0x11u;      /* SLEEP | ALLCALL */
    p->regs[0x01] = 0x04u;           /* MODE2: OUTDRV */
    p->regs[REG_PRE_SCALE] = 0x1Eu;  /* 200 Hz */
    for (unsigned c = 0; c < CHANNELS; c++) {
        p->regs[REG_LED0 + 4u * c + 3u] = 0x10u; /* full off */
    }
}

/* the pulse on `channel` as the registers say now: (width, period) in ns, (0, 0) asleep */
static void pca9685_output(const pca9685 *p, unsigned channel, uint32_t *width, uint32_t *period)
{
    const uint8_t *led = &p->regs[REG_LED0 + 4u * channel];
    uint32_t count_ns = OSC_NS * ((uint32_t)p->regs[REG_PRE_SCALE] + 1u);
    uint32_t on = led[0] | (uint32_t)(led[1] & 0x0Fu) << 8, off = led[2] | (uint32_t)(led[3] & 0x0Fu) << 8;
    if (p->regs[REG_MODE1] & MODE1_SLEEP) {
        *width = *period = 0;
        return;
    }
    *period = 4096u * count_ns;
    if (led[3] & 0x10u) {
        *width = 0;
    } else if (led[1] & 0x10u) {
        *width = *period;
    } else {
        *width = ((off - on) & 0xFFFu) * count_ns;
    }
}

static void pca9685_log_changes(pca9685 *p)
{
    for (unsigned c = 0; c < CHANNELS; c++) {
        uint32_t width, period;
        pca9685_output(p, c, &width, &period);
        if (width != p->width_ns[c] || period != p->period_ns[c]) {
            p->width_ns[c] = width;
            p->period_ns[c] = period;
            fprintf(log_file, "pca9685 0x%02x channel %u width_ns %lu period_ns %lu uart %lu cycle %llu\n",
                    p->address, c, (unsigned long)width, (unsigned long)period, uart_bytes,
                    (unsigned long long)p->avr->cycle);
        }
    }
}

static void pca9685_write(pca9685 *p, uint8_t value)
{
    uint8_t reg = p->pointer;
    if (reg >= REG_ALL_LED && reg < REG_ALL_LED + 4u) {
        for (unsigned c = 0; c < CHANNELS; c++) {
            p->regs[REG_LED0 + 4u * c + (reg - REG_ALL_LED)] = value;
        }
    } else if (reg == REG_PRE_SCALE) {
        if (p->regs[REG_MODE1] & MODE1_SLEEP) {
            p->regs[reg] = value;
        }
    } else if (reg <= REG_LED15_OFF_H || reg >= REG_ALL_LED) {
        p->regs[reg] = value;
    }
    if (p->regs[REG_MODE1] & MODE1_AI) {
        p->pointer = reg == REG_LED15_OFF_H ? 0u : (uint8_t)(reg + 1u);
    }
}

/* the bus as simavr's TWI master drives it: START (with the address byte), WRITE (a byte), STOP */
static void pca9685_bus(struct avr_irq_t *irq, uint32_t value, void *param)
{
    pca9685 *p = param;
    avr_twi_msg_irq_t message = {.u.v = value};
    (void)irq;
    if (message.u.twi.msg & TWI_COND_STOP) {
        if (p->selected) {
            pca9685_log_changes(p);
        }
        p->selected = 0;
    }
    if (message.u.twi.msg & TWI_COND_START) {
        p->selected = message.u.twi.addr == (uint8_t)(p->address << 1); /* a write to us; reads NACKed */
        p->index = 0;
        if (p->selected) {
            avr_raise_irq(p->irq + TWI_IRQ_INPUT, avr_twi_irq_msg(TWI_COND_ACK, message.u.twi.addr, 1));
        }
    }
    if (p->selected && (message.u.twi.msg & TWI_COND_WRITE)) {
        avr_raise_irq(p->irq + TWI_IRQ_INPUT, avr_twi_irq_msg(TWI_COND_ACK, message.u.twi.addr, 1));
        if (p->index++ == 0) {
            p->pointer = message.u.twi.data;
        } else {
            pca9685_write(p, message.u.twi.data);
        }
    }
}

static void pca9685_attach(avr_t *avr, pca9685 *p, uint8_t address)
{
    static const char *names[2] = {[TWI_IRQ_INPUT] = "8>pca9685.out", [TWI_IRQ_OUTPUT] = "32<pca9685.in"};
    memset(p, 0, sizeof *p);
    p->avr = avr;
    p->address = address;
    pca9685_reset(p);
    p->irq = avr_alloc_irq(&avr->irq_pool, 0, 2, names);
    avr_irq_register_notify(p->irq + TWI_IRQ_OUTPUT, pca9685_bus, p);
    avr_connect_irq(p->irq + TWI_IRQ_INPUT, avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT));
    avr_connect_irq(avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), p->irq + TWI_IRQ_OUTPUT);
}

static void uart_byte(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)param;
    fputc((int)(value & 0xFFu), uart_file);
    uart_bytes++;
}

int main(int argc, char *argv[])
{
    const char *mcu = "atmega2560", *log_path = NULL, *uart_path = NULL;
    unsigned long hz = 16000000ul;
    static pca9685 boards[BOARDS];
    int option, state;
    while ((option = getopt(argc, argv, "m:f:o:l:")) != -1) {
        if (option == 'm') {
            mcu = optarg;
        } else if (option == 'f') {
            hz = strtoul(optarg, NULL, 10);
        } else if (option == 'o') {
            uart_path = optarg;
        } else if (option == 'l') {
            log_path = optarg;
        } else {
            return 2;
        }
    }
    if (optind + 1 != argc) {
        fprintf(stderr, "usage: %s [-m MCU] [-f HZ] [-o UART] [-l LOG] FW.ELF\n", argv[0]);
        return 2;
    }
    log_file = log_path ? fopen(log_path, "w") : stderr;
    uart_file = uart_path ? fopen(uart_path, "wb") : stdout;
    if (log_file == NULL || uart_file == NULL) {
        fprintf(stderr, "servo_sim: cannot open the log or the UART file\n");
        return 2;
    }
    avr_t *avr = sim_start("servo_sim", mcu, hz, argv[optind], uart_byte);
    if (avr == NULL) {
        return 2;
    }
    for (unsigned b = 0; b < BOARDS; b++) {
        pca9685_attach(avr, &boards[b], (uint8_t)(0x40u + b));
    }
    do {
        state = avr_run(avr);
    } while (state != cpu_Done && state != cpu_Crashed);
    fclose(uart_file);
    fclose(log_file);
    return state == cpu_Crashed ? 70 : 0;
}
