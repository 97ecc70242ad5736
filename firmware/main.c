/* The humanoid controller as firmware: push the sample commands, run the
 * timed net to the end time and print its trace, one event per line, exactly
 * as `pnc simulate` prints it.  The same file runs on the Cortex-M target
 * (output by semihosting), on the ATmega328P (its UART) and on the host
 * (stdio); see console.h.
 *
 * The main loop is a timer-driven one (docs/firmware.md): humanoid_tick(now)
 * with `now` the tick of the model's clock, here counted by the loop itself so
 * that every emulator prints the same trace, and idle stretches skipped (a
 * tickless loop); on a board `now` is the count of a 1 ms timer interrupt.
 *
 * commands.inc is written at build time by csv2c.py from the command CSV:
 * the tokens as C initialisers, push_commands() and RUN_UNTIL_TICKS.
 * The controller streams its trace piece by piece (each line ends with its
 * '\n'), so no line buffer is needed. */

#include "humanoid.h"

#include "commands.inc"
#include "console.h"

/* The AVR firmware drives the joints' servos (servo.h: two PCA9685 boards on I2C): the
 * controller marks each joint it moves, and the loop sends the marked ones after each tick. */
#ifdef FIRMWARE_SERVOS
#include "servo.h"
#else
#define servo_start(s) ((void)(s))
#define servo_flush(s) ((void)(s))
#endif

/* Static, so the controller's state lives in .bss rather than on the stack. */
static humanoid_state controller;

#if PNC_TRACE
static void write_trace(void *context, const char *text, uint32_t length)
{
    (void)context;
    console_write_n(text, length);
}
#define mark_clock() ((void)0)
#else
/* The lean build (the Uno's: no trace, docs/firmware.md "A worked example") writes where the
 * controller's clock stands after each call that moved it, `@<ticks>` a line, so that a check can
 * place what the servos put out in the run's time (servo_check.py). */
static void mark_clock(void)
{
    static int64_t marked = -1;
    if (controller.now != marked) {
        marked = controller.now;
        console_write("@");
        console_write_decimal((uint32_t)marked, 1);
        console_write("\n");
    }
}
#endif

/* The tick of the next call: the next tick while work is left, else the one
 * after the next event (nothing is due before), never past the end. */
static int64_t next_call(int64_t now, int status)
{
    int64_t next = now + 1;
    if (status != HUMANOID_WORK_LEFT) {
        int64_t due = humanoid_next_event(&controller);
        if (due >= RUN_UNTIL_TICKS) {
            next = RUN_UNTIL_TICKS;
        } else if (due >= next) {
            next = due + 1;
        }
    }
    return next < RUN_UNTIL_TICKS ? next : RUN_UNTIL_TICKS;
}

int main(void)
{
    int status = HUMANOID_OK, refused;
    humanoid_init(&controller);
#if PNC_TRACE
    humanoid_set_trace(&controller, write_trace, 0);
#endif
    servo_start(&controller);
    /* The script arrives at time 0.  A token the queue has no room for is
     * refused (HUMANOID_ERR_FULL) and the run goes on without it, as in pnc
     * simulate; the exit status says so (2). */
    refused = push_commands(&controller);
    /* tick(now) runs every instant before `now`: the events of tick t run in
     * the call for t + 1, stamped t, or in the next calls when an instant is
     * more work than one call does (HUMANOID_WORK_LEFT: the timer goes on,
     * one tick a call, while the controller's clock trails).  The calls an
     * idle controller would spend doing nothing are skipped, as a tickless
     * loop sleeps until the timer passes humanoid_next_event: some 2 000
     * calls for figure 5 instead of one per tick (440 001), the same trace.
     * The last calls, at RUN_UNTIL_TICKS, end the run where pnc simulate
     * --until ends it. */
    for (int64_t now = 0;; now = next_call(now, status)) {
        status = humanoid_tick(&controller, now);
        servo_flush(&controller);
        mark_clock();
        if (status < 0 || (now == RUN_UNTIL_TICKS && status != HUMANOID_WORK_LEFT)) {
            break;
        }
    }
#if PNC_TRACE
    /* The trace's last two lines: how the run ended and the final marking. */
    humanoid_finish(&controller, RUN_UNTIL_TICKS);
#endif
    /* A negative status is a run-time error; the trace already says which. */
    console_exit(status < 0 ? 1 : refused > 0 ? 2 : 0);
    return 0;
}
