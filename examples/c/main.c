/* Drive the compiled humanoid controller from C.
 *
 * generated/humanoid.h is what `pnc compile models/humanoid -o generated`
 * writes: the whole controller in one C99 header, with a caller-owned state
 * struct, no heap and no stdio.  This program pushes the paper's four sample
 * commands (figure 5), lets a completion callback stand in for the servos
 * (one call per completed move), runs the clock to 440 TU in a timer-driven
 * loop (one humanoid_tick per tick, docs/firmware.md) and prints the
 * commanded angles along the way, exactly as examples/python/drive_humanoid.py
 * does with the generated Python controller.
 *
 *   make host        runs it on this machine
 *   make cortex-m    runs it on a Cortex-M3 under QEMU (same output)
 *
 * Output goes through console.h (stdio on the host, semihosting on the
 * board), so the program itself needs no C library.
 */

#include "humanoid.h"

#include "console.h"

/* The implementation is compiled once, in firmware/controller.c:
 *     #define HUMANOID_IMPLEMENTATION
 *     #include "humanoid.h"                                              */

#define TU(x) ((int64_t)(x) * HUMANOID_TICKS_PER_TU) /* TU -> ticks */
#define COUNT_OF(array) (sizeof(array) / sizeof((array)[0]))

/* Figure 5: module, axis, action, degrees, start_at, duration.  Fixed-point
 * fields are scaled integers, like every time (at 3 decimals 5.0 is 5000). */
static const humanoid_Command figure5[] = {
    {HUMANOID_Link_HN, HUMANOID_Axis_gamma, HUMANOID_Action_add, TU(5), TU(0), TU(60)},
    {HUMANOID_Link_TR, HUMANOID_Axis_beta, HUMANOID_Action_x_goto, TU(-40), TU(60), TU(60)},
    {HUMANOID_Link_HN, HUMANOID_Axis_alpha, HUMANOID_Action_x_goto, TU(30), TU(120), TU(60)},
    {HUMANOID_Link_HN, HUMANOID_Axis_alpha, HUMANOID_Action_x_goto, TU(-30), TU(180), TU(60)},
};

/* The angles those commands move, by the ids the header gives the model's
 * variables (`HN.alpha` is HUMANOID_V_HN_dot_alpha). */
static const int shown[] = {HUMANOID_V_HN_dot_alpha, HUMANOID_V_HN_dot_gamma, HUMANOID_V_TR_dot_beta};

/* Where figure 5's commands start and end, in TU. */
static const int checkpoints[] = {0, 60, 120, 180, 240};
#define UNTIL_TU 440

static humanoid_state robot;                            /* static: in .bss, not on the stack */
static uint32_t servo_moves[HUMANOID_TRANSITION_COUNT]; /* completed moves per transition */

/* The moving transitions are the ones named like 'tHNa+' and 'tHNa-'. */
static int is_move(const char *name)
{
    const char *last = name;
    while (last[0] != '\0' && last[1] != '\0') {
        ++last;
    }
    return *last == '+' || *last == '-';
}

/* Called after every completion: on a robot this is where a move's new angle
 * would go to the joint's servo. */
static void servo(void *context, humanoid_state *s, int transition)
{
    (void)s;
    uint32_t *moves = context;
    if (is_move(humanoid_transition_name(transition))) {
        ++moves[transition];
    }
}

static void attach_servos(void)
{
    humanoid_on_complete(&robot, servo, servo_moves);
}

/* A non-negative time in ticks as TU with the model's decimals: "60.000". */
static void write_time(int64_t ticks)
{
    console_write_decimal((uint32_t)(ticks / HUMANOID_TICKS_PER_TU), 1);
    console_write(".");
    console_write_decimal((uint32_t)(ticks % HUMANOID_TICKS_PER_TU), HUMANOID_PRECISION);
}

/* `t=60.000 HN.alpha=0.000 HN.gamma=5.000 TR.beta=0.000` */
static void print_angles(int64_t ticks)
{
    console_write("t=");
    write_time(ticks);
    for (unsigned i = 0; i < COUNT_OF(shown); ++i) {
        char value[32];
        humanoid_format_var(&robot, shown[i], value, sizeof value);
        console_write(" ");
        console_write(humanoid_var_name(shown[i]));
        console_write("=");
        console_write(value);
    }
    console_write("\n");
}

/* `servo moves: tHNa+ 60, tHNa- 120, ...` in transition order. */
static void print_servo_moves(void)
{
    const char *separator = "servo moves: ";
    for (int t = 0; t < HUMANOID_TRANSITION_COUNT; ++t) {
        if (servo_moves[t] != 0u) {
            console_write(separator);
            console_write(humanoid_transition_name(t));
            console_write(" ");
            console_write_decimal(servo_moves[t], 1);
            separator = ", ";
        }
    }
    console_write("\n");
}

int main(void)
{
    unsigned next = 0; /* the next checkpoint to print */
    humanoid_init(&robot);
    for (unsigned i = 0; i < COUNT_OF(figure5); ++i) {
        if (humanoid_push_pCommandsBuffer(&robot, &figure5[i]) != HUMANOID_OK) {
            console_write("the command buffer is full\n"); /* HUMANOID_ERR_FULL: see humanoid_room */
            return 1;
        }
    }
    attach_servos();
    /* A timer-driven loop: on a board `now` is the count of the timer
     * interrupt, one tick each millisecond (here 1 TU = 1000 ticks). */
    for (int64_t now = 0; now <= TU(UNTIL_TU); ++now) {
        /* tick(now) runs every instant before `now`: the moves at T are done
         * in the call for T + 1 tick (or a few calls later, HUMANOID_WORK_LEFT,
         * when an instant is more work than one call does). */
        int status = humanoid_tick(&robot, now);
        if (status < 0) {
            console_write("run-time error\n");
            return 1;
        }
        /* the angles at a checkpoint, once its instant is done (the closed loop's arrivals make some
         * instants more work than one call: nothing else happens until 0.25 TU later) */
        if (next < COUNT_OF(checkpoints) && now > TU(checkpoints[next]) && status != HUMANOID_WORK_LEFT) {
            print_angles(TU(checkpoints[next++]));
        }
    }
    print_angles(TU(UNTIL_TU));
    print_servo_moves();
    return 0;
}
