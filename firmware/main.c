/* The humanoid controller as firmware: push the sample commands, run the
 * timed net to the end time and print its trace, one event per line, exactly
 * as `pnc simulate` prints it.  The same file runs on the Cortex-M target
 * (output by semihosting), on the ATmega328P (its UART) and on the host
 * (stdio); see console.h.
 *
 * commands.inc is written at build time by csv2c.py from the command CSV:
 * the tokens as C initialisers, push_commands() and RUN_UNTIL_TICKS.
 * The controller streams its trace piece by piece (each line ends with its
 * '\n'), so no line buffer is needed. */

#include "humanoid.h"

#include "commands.inc"
#include "console.h"

/* Static, so the controller's state lives in .bss rather than on the stack. */
static humanoid_state controller;

static void write_trace(void *context, const char *text, uint32_t length)
{
    (void)context;
    console_write_n(text, length);
}

int main(void)
{
    humanoid_init(&controller);
    humanoid_set_trace(&controller, write_trace, 0);
    /* A refused token (a full queue) is not handled here: the controller
     * keeps the error, run_until returns it at once, and the trace ends with
     * `end error: queue overflow in ...`, exactly as in pnc simulate. */
    (void)push_commands(&controller);
    int status = humanoid_run_until(&controller, RUN_UNTIL_TICKS);
    /* The trace's last two lines: how the run ended and the final marking. */
    humanoid_finish(&controller, RUN_UNTIL_TICKS);
    /* A negative status is a run-time error; the trace already says which. */
    console_exit(status < 0 ? 1 : 0);
    return 0;
}
