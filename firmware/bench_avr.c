/* The work per call on an AVR at 16 MHz (the firmware's, AVR_MCU): `make -C firmware bench-avr` (under simavr, whose
 * timers count the emulated cycles).
 *
 * A timer-driven loop calls humanoid_tick(now) once per tick (1 ms at 1 TU = 1 s), and Timer1
 * (clk/64: 4 us a count, 262 ms before it wraps) times every call.  Three scenarios, each from
 * init; each prints its worst call, in microseconds, the tick of that call, and all its calls' time:
 *   figure5   the paper's four commands, run to 440 TU;
 *   22axes    one goto per axis, all 22 moving at once over 60 TU;
 *   burst24   24 commands pushed at one instant (at 10 TU) into a busy controller;
 *   waitingN  N commands waiting in pCommandsBuffer (for the head, whose buffer of 8 is full), and one
 *             command for the torso each TU from 1 to 20 TU, dispatched past them: the worst of those
 *             calls, for N = 0, 4, 8 and 12 (bench/avr_step.py prints what each waiting command adds).
 * The controller is built lean (-DPNC_TRACE=0 -DPNC_CALLBACKS=0), as firmware that drives servos is. */

#include <avr/io.h>

#include "humanoid.h"

#include "console.h"

#define TU(x) ((int64_t)(x) * HUMANOID_TICKS_PER_TU)

static humanoid_state robot;

static humanoid_Command command(uint8_t link, uint8_t axis, uint8_t action, int32_t degrees, int32_t start_at,
                                int32_t duration)
{
    humanoid_Command c;
    c.module = link;
    c.axis = axis;
    c.action = action;
    c.degrees = degrees;
    c.start_at = (__typeof__(c.start_at))start_at; /* a time (uint32_t) now, int32_t in headers before it */
    c.duration = duration;
    return c;
}

/* the worst call from `from` to `until`; push(now) hands in what arrives at that tick */
#define NO_SUFFIX 0xFFFFu

/* a string in flash (PSTR): the 2 KiB of RAM are the controller's */
static void write_rom(const char *text)
{
    char c;
    while ((c = (char)pgm_read_byte(text++)) != '\0') {
        console_write_n(&c, 1u);
    }
}

/* the scenario's name, and its number (waiting4): the names are in RAM, so they share their letters */
static void write_name(const char *name, unsigned suffix)
{
    write_rom(name);
    if (suffix != NO_SUFFIX) {
        console_write_decimal((uint32_t)suffix, 1);
    }
}

static void measure_from(const char *name, unsigned suffix, int64_t from, int64_t until, int (*push)(int64_t now))
{
    uint16_t worst = 0;
    int64_t worst_at = 0;
    int refused = 0;
    int64_t behind = 0; /* the most ticks the controller's clock trailed the caller's, work left */
    uint32_t total = 0; /* every call's time, in Timer1 counts */
    for (int64_t now = from; now <= until; ++now) {
        uint16_t start, spent;
        int status;
        refused += push(now);
        start = TCNT1;
        status = humanoid_tick(&robot, now);
        spent = (uint16_t)(TCNT1 - start);
        total += spent;
        if (status < 0) {
            write_name(name, suffix);
            write_rom(PSTR(" error\n"));
            return;
        }
#ifdef HUMANOID_WORK_LEFT
        if (status == HUMANOID_WORK_LEFT && now - robot.now > behind) {
            behind = now - robot.now;
        }
#endif
        if (spent > worst) {
            worst = spent;
            worst_at = now;
        }
    }
    write_name(name, suffix);
    write_rom(PSTR(" us="));
    console_write_decimal((uint32_t)worst * 4u, 1);
    write_rom(PSTR(" tick="));
    console_write_decimal((uint32_t)worst_at, 1);
    write_rom(PSTR(" refused="));
    console_write_decimal((uint32_t)refused, 1);
    write_rom(PSTR(" behind="));
    console_write_decimal((uint32_t)behind, 1);
    write_rom(PSTR(" total="));
    console_write_decimal(total * 4u, 1);
    write_rom(PSTR("\n"));
}

static void measure(const char *name, int64_t until, int (*push)(int64_t now))
{
    measure_from(name, NO_SUFFIX, 0, until, push);
}

static int push_figure5(int64_t now)
{
    static const humanoid_Command figure5[] PNC_ROM = {
        {HUMANOID_Link_HN, HUMANOID_Axis_gamma, HUMANOID_Action_add, 5000, 0, 60000},
        {HUMANOID_Link_TR, HUMANOID_Axis_beta, HUMANOID_Action_x_goto, -40000, 60000, 60000},
        {HUMANOID_Link_HN, HUMANOID_Axis_alpha, HUMANOID_Action_x_goto, 30000, 120000, 60000},
        {HUMANOID_Link_HN, HUMANOID_Axis_alpha, HUMANOID_Action_x_goto, -30000, 180000, 60000},
    };
    int refused = 0;
    if (now == 0) {
        for (unsigned i = 0; i < 4u; i++) {
            humanoid_Command c;
            pnc_rom_copy(&c, &figure5[i], (unsigned)sizeof c);
            refused += humanoid_push_pCommandsBuffer(&robot, &c) != HUMANOID_OK;
        }
    }
    return refused;
}

/* the 22 axes: every link's, as the model has them (the legs' and feet's gamma only) */
static const uint8_t axis_link[22] PNC_ROM = {0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 4, 5, 5, 5, 6, 6, 6, 7, 7, 7, 8, 9};
static const uint8_t axis_of[22] PNC_ROM = {0, 1, 2, 0, 1, 2, 0, 1, 2, 2, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 2, 2};

static int push_22(int64_t now)
{
    int refused = 0;
    if (now == 0) {
        for (unsigned i = 0; i < 22u; i++) {
            humanoid_Command c = command((uint8_t)PNC_R8(axis_link[i]), (uint8_t)PNC_R8(axis_of[i]), HUMANOID_Action_x_goto, 30000, 0, 60000);
            refused += humanoid_push_pCommandsBuffer(&robot, &c) != HUMANOID_OK;
        }
    }
    return refused;
}

static int push_burst(int64_t now)
{
    int refused = 0;
    if (now == TU(10)) {
        for (unsigned i = 0; i < 24u; i++) {
            humanoid_Command c = command((uint8_t)PNC_R8(axis_link[i % 22u]), (uint8_t)PNC_R8(axis_of[i % 22u]), HUMANOID_Action_add,
                                         (int32_t)(5000 + 1000 * (int32_t)i), TU(10), 20000);
            refused += humanoid_push_pCommandsBuffer(&robot, &c) != HUMANOID_OK;
        }
    }
    return refused;
}

/* N waiting: 9 + N long moves of the head's alpha at 0 (one moving, 8 in the link's buffer, N in the shared
 * buffer), then a short move of the torso's beta at each TU from 1 to 20 TU */
static unsigned waiting;

static int push_waiting(int64_t now)
{
    int refused = 0;
    if (now == 0) {
        for (unsigned i = 0; i < 9u + waiting; i++) {
            humanoid_Command c = command(HUMANOID_Link_HN, HUMANOID_Axis_alpha, HUMANOID_Action_x_goto,
                                         (int32_t)(i % 2u ? -30000 : 30000), 0, 100000);
            refused += humanoid_push_pCommandsBuffer(&robot, &c) != HUMANOID_OK;
        }
    } else if (now % TU(1) == 0 && now <= TU(20)) {
        humanoid_Command c = command(HUMANOID_Link_TR, HUMANOID_Axis_beta, HUMANOID_Action_add, 500, 0, 500);
        refused += humanoid_push_pCommandsBuffer(&robot, &c) != HUMANOID_OK;
    }
    return refused;
}

static void measure_waiting(unsigned count)
{
    waiting = count;
    humanoid_init(&robot);
    (void)push_waiting(0);
    for (int64_t now = 0; now < TU(1); ++now) { /* the setup is not measured: the dispatches past it are */
        (void)humanoid_tick(&robot, now);
    }
    measure_from(PSTR("waiting"), count, TU(1), TU(21), push_waiting);
}

int main(void)
{
    TCCR1A = 0;
    TCCR1B = _BV(CS11) | _BV(CS10); /* clk / 64 */
    humanoid_init(&robot);
    measure(PSTR("figure5"), TU(440), push_figure5);
    humanoid_init(&robot);
    measure(PSTR("22axes"), TU(70), push_22);
    humanoid_init(&robot);
    measure(PSTR("burst24"), TU(40), push_burst);
    for (unsigned count = 0; count <= 12u; count += 4u) {
        measure_waiting(count);
    }
    console_exit(0);
    return 0;
}
