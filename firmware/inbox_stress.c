/* The inbox under random interrupts, on the Cortex-M3 (QEMU): `make -C firmware run-stress`.
 *
 * SysTick fires at random intervals (its reload value is drawn anew in every interrupt) and its
 * handler posts a random command through humanoid_post_pCommandsBuffer, the one call an
 * interrupt may make (docs/firmware.md); one interrupt in 32 posts a burst of 12, more than the
 * inbox holds.  One command in eight has a field outside its range
 * (an enum beyond its members, degrees beyond 360).  Meanwhile the main loop calls
 * humanoid_tick(now) once per tick, as a timer-driven firmware does, and checks after every
 * call that the token queues are intact: each typed place's list is as long as its marking,
 * and the free list and the lists hold every cell of the pool once.
 *
 * After STRESS_PUSHES interrupts it stops the timer, lets the controller run until it is quiet
 * and checks the books: every post was either taken or refused with a status (the ring full, a
 * field out of range), every command taken was consumed by exactly one dispatcher (or the
 * rejecting transition), and nothing is left in any queue.  It prints one line of counts and
 * `ok`, and exits 0; or names what broke and exits 1. */

#define HUMANOID_IMPLEMENTATION
#include "humanoid.h"

#include "console.h"

#ifndef STRESS_PUSHES
#define STRESS_PUSHES 10000u
#endif

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static humanoid_state robot;
/* written by the interrupt only, read by the main loop once the timer is off */
static volatile uint32_t posted, taken, full, out_of_range, other;
static uint32_t seed = 0x2545F491u; /* the interrupt's own random stream */
static uint32_t consumed;           /* commands the dispatchers took (the main loop's callback) */

static uint32_t next_random(void)
{
    seed ^= seed << 13;
    seed ^= seed >> 17;
    seed ^= seed << 5;
    return seed;
}

static humanoid_Command random_command(void)
{
    uint32_t r = next_random();
    humanoid_Command c;
    c.module = (uint8_t)(r % 10u);
    c.axis = (uint8_t)((r >> 4) % 3u);
    c.action = (uint8_t)((r >> 6) & 1u);
    c.degrees = (int32_t)((r >> 8) % 4001u) - 2000;          /* -2 .. 2 degrees */
    c.start_at = 0;
    c.duration = (int32_t)((r >> 20) % 1001u);               /* 0 .. 1 TU */
    switch ((r >> 29) & 7u) {                                /* one in eight out of range */
    case 0:
        if (((r >> 3) & 1u) != 0u) {
            c.module = (uint8_t)(10u + (r & 3u));
        } else {
            c.degrees = 361000;
        }
        break;
    default:
        break;
    }
    return c;
}

void systick_handler(void)
{
    /* one interrupt in 32 posts a burst of 12, more than the inbox holds: some are refused as full
     * however fast the main loop drains it */
    unsigned burst = next_random() % 32u == 0u ? 12u : 1u;
    while (burst-- > 0u && posted < STRESS_PUSHES) {
        humanoid_Command c = random_command();
        int status = humanoid_post_pCommandsBuffer(&robot, &c);
        if (status == HUMANOID_OK) {
            taken = taken + 1u;
        } else if (status == HUMANOID_ERR_FULL) {
            full = full + 1u;
        } else if (status == HUMANOID_ERR_RANGE) {
            out_of_range = out_of_range + 1u;
        } else {
            other = other + 1u;
        }
        posted = posted + 1u;
    }
    SYST_RVR = 300u + next_random() % 6000u; /* the next interrupt, 300 to 6300 cycles on */
}

static void count_consumed(void *context, humanoid_state *s, int transition)
{
    (void)context;
    (void)s;
    switch (transition) {
    case HUMANOID_T_tRejectCommand:
    case HUMANOID_T_tHNdispatcher:
    case HUMANOID_T_tLAdispatcher:
    case HUMANOID_T_tRAdispatcher:
    case HUMANOID_T_tLFdispatcher:
    case HUMANOID_T_tRFdispatcher:
    case HUMANOID_T_tTRdispatcher:
    case HUMANOID_T_tLTdispatcher:
    case HUMANOID_T_tRTdispatcher:
    case HUMANOID_T_tLLdispatcher:
    case HUMANOID_T_tRLdispatcher:
        ++consumed;
        break;
    default:
        break;
    }
}

#define NO_CELL ((__typeof__(robot.next_cell[0]))~0u)
#define POOL ((unsigned)(sizeof robot.next_cell / sizeof robot.next_cell[0]))

/* the queues' lists: each as long as its place's marking, every cell of the pool in one list once */
static int queues_intact(void)
{
    static uint8_t seen[POOL];
    unsigned cells = 0, p, i;
    for (i = 0; i < POOL; i++) {
        seen[i] = 0;
    }
    for (p = 0; p < HUMANOID_PLACE_COUNT; p++) {
        unsigned q = humanoid_place_queue[p], length = 0;
        __typeof__(robot.next_cell[0]) cell;
        if (q == 0xFFu) {
            continue;
        }
        for (cell = robot.queue_head[q]; cell != NO_CELL; cell = robot.next_cell[cell]) {
            if (cell >= POOL || seen[cell]++ != 0u) {
                return 0;
            }
            length++;
        }
        if (length != humanoid_tokens(&robot, (int)p)) {
            return 0;
        }
        cells += length;
    }
    for (__typeof__(robot.next_cell[0]) cell = robot.free_cell[0]; cell != NO_CELL; cell = robot.next_cell[cell]) {
        if (cell >= POOL || seen[cell]++ != 0u) {
            return 0;
        }
        cells++;
    }
    return cells == POOL;
}

static void write_count(const char *name, uint32_t value)
{
    console_write(name);
    console_write_decimal(value, 1);
}

static int fail(const char *what)
{
    console_write("inbox stress: ");
    console_write(what);
    console_write("\n");
    return 1;
}

int main(void)
{
    int64_t now = 0;
    int64_t quiet_since = -1;
    humanoid_init(&robot);
    humanoid_on_complete(&robot, count_consumed, 0);
    SYST_RVR = 1000u;
    SYST_CVR = 0u;
    SYST_CSR = 7u; /* the processor clock, the interrupt on, counting */
    for (;;) {
        int status = humanoid_tick(&robot, ++now);
        if (status < 0) { /* 0, or HUMANOID_WORK_LEFT: the next call goes on */
            return fail("tick returned an error");
        }
        if (!queues_intact()) {
            return fail("a queue's list does not match its marking (corrupted)");
        }
        if (posted < STRESS_PUSHES) {
            continue;
        }
        SYST_CSR = 0u; /* every interrupt has run */
        if (robot.inbox_head != robot.inbox_tail || humanoid_end_reason(&robot) == HUMANOID_END_STOP) {
            quiet_since = -1;
            continue;
        }
        if (quiet_since < 0) {
            quiet_since = now;
        }
        if (now - quiet_since > 2) {
            break;
        }
    }
    write_count("posted=", posted);
    write_count(" taken=", taken);
    write_count(" refused_full=", full);
    write_count(" refused_range=", out_of_range);
    write_count(" consumed=", consumed);
    write_count(" ticks=", (uint32_t)now);
    console_write("\n");
    if (other != 0u || posted != taken + full + out_of_range) {
        return fail("a post was neither taken nor refused with a status");
    }
    if (consumed != taken) {
        return fail("the commands taken were not each consumed once");
    }
    for (int p = 0; p < HUMANOID_PLACE_COUNT; p++) {
        if (humanoid_place_queue[p] != 0xFFu && humanoid_tokens(&robot, p) != 0u) {
            return fail("a command was left in a queue");
        }
    }
    console_write("ok\n");
    return 0;
}
