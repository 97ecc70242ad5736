/* pnc's C engine on its own: a hand-written model in the layout pnc's C back
 * end generates (configuration macros, tables, state struct, logic), the
 * engine included from pnc/runtime/, and checks of what the engine promises.
 * tests/test_runtime_c.py builds it with the strict flags and the sanitizers.
 *
 * The model: tProduce (ft 1) takes pIdle and gives back pIdle + pBuf; tConsume
 * (ft 0.5, a guard that counts its calls) takes pBuf; tWait takes pGo once the
 * clock reaches 1.25 (a guard on `now` with a wake-up); pCmd is a typed input
 * place of Cmd tokens that nothing reads.  Precision 3. */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef struct {
    uint8_t axis;
    int64_t degrees;
} tiny_Cmd;
/* the kept times: TINY_TIME_BITS 64 (the default) or 32 (tests/test_runtime_c.py builds both) */
#ifndef TINY_TIME_BITS
#define TINY_TIME_BITS 64
#endif
#if TINY_TIME_BITS == 32
typedef uint32_t tiny_when;
#else
typedef int64_t tiny_when;
#endif
typedef uint8_t tiny_count;
typedef struct tiny_state tiny_state;
struct tiny_state {
    int64_t now;
    tiny_count marking[4];
    int64_t vars[1];
    uint8_t candidates[1];
    uint8_t candidates_low;
    uint8_t busy[1];
    tiny_when flying_when[3];
    uint8_t flying_transition[3];
    uint8_t flying_first, flying;
    tiny_when wake[1];
    tiny_when wake_first;
    uint8_t next_cell[2];
    uint8_t queue_head[1], queue_tail[1];
    uint8_t free_cell[1];
    tiny_Cmd pool_Cmd[2];
    tiny_Cmd slot_Cmd[1];
    uint8_t found[1];
    int16_t error;
    int16_t error_arg;
    uint8_t error_transition, current;
    bool dead;
    uint8_t instant;
    uint32_t instant_events;
#if TINY_TIME_BITS == 32
    int64_t dead_at;
#endif
    uint8_t journal_count;
    uint8_t journal_var[1];
    int64_t journal_old[1];
    void (*write)(void *ctx, const char *text, uint32_t length);
    void *write_ctx;
    void (*callback)(void *ctx, tiny_state *s, int transition);
    void *callback_ctx;
};

/* the configuration macros (PNC(name) and the PNC_* the engine reads), written from their declaration in
 * pnc/backends/c_engine.py by tests/test_runtime_c.py, where TINY_CONFIG holds this model's values */
#include "engine_test_config.h"
#include "pnc_engine.h"

/* places: 0 pIdle, 1 pBuf, 2 pGo, 3 pCmd (typed); transitions: 0 tProduce, 1 tConsume, 2 tWait */
/* arcs by shape: tProduce has its own (pIdle -> pIdle + pBuf); tConsume and tWait share one (a single input
 * arc), counted from their bases pBuf and pGo */
static const uint8_t tiny_arc_shape[3] = {0, 1, 1};
static const uint8_t tiny_arc_base[3] = {0, 1, 2};
static const uint8_t tiny_arc_first[3] = {0, 3, 4};
static const uint8_t tiny_arc_inputs[2] = {1, 1};
static const uint8_t tiny_arc_inhibitors[2] = {0, 0};
static const uint8_t tiny_arc_place[4] = {0, 0, 1, 0};
static const uint8_t tiny_arc_extra[4] = {0xFF, 0xFF, 0xFF, 0xFF};
/* readers by pattern: places 0..2 are each read by the transition of their rank (pattern {0}, base = the
 * rank), pCmd and the variable by none */
static const uint8_t tiny_place_readers_of[4] = {0, 0, 0, 1};
static const uint8_t tiny_place_readers_base[4] = {0, 1, 2, 0};
static const uint8_t tiny_place_readers_first[3] = {0, 1, 1};
static const uint8_t tiny_place_readers[1] = {0};
static const uint8_t tiny_var_readers_of[1] = {0};
static const uint8_t tiny_var_readers_base[1] = {0};
static const uint8_t tiny_var_readers_first[2] = {0, 0};
static const uint8_t tiny_var_readers[1] = {0};
static const uint8_t tiny_m0[4] = {1, 0, 1, 0};
static const uint8_t tiny_inputs[1] = {3};
static const uint8_t tiny_place_queue[4] = {0xFF, 0xFF, 0xFF, 0};
static const uint8_t tiny_typed_record[1] = {0};
static const uint32_t tiny_queue_capacity[1] = {2};
static const uint16_t tiny_record_size[1] = {(uint16_t)sizeof(tiny_Cmd)};
static const uint8_t tiny_record_first_cell[2] = {0, 2};
static const uint8_t tiny_clock_transitions[1] = {2};
static const uint8_t tiny_clock_of[3] = {0xFF, 0xFF, 0};

static unsigned char *tiny_cell_bytes(tiny_state *s, int record, unsigned cell) {
    (void)record;
    return (unsigned char *)&s->pool_Cmd[cell];
}
static unsigned char *tiny_slot_bytes(tiny_state *s, int record, unsigned slot) {
    (void)record;
    return (unsigned char *)&s->slot_Cmd[slot];
}
int64_t tiny_var(const tiny_state *s, int var) {
    return var == 0 ? s->vars[0] : 0;
}
static void tiny_init_variables(tiny_state *s) {
    (void)s;
}
#if PNC_TRACE
static const char *const tiny_names[] = {"", "pIdle", "pBuf", "pGo", "pCmd", "tProduce", "tConsume", "tWait", "v"};
const char *tiny_place_name(int place) {
    return tiny_names[place >= 0 && place < 4 ? place + 1 : 0];
}
const char *tiny_transition_name(int transition) {
    return tiny_names[transition >= 0 && transition < 3 ? transition + 5 : 0];
}
const char *tiny_var_name(int var) {
    return tiny_names[var == 0 ? 8 : 0];
}
static const char *tiny_warn_message(int message) {
    (void)message;
    return "";
}
static const char *tiny_fail_message(int message) {
    (void)message;
    return "";
}
static const uint8_t tiny_var_kind[1] = {0};
static const uint8_t tiny_var_enum[1] = {0};
static uint32_t tiny_enum_text(char *buf, int enum_id, int member) {
    (void)buf, (void)enum_id, (void)member;
    return 0;
}
#endif

static bool tiny_logic_try(tiny_state *s, int t);
static int64_t tiny_logic_wake(tiny_state *s, int t);
static int64_t tiny_logic_start(tiny_state *s, int t);
static void tiny_logic_complete(tiny_state *s, int t);
static void tiny_init_tokens(tiny_state *s);

#include "pnc_engine.c"

static int consume_checks = 0, wait_checks = 0;

static bool tiny_logic_try(tiny_state *s, int t) {
    if (t == 1) {
        consume_checks++;
        return true;
    }
    if (t == 2) {
        wait_checks++;
        return s->now >= 1250;
    }
    return true;
}
static int64_t tiny_logic_wake(tiny_state *s, int t) {
    (void)t;
    return tiny_wake_cmp(0, 1250, s->now);
}
static int64_t tiny_logic_start(tiny_state *s, int t) {
    (void)s;
    return t == 0 ? 1000 : t == 1 ? 500 : 0;
}
static void tiny_logic_complete(tiny_state *s, int t) {
    (void)s, (void)t;
}
static void tiny_init_tokens(tiny_state *s) {
    (void)s;
}

/* ---- the checks ---- */

static char trace[4096];
static size_t trace_length = 0;
static void record(void *ctx, const char *text, uint32_t length) {
    (void)ctx;
    memcpy(trace + trace_length, text, length);
    trace_length += length;
    trace[trace_length] = '\0';
}

#include "check.h"

static int completions = 0;
static void completed(void *ctx, tiny_state *s, int transition) {
    (void)ctx, (void)s;
    completions += transition == 1;
}

/* tick(now) until the controller has done every instant before now (each call does PNC_TICK_WORK at most) */
static int tick_through(tiny_state *s, int64_t now) {
    int result;
    do {
        result = tiny_tick(s, now);
    } while (result == PNC_WORK_LEFT);
    return result;
}

int main(void) {
    static tiny_state s;
    tiny_Cmd cmd = {1, 2500};

    /* the timed semantics, event by event, with the firings in flight at the stop */
    tiny_init(&s);
    tiny_set_trace(&s, record, NULL);
    tiny_on_complete(&s, completed, NULL);
    CHECK(tiny_run_until(&s, 2600) == 0);
    tiny_finish(&s, 2600);
    CHECK(strcmp(trace,
                 "0.000 start tProduce\n1.000 complete tProduce\n1.000 start tProduce\n1.000 start tConsume\n"
                 "1.250 start tWait\n1.250 complete tWait\n1.500 complete tConsume\n2.000 complete tProduce\n"
                 "2.000 start tProduce\n2.000 start tConsume\n2.500 complete tConsume\n2.600 end stop\n"
                 "2.600 marking firing tProduce@3.000\n") == 0);
    CHECK(completions == 2);
    /* tConsume's guard runs when pBuf changes, never at 1.25 or 1.5 */
    CHECK(consume_checks == 2);
    /* tWait's guard runs at 0 (wake-up 1.25) and at 1.25; not at 1, an instant before its wake-up: time
     * alone cannot let it start before 1.25, and nothing else it reads changed */
    CHECK(wait_checks == 2);
    CHECK(tiny_end_reason(&s) == PNC_END_STOP);

    /* a dead run with an empty input place is quiescent; a token left in it makes it a deadlock */
    tiny_init(&s);
    s.marking[0] = 0; /* no producer */
    CHECK(tiny_run_until(&s, 5000) == 0 && tiny_end_reason(&s) == PNC_END_QUIESCENT);
    CHECK(tiny_push(&s, 3, &cmd) == PNC_OK && tiny_push(&s, 3, &cmd) == PNC_OK);
    CHECK(tiny_run_until(&s, 5000) == 0 && tiny_end_reason(&s) == PNC_END_DEADLOCK && tiny_tokens(&s, 3) == 2u);

    /* a full queue refuses the token with a status, and the run goes on */
    CHECK(tiny_room(&s, 3) == 0u && tiny_room(&s, 9) == 0u);
    CHECK(tiny_push(&s, 3, &cmd) == PNC_ERR_FULL && tiny_error(&s) == 0 && tiny_tokens(&s, 3) == 2u);
    trace_length = 0;
    tiny_set_trace(&s, record, NULL);
    tiny_finish(&s, 5000);
    CHECK(strstr(trace, "end deadlock\n") != NULL);

    /* tick(now): the instants before now, then the clock held at now, so a token pushed between two
     * calls arrives at the earlier one, and an idle controller does not run ahead of the clock */
    tiny_init(&s);
    s.marking[0] = 0;
    CHECK(tiny_room(&s, 3) == 2u && tiny_room(&s, 1) == 255u);
    CHECK(tiny_tick(&s, 0) == 0);
    /* tWait's guard polls the clock: 7000 instants are more than one call's work (PNC_TICK_WORK), so the
     * call stops with work left and the controller's clock behind; the next calls go on from there */
    CHECK(tiny_tick(&s, 7000) == PNC_WORK_LEFT && s.now < 7000 && tiny_error(&s) == 0);
    CHECK(tick_through(&s, 7000) == 0 && s.now == 7000 && tiny_end_reason(&s) == PNC_END_QUIESCENT);
    trace_length = 0;
    tiny_set_trace(&s, record, NULL);
    CHECK(tiny_add_tokens(&s, 1, 1) == PNC_OK);
    CHECK(tick_through(&s, 7001) == 0 && strcmp(trace, "7.000 start tConsume\n") == 0);
    CHECK(tick_through(&s, 7500) == 0 && strcmp(trace, "7.000 start tConsume\n") == 0);
    CHECK(tick_through(&s, 7501) == 0 && strcmp(trace, "7.000 start tConsume\n7.500 complete tConsume\n") == 0);
    CHECK(tiny_tick(&s, 7000) == PNC_ERR_PAST && tiny_error(&s) == 0);
    trace_length = 0;
    tiny_finish(&s, 9000);
    CHECK(strcmp(trace, "7.500 end quiescent\n7.500 marking\n") == 0); /* where it went quiet, not the clock */

    /* bad places and counts are refused with a code, never an out-of-bounds write */
    CHECK(tiny_add_tokens(&s, 9, 1) == PNC_ERR_BAD_PLACE && tiny_add_tokens(&s, 3, 1) == PNC_ERR_BAD_PLACE);
    CHECK(tiny_tokens(&s, -1) == 0u && tiny_var(&s, 5) == 0);

    /* checked arithmetic: an overflow is the run's error, the result 0 */
    tiny_init(&s);
    CHECK(tiny_mul(&s, INT64_MAX, 2) == 0 && s.error == PNC_ERR_OVERFLOW);
    tiny_init(&s);
    CHECK(tiny_fdiv(&s, 1, 0) == 0 && s.error == PNC_ERR_DIV_ZERO);
    tiny_init(&s);
    CHECK(tiny_fmul(&s, -7500, 2500) == -18750 && tiny_div(&s, -7, 2) == -3 && tiny_mod(&s, -7, 2) == -1);

    return checks_passed();
}
