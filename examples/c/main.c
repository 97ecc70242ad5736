/* Drive the compiled humanoid controller from C.
 *
 * generated/humanoid.h is what `pnc compile models/humanoid -o generated`
 * writes: the whole controller in one C99 header, with a caller-owned state
 * struct, no heap and no stdio.  This program pushes the paper's four sample
 * commands (figure 5), advances the controller's clock in steps and prints
 * the joint angles that are not at 0 after each step.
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

/* Figure 5: module, axis, action, degrees, start_at, duration.  Fixed-point
 * fields are scaled integers, like every time (3 decimals: 5.0 is 5000). */
static const humanoid_Command figure5[] = {
    {HUMANOID_Link_HN, HUMANOID_Axis_gamma, HUMANOID_Action_add, TU(5), TU(0), TU(60)},
    {HUMANOID_Link_TR, HUMANOID_Axis_beta, HUMANOID_Action_x_goto, TU(-40), TU(60), TU(60)},
    {HUMANOID_Link_HN, HUMANOID_Axis_alpha, HUMANOID_Action_x_goto, TU(30), TU(120), TU(60)},
    {HUMANOID_Link_HN, HUMANOID_Axis_alpha, HUMANOID_Action_x_goto, TU(-30), TU(180), TU(60)},
};
#define FIGURE5_COUNT (sizeof figure5 / sizeof figure5[0])

/* The 22 joint angles, by the ids the header defines for the model's
 * variables (`HN.alpha` is HUMANOID_V_HN_dot_alpha). */
static const int angles[] = {
    HUMANOID_V_HN_dot_alpha, HUMANOID_V_HN_dot_beta, HUMANOID_V_HN_dot_gamma,
    HUMANOID_V_LA_dot_alpha, HUMANOID_V_LA_dot_beta, HUMANOID_V_LA_dot_gamma,
    HUMANOID_V_RA_dot_alpha, HUMANOID_V_RA_dot_beta, HUMANOID_V_RA_dot_gamma,
    HUMANOID_V_LF_dot_gamma, HUMANOID_V_RF_dot_gamma,
    HUMANOID_V_TR_dot_alpha, HUMANOID_V_TR_dot_beta, HUMANOID_V_TR_dot_gamma,
    HUMANOID_V_LT_dot_alpha, HUMANOID_V_LT_dot_beta, HUMANOID_V_LT_dot_gamma,
    HUMANOID_V_RT_dot_alpha, HUMANOID_V_RT_dot_beta, HUMANOID_V_RT_dot_gamma,
    HUMANOID_V_LL_dot_gamma, HUMANOID_V_RL_dot_gamma,
};
#define ANGLE_COUNT (sizeof angles / sizeof angles[0])

/* Print the moments when each command should have finished, and the end. */
static const int checkpoints[] = {60, 120, 180, 240, 440};
#define CHECKPOINT_COUNT (sizeof checkpoints / sizeof checkpoints[0])

static humanoid_state robot; /* static: in .bss, not on the stack */

/* Unsigned decimal, no stdio (the board has none). */
static void write_number(unsigned value)
{
    char digits[12];
    int n = 0;
    do {
        digits[n++] = (char)('0' + value % 10u);
        value /= 10u;
    } while (value != 0u);
    char text[12];
    for (int i = 0; i < n; ++i) {
        text[i] = digits[n - 1 - i];
    }
    text[n] = '\0';
    console_write(text);
}

/* One line: `at t=60: HN.gamma=5.000` (angles at 0 are left out). */
static void print_angles(int time)
{
    console_write("at t=");
    write_number((unsigned)time);
    console_write(":");
    for (unsigned i = 0; i < ANGLE_COUNT; ++i) {
        if (humanoid_var(&robot, angles[i]) != 0) {
            char value[32];
            humanoid_format_var(&robot, angles[i], value, sizeof value);
            console_write(" ");
            console_write(humanoid_var_names[angles[i]]);
            console_write("=");
            console_write(value);
        }
    }
    console_write("\n");
}

int main(void)
{
    humanoid_init(&robot);
    for (unsigned i = 0; i < FIGURE5_COUNT; ++i) {
        if (humanoid_push_pCommandsBuffer(&robot, &figure5[i]) != HUMANOID_OK) {
            console_write("the command queue is full\n");
            return 1;
        }
    }
    for (unsigned i = 0; i < CHECKPOINT_COUNT; ++i) {
        /* run_until(T) handles every event before T (like STOP_AT, nothing
         * happens at T itself): one tick more includes the moves at T. */
        int status = humanoid_run_until(&robot, TU(checkpoints[i]) + 1);
        if (status != HUMANOID_OK) {
            console_write("the controller stopped with an error\n");
            return 1;
        }
        print_angles(checkpoints[i]);
    }
    return 0;
}
