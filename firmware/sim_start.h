/* What firmware/servo_sim.c and firmware/profile_sim.c set up alike on Debian's libsimavr: an MCU
 * with the firmware loaded at its clock, simavr's own messages kept out of the output, and USART0's
 * bytes handed to `on_byte` rather than simavr's line-buffered stdio.  NULL (and a message on
 * stderr, naming `who`) when the MCU or the ELF cannot be had. */
#ifndef FIRMWARE_SIM_START_H
#define FIRMWARE_SIM_START_H

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "avr_uart.h"
#include "sim_avr.h"
#include "sim_elf.h"
#include "sim_io.h"

static avr_t *sim_start(const char *who, const char *mcu, unsigned long hz, const char *elf,
                        avr_irq_notify_t on_byte)
{
    elf_firmware_t firmware;
    uint32_t flags = 0;
    avr_t *avr;
    memset(&firmware, 0, sizeof firmware);
    avr = avr_make_mcu_by_name(mcu);
    if (avr == NULL || elf_read_firmware(elf, &firmware) != 0) {
        fprintf(stderr, "%s: cannot make the MCU %s or read %s\n", who, mcu, elf);
        return NULL;
    }
    firmware.frequency = (uint32_t)hz;
    avr_init(avr);
    avr->log = LOG_ERROR; /* simavr's own messages ("Loaded ...") stay out of the UART's bytes */
    avr_load_firmware(avr, &firmware);
    avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
    flags &= ~(uint32_t)(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), on_byte, NULL);
    return avr;
}

#endif
