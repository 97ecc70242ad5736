/* The humanoid controller as firmware: push the sample commands, run the
 * timed net to the end time and print its trace, one event per line, exactly
 * as `pnc simulate` prints it.  The same file runs on the Cortex-M target
 * (output by semihosting) and on the host (stdio); see console.h.
 *
 * commands.inc is written at build time by csv2c.py from the command CSV:
 * the tokens as C initialisers, push_commands() and RUN_UNTIL_TICKS.
 * The header hands each trace line to print_trace_line without its line
 * break. */

#include "humanoid.h"

#include "commands.inc"
#include "console.h"

/* Static, so the controller's state lives in .bss rather than on the stack. */
static humanoid_state controller;

static void print_trace_line(void *context, const char *line)
{
    (void)context;
    console_write(line);
    console_write("\n");
}

int main(void)
{
    humanoid_init(&controller);
    humanoid_set_trace(&controller, print_trace_line, 0);
    /* A refused token (a full queue) is not handled here: the controller
     * keeps the error, run_until returns it at once, and the trace ends with
     * `end error: queue overflow in ...`, exactly as in pnc simulate. */
    (void)push_commands(&controller);
    int status = humanoid_run_until(&controller, RUN_UNTIL_TICKS);
    /* The trace's last two lines: how the run ended and the final marking. */
    humanoid_finish(&controller, RUN_UNTIL_TICKS);
    /* A negative status is a run-time error; the trace already says which. */
    return status < 0 ? 1 : 0;
}
