/* The humanoid controller as firmware: push the sample commands, run the
 * timed net to the end time and print its trace, one event per line, exactly
 * as `pnc simulate` prints it.  The same file runs on the Cortex-M target
 * (output by semihosting) and on the host (stdio); see console.h.
 *
 * commands.inc is written at build time by csv2c.py from the command CSV:
 * the tokens as C initialisers, push_commands() and RUN_UNTIL_TICKS. */

#include "humanoid.h"

#include "commands.inc"
#include "console.h"

/* Static, so the controller's state lives in .bss rather than on the stack. */
static humanoid_state controller;

static void print_trace_line(void *context, const char *line)
{
    (void)context;
    console_write(line);
    /* One call per trace line; add the line break if the header leaves it out. */
    const char *last = line;
    while (*last && last[1]) {
        ++last;
    }
    if (*last != '\n') {
        console_write("\n");
    }
}

int main(void)
{
    humanoid_init(&controller);
    humanoid_set_trace(&controller, print_trace_line, 0);
    if (push_commands(&controller) != 0) {
        console_write("firmware: the controller refused a command token (queue full?)\n");
        return 1;
    }
    /* A negative result is a run-time error; the trace already ends with it. */
    return humanoid_run_until(&controller, RUN_UNTIL_TICKS) < 0 ? 1 : 0;
}
