/* The real-time contract of a generated controller (the humanoid, generated/humanoid.h), on the host:
 * tick(now) in a timer-driven loop, refusals with a status that leave the run going, range checks.
 * tests/test_realtime_c.py builds it with the strict flags and the sanitizers. */
#include <stdio.h>
#include <string.h>

#define HUMANOID_IMPLEMENTATION
#include "humanoid.h"

#define TU(x) ((int64_t)(x) * HUMANOID_TICKS_PER_TU)

#include "check.h"

static char first_line[128];
static size_t first_length = 0;
static int lines = 0;
static void record(void *ctx, const char *text, uint32_t length) {
    (void)ctx;
    if (lines == 0 && first_length + length < sizeof first_line) {
        memcpy(first_line + first_length, text, length);
        first_length += length;
        first_line[first_length] = '\0';
    }
    lines += text[length - 1] == '\n';
}

static humanoid_state s;

/* the whole trace of a run, to compare two ways of running the same commands */
static char whole[1 << 16];
static size_t whole_length = 0;
static void record_whole(void *ctx, const char *text, uint32_t length) {
    (void)ctx;
    if (whole_length + length < sizeof whole) {
        memcpy(whole + whole_length, text, length);
        whole_length += length;
        whole[whole_length] = '\0';
    }
}

/* 24 commands for 22 axes, pushed at one instant (10 TU) into a controller already moving one joint */
static void push_burst(void) {
    static const uint8_t link[22] = {0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 4, 5, 5, 5, 6, 6, 6, 7, 7, 7, 8, 9};
    static const uint8_t axis[22] = {0, 1, 2, 0, 1, 2, 0, 1, 2, 2, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 2, 2};
    int i;
    for (i = 0; i < 24; i++) {
        humanoid_Command c = {link[i % 22], axis[i % 22], HUMANOID_Action_add, (int32_t)(TU(5) + TU(1) * i), (int32_t)TU(10),
                              (int32_t)TU(20)};
        CHECK(humanoid_push_pCommandsBuffer(&s, &c) == HUMANOID_OK);
    }
}

/* The burst's instants are more work than one tick does: they are spread over calls (tick says so with
 * HUMANOID_WORK_LEFT and the clock trails), and the trace is the one run_until writes in one go. */
static void check_spread_instants(void) {
    humanoid_Command first = {HUMANOID_Link_HN, HUMANOID_Axis_gamma, HUMANOID_Action_add, TU(5), 0, TU(20)};
    static char expected[sizeof whole];
    int64_t now, behind = 0;
    int left = 0;
    humanoid_init(&s);
    humanoid_set_trace(&s, record_whole, 0);
    CHECK(humanoid_push_pCommandsBuffer(&s, &first) == HUMANOID_OK);
    CHECK(humanoid_advance_to(&s, TU(10)) == HUMANOID_OK);
    push_burst();
    CHECK(humanoid_run_until(&s, TU(40)) == HUMANOID_OK);
    memcpy(expected, whole, whole_length + 1);
    whole_length = 0;
    humanoid_init(&s);
    humanoid_set_trace(&s, record_whole, 0);
    CHECK(humanoid_push_pCommandsBuffer(&s, &first) == HUMANOID_OK);
    for (now = 0; now <= TU(40); ++now) {
        int status = humanoid_tick(&s, now);
        CHECK(status == HUMANOID_OK || status == HUMANOID_WORK_LEFT);
        if (status == HUMANOID_WORK_LEFT) {
            left++;
            behind = now - s.now > behind ? now - s.now : behind;
        }
        if (now == TU(10)) {
            CHECK(status == HUMANOID_OK); /* the controller is idle before the burst: its clock is at 10 TU */
            push_burst();
        }
    }
    CHECK(left > 0 && behind > 1 && behind < TU(1)); /* spread over calls, and caught up long before 40 TU */
    CHECK(whole_length > 0 && strcmp(whole, expected) == 0);
}

static int64_t gamma_at(int64_t from, int64_t to) {
    for (int64_t now = from; now <= to; ++now) {
        CHECK(humanoid_tick(&s, now) >= 0); /* 0, or work left for the next call */
    }
    return humanoid_var(&s, HUMANOID_V_HN_dot_gamma);
}

int main(void) {
    humanoid_Command move = {HUMANOID_Link_HN, HUMANOID_Axis_gamma, HUMANOID_Action_add, TU(5), 0, TU(2)};
    int i, result = 0;

    /* an idle controller: a command pushed at 10 TU starts at 10 TU and moves over its 2 TU, not at once */
    humanoid_init(&s);
    humanoid_set_trace(&s, record, 0);
    CHECK(gamma_at(0, TU(10)) == 0 && lines == 0);
    CHECK(humanoid_push_pCommandsBuffer(&s, &move) == HUMANOID_OK);
    CHECK(gamma_at(TU(10) + 1, TU(11)) > 0 && humanoid_var(&s, HUMANOID_V_HN_dot_gamma) < TU(5));
    CHECK(strncmp(first_line, "10.000 start ", 13) == 0);
    CHECK(gamma_at(TU(11) + 1, TU(13)) == TU(5));
    CHECK(humanoid_tick(&s, TU(12)) == HUMANOID_ERR_PAST && humanoid_error(&s) == HUMANOID_OK);

    /* a full queue refuses with a status, the run goes on, and room says when it takes tokens again */
    humanoid_init(&s);
    CHECK(humanoid_room(&s, HUMANOID_P_pCommandsBuffer) == HUMANOID_CAPACITY_pCommandsBuffer);
    for (i = 0; i < (int)HUMANOID_CAPACITY_pCommandsBuffer + 1; i++) {
        result = humanoid_push_pCommandsBuffer(&s, &move);
    }
    CHECK(result == HUMANOID_ERR_FULL && humanoid_error(&s) == HUMANOID_OK);
    CHECK(humanoid_room(&s, HUMANOID_P_pCommandsBuffer) == 0u);
    CHECK(gamma_at(0, TU(3)) > 0 && humanoid_room(&s, HUMANOID_P_pCommandsBuffer) > 0u);
    CHECK(humanoid_push_pCommandsBuffer(&s, &move) == HUMANOID_OK);

    /* a field outside its declared range is refused, never run: enum members too */
    humanoid_init(&s);
    {
        humanoid_Command bad = move;
        bad.module = 12;
        CHECK(humanoid_push_pCommandsBuffer(&s, &bad) == HUMANOID_ERR_RANGE);
        bad = move;
        bad.axis = 7;
        CHECK(humanoid_push_pCommandsBuffer(&s, &bad) == HUMANOID_ERR_RANGE);
        bad = move;
        bad.action = 9;
        CHECK(humanoid_push_pCommandsBuffer(&s, &bad) == HUMANOID_ERR_RANGE);
        bad = move;
        bad.degrees = TU(361);
        CHECK(humanoid_push_pCommandsBuffer(&s, &bad) == HUMANOID_ERR_RANGE);
    }
    CHECK(humanoid_tokens(&s, HUMANOID_P_pCommandsBuffer) == 0u && humanoid_error(&s) == HUMANOID_OK);

    /* the inbox (an interrupt's way in): posts are refused with a status when it is full or a field is out of
     * range, tick takes them into the queue in order, and a letter for a full queue waits in the inbox */
    humanoid_init(&s);
    for (i = 0; i < (int)HUMANOID_INBOX; i++) {
        CHECK(humanoid_post_pCommandsBuffer(&s, &move) == HUMANOID_OK);
    }
    CHECK(humanoid_post_pCommandsBuffer(&s, &move) == HUMANOID_ERR_FULL);
    CHECK(humanoid_tokens(&s, HUMANOID_P_pCommandsBuffer) == 0u);
    CHECK(humanoid_tick(&s, 0) == HUMANOID_OK && s.inbox_head == s.inbox_tail);
    CHECK(humanoid_tokens(&s, HUMANOID_P_pCommandsBuffer) == HUMANOID_INBOX);
    {
        humanoid_Command bad = move;
        bad.axis = 7;
        CHECK(humanoid_post_pCommandsBuffer(&s, &bad) == HUMANOID_ERR_RANGE && s.inbox_head == s.inbox_tail);
    }
    humanoid_init(&s);
    for (i = 0; i < (int)HUMANOID_CAPACITY_pCommandsBuffer; i++) {
        CHECK(humanoid_push_pCommandsBuffer(&s, &move) == HUMANOID_OK);
    }
    CHECK(humanoid_post_pCommandsBuffer(&s, &move) == HUMANOID_OK);
    CHECK(humanoid_tick(&s, 0) == HUMANOID_OK && (uint8_t)(s.inbox_head - s.inbox_tail) == 1u);
    CHECK(gamma_at(1, TU(2)) > 0 && s.inbox_head == s.inbox_tail); /* taken once the dispatcher made room */

    check_spread_instants();

    return checks_passed();
}
