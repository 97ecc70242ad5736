/* Where an AVR program's cycles go: the program under simavr, every instruction's cycles counted by
 * the address it ran at, and by the call sites it ran under.  The bench of `make profile-avr`
 * (profile_avr.py maps the addresses to functions and source lines).
 *
 *     profile_sim [-m MCU] [-f HZ] [-e ENTRY [-w]] FW.ELF > PROFILE
 *
 * ENTRY (a word address in hex, e.g. humanoid_tick's): count only inside calls of the function at
 * that address (from its first instruction until it returns); without it, count everything.
 * -w: of those calls, only the slowest (in each line's span): where a worst call's time goes.
 * The program's UART goes to stderr.  At every newline the program writes, the profile since the
 * last one is printed and cleared, so a bench that prints one line per scenario gets one profile each:
 *
 *     line figure5 us=1340 ...
 *     self 0x1a2c 123456        cycles spent at word address 0x1a2c
 *     under 0x0f10 987654       cycles spent below the call made at 0x0f10 (inclusive: the callee and
 *                               everything it called; the engine does not recurse)
 *
 * The call stack is shadowed by decoding call/rcall/icall/eicall and ret at the address about to run
 * (interrupts count where they interrupt: the bench enables none).  Linked with Debian's libsimavr. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sim_start.h"

#define WORDS (1u << 17) /* 256 KiB of flash */
#define DEPTH 64u

static uint64_t self_cycles[WORDS], under_cycles[WORDS];
/* -w: the call under way in `call_*`, the addresses it touched listed once each (`touched`) */
static uint64_t call_self[WORDS], call_under[WORDS], call_total, worst_total;
static uint32_t touched[WORDS];
static uint8_t is_touched[WORDS];
static unsigned touched_count;
static int worst_only;
static uint32_t stack[DEPTH]; /* call sites (word addresses) of the frames below the entry */
static unsigned depth;
static char line[512];
static unsigned line_length;

static void dump(void)
{
    printf("line %.*s\n", (int)line_length, line);
    for (uint32_t pc = 0; pc < WORDS; pc++) {
        if (self_cycles[pc] != 0u) {
            printf("self 0x%x %llu\n", (unsigned)pc, (unsigned long long)self_cycles[pc]);
        }
        if (under_cycles[pc] != 0u) {
            printf("under 0x%x %llu\n", (unsigned)pc, (unsigned long long)under_cycles[pc]);
        }
    }
    memset(self_cycles, 0, sizeof self_cycles);
    memset(under_cycles, 0, sizeof under_cycles);
    line_length = 0;
    worst_total = 0;
}

static void count(uint32_t pc, uint64_t spent, int under)
{
    if (!worst_only) {
        (under ? under_cycles : self_cycles)[pc] += spent;
        return;
    }
    if (!is_touched[pc]) {
        is_touched[pc] = 1;
        touched[touched_count++] = pc;
    }
    (under ? call_under : call_self)[pc] += spent;
}

/* -w: the call that just returned, kept if it is the slowest so far */
static void call_done(void)
{
    int slowest = call_total > worst_total;
    if (slowest) {
        memset(self_cycles, 0, sizeof self_cycles);
        memset(under_cycles, 0, sizeof under_cycles);
        worst_total = call_total;
    }
    for (unsigned i = 0; i < touched_count; i++) {
        uint32_t pc = touched[i];
        if (slowest) {
            self_cycles[pc] = call_self[pc];
            under_cycles[pc] = call_under[pc];
        }
        call_self[pc] = call_under[pc] = 0;
        is_touched[pc] = 0;
    }
    touched_count = 0;
    call_total = 0;
}

static void uart_byte(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)param;
    fputc((int)(value & 0xFFu), stderr);
    if ((value & 0xFFu) == '\n') {
        dump();
    } else if (line_length < sizeof line) {
        line[line_length++] = (char)value;
    }
}

static uint16_t word_at(const avr_t *avr, uint32_t pc)
{
    return (uint16_t)(avr->flash[2u * pc] | (avr->flash[2u * pc + 1u] << 8));
}

/* 1: a call (the frame below starts), -1: a return, 0: neither */
static int call_or_return(const avr_t *avr, uint32_t pc)
{
    uint16_t op = word_at(avr, pc);
    if (op == 0xD000u) {
        return 0; /* `rcall .+0`: avr-gcc's way to reserve a frame's bytes on the stack, no call */
    }
    if ((op & 0xFE0Eu) == 0x940Eu || (op & 0xF000u) == 0xD000u || op == 0x9509u || op == 0x9519u) {
        return 1;
    }
    return (op == 0x9508u || op == 0x9518u) ? -1 : 0;
}

int main(int argc, char *argv[])
{
    const char *mcu = "atmega2560";
    unsigned long hz = 16000000ul;
    long entry = -1;
    int option, state;
    int inside;
    while ((option = getopt(argc, argv, "m:f:e:w")) != -1) {
        if (option == 'm') {
            mcu = optarg;
        } else if (option == 'f') {
            hz = strtoul(optarg, NULL, 10);
        } else if (option == 'e') {
            entry = strtol(optarg, NULL, 16);
        } else if (option == 'w') {
            worst_only = 1;
        } else {
            return 2;
        }
    }
    if (optind + 1 != argc) {
        fprintf(stderr, "usage: %s [-m MCU] [-f HZ] [-e ENTRY [-w]] FW.ELF\n", argv[0]);
        return 2;
    }
    avr_t *avr = sim_start("profile_sim", mcu, hz, argv[optind], uart_byte);
    if (avr == NULL) {
        return 2;
    }
    inside = entry < 0;
    do {
        uint32_t pc = avr->pc / 2u;
        avr_cycle_count_t before = avr->cycle;
        int kind;
        if (!inside && (long)pc == entry) {
            inside = 1;
            depth = 0;
        }
        kind = inside ? call_or_return(avr, pc) : 0;
        state = avr_run(avr);
        if (inside && pc < WORDS) {
            uint64_t spent = avr->cycle - before;
            count(pc, spent, 0);
            call_total += spent;
            for (unsigned i = 0; i < depth && i < DEPTH; i++) {
                count(stack[i], spent, 1);
            }
            if (kind > 0) {
                if (depth < DEPTH) {
                    stack[depth] = pc;
                }
                depth++;
            } else if (kind < 0) {
                if (depth == 0u) {
                    inside = entry < 0; /* the entry returned */
                    if (worst_only) {
                        call_done();
                    }
                } else {
                    depth--;
                }
            }
        }
    } while (state != cpu_Done && state != cpu_Crashed);
    if (line_length > 0u) {
        dump();
    }
    return state == cpu_Crashed ? 70 : 0;
}
