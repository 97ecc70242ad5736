/* pnc_engine.c: pnc's C engine, the timed semantics of docs/semantics.md over one model's tables.
 *
 * C99, <stdint.h> and <stdbool.h> only: no heap, no recursion, no floating
 * point, no stdio.  The generated header `<model>.h` contains this file
 * verbatim in its implementation part, after the model's configuration
 * macros, tables, state struct and the prototypes of its logic; PNC(name)
 * is `<model>_name`, so two models can live in one program.  docs/ir.md
 * describes the tables; tests/test_runtime_c.py tests this file on its own.
 *
 * Event-driven (docs/ir.md, "The engine"):
 * - a candidate bit per transition, in scan order (priority, then index),
 *   says that its start condition may have changed since it was last found
 *   false.  A change of a place's marking or of a variable marks only the
 *   transitions that read it (the `readers` tables); the transition to start
 *   is the first candidate that can start.
 * - the firings in flight wait in a ring sorted by (completion, start order);
 * - a transition held back by a guard on the clock stores its wake-up tick;
 *   the clock jumps to the earliest completion or wake-up.
 * Work per event: its arcs and logic, one bit per transition it marks, and
 * the start conditions of those candidates; inserting a firing moves at most
 * the firings in flight that complete later (the header states the bounds).
 *
 * Under GPenSIM's rules (PNC_GPENSIM, docs/gpensim.md "Run-time rules") a run
 * is GPenSIM v10's loop instead: see "GPenSIM's loop" below.  Its clock is an
 * IEEE-754 double, as GPenSIM's is, held as its bits and added in integer
 * arithmetic (still no floating point).
 */

#ifndef PNC_GPENSIM
#define PNC_GPENSIM 0
#endif
#ifndef PNC_RANDOM
#define PNC_RANDOM 0
#endif
#ifndef PNC_ARRAYS
#define PNC_ARRAYS 0
#endif

/* ---- errors: the first one ends the run ---- */

static inline void PNC(fail)(PNC(state) *s, int code, int arg) {
    if (s->error == 0) {
        s->error = (int16_t)code;
        s->error_arg = (int16_t)arg;
        s->error_transition = s->current;
    }
}

/* ---- checked int64 arithmetic (pnc.model.evaluate); after an error the result is 0 ---- */

/* add and sub compute in uint64_t, where wrapping is defined, and overflowed when the result's sign is
 * wrong (operands of one sign, a sum of the other; operands of different signs, a difference with b's):
 * the comparisons `a > INT64_MAX - b` they replace made avr-gcc assume "no signed overflow" wherever a
 * constant b was inlined, and -Wstrict-overflow (in -Wall at -Os) fails the build */
static inline int64_t PNC(add)(PNC(state) *s, int64_t a, int64_t b) {
    uint64_t sum = (uint64_t)a + (uint64_t)b;
    if ((((uint64_t)a ^ sum) & ((uint64_t)b ^ sum)) >> 63 != 0u) {
        PNC(fail)(s, PNC_ERR_OVERFLOW, 0);
        return 0;
    }
    return a + b;
}

static inline int64_t PNC(sub)(PNC(state) *s, int64_t a, int64_t b) {
    uint64_t difference = (uint64_t)a - (uint64_t)b;
    if ((((uint64_t)a ^ (uint64_t)b) & ((uint64_t)a ^ difference)) >> 63 != 0u) {
        PNC(fail)(s, PNC_ERR_OVERFLOW, 0);
        return 0;
    }
    return a - b;
}

static inline int64_t PNC(mul)(PNC(state) *s, int64_t a, int64_t b) {
    bool overflow;
    if (a > 0) {
        overflow = b > 0 ? a > INT64_MAX / b : b < INT64_MIN / a;
    } else {
        overflow = b > 0 ? a < INT64_MIN / b : (a != 0 && b < INT64_MAX / a);
    }
    if (overflow) {
        PNC(fail)(s, PNC_ERR_OVERFLOW, 0);
        return 0;
    }
    return a * b;
}

static inline int64_t PNC(div)(PNC(state) *s, int64_t a, int64_t b) {
    if (b == 0) {
        PNC(fail)(s, PNC_ERR_DIV_ZERO, 0);
        return 0;
    }
    if (a == INT64_MIN && b == -1) {
        PNC(fail)(s, PNC_ERR_OVERFLOW, 0);
        return 0;
    }
    return a / b;
}

/* trunc(a / b) for |a| < 2^47 and 0 < |b| < 2^15, as the generated logic proves them: the magnitude's
 * upper 32 bits, then the remainder with the lower 16, each a 32-bit division.  A 64-bit division is a
 * library loop of 64 steps on an 8-bit AVR; this is two of 32. */
static inline int64_t PNC(div_narrow)(int64_t a, int32_t b) {
    uint64_t magnitude = a < 0 ? (uint64_t)(-a) : (uint64_t)a;
    uint32_t divisor = b < 0 ? (uint32_t)(-b) : (uint32_t)b;
    uint32_t upper = (uint32_t)(magnitude >> 16);
    uint32_t lower = ((upper % divisor) << 16) | (uint32_t)(magnitude & 0xFFFFu);
    uint64_t quotient = ((uint64_t)(upper / divisor) << 16) | (uint64_t)(lower / divisor);
    return (a < 0) != (b < 0) ? -(int64_t)quotient : (int64_t)quotient;
}

static inline int64_t PNC(mod)(PNC(state) *s, int64_t a, int64_t b) {
    if (b == 0) {
        PNC(fail)(s, PNC_ERR_DIV_ZERO, 0);
        return 0;
    }
    return b == -1 ? 0 : a % b;
}

static inline int64_t PNC(neg)(PNC(state) *s, int64_t a) {
    if (a == INT64_MIN) {
        PNC(fail)(s, PNC_ERR_OVERFLOW, 0);
        return 0;
    }
    return -a;
}

static inline int64_t PNC(abs)(PNC(state) *s, int64_t a) {
    return a < 0 ? PNC(neg)(s, a) : a;
}

/* fixed a*b: the exact product must fit int64, then truncate toward zero */
static inline int64_t PNC(fmul)(PNC(state) *s, int64_t a, int64_t b) {
    int64_t product = PNC(mul)(s, a, b);
    return s->error ? 0 : PNC(div)(s, product, PNC_TICKS_PER_TU);
}

static inline int64_t PNC(fdiv)(PNC(state) *s, int64_t a, int64_t b) {
    int64_t scaled;
    if (b == 0) {
        PNC(fail)(s, PNC_ERR_DIV_ZERO, 0);
        return 0;
    }
    scaled = PNC(mul)(s, a, PNC_TICKS_PER_TU);
    return s->error ? 0 : PNC(div)(s, scaled, b);
}

static inline int64_t PNC(min)(int64_t a, int64_t b) {
    return a < b ? a : b;
}

static inline int64_t PNC(max)(int64_t a, int64_t b) {
    return a > b ? a : b;
}

static inline int64_t PNC(clamp)(int64_t x, int64_t lo, int64_t hi) {
    return PNC(max)(lo, PNC(min)(x, hi));
}

#if PNC_RANDOM
/* ---- random draws (pnc.model.draws, bit for bit; docs/semantics.md, "Random draws") ----
 * A draw is a function of (seed, transition, its firing count, the draw's site, a word number), never
 * the next number of a sequence: the order in which anything is evaluated does not matter.  Integers
 * only (64-bit multiplications, no division but one modulo): the same values on an AVR as on a PC. */

static inline uint64_t PNC(mix64)(uint64_t z) { /* SplitMix64's finaliser */
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

/* the word of a key (pnc.model.draws.word): the seed mixed with the key's five words in turn */
static inline uint64_t PNC(mix_key)(uint64_t seed, const uint64_t key[5]) {
    uint64_t z = seed;
    unsigned i;
    for (i = 0; i < 5u; i++) {
        z = PNC(mix64)(z + UINT64_C(0x9E3779B97F4A7C15) * (key[i] + 1u));
    }
    return z;
}

/* word j of draw `site` of the transition under way (s->current); `moment` 1 in a guard: drawn again at
 * every instant (GPenSIM's rules: every loop) */
static inline uint64_t PNC(word)(const PNC(state) *s, unsigned site, unsigned moment, unsigned j) {
    uint64_t key[5];
    key[0] = (uint64_t)s->current;
    key[1] = (uint64_t)s->started[s->current];
#if PNC_GPENSIM
    key[2] = moment != 0u ? (uint64_t)s->loops + 1u : 0u;
#else
    key[2] = moment != 0u ? (uint64_t)s->now + 1u : 0u;
#endif
    key[3] = (uint64_t)site;
    key[4] = (uint64_t)j;
    return PNC(mix_key)(s->seed, key);
}

/* floor(a * b / 2^32) in 32-bit halves (no 128-bit integer); at or above 2^63 it is an overflow */
static inline int64_t PNC(mul_q32)(PNC(state) *s, uint64_t a, uint64_t b) {
    const uint64_t limit = (uint64_t)INT64_MAX, low32 = UINT64_C(0xFFFFFFFF);
    uint64_t a1 = a >> 32, a0 = a & low32, b1 = b >> 32, b0 = b & low32;
    uint64_t high = a1 * b1, parts[3], sum;
    unsigned i;
    if (high > (limit >> 32)) {
        PNC(fail)(s, PNC_ERR_OVERFLOW, 0);
        return 0;
    }
    sum = high << 32;
    parts[0] = a1 * b0;
    parts[1] = a0 * b1;
    parts[2] = (a0 * b0) >> 32;
    for (i = 0; i < 3u; i++) {
        if (parts[i] > limit - sum) {
            PNC(fail)(s, PNC_ERR_OVERFLOW, 0);
            return 0;
        }
        sum += parts[i];
    }
    return (int64_t)sum;
}

/* -log2(u / 2^53) with 32 fraction bits (truncated), u in [1, 2^53]: the bits of log2 by repeated squaring */
static inline uint64_t PNC(neg_log2_q32)(uint64_t u) {
    unsigned k = 0, i;
    uint64_t x;
    uint32_t fraction = 0;
    while (k < 63u && (u >> (k + 1u)) != 0u) {
        k++;
    }
    x = k <= 31u ? u << (31u - k) : u >> (k - 31u); /* u / 2^k in Q31: [2^31, 2^32) */
    for (i = 0; i < 32u; i++) {
        x = (x * x) >> 31;
        fraction <<= 1;
        if (x >= (UINT64_C(1) << 32)) {
            x >>= 1;
            fraction |= 1u;
        }
    }
    return (UINT64_C(53) << 32) - (((uint64_t)k << 32) + fraction);
}

/* The distributions on their words w (one, or three for normrnd), raw arguments and raw results. */

/* randi(lo, hi), and unifrnd on raw fixed values: lo + w mod (hi - lo + 1) */
static inline int64_t PNC(randi_of)(PNC(state) *s, uint64_t w, int64_t lo, int64_t hi) {
    uint64_t span;
    if (lo > hi) {
        PNC(fail)(s, PNC_ERR_RANDOM, 0);
        return 0;
    }
    span = (uint64_t)hi - (uint64_t)lo;
    if (span > (uint64_t)INT64_MAX) {
        PNC(fail)(s, PNC_ERR_OVERFLOW, 0);
        return 0;
    }
    return (int64_t)((uint64_t)lo + w % (span + 1u));
}

/* normrnd(mu, sigma): Irwin-Hall, twelve 16-bit uniforms (the quarters of three words) */
static inline int64_t PNC(normrnd_of)(PNC(state) *s, const uint64_t w[3], int64_t mu, int64_t sigma) {
    int64_t total = 0, product;
    unsigned j, q;
    if (sigma < 0) {
        PNC(fail)(s, PNC_ERR_RANDOM, 0);
        return 0;
    }
    for (j = 0; j < 3u; j++) {
        for (q = 0; q < 4u; q++) {
            total += (int64_t)((w[j] >> (16u * q)) & 0xFFFFu);
        }
    }
    product = PNC(mul)(s, sigma, total - INT64_C(393210));
    if (s->error) {
        return 0;
    }
    product = PNC(div)(s, product, INT64_C(65535));
    return s->error ? 0 : PNC(add)(s, mu, product);
}

/* exprnd(mu): floor(mu * E / 2^32), E = -ln U in Q32 = -log2 U times ln 2 (2977044471 / 2^32) */
static inline int64_t PNC(exprnd_of)(PNC(state) *s, uint64_t w, int64_t mu) {
    int64_t e;
    if (mu < 0) {
        PNC(fail)(s, PNC_ERR_RANDOM, 0);
        return 0;
    }
    e = PNC(mul_q32)(s, PNC(neg_log2_q32)((w >> 11) + 1u), UINT64_C(2977044471));
    return s->error ? 0 : PNC(mul_q32)(s, (uint64_t)mu, (uint64_t)e);
}

/* The draws of a transition's logic: the words of its firing (or, in a guard, of the moment) */
static inline int64_t PNC(randi)(PNC(state) *s, unsigned site, unsigned moment, int64_t lo, int64_t hi) {
    return PNC(randi_of)(s, PNC(word)(s, site, moment, 0u), lo, hi);
}

static inline int64_t PNC(unifrnd)(PNC(state) *s, unsigned site, unsigned moment, int64_t a, int64_t b) {
    return PNC(randi)(s, site, moment, a, b);
}

/* rand(): [0, 1) on the grid of the precision */
static inline int64_t PNC(rand)(PNC(state) *s, unsigned site, unsigned moment) {
    return (int64_t)(PNC(word)(s, site, moment, 0u) % (uint64_t)PNC_TICKS_PER_TU);
}

static inline int64_t PNC(normrnd)(PNC(state) *s, unsigned site, unsigned moment, int64_t mu, int64_t sigma) {
    uint64_t w[3];
    unsigned j;
    for (j = 0; j < 3u; j++) {
        w[j] = PNC(word)(s, site, moment, j);
    }
    return PNC(normrnd_of)(s, w, mu, sigma);
}

static inline int64_t PNC(randn)(PNC(state) *s, unsigned site, unsigned moment) {
    return PNC(normrnd)(s, site, moment, 0, PNC_TICKS_PER_TU);
}

static inline int64_t PNC(exprnd)(PNC(state) *s, unsigned site, unsigned moment, int64_t mu) {
    return PNC(exprnd_of)(s, PNC(word)(s, site, moment, 0u), mu);
}

#if PNC_ARRAYS
/* ---- arrays, made when the run starts (pnc.model.draws.array_values, bit for bit) ----
 * An array's values: its list, or one draw per element keyed by (2^32 - 1, the array, the element, 0, j),
 * then each step: a sort (insertion: no recursion, no heap), a reversal, or a shuffle (Fisher-Yates from
 * the end, element i with w mod (i + 1), w the word of (2^32 - 1, the array, i, the step's number, 0)). */

static inline uint64_t PNC(array_word)(const PNC(state) *s, unsigned a, unsigned element, unsigned stage,
                                       unsigned j) {
    uint64_t key[5];
    key[0] = UINT64_C(0xFFFFFFFF);
    key[1] = (uint64_t)a;
    key[2] = (uint64_t)element;
    key[3] = (uint64_t)stage;
    key[4] = (uint64_t)j;
    return PNC(mix_key)(s->seed, key);
}

/* element i of array a as its base stage makes it: a listed value, or its draw */
static int64_t PNC(array_made)(PNC(state) *s, unsigned a, unsigned i) {
    unsigned kind = PNC_ARRAY_BASE(a), j;
    int64_t x = PNC_ARRAY_ARG(a, 0u), y = PNC_ARRAY_ARG(a, 1u);
    uint64_t w[3];
    if (kind == PNC_ARRAY_LISTED) {
        return PNC_ARRAY_LIST((unsigned)x + i);
    }
    for (j = 0; j < 3u; j++) {
        w[j] = PNC(array_word)(s, a, i, 0u, j);
    }
    switch (kind) {
    case PNC_ARRAY_RAND:
        return (int64_t)(w[0] % (uint64_t)PNC_TICKS_PER_TU);
    case PNC_ARRAY_NORMRND:
        return PNC(normrnd_of)(s, w, x, y);
    case PNC_ARRAY_RANDN:
        return PNC(normrnd_of)(s, w, 0, PNC_TICKS_PER_TU);
    case PNC_ARRAY_EXPRND:
        return PNC(exprnd_of)(s, w[0], x);
    default: /* randi, unifrnd */
        return PNC(randi_of)(s, w[0], x, y);
    }
}

static void PNC(array_apply)(PNC(state) *s, unsigned a, unsigned stage, unsigned step) {
    int64_t *v = &s->array_values[PNC_ARRAY_FIRST(a)];
    unsigned length = PNC_ARRAY_FIRST(a + 1u) - PNC_ARRAY_FIRST(a), i, k;
    int64_t x;
    for (i = length; i-- > 1u;) {
        if (step == PNC_ARRAY_SHUFFLE) {
            k = (unsigned)(PNC(array_word)(s, a, i, stage, 0u) % (uint64_t)(i + 1u));
            x = v[i];
            v[i] = v[k];
            v[k] = x;
        } else if (step == PNC_ARRAY_REVERSE && length - 1u - i < i) {
            k = length - 1u - i;
            x = v[i];
            v[i] = v[k];
            v[k] = x;
        }
    }
    if (step == PNC_ARRAY_SORT) {
        for (i = 1u; i < length; i++) {
            x = v[i];
            for (k = i; k > 0u && v[k - 1u] > x; k--) {
                v[k] = v[k - 1u];
            }
            v[k] = x;
        }
    }
}

/* every array's values for the run's seed (its draws' parameters were checked when the model was read) */
static void PNC(init_arrays)(PNC(state) *s) {
    unsigned a, i, stage;
    for (a = 0; a < PNC_ARRAY_COUNT; a++) {
        unsigned first = PNC_ARRAY_FIRST(a), length = PNC_ARRAY_FIRST(a + 1u) - first;
        for (i = 0; i < length; i++) {
            s->array_values[first + i] = PNC(array_made)(s, a, i);
        }
        for (stage = 1u; stage <= PNC_ARRAY_STEPS && PNC_ARRAY_STEP(a, stage - 1u) != 0u; stage++) {
            PNC(array_apply)(s, a, stage, PNC_ARRAY_STEP(a, stage - 1u));
        }
    }
}

/* X[index], from 1 */
static inline int64_t PNC(element)(PNC(state) *s, unsigned a, int64_t index) {
    unsigned first = PNC_ARRAY_FIRST(a), length = PNC_ARRAY_FIRST(a + 1u) - first;
    if (index < 1 || index > (int64_t)length) {
        PNC(fail)(s, PNC_ERR_INDEX, (int)a);
        return 0;
    }
    return s->array_values[first + (unsigned)(index - 1)];
}
#endif
#endif

/* ---- times in tokens (`field: time;`): the low 32 bits of their ticks ----
 * A token keeps a time in 32 bits, so a command record stays small (an AVR's queue cells), and the clock
 * never expires: read, the bits are the time nearest the clock (serial-number arithmetic, RFC 1982: the
 * signed difference from the clock's low 32 bits).  Exact while the time is within 2^31 - 1 ticks of the
 * clock when it is read, before or after (24.8 days at 1 ms a tick): a command is read when its axis takes
 * it, so it may be sent up to 24.8 days ahead, and wait up to 24.8 days past its time. */
static inline int64_t PNC(time_of)(const PNC(state) *s, uint32_t low) {
    uint32_t ahead = low - (uint32_t)((uint64_t)s->now & UINT32_C(0xFFFFFFFF));
    return ahead <= UINT32_C(0x7FFFFFFF) ? s->now + (int64_t)ahead
                                          : s->now - (int64_t)(UINT32_C(0xFFFFFFFF) - ahead) - 1;
}

/* the firings in flight are a ring of PNC_IN_FLIGHT slots (fly, below) */
static inline unsigned PNC(ring)(unsigned i) {
    return i >= PNC_IN_FLIGHT ? i - PNC_IN_FLIGHT : i;
}

/* ---- the times the state keeps: completions of the firings in flight, wake-up ticks ----
 * PNC_TIME_BITS 64: the ticks themselves.  PNC_TIME_BITS 32 (<N>_TIME_BITS, docs/firmware.md): ticks after
 * the clock's epoch, `now` with its low 31 bits cleared, so a kept time within 2^31 - 1 ticks of the clock
 * always fits below UINT32_MAX (never) and a time is due when it is at most the clock's low 31 bits, a
 * 32-bit comparison.  Exact: a firing time beyond 2^31 - 1 ticks is the run's error (PNC_ERR_LONG_FT) unless
 * the intervals prove there is none (PNC_LONG_FT 0); a wake-up beyond it is brought forward to it, where the
 * transition is examined once more, finds its guard still false and sets its wake-up again (no event, no
 * trace).  When the clock crosses into another epoch, every kept time is moved (clock_to): once in 2^31
 * ticks, 24.8 days at 1 ms a tick. */
#if PNC_GPENSIM && PNC_TIME_BITS != 64
#error "GPenSIM's run-time rules keep 64-bit times"
#endif
#if PNC_TIME_BITS == 32
#define PNC_WHEN_NEVER UINT32_MAX
#define PNC_EPOCH_MASK UINT32_C(0x7FFFFFFF)
#define PNC_TIME_LIMIT INT64_C(0x7FFFFFFF) /* the farthest a kept time may be from the clock */

/* the clock's ticks since its epoch */
static inline uint32_t PNC(since_epoch)(const PNC(state) *s) {
    return (uint32_t)((uint64_t)s->now & PNC_EPOCH_MASK);
}

static inline int64_t PNC(at)(const PNC(state) *s, PNC_WHEN_T when) {
    return when == PNC_WHEN_NEVER ? PNC_NEVER : s->now - (int64_t)PNC(since_epoch)(s) + (int64_t)when;
}

/* `ticks`, from the clock to the clock + PNC_TIME_LIMIT, as kept */
static inline PNC_WHEN_T PNC(keep)(const PNC(state) *s, int64_t ticks) {
    return (uint32_t)(ticks - s->now) + PNC(since_epoch)(s);
}

static inline bool PNC(due)(const PNC(state) *s, PNC_WHEN_T when) {
    return when <= PNC(since_epoch)(s);
}

/* a wake-up as kept: never, or brought forward to the farthest time a kept time may be */
static inline PNC_WHEN_T PNC(wake_when)(const PNC(state) *s, int64_t ticks) {
    if (ticks == PNC_NEVER) {
        return PNC_WHEN_NEVER;
    }
    return PNC(keep)(s, ticks - s->now > PNC_TIME_LIMIT ? s->now + PNC_TIME_LIMIT : PNC(max)(ticks, s->now));
}

static inline uint32_t PNC(moved)(PNC_WHEN_T when, uint32_t shift) {
    return when == PNC_WHEN_NEVER ? when : when - shift;
}

/* every kept time relative to the epoch of the clock at `ticks`: the live ones are within
 * PNC_TIME_LIMIT of it, so they move by the difference of the epochs modulo 2^32 (its low 32 bits are
 * the difference of the clocks' bit 31s), forwards or back: advance_to brings the clock back from an
 * instant it looked at to `ticks`, and a dead controller's clock may jump by any amount */
static inline void PNC(clock_to)(PNC(state) *s, int64_t ticks) {
    uint64_t other_epoch = ((uint64_t)ticks ^ (uint64_t)s->now) & ~(uint64_t)PNC_EPOCH_MASK;
    uint32_t shift = ((uint32_t)(uint64_t)ticks & ~PNC_EPOCH_MASK) - ((uint32_t)(uint64_t)s->now & ~PNC_EPOCH_MASK);
    unsigned k;
    s->now = ticks;
    if (other_epoch == 0u) {
        return; /* the common case: the same epoch, nothing moves */
    }
    for (k = 0; k < s->flying; k++) {
        unsigned i = PNC(ring)(s->flying_first + k);
        s->flying_when[i] -= shift;
    }
#if PNC_CLOCKS > 0
    for (k = 0; k < PNC_CLOCKS; k++) {
        s->wake[k] = PNC(moved)(s->wake[k], shift);
    }
    s->wake_first = PNC(moved)(s->wake_first, shift);
#endif
}
#else
#define PNC_WHEN_NEVER PNC_NEVER

static inline int64_t PNC(at)(const PNC(state) *s, PNC_WHEN_T when) {
    (void)s;
    return when;
}

static inline PNC_WHEN_T PNC(keep)(const PNC(state) *s, int64_t ticks) {
    (void)s;
    return ticks;
}

static inline bool PNC(due)(const PNC(state) *s, PNC_WHEN_T when) {
    return when <= s->now;
}

static inline PNC_WHEN_T PNC(wake_when)(const PNC(state) *s, int64_t ticks) {
    (void)s;
    return ticks;
}

static inline void PNC(clock_to)(PNC(state) *s, int64_t ticks) {
    s->now = ticks;
}
#endif

/* ---- wake-up times (pnc.model.evaluate.wake_time); PNC_NEVER: not by time alone ---- */

static inline int64_t PNC(wake_part)(PNC(state) *s, int64_t part) {
    if (part == PNC_WAKE_ERROR) {
        s->error = 0; /* the error of a trial evaluation is not the run's: poll instead */
        return s->now + 1;
    }
    return part;
}

static inline int64_t PNC(wake_and)(int64_t a, int64_t b) {
    return (a == PNC_NEVER || b == PNC_NEVER) ? PNC_NEVER : PNC(max)(a, b);
}

static inline int64_t PNC(wake_or)(int64_t a, int64_t b) {
    return PNC(min)(a, b);
}

/* first tick after now at which `tick op bound` could hold: op 0 >=, 1 >, 2 <=, 3 <, 4 ==, 5 != */
static inline int64_t PNC(wake_cmp)(int op, int64_t bound, int64_t now) {
    int64_t following = now + 1;
    switch (op) {
    case 0:
        return PNC(max)(following, bound);
    case 1:
        return bound == INT64_MAX ? PNC_NEVER : PNC(max)(following, bound + 1);
    case 2:
        return following <= bound ? following : PNC_NEVER;
    case 3:
        return following < bound ? following : PNC_NEVER;
    case 4:
        return bound >= following ? bound : PNC_NEVER;
    default:
        return following;
    }
}

/* ---- the candidates: one bit per transition, by rank (scan order) ---- */

/* bit i (0..7) of a byte: an AVR shifts by a variable count in a loop, one bit a turn, so it reads the bit
 * from a table in flash (marking a candidate is the engine's most frequent operation) */
#if defined(__AVR__)
static const uint8_t PNC(bits)[8] PNC_ROM = {1u, 2u, 4u, 8u, 16u, 32u, 64u, 128u};
#define PNC_BIT(i) PNC_R8(PNC(bits)[(i) & 7u])
#else
#define PNC_BIT(i) (1u << ((i) & 7u))
#endif

static inline void PNC(mark_rank)(PNC(state) *s, unsigned rank) {
    unsigned byte = rank >> 3;
    s->candidates[byte] = (uint8_t)(s->candidates[byte] | PNC_BIT(rank));
    if (byte < s->candidates_low) {
        s->candidates_low = (PNC_RANK_T)byte;
    }
}

/* the lowest candidate rank, removed from the candidates; -1 if none */
static inline int PNC(take_candidate)(PNC(state) *s) {
    unsigned byte;
    for (byte = s->candidates_low; byte < PNC_CANDIDATE_BYTES; byte++) {
        unsigned bits = s->candidates[byte];
        if (bits != 0u) {
            unsigned bit = 0;
            while ((bits & 1u) == 0u) {
                bits >>= 1;
                bit++;
            }
            s->candidates[byte] = (uint8_t)(s->candidates[byte] & ~(1u << bit));
            s->candidates_low = (PNC_RANK_T)byte;
            return (int)(byte * 8u + bit);
        }
    }
    s->candidates_low = (PNC_RANK_T)PNC_CANDIDATE_BYTES;
    return -1;
}

/* mark the ranks base + readers[first..last) */
static inline void PNC(mark_readers)(PNC(state) *s, unsigned base, unsigned first, unsigned last,
                                     const PNC_RANK_T *readers) {
    unsigned i;
    for (i = first; i < last; i++) {
        PNC(mark_rank)(s, base + PNC_READ_RANK(readers[i]));
    }
}

/* the transitions whose start condition reads place p */
static inline void PNC(touch_place)(PNC(state) *s, int p) {
    unsigned pattern = PNC_PLACE_READERS(p);
    PNC(mark_readers)(s, PNC_READ_RANK(PNC(place_readers_base)[p]), PNC_READ_OFFSET(PNC(place_readers_first)[pattern]),
                      PNC_READ_OFFSET(PNC(place_readers_first)[pattern + 1]), PNC(place_readers));
}

/* the transitions whose start condition reads variable v */
static inline void PNC(mark_var_readers)(PNC(state) *s, int v) {
    unsigned pattern = PNC_VAR_READERS(v);
    PNC(mark_readers)(s, PNC_READ_RANK(PNC(var_readers_base)[v]), PNC_READ_OFFSET(PNC(var_readers_first)[pattern]),
                      PNC_READ_OFFSET(PNC(var_readers_first)[pattern + 1]), PNC(var_readers));
}

/* variable v is about to change from `old`: mark its readers (and note the old value for the trace) */
static inline void PNC(touch_var)(PNC(state) *s, int v, int64_t old) {
#if PNC_TRACE
    unsigned i;
    for (i = 0; i < s->journal_count && s->journal_var[i] != (PNC_VAR_T)v; i++) {
    }
    if (i == s->journal_count && i < PNC_JOURNAL) {
        s->journal_var[i] = (PNC_VAR_T)v;
        s->journal_old[i] = old;
        s->journal_count = (uint8_t)(i + 1u);
    }
#else
    (void)old;
#endif
#if PNC_IO
    PNC(io_touched)(s, v); /* an output about to change: the ideal plant and the output hook see it after the event */
#endif
    PNC(mark_var_readers)(s, v);
}

#if PNC_VAR_COUNT > 0
/* touch_var for the variable at `at` in var_global (a logic body's row names a variable by its array and
 * its index there): one table read here instead of one at every assignment */
static inline void PNC(touch_var_at)(PNC(state) *s, unsigned at, int64_t old) {
    PNC(touch_var)(s, (int)PNC_VAR_GLOBAL(at), old);
}
#endif

static inline bool PNC(busy)(const PNC(state) *s, int t) {
    return (s->busy[(unsigned)t >> 3] & PNC_BIT((unsigned)t)) != 0u;
}

static inline void PNC(set_busy)(PNC(state) *s, int t, bool busy) {
    unsigned byte = (unsigned)t >> 3, bit = PNC_BIT((unsigned)t);
    s->busy[byte] = (uint8_t)(busy ? (s->busy[byte] | bit) : (s->busy[byte] & ~bit));
}

static inline int64_t PNC(count_of)(const PNC(state) *s, int p) {
    return (int64_t)s->marking[p];
}

/* ---- token queues: one pool of cells per record type, a linked list per typed place ---- */
#if PNC_HAS_QUEUES

/* the bytes of a token: cell `cell` of the pool, or slot `slot`, of a record type */
static inline unsigned char *PNC(cell)(PNC(state) *s, int record, PNC_CELL_T cell) {
    return PNC(cell_bytes)(s, record, (unsigned)(cell - PNC_READ_CELL(PNC(record_first_cell)[record])));
}

static inline void PNC(copy)(unsigned char *to, const unsigned char *from, unsigned size) {
    while (size-- > 0u) {
        *to++ = *from++;
    }
}

#if PNC_INDEX_CELLS > 0
/* ---- the queue index (pnc/ir/index.py): for each indexed queue and each value (key) of its index
 * field, first_of holds a cell of the queue with no token of that key before it (the first token of that
 * key, once a select has sought it), or PNC_NO_CELL when the queue holds none.  A select whose where
 * clause begins with `token.field == key` starts there instead of at the head: the tokens it skips have
 * another key, so its where clause is false for each of them (and that first test cannot fail). ---- */
#define PNC_NOT_INDEXED 0xFFFFu

/* a token was appended to queue q, in `cell` */
static inline void PNC(index_appended)(PNC(state) *s, int q, PNC_CELL_T cell) {
    unsigned base = PNC_R16(PNC(queue_index)[q]);
    unsigned key;
    if (base == PNC_NOT_INDEXED) {
        return;
    }
    key = PNC(cell_key)(s, q, cell);
    if (key < PNC_R16(PNC(queue_keys)[q]) && s->first_of[base + key] == PNC_NO_CELL) {
        s->first_of[base + key] = cell;
    }
}

/* `cell` (still linked to its successor) leaves queue q: an entry naming it moves on to its successor */
static inline void PNC(index_removed)(PNC(state) *s, int q, PNC_CELL_T cell) {
    unsigned base = PNC_R16(PNC(queue_index)[q]);
    PNC_CELL_T *entry, *last;
    if (base == PNC_NOT_INDEXED) {
        return;
    }
    last = &s->first_of[base + PNC_R16(PNC(queue_keys)[q])];
    for (entry = &s->first_of[base]; entry < last; entry++) {
        if (*entry == cell) {
            *entry = s->next_cell[cell];
        }
    }
}

/* where a select for tokens of key `key` in queue q starts: the first such token (the index entry moves up
 * to it), PNC_NO_CELL if there is none; the head when q is not indexed.  A key outside the field's values
 * (PNC_NO_KEY for one that is not even an unsigned) is held by no token. */
#define PNC_NO_KEY 0xFFFFu
static inline PNC_CELL_T PNC(index_seek)(PNC(state) *s, int q, unsigned key) {
    unsigned base = PNC_R16(PNC(queue_index)[q]);
    PNC_CELL_T *entry, cell;
    if (base == PNC_NOT_INDEXED) {
        return s->queue_head[q];
    }
    if (key >= PNC_R16(PNC(queue_keys)[q])) {
        return PNC_NO_CELL;
    }
    entry = &s->first_of[base + key];
    cell = *entry;
    while (cell != PNC_NO_CELL && PNC(cell_key)(s, q, cell) != key) {
        cell = s->next_cell[cell];
    }
    *entry = cell;
    return cell;
}

/* may queue q hold a token of key `key` (a select whose where clause begins with a choice of keys)? */
static inline bool PNC(index_holds)(const PNC(state) *s, int q, unsigned key) {
    unsigned base = PNC_R16(PNC(queue_index)[q]);
    if (base == PNC_NOT_INDEXED) {
        return true;
    }
    return key < PNC_R16(PNC(queue_keys)[q]) && s->first_of[base + key] != PNC_NO_CELL;
}
#endif

/* remove the token in `cell` of typed place q (into slot `keep` of its record if not PNC_NONE;
   OR-ed into `merge` if not null: a colour set's bools, false = all bits 0, so bytes OR as fields do;
   its value fields' bytes are masked out) */
static inline void PNC(take_token)(PNC(state) *s, int q, PNC_CELL_T cell, unsigned keep, unsigned char *merge) {
    int record = (int)PNC_R8(PNC(typed_record)[q]);
    PNC_CELL_T previous = PNC_NO_CELL, walk = s->queue_head[q];
    while (walk != cell) { /* a pointer walk: the list is singly linked */
        previous = walk;
        walk = s->next_cell[walk];
    }
    if (keep != PNC_NONE) {
        PNC(copy)(PNC(slot_bytes)(s, record, keep), PNC(cell)(s, record, cell), PNC_R16(PNC(record_size)[record]));
    }
#if PNC_OUTPUT_TOKENS
    if (merge != 0) {
        const unsigned char *from = PNC(cell)(s, record, cell);
        unsigned size = PNC_R16(PNC(record_size)[record]), at;
        for (at = 0u; at < size; at++) { /* the colours only: a value field stays 0 */
            merge[at] = (unsigned char)(merge[at] | (from[at] & PNC(merged_byte)(record, at)));
        }
    }
#else
    (void)merge;
#endif
    if (previous == PNC_NO_CELL) {
        s->queue_head[q] = s->next_cell[cell];
    } else {
        s->next_cell[previous] = s->next_cell[cell];
    }
    if (s->queue_tail[q] == cell) {
        s->queue_tail[q] = previous;
    }
#if PNC_INDEX_CELLS > 0
    PNC(index_removed)(s, q, cell);
#endif
    s->next_cell[cell] = s->free_cell[record];
    s->free_cell[record] = cell;
}

/* append a copy of `token` to typed place q; false if the pool of its record is exhausted */
static inline bool PNC(append_token)(PNC(state) *s, int q, const unsigned char *token) {
    int record = (int)PNC_R8(PNC(typed_record)[q]);
    PNC_CELL_T cell = s->free_cell[record];
    if (cell == PNC_NO_CELL) {
        return false;
    }
    s->free_cell[record] = s->next_cell[cell];
    PNC(copy)(PNC(cell)(s, record, cell), token, PNC_R16(PNC(record_size)[record]));
    s->next_cell[cell] = PNC_NO_CELL;
    if (s->queue_tail[q] == PNC_NO_CELL) {
        s->queue_head[q] = cell;
    } else {
        s->next_cell[s->queue_tail[q]] = cell;
    }
    s->queue_tail[q] = cell;
#if PNC_INDEX_CELLS > 0
    PNC(index_appended)(s, q, cell);
#endif
    return true;
}

static inline bool PNC(cells_free)(const PNC(state) *s, int record, uint32_t wanted) {
    PNC_CELL_T cell = s->free_cell[record];
    while (wanted > 0u && cell != PNC_NO_CELL) {
        wanted--;
        cell = s->next_cell[cell];
    }
    return wanted == 0u;
}
#endif

/* ---- enabling ---- */

/* pnc.model.net's firing rule: enough tokens on every input arc (a reset arc, weight 0, needs none),
 * every inhibitor place below its weight */
static inline bool PNC(enabled)(const PNC(state) *s, int t) {
    unsigned shape = PNC_SHAPE(t);
    unsigned arc = PNC_READ_OFFSET(PNC(arc_first)[shape]);
    unsigned inputs = arc + PNC_R8(PNC(arc_inputs)[shape]);
    unsigned inhibitors = inputs + PNC_R8(PNC(arc_inhibitors)[shape]);
    for (; arc < inputs; arc++) {
        if ((uint32_t)s->marking[PNC_ARC_PLACE(t, arc)] < PNC_ARC_WEIGHT(arc)) {
            return false;
        }
    }
    for (; arc < inhibitors; arc++) {
        if ((uint32_t)s->marking[PNC_ARC_PLACE(t, arc)] >= PNC_INHIBITOR_WEIGHT(arc)) {
            return false;
        }
    }
    return true;
}

#define PNC_NO_CANDIDATE (-2)

/* Take the first candidate in scan order off the candidates and examine it: the transition if it can
 * start now, -1 if it cannot (an error also gives -1), PNC_NO_CANDIDATE if there is none.  One candidate
 * per call, so that an instant can stop between two of them (tick's work per call). */
static inline int PNC(examine)(PNC(state) *s) {
    int rank = PNC(take_candidate)(s);
    int t;
    if (rank < 0) {
        return PNC_NO_CANDIDATE;
    }
    t = (int)PNC_SCAN(rank);
    if (PNC(busy)(s, t)) {
        return -1;
    }
    if (!PNC(enabled)(s, t)) {
#if PNC_CLOCKS > 0
        if (PNC_CLOCK_OF(t) != PNC_NO_CLOCK) {
            s->wake[PNC_CLOCK_OF(t)] = PNC_WHEN_NEVER;
        }
#endif
        return -1;
    }
    s->current = (PNC_TRANSITION_T)t;
    if (PNC(logic_try)(s, t)) {
        return t;
    }
#if PNC_CLOCKS > 0
    if (s->error == 0 && PNC_CLOCK_OF(t) != PNC_NO_CLOCK) {
        s->wake[PNC_CLOCK_OF(t)] = PNC(wake_when)(s, PNC(logic_wake)(s, t));
    }
#endif
    return -1;
}

/* ---- the firings in flight: a ring sorted by (completion, start order) ---- */

/* A dead run has nothing in flight, so the ring's first slot keeps when it went dead: the trace's end
 * (tick and advance_to hold the clock beyond it) without a field of its own in the state; with 32-bit kept
 * times (relative to the clock, which goes on) the trace keeps it in dead_at. */
static inline void PNC(mark_dead_at)(PNC(state) *s) {
    s->flying_first = 0;
#if PNC_TIME_BITS == 32
#if PNC_TRACE
    s->dead_at = s->now; /* kept times are near the clock, and a dead run's clock goes on */
#endif
#else
    s->flying_when[0] = s->now;
#endif
}

static inline void PNC(fly)(PNC(state) *s, int t, int64_t completion_ticks) {
    unsigned k = s->flying;
    PNC_WHEN_T completion = PNC(keep)(s, completion_ticks);
#if PNC_IN_FLIGHT < PNC_TRANSITION_COUNT
    if (k == PNC_IN_FLIGHT) { /* beyond the proven bound: tokens were added where the proof did not allow */
        PNC(fail)(s, PNC_ERR_IN_FLIGHT, PNC_IN_FLIGHT);
        return;
    }
#endif
    /* after every firing that completes at the same time or earlier: they started before it */
    while (k > 0u && s->flying_when[PNC(ring)(s->flying_first + k - 1u)] > completion) {
        unsigned from = PNC(ring)(s->flying_first + k - 1u), to = PNC(ring)(s->flying_first + k);
        s->flying_when[to] = s->flying_when[from];
        s->flying_transition[to] = s->flying_transition[from];
        k--;
    }
    k = PNC(ring)(s->flying_first + k);
    s->flying_when[k] = completion;
    s->flying_transition[k] = (PNC_TRANSITION_T)t;
    s->flying = (PNC_FLYING_T)(s->flying + 1u);
}

#if PNC_GPENSIM
/* ---- GPenSIM's clock: non-negative IEEE-754 doubles as their bits, in integer arithmetic ----
 * For non-negative finite doubles the order of the bit patterns is the order
 * of the numbers, so comparing clocks is comparing integers. */

#define PNC_D_ONE (UINT64_C(1) << 52) /* the implicit bit of a normal double's significand */

/* a + b, rounded to the nearest double, ties to even: a double addition */
static inline uint64_t PNC(dadd)(uint64_t a, uint64_t b) {
    uint64_t ma, mb, sum, low;
    unsigned ea, eb, shift;
    if (a < b) {
        uint64_t larger = b;
        b = a;
        a = larger;
    }
    if (b == 0u) {
        return a;
    }
    ea = (unsigned)(a >> 52);
    eb = (unsigned)(b >> 52);
    ma = a & (PNC_D_ONE - 1u);
    mb = b & (PNC_D_ONE - 1u);
    if (ea != 0u) {
        ma |= PNC_D_ONE;
    } else {
        ea = 1u; /* subnormal */
    }
    if (eb != 0u) {
        mb |= PNC_D_ONE;
    } else {
        eb = 1u;
    }
    ma <<= 3; /* three more bits: guard, round and sticky */
    mb <<= 3;
    shift = ea - eb;
    if (shift > 55u) {
        mb = 1u; /* all of b is below a's last bit: only the sticky bit is left */
    } else if (shift > 0u) {
        mb = (mb >> shift) | ((mb & ((UINT64_C(1) << shift) - 1u)) != 0u ? 1u : 0u);
    }
    sum = ma + mb;
    if (sum >= (PNC_D_ONE << 4)) { /* a carry out of the 53 bits */
        sum = (sum >> 1) | (sum & 1u);
        ea++;
    }
    low = sum & 7u;
    sum >>= 3;
    if (low > 4u || (low == 4u && (sum & 1u) != 0u)) {
        sum++;
        if (sum == (PNC_D_ONE << 1)) {
            sum >>= 1;
            ea++;
        }
    }
    if (sum < PNC_D_ONE) {
        return sum; /* still subnormal */
    }
    if (ea >= 2047u) {
        return UINT64_C(0x7FF0000000000000); /* infinity: no clock gets there */
    }
    return ((uint64_t)ea << 52) | (sum - PNC_D_ONE);
}

/* the double nearest n / d (0 < d < 2^62): what Python's n / d and MATLAB's reading of a decimal give */
static inline uint64_t PNC(dratio)(uint64_t n, uint64_t d) {
    uint64_t q = n / d, r = n % d, low;
    int exponent = 0; /* the quotient is (q + r / d) * 2^exponent */
    bool sticky = false;
    if (n == 0u) {
        return 0u;
    }
    while (q >= (UINT64_C(1) << 55)) {
        sticky = sticky || (q & 1u) != 0u;
        q >>= 1;
        exponent++;
    }
    while (q < (UINT64_C(1) << 54)) { /* long division, one bit at a time: 55 significant bits */
        r <<= 1;
        q <<= 1;
        if (r >= d) {
            r -= d;
            q |= 1u;
        }
        exponent--;
    }
    sticky = sticky || r != 0u;
    low = q & 3u; /* the half bit and the next one */
    q >>= 2;
    exponent += 2;
    if (low == 3u || (low == 2u && (sticky || (q & 1u) != 0u))) {
        q++;
        if (q == (PNC_D_ONE << 1)) {
            q >>= 1;
            exponent++;
        }
    }
    return ((uint64_t)(exponent + 1075) << 52) | (q - PNC_D_ONE);
}

/* bit i of the 128-bit hi:lo, and whether any bit below i is set */
static inline bool PNC(bit128)(uint64_t hi, uint64_t lo, unsigned i) {
    return ((i >= 64u ? hi >> (i - 64u) : lo >> i) & 1u) != 0u;
}

static inline bool PNC(any_below128)(uint64_t hi, uint64_t lo, unsigned i) {
    if (i == 0u) {
        return false;
    }
    if (i < 64u) {
        return (lo & ((UINT64_C(1) << i) - 1u)) != 0u;
    }
    return lo != 0u || (i > 64u && (hi & ((UINT64_C(1) << (i - 64u)) - 1u)) != 0u);
}

/* a clock in ticks: x * PNC_TICKS_PER_TU rounded to the nearest integer, ties to even.  The
 * product is exact here and a double in Python (round(x * scale)); the two round differently
 * only when x * scale lies within an ulp of a half tick, and GPenSIM's clock, a sum of steps
 * of whole ticks, is always within a few ulps of whole ticks. */
static inline int64_t PNC(dticks)(uint64_t x) {
    uint64_t m = x & (PNC_D_ONE - 1u), scale = (uint64_t)PNC_TICKS_PER_TU;
    uint64_t p0, p1, p2, p3, mid, lo, hi, q;
    unsigned e = (unsigned)(x >> 52), shift;
    if (e != 0u) {
        m |= PNC_D_ONE;
    } else {
        e = 1u;
    }
    if (e >= 1075u) {
        return INT64_MAX; /* 2^52 TU and more: no clock gets there */
    }
    shift = 1075u - e; /* x = m / 2^shift */
    if (shift >= 120u) {
        return 0; /* below half a tick */
    }
    /* m * scale as 128 bits, from 32-bit halves */
    p0 = (m & 0xFFFFFFFFu) * (scale & 0xFFFFFFFFu);
    p1 = (m & 0xFFFFFFFFu) * (scale >> 32);
    p2 = (m >> 32) * (scale & 0xFFFFFFFFu);
    p3 = (m >> 32) * (scale >> 32);
    mid = (p0 >> 32) + (p1 & 0xFFFFFFFFu) + (p2 & 0xFFFFFFFFu);
    lo = (p0 & 0xFFFFFFFFu) | (mid << 32);
    hi = p3 + (p1 >> 32) + (p2 >> 32) + (mid >> 32);
    q = shift >= 64u ? hi >> (shift - 64u) : (lo >> shift) | (hi << (64u - shift));
    if (PNC(bit128)(hi, lo, shift - 1u) && (PNC(any_below128)(hi, lo, shift - 1u) || (q & 1u) != 0u)) {
        q++;
    }
    return (int64_t)q;
}

#if PNC_GPENSIM && PNC_GP_DYNAMIC_PRIORITY
/* transition t's priority now: its priority variable's value (GPenSIM's priorset), else the fixed one */
static inline int64_t PNC(gp_priority)(const PNC(state) *s, int t) {
    unsigned var = PNC_PRIORITY_VAR(t);
    return var == 0u ? PNC_PRIORITY_FIXED(t) : PNC(var)(s, (int)var - 1);
}
#endif

/* GPenSIM's add_to_events_queue (rule G3): a new firing goes before the first one that completes
 * later or at the same time (last in, first out), but right after an equal one of higher priority
 * when priorities exist.  The ring is in completion order: the queue's. */
static inline void PNC(gp_fly)(PNC(state) *s, int t, int64_t completion, uint64_t due) {
    unsigned k = 0, i, at;
#if PNC_IN_FLIGHT < PNC_TRANSITION_COUNT
    if (s->flying == PNC_IN_FLIGHT) {
        PNC(fail)(s, PNC_ERR_IN_FLIGHT, PNC_IN_FLIGHT);
        return;
    }
#endif
    while (k < s->flying) {
        uint64_t queued = s->flying_due[PNC(ring)(s->flying_first + k)];
        if (due < queued) {
            break;
        }
        if (due == queued) {
#if PNC_GP_DYNAMIC_PRIORITY
            if (PNC(gp_priority)(s, t) < PNC(gp_priority)(s, (int)s->flying_transition[PNC(ring)(s->flying_first + k)])) {
                k++;
            }
#elif PNC_GP_PRIORITISED
            if (PNC_PRIORITY_CLASS(t) < PNC_PRIORITY_CLASS(s->flying_transition[PNC(ring)(s->flying_first + k)])) {
                k++;
            }
#endif
            break;
        }
        k++;
    }
    for (i = s->flying; i > k; i--) {
        unsigned to = PNC(ring)(s->flying_first + i), from = PNC(ring)(s->flying_first + i - 1u);
        s->flying_when[to] = s->flying_when[from];
        s->flying_transition[to] = s->flying_transition[from];
        s->flying_due[to] = s->flying_due[from];
    }
    at = PNC(ring)(s->flying_first + k);
    s->flying_when[at] = completion;
    s->flying_transition[at] = (PNC_TRANSITION_T)t;
    s->flying_due[at] = due;
    s->flying = (PNC_FLYING_T)(s->flying + 1u);
}
#define PNC_UNSELECTED(s, q) ((s)->queue_tail[q]) /* GPenSIM takes the newest token (rule G6) */
#else
#define PNC_UNSELECTED(s, q) ((s)->queue_head[q]) /* the oldest token */
#endif

/* ---- trace output, piece by piece ---- */
#if PNC_TRACE

static inline void PNC(out)(PNC(state) *s, const char *text, uint32_t length) {
    if (s->write != 0 && length > 0u) {
        s->write(s->write_ctx, text, length);
    }
}

/* a NUL-terminated string from the constant tables (flash on an AVR) */
static inline void PNC(out_rom)(PNC(state) *s, const char *text) {
#if defined(__AVR__)
    char piece[16];
    uint32_t n = 0;
    char c;
    while ((c = (char)pgm_read_byte(text++)) != '\0') {
        piece[n++] = c;
        if (n == sizeof piece) {
            PNC(out)(s, piece, n);
            n = 0;
        }
    }
    PNC(out)(s, piece, n);
#else
    uint32_t n = 0;
    while (text[n] != '\0') {
        n++;
    }
    PNC(out)(s, text, n);
#endif
}

/* the digits of `value`, at least min_digits of them, right-aligned before `end` */
static inline char *PNC(digits)(char *end, uint64_t value, int min_digits) {
    do {
        *--end = (char)('0' + (int)(value % 10u));
        value /= 10u;
        min_digits--;
    } while (value != 0u || min_digits > 0);
    return end;
}

/* a value as text into buf (kind: 0 int, 1 fixed, 2 bool, 3 enum); its length */
static inline uint32_t PNC(value_text)(char *buf, int kind, int enum_id, int64_t value) {
    char digits[24];
    char *end = digits + sizeof digits, *first;
    uint32_t n = 0;
    uint64_t magnitude = value < 0 ? (uint64_t)(-(value + 1)) + 1u : (uint64_t)value;
    if (kind == 2) {
        if (value) {
            buf[0] = 't';
            buf[1] = 'r';
            buf[2] = 'u';
            buf[3] = 'e';
            return 4;
        }
        buf[0] = 'f';
        buf[1] = 'a';
        buf[2] = 'l';
        buf[3] = 's';
        buf[4] = 'e';
        return 5;
    }
    if (kind == 3) {
        return PNC(enum_text)(buf, enum_id, (int)value);
    }
    if (kind == 1) {
#if PNC_PRECISION > 0
        first = PNC(digits)(end, magnitude % (uint64_t)PNC_TICKS_PER_TU, PNC_PRECISION);
        *--first = '.';
        first = PNC(digits)(first, magnitude / (uint64_t)PNC_TICKS_PER_TU, 1);
#else
        first = PNC(digits)(end, magnitude, 1);
#endif
    } else {
        first = PNC(digits)(end, magnitude, 1);
    }
    if (value < 0) {
        *--first = '-';
    }
    while (first < end) {
        buf[n++] = *first++;
    }
    return n;
}

static inline void PNC(out_time)(PNC(state) *s, int64_t ticks) {
    char text[24];
    PNC(out)(s, text, PNC(value_text)(text, 1, 0, ticks));
}

/* `<time> start|complete <transition>[ <var>=<value>...]`: the variables that changed, in declaration order */
static inline void PNC(event_line)(PNC(state) *s, int t, const char *kind) {
    unsigned printed = 0;
    int last = -1;
    if (s->write == 0) {
        return;
    }
    PNC(out_time)(s, s->now);
    PNC(out_rom)(s, kind);
    PNC(out_rom)(s, PNC(transition_name)(t));
    while (printed < s->journal_count) {
        unsigned i, best = PNC_JOURNAL;
        for (i = 0; i < s->journal_count; i++) {
            if ((int)s->journal_var[i] > last && (best == PNC_JOURNAL || s->journal_var[i] < s->journal_var[best])) {
                best = i;
            }
        }
        last = (int)s->journal_var[best];
        printed++;
        if (PNC(var)(s, last) != s->journal_old[best]) {
            char text[48];
            PNC(out_rom)(s, PNC_PSTR(" "));
            PNC(out_rom)(s, PNC(var_name)(last));
            PNC(out_rom)(s, PNC_PSTR("="));
            PNC(out)(s, text, PNC(format_var)(s, last, text, sizeof text) );
        }
    }
    PNC(out_rom)(s, PNC_PSTR("\n"));
}

static inline void PNC(warn)(PNC(state) *s, int message) {
    if (s->write == 0) {
        return;
    }
    PNC(out_time)(s, s->now);
    PNC(out_rom)(s, PNC_PSTR(" warn "));
    PNC(out_rom)(s, PNC(transition_name)((int)s->current));
    PNC(out_rom)(s, PNC_PSTR(" "));
    PNC(out_rom)(s, PNC(warn_message)(message));
    PNC(out_rom)(s, PNC_PSTR("\n"));
}
#else
static inline void PNC(warn)(PNC(state) *s, int message) {
    (void)s;
    (void)message;
}
#endif

/* ---- starting and completing ---- */

static inline void PNC(start)(PNC(state) *s, int t) {
    unsigned shape = PNC_SHAPE(t);
    unsigned arc = PNC_READ_OFFSET(PNC(arc_first)[shape]);
    unsigned inputs = arc + PNC_R8(PNC(arc_inputs)[shape]);
    int64_t duration, completion;
#if PNC_OUTPUT_TOKENS
    unsigned char *output = 0;
#endif
    s->current = (PNC_TRANSITION_T)t;
#if PNC_RANDOM
    s->started[t]++; /* the counter of this firing's draws */
#endif
#if PNC_CLOCKS > 0
    if (PNC_CLOCK_OF(t) != PNC_NO_CLOCK) {
        s->wake[PNC_CLOCK_OF(t)] = PNC_WHEN_NEVER;
    }
#endif
#if PNC_OUTPUT_TOKENS
    if (PNC_R8(PNC(output_record)[t]) != PNC_NONE) { /* made from nothing: every colour false */
        unsigned size = PNC_R16(PNC(record_size)[PNC_R8(PNC(output_record)[t])]);
        output = PNC(slot_bytes)(s, (int)PNC_R8(PNC(output_record)[t]), PNC_OUTPUT_CELL(t));
        while (size-- > 0u) {
            output[size] = 0u;
        }
    }
#endif
    for (; arc < inputs; arc++) {
        int p = (int)PNC_ARC_PLACE(t, arc);
        uint32_t w = PNC_ARC_WEIGHT(arc);
#if PNC_HAS_QUEUES
        int q = (int)PNC_R8(PNC(place_queue)[p]);
        if (q != (int)PNC_NONE && w == 0u) { /* a reset arc: every token left goes, none kept or merged */
            while (s->marking[p] > 0) {
                PNC(take_token)(s, q, s->queue_head[q], PNC_NONE, 0);
                s->marking[p] = (PNC_COUNT_T)(s->marking[p] - 1);
            }
        } else if (q != (int)PNC_NONE) {
            unsigned token = PNC_R8(PNC(arc_extra)[arc]);
            unsigned char *merge = 0;
            uint32_t k;
#if PNC_OUTPUT_TOKENS
            if (output != 0 && PNC_R8(PNC(typed_record)[q]) == PNC_R8(PNC(output_record)[t])) {
                merge = output;
            }
#endif
            if (token != PNC_NONE && (token & PNC_SELECTED) != 0u) {
                PNC(take_token)(s, q, s->found[token & ~PNC_SELECTED], PNC_NONE, merge);
            } else {
                PNC(take_token)(s, q, PNC_UNSELECTED(s, q), token, merge);
            }
            for (k = 1; k < w; k++) {
                PNC(take_token)(s, q, PNC_UNSELECTED(s, q), PNC_NONE, merge);
            }
        }
#endif
        s->marking[p] = w == 0u ? (PNC_COUNT_T)0 : (PNC_COUNT_T)(s->marking[p] - w); /* 0: a reset arc */
        PNC(touch_place)(s, p);
    }
#if PNC_TRACE
    s->journal_count = 0;
#endif
    duration = PNC(logic_start)(s, t);
    if (s->error != 0) {
        return;
    }
    if (duration < 0) {
        PNC(fail)(s, PNC_ERR_NEGATIVE_FT, 0);
        return;
    }
    completion = PNC(add)(s, s->now, duration);
    if (s->error != 0) {
        return;
    }
#if PNC_TIME_BITS == 32 && PNC_LONG_FT
    if (duration > PNC_TIME_LIMIT) { /* beyond what a kept completion holds (<N>_TIME_BITS 64 holds it) */
        PNC(fail)(s, PNC_ERR_LONG_FT, 0);
        return;
    }
#endif
#if PNC_GPENSIM
    /* it is due when GPenSIM's clock reaches clock + firing time, added as doubles */
    PNC(gp_fly)(s, t, completion, PNC(dadd)(s->clock, PNC(dratio)((uint64_t)duration, (uint64_t)PNC_TICKS_PER_TU)));
#else
    PNC(fly)(s, t, completion);
#endif
    if (s->error != 0) {
        return;
    }
    PNC(set_busy)(s, t, true);
#if PNC_IO
    PNC(io_event)(s);
#endif
#if PNC_TRACE
    PNC(event_line)(s, t, PNC_PSTR(" start "));
#endif
}

/* deposit the outputs of t: false after an overflow (the run's error) */
static inline bool PNC(deposit)(PNC(state) *s, int t) {
    unsigned shape = PNC_SHAPE(t);
    unsigned arc = PNC_READ_OFFSET(PNC(arc_first)[shape]) + PNC_R8(PNC(arc_inputs)[shape])
                   + PNC_R8(PNC(arc_inhibitors)[shape]);
    unsigned last = PNC_READ_OFFSET(PNC(arc_first)[shape + 1]);
    for (; arc < last; arc++) {
        int p = (int)PNC_ARC_PLACE(t, arc);
        uint32_t w = PNC_ARC_WEIGHT(arc);
#if PNC_HAS_QUEUES
        int q = (int)PNC_R8(PNC(place_queue)[p]);
        if (q != (int)PNC_NONE) {
            int record = (int)PNC_R8(PNC(typed_record)[q]);
            uint32_t k;
            if ((uint64_t)s->marking[p] + w > PNC_R32(PNC(queue_capacity)[q]) || !PNC(cells_free)(s, record, w)) {
                PNC(fail)(s, PNC_ERR_QUEUE_OVERFLOW, p);
                return false;
            }
            for (k = 0; k < w; k++) {
                (void)PNC(append_token)(s, q, PNC(slot_bytes)(s, record, PNC_R8(PNC(arc_extra)[arc])));
            }
        } else
#endif
        if ((uint64_t)s->marking[p] + w > PNC_COUNT_MAX) {
            PNC(fail)(s, PNC_ERR_COUNT_OVERFLOW, p);
            return false;
        }
        s->marking[p] = (PNC_COUNT_T)(s->marking[p] + w);
        PNC(touch_place)(s, p);
    }
    return true;
}

static inline void PNC(complete)(PNC(state) *s, int t) {
    s->current = (PNC_TRANSITION_T)t;
    PNC(set_busy)(s, t, false);
    PNC(mark_rank)(s, PNC_RANK(t)); /* idle again: it may start again */
    if (!PNC(deposit)(s, t)) {
        return;
    }
#if PNC_TRACE
    s->journal_count = 0;
#endif
    PNC(logic_complete)(s, t);
    if (s->error != 0) {
        return;
    }
#if PNC_IO
    PNC(io_event)(s);
#endif
#if PNC_TRACE
    PNC(event_line)(s, t, PNC_PSTR(" complete "));
#endif
#if PNC_CALLBACKS
    if (s->callback != 0) {
        s->callback(s->callback_ctx, s, t);
    }
#endif
}

/* s->instant: where the open instant is (0: none is open) */
#define PNC_INSTANT_STARTS 1u      /* starting what can start, candidate by candidate */
#define PNC_INSTANT_COMPLETIONS 2u /* completing the firings due, in their order */
#define PNC_INSTANT_CHANGED 4u     /* this round started or completed something: another round follows */

/* an event of the instant: false (the run's error) past the zero-time cycle bound */
static inline bool PNC(count_event)(PNC(state) *s) {
    if (++s->instant_events > PNC_MAX_EVENTS_PER_INSTANT) {
        PNC(fail)(s, PNC_ERR_ZENO, 0);
        return false;
    }
    s->instant = (uint8_t)(s->instant | PNC_INSTANT_CHANGED);
    return true;
}

/* an instant begins: re-examine what reads the clock and is due, that is whose wake-up tick has come (wake_time's
 * lower bound: before it, time alone cannot let it start, and anything else that could marks it through
 * its readers).  One not enabled, or whose guard does not wait for the clock, has PNC_NEVER there and
 * becomes a candidate when a place or a variable it reads changes, as every transition does: an idle or
 * moving axis's timeout costs an instant nothing, and a waiting one only once its deadline is there.  At the
 * beginning of the instant, not where the clock is set: advance_to looks at the next instant and holds the
 * clock before it, where a wake-up marked then would have next_event poll every tick until it is due. */
static inline void PNC(mark_woken)(PNC(state) *s) {
#if PNC_CLOCKS > 0
    unsigned c;
    if (!PNC(due)(s, s->wake_first)) {
        return; /* none is due: the common case, one comparison */
    }
    for (c = 0; c < PNC_CLOCKS; c++) {
        if (PNC(due)(s, s->wake[c])) {
            PNC(mark_rank)(s, PNC_RANK(PNC_CLOCK_TRANSITION(c)));
        }
    }
#else
    (void)s;
#endif
}

/* One instant: rounds of starts (every candidate that can start, in scan order) then completions (every
 * firing due, in completion order), until a round changes nothing.  *work is what this call may still
 * do: each candidate examined, each start and each completion costs one.  true when the instant is done
 * (or the run failed); false when the work ran out first: the instant stays open in s->instant, and the
 * next call goes on exactly where this one stopped, at the same model time, so the events and their
 * order are the same as in one go. */
static inline bool PNC(instant)(PNC(state) *s, uint32_t *work) {
    if (s->instant == 0u) {
        PNC(mark_woken)(s);
        s->instant = PNC_INSTANT_STARTS;
        s->instant_events = 0;
    }
    for (;;) {
        if ((s->instant & PNC_INSTANT_STARTS) != 0u) {
            int t;
            if (*work == 0u) {
                return false;
            }
            --*work;
            t = PNC(examine)(s);
            if (t == PNC_NO_CANDIDATE) {
                s->instant = (uint8_t)((s->instant & PNC_INSTANT_CHANGED) | PNC_INSTANT_COMPLETIONS);
            } else if (t >= 0) {
                *work -= *work > 0u ? 1u : 0u; /* an examined transition starts at once: its select is bound */
                PNC(start)(s, t);
                if (s->error != 0 || !PNC(count_event)(s)) {
                    return true;
                }
            }
            if (s->error != 0) {
                return true;
            }
        } else if (s->flying > 0u && PNC(due)(s, s->flying_when[s->flying_first])) {
            int t = (int)s->flying_transition[s->flying_first];
            if (*work == 0u) {
                return false;
            }
            --*work;
            s->flying_first = (PNC_FLYING_T)PNC(ring)(s->flying_first + 1u);
            s->flying = (PNC_FLYING_T)(s->flying - 1u);
            PNC(complete)(s, t);
            if (s->error != 0 || !PNC(count_event)(s)) {
                return true;
            }
        } else if ((s->instant & PNC_INSTANT_CHANGED) != 0u) {
            s->instant = PNC_INSTANT_STARTS; /* a new round */
        } else {
            s->instant = 0u;
            return true;
        }
    }
}

#if PNC_CLOCKS > 0
/* the earliest wake-up tick (PNC_NEVER if none) */
static inline PNC_WHEN_T PNC(first_wake)(const PNC(state) *s) {
    PNC_WHEN_T earliest = PNC_WHEN_NEVER;
    unsigned c;
    for (c = 0; c < PNC_CLOCKS; c++) {
        earliest = s->wake[c] < earliest ? s->wake[c] : earliest;
    }
    return earliest;
}
#endif

/* the next instant: the earliest completion or wake-up; false if there is none.  The wake-ups change
 * only inside an instant, and step_within keeps their earliest in s->wake_first after each one */
static inline bool PNC(next_instant)(const PNC(state) *s, int64_t *next) {
    PNC_WHEN_T earliest = s->flying > 0u ? s->flying_when[s->flying_first] : PNC_WHEN_NEVER;
#if PNC_CLOCKS > 0
    earliest = s->wake_first < earliest ? s->wake_first : earliest;
#endif
    if (earliest == PNC_WHEN_NEVER) {
        return false;
    }
    *next = PNC(at)(s, earliest);
    return true;
}

#if PNC_GPENSIM
/* ---- GPenSIM's loop (docs/gpensim.md, "Run-time rules", G1-G6) ----
 * One loop: the transitions enabled at its start are visited once, in scan
 * order (priority, then name), and each one still enabled, idle and allowed by
 * its logic starts; then every firing due (its completion <= the clock, as
 * doubles) completes, in the queue's order; the clock steps by PNC_GP_STEP
 * only after a loop without completions.  The loop's events are stamped with
 * the clock in ticks.  GPenSIM looks at every transition in every loop, so the
 * work per loop is the whole net (its arcs and start conditions). */

/* a transition that reads the clock is enabled: time alone could let it start */
static inline bool PNC(gp_dead)(const PNC(state) *s) {
#if PNC_CLOCKS > 0
    unsigned c;
    for (c = 0; c < PNC_CLOCKS; c++) {
        if (PNC(enabled)(s, (int)PNC_CLOCK_TRANSITION(c))) {
            return false;
        }
    }
#endif
    return s->flying == 0u;
}

/* has the run reached `until` ticks (until < 0: GPenSIM's MAX_LOOP loops)?  The first loop always runs */
static inline bool PNC(gp_reached)(const PNC(state) *s, int64_t until) {
    if (s->loops == 0u) {
        return false;
    }
    if (until < 0) {
        return s->loops >= (uint32_t)PNC_GP_MAX_LOOP;
    }
    return s->clock >= PNC(dratio)((uint64_t)until, (uint64_t)PNC_TICKS_PER_TU);
}

#if PNC_GP_DYNAMIC_PRIORITY
/* firing_start's order when priorities change at run time: the transitions enabled at the loop's start,
 * sorted by their priorities then, highest first, ties in name order (MATLAB's stable sort); an
 * insertion sort, since GPenSIM's nets are small.  Returns how many. */
static inline unsigned PNC(gp_visit_order)(const PNC(state) *s, PNC_TRANSITION_T *order) {
    unsigned i, n = 0;
    for (i = 0; i < PNC_TRANSITION_COUNT; i++) {
        int t = (int)PNC_NAME_ORDER(i);
        int64_t priority;
        unsigned j;
        if (!PNC(enabled)(s, t)) {
            continue;
        }
        priority = PNC(gp_priority)(s, t);
        for (j = n; j > 0u && PNC(gp_priority)(s, (int)order[j - 1u]) < priority; j--) {
            order[j] = order[j - 1u];
        }
        order[j] = (PNC_TRANSITION_T)t;
        n++;
    }
    return n;
}
#endif

/* start the transitions visited in one loop that are still enabled, idle and allowed by their logic */
static inline uint32_t PNC(gp_starts)(PNC(state) *s) {
    uint32_t started = 0;
#if PNC_GP_DYNAMIC_PRIORITY
    PNC_TRANSITION_T order[PNC_TRANSITION_COUNT];
    unsigned i, visits = PNC(gp_visit_order)(s, order);
    for (i = 0; i < visits; i++) {
        int t = (int)order[i];
        if (PNC(busy)(s, t) || !PNC(enabled)(s, t)) {
            continue;
        }
#else
    uint8_t visit[PNC_CANDIDATE_BYTES]; /* by rank: enabled at the loop's start */
    unsigned rank;
    for (rank = 0; rank < PNC_TRANSITION_COUNT; rank++) {
        if ((rank & 7u) == 0u) {
            visit[rank >> 3] = 0u;
        }
        if (PNC(enabled)(s, (int)PNC_SCAN(rank))) {
            visit[rank >> 3] = (uint8_t)(visit[rank >> 3] | (1u << (rank & 7u)));
        }
    }
    for (rank = 0; rank < PNC_TRANSITION_COUNT; rank++) {
        int t = (int)PNC_SCAN(rank);
        if ((visit[rank >> 3] & (1u << (rank & 7u))) == 0u || PNC(busy)(s, t) || !PNC(enabled)(s, t)) {
            continue;
        }
#endif
        s->current = (PNC_TRANSITION_T)t;
        if (PNC(logic_try)(s, t)) {
            PNC(start)(s, t);
            started++;
        }
        if (s->error != 0) {
            return started;
        }
    }
    return started;
}

static inline void PNC(gp_loop)(PNC(state) *s, int64_t until) {
    uint32_t started, completed = 0;
    s->loops++;
    s->now = PNC(dticks)(s->clock);
    started = PNC(gp_starts)(s);
    if (s->error != 0) {
        return;
    }
    while (s->flying > 0u && s->flying_due[s->flying_first] <= s->clock) {
        int t = (int)s->flying_transition[s->flying_first];
        s->flying_first = (PNC_FLYING_T)PNC(ring)(s->flying_first + 1u);
        s->flying = (PNC_FLYING_T)(s->flying - 1u);
        PNC(complete)(s, t);
        if (s->error != 0) {
            return;
        }
        completed++;
    }
    if (completed > 0u) { /* the clock stays: the loop repeats at the same time */
        s->at_clock += started + completed;
        if (s->at_clock > PNC_MAX_EVENTS_PER_INSTANT) {
            PNC(fail)(s, PNC_ERR_ZENO, 0);
        }
        return;
    }
    s->at_clock = 0;
    if (started == 0u && PNC(gp_dead)(s)) {
        s->dead = true; /* no more events can come, until a token is pushed */
        PNC(mark_dead_at)(s);
    } else if (PNC_GP_STEP == 0u && started == 0u) {
        if (until >= 0) {
            PNC(fail)(s, PNC_ERR_FROZEN_CLOCK, 0); /* GPenSIM would loop forever */
        } else {
            s->loops = (uint32_t)PNC_GP_MAX_LOOP;
        }
    } else {
        s->clock = PNC(dadd)(s->clock, PNC_GP_STEP);
    }
}

static inline int PNC(gp_step)(PNC(state) *s, int64_t until) {
    if (s->error != 0) {
        return s->error;
    }
    if (s->dead || PNC(gp_reached)(s, until)) {
        return 0;
    }
    PNC(gp_loop)(s, until);
    if (s->error != 0) {
        return s->error;
    }
    return (s->dead || PNC(gp_reached)(s, until)) ? 0 : 1;
}
#endif

/* ---- the API ---- */

void PNC(init)(PNC(state) *s) {
    unsigned i;
    unsigned char *bytes = (unsigned char *)s;
    for (i = 0; i < (unsigned)sizeof *s; i++) {
        bytes[i] = 0u;
    }
#if defined(PNC_M0_MARKED)
#if PNC_M0_MARKED > 0
    for (i = 0; i < PNC_M0_MARKED; i++) {
        s->marking[PNC_READ_PLACE(PNC(m0_place)[i])] = (PNC_COUNT_T)PNC_READ_COUNT(PNC(m0_count)[i]);
    }
#endif
#else
    for (i = 0; i < PNC_PLACE_COUNT; i++) {
        s->marking[i] = (PNC_COUNT_T)PNC_READ_COUNT(PNC(m0)[i]);
    }
#endif
    for (i = 0; i < PNC_TRANSITION_COUNT; i++) {
        PNC(mark_rank)(s, i); /* everything is new: every transition is a candidate */
    }
#if PNC_CLOCKS > 0
    for (i = 0; i < PNC_CLOCKS; i++) {
        s->wake[i] = PNC_WHEN_NEVER;
    }
    s->wake_first = PNC_WHEN_NEVER;
#endif
#if PNC_HAS_QUEUES
    for (i = 0; i < PNC_QUEUES; i++) {
        s->queue_head[i] = PNC_NO_CELL;
        s->queue_tail[i] = PNC_NO_CELL;
    }
#if PNC_INDEX_CELLS > 0
    for (i = 0; i < PNC_INDEX_CELLS; i++) {
        s->first_of[i] = PNC_NO_CELL; /* every queue is empty */
    }
#endif
    for (i = 0; i < PNC_RECORDS; i++) {
        PNC_CELL_T first = PNC_READ_CELL(PNC(record_first_cell)[i]), last = PNC_READ_CELL(PNC(record_first_cell)[i + 1]);
        PNC_CELL_T cell;
        s->free_cell[i] = first < last ? first : PNC_NO_CELL;
        for (cell = first; cell < last; cell++) {
            s->next_cell[cell] = (PNC_CELL_T)(cell + 1u < last ? cell + 1u : PNC_NO_CELL);
        }
    }
#endif
    PNC(init_variables)(s);
#if PNC_ARRAYS
    PNC(init_arrays)(s);
#endif
    PNC(init_tokens)(s);
    /* The all-candidates pass, here and not in the first call of a real-time loop: a transition the initial
     * marking does not enable is no candidate until a place it reads changes (which marks it again), as the
     * first instant would have found.  What stays is enabled; its guard is examined by that instant. */
    for (i = 0; i < PNC_TRANSITION_COUNT; i++) {
        if (!PNC(enabled)(s, (int)PNC_SCAN(i))) {
            s->candidates[i >> 3] = (uint8_t)(s->candidates[i >> 3] & ~(1u << (i & 7u)));
        }
    }
#if PNC_GPENSIM
    s->now = PNC_GP_START_TICKS;
    s->clock = PNC_GP_START;
#endif
}

#if PNC_RANDOM
void PNC(init_seeded)(PNC(state) *s, uint64_t seed) {
    PNC(init)(s);
    s->seed = seed;
#if PNC_ARRAYS
    PNC(init_arrays)(s); /* made again from this seed */
#endif
}
#endif

int PNC(add_tokens)(PNC(state) *s, int place, uint32_t count) {
    if (place < 0 || place >= PNC_PLACE_COUNT
#if PNC_HAS_QUEUES
        || PNC_R8(PNC(place_queue)[place]) != PNC_NONE
#endif
    ) {
        return PNC_ERR_BAD_PLACE;
    }
    if (s->error != 0) {
        return s->error;
    }
    if ((uint64_t)s->marking[place] + count > PNC_COUNT_MAX) {
        PNC(fail)(s, PNC_ERR_COUNT_OVERFLOW, place);
        return s->error;
    }
    s->marking[place] = (PNC_COUNT_T)(s->marking[place] + count);
    PNC(touch_place)(s, place);
    s->dead = false;
    return PNC_OK;
}

#if PNC_HAS_QUEUES
/* the push_<place> functions: append a token to typed place p */
static inline int PNC(push)(PNC(state) *s, int p, const void *token) {
    int q = (int)PNC_R8(PNC(place_queue)[p]);
    if (s->error != 0) {
        return s->error;
    }
    if ((uint32_t)s->marking[p] + 1u > PNC_R32(PNC(queue_capacity)[q]) ||
        !PNC(append_token)(s, q, (const unsigned char *)token)) {
        return PNC_ERR_FULL; /* refused: the caller keeps the token, the run goes on */
    }
    s->marking[p] = (PNC_COUNT_T)(s->marking[p] + 1u);
    PNC(touch_place)(s, p);
    s->dead = false;
    return PNC_OK;
}
#endif

#if PNC_INBOX > 0
/* ---- the inbox: a lock-free ring of letters, one producer (an interrupt), one consumer (tick) ----
 * The producer writes only inbox_head and the letter at head; the consumer writes only inbox_tail.
 * Both indices are uint8_t, so each load and store of one is a single access on every target
 * (an 8-bit AVR included), and they count modulo 256: head - tail is the number of letters
 * waiting (PNC_INBOX, a power of 2 up to 128, divides 256).
 *
 * Memory ordering: the producer must write a letter before it publishes it (the store to
 * inbox_head), and the consumer must read a letter after it saw it published (the load of
 * inbox_head) and before it hands the slot back (the store to inbox_tail).  The indices are
 * volatile and PNC_INBOX_BARRIER() keeps the compiler from moving the letter's accesses across
 * them.  That is all a single core needs: an interrupt sees the interrupted code's stores in
 * program order (Cortex-M, AVR).  With the producer on another core or a DMA engine, define
 * PNC_INBOX_BARRIER() as that machine's data memory barrier (e.g. __DMB() on a Cortex-M7 or an
 * RP2040's two M0+ cores). */
#ifndef PNC_INBOX_BARRIER
#if defined(__GNUC__)
#define PNC_INBOX_BARRIER() __asm__ __volatile__("" ::: "memory")
#else
#define PNC_INBOX_BARRIER() ((void)0) /* volatile accesses alone: no reordering across them is assumed */
#endif
#endif

/* the post_<place> functions (the producer): PNC_OK, or PNC_ERR_FULL with the letter not posted */
static inline int PNC(post)(PNC(state) *s, int p, const void *token, unsigned size) {
    uint8_t head = s->inbox_head; /* only the producer writes it */
    PNC_LETTER_T *letter;
    if ((uint8_t)(head - s->inbox_tail) >= PNC_INBOX) {
        return PNC_ERR_FULL;
    }
    letter = &s->inbox[head & (PNC_INBOX - 1u)];
    letter->place = (PNC_PLACE_T)p;
    PNC(copy)((unsigned char *)&letter->token, (const unsigned char *)token, size);
    PNC_INBOX_BARRIER(); /* the letter is complete before it is published */
    s->inbox_head = (uint8_t)(head + 1u);
    return PNC_OK;
}

/* the consumer, at the start of tick: the letters posted so far, in order, into their queues.  A letter
 * whose queue is full waits there (and the ones behind it): the inbox fills and the producer is told */
static inline void PNC(drain)(PNC(state) *s) {
    uint8_t tail = s->inbox_tail, head = s->inbox_head;
    PNC_INBOX_BARRIER(); /* the letters are read after head was */
    while (tail != head && PNC(push)(s, (int)s->inbox[tail & (PNC_INBOX - 1u)].place,
                                     &s->inbox[tail & (PNC_INBOX - 1u)].token) == PNC_OK) {
        tail = (uint8_t)(tail + 1u);
    }
    PNC_INBOX_BARRIER(); /* and before their slots are handed back */
    s->inbox_tail = tail;
}
#endif

/* step within *work: PNC_WORK_LEFT when the work ran out in the instant (still open) */
static inline int PNC(step_within)(PNC(state) *s, int64_t until, uint32_t *work) {
    int64_t next = 0;
    if (s->error != 0) {
        return s->error;
    }
    if (s->instant == 0u && (s->dead || s->now >= until)) {
        return 0;
    }
    if (!PNC(instant)(s, work)) {
        return PNC_WORK_LEFT;
    }
    if (s->error != 0) {
        return s->error;
    }
#if PNC_CLOCKS > 0
    s->wake_first = PNC(first_wake)(s); /* the one scan of the wake-ups per instant */
#endif
    if (!PNC(next_instant)(s, &next)) {
        s->dead = true; /* until a token is pushed */
        PNC(mark_dead_at)(s);
        return 0;
    }
    PNC(clock_to)(s, next);
    return 1;
}

/* every instant before `ticks` within *work, then the clock held at `ticks` (advance_to) */
static inline int PNC(advance_within)(PNC(state) *s, int64_t ticks, uint32_t *work) {
    int result;
    do {
        result = PNC(step_within)(s, ticks, work);
    } while (result == 1);
    if (result == 0 && (s->dead || s->now > ticks)) {
        PNC(clock_to)(s, ticks); /* nothing was due in between */
    }
    return result;
}

/* as much work as a call of step, run_until and advance_to may do: all of it (the zeno bound ends an
 * instant that never ends) */
#define PNC_ALL_WORK UINT32_MAX

int PNC(step)(PNC(state) *s, int64_t until) {
    uint32_t work = PNC_ALL_WORK;
#if PNC_GPENSIM
    (void)work;
    return PNC(gp_step)(s, until);
#else
    return PNC(step_within)(s, until, &work);
#endif
}

int PNC(run_until)(PNC(state) *s, int64_t until) {
    int result;
    do {
        result = PNC(step)(s, until);
    } while (result > 0);
    return result;
}

int PNC(advance_to)(PNC(state) *s, int64_t ticks) {
    uint32_t work = PNC_ALL_WORK;
#if PNC_GPENSIM
    (void)s;
    (void)ticks;
    (void)work;
    return PNC_ERR_POLICY; /* GPenSIM's loop has no such event */
#else
    return PNC(advance_within)(s, ticks, &work);
#endif
}

int PNC(tick)(PNC(state) *s, int64_t now_ticks) {
    uint32_t work = PNC_TICK_WORK;
#if PNC_GPENSIM
    (void)s;
    (void)now_ticks;
    (void)work;
    return PNC_ERR_POLICY;
#else
    if (s->error != 0) {
        return s->error;
    }
    if (now_ticks < s->now) {
        return PNC_ERR_PAST; /* a clock that went back (a wrapped timer): the controller's time never does */
    }
#if PNC_INBOX > 0
    if (s->instant == 0u) {
        PNC(drain)(s); /* posted since the last call: they arrive at the clock that call held */
    }
#endif
    return PNC(advance_within)(s, now_ticks, &work);
#endif
}

int64_t PNC(next_event)(const PNC(state) *s) {
    int64_t next = PNC_NEVER;
#if PNC_GPENSIM
    (void)next;
    return s->now; /* tick is not for GPenSIM's loop: no promise */
#else
    bool pending = s->instant != 0u || s->candidates_low < (uint8_t)PNC_CANDIDATE_BYTES; /* a push, an input */
#if PNC_INBOX > 0
    pending = pending || s->inbox_tail != s->inbox_head; /* letters the next call takes in */
#endif
    if (s->error != 0) {
        return PNC_NEVER; /* every call returns the error */
    }
    if (pending) {
        return s->now;
    }
    if (s->dead || !PNC(next_instant)(s, &next)) {
        return PNC_NEVER; /* until a token is pushed or an input written */
    }
    return next;
#endif
}

int PNC(end_reason)(const PNC(state) *s) {
    unsigned i;
    if (s->error != 0) {
        return PNC_END_ERROR;
    }
    if (!s->dead) {
        return PNC_END_STOP;
    }
#if PNC_INPUT_COUNT > 0
    for (i = 0; i < PNC_INPUT_COUNT; i++) {
        if (s->marking[PNC_READ_PLACE(PNC(inputs)[i])] != 0u) {
            return PNC_END_DEADLOCK;
        }
    }
    return PNC_END_QUIESCENT;
#else
    (void)i;
    return PNC_END_DEADLOCK;
#endif
}

uint32_t PNC(tokens)(const PNC(state) *s, int place) {
    return (place >= 0 && place < PNC_PLACE_COUNT) ? (uint32_t)s->marking[place] : 0u;
}

uint32_t PNC(room)(const PNC(state) *s, int place) {
    uint32_t left;
    if (place < 0 || place >= PNC_PLACE_COUNT) {
        return 0u;
    }
    left = (uint32_t)PNC_COUNT_MAX - (uint32_t)s->marking[place];
#if PNC_HAS_QUEUES
    if (PNC_R8(PNC(place_queue)[place]) != PNC_NONE) {
        int q = (int)PNC_R8(PNC(place_queue)[place]);
        uint32_t free_cells = 0;
        PNC_CELL_T cell = s->free_cell[PNC_R8(PNC(typed_record)[q])];
        left = PNC_R32(PNC(queue_capacity)[q]) - (uint32_t)s->marking[place];
        while (free_cells < left && cell != PNC_NO_CELL) { /* the pool may be shared: count its free cells */
            free_cells++;
            cell = s->next_cell[cell];
        }
        left = free_cells;
    }
#endif
    return left;
}

int PNC(error)(const PNC(state) *s) {
    return s->error;
}

#if PNC_CALLBACKS
void PNC(on_complete)(PNC(state) *s, void (*callback)(void *ctx, PNC(state) *s, int transition), void *ctx) {
    s->callback = callback;
    s->callback_ctx = ctx;
}
#endif

#if PNC_TRACE
void PNC(set_trace)(PNC(state) *s, void (*write)(void *ctx, const char *text, uint32_t length), void *ctx) {
    s->write = write;
    s->write_ctx = ctx;
}

uint32_t PNC(format_var)(const PNC(state) *s, int var, char *buf, uint32_t size) {
    char text[48];
    uint32_t n = 0, i;
    if (size == 0u) {
        return 0u;
    }
    if (var >= 0 && var < PNC_VAR_COUNT) {
        n = PNC(value_text)(text, (int)PNC_R8(PNC(var_kind)[var]), (int)PNC_R8(PNC(var_enum)[var]), PNC(var)(s, var));
    }
    if (n > size - 1u) {
        n = size - 1u;
    }
    for (i = 0; i < n; i++) {
        buf[i] = text[i];
    }
    buf[n] = '\0';
    return n;
}

static inline void PNC(error_text)(PNC(state) *s) {
    const char *where = PNC(transition_name)((int)s->error_transition);
    switch (s->error) {
    case PNC_ERR_DIV_ZERO:
        PNC(out_rom)(s, PNC_PSTR("division by zero in "));
        break;
    case PNC_ERR_OVERFLOW:
        PNC(out_rom)(s, PNC_PSTR("overflow in "));
        break;
    case PNC_ERR_RANGE:
        PNC(out_rom)(s, PNC(var_name)(s->error_arg));
        PNC(out_rom)(s, PNC_PSTR(" out of range in "));
        break;
    case PNC_ERR_NEGATIVE_FT:
        PNC(out_rom)(s, PNC_PSTR("negative firing time in "));
        break;
#if PNC_TIME_BITS == 32 && PNC_LONG_FT
    case PNC_ERR_LONG_FT:
        PNC(out_rom)(s, PNC_PSTR("firing time beyond 2^31 - 1 ticks (TIME_BITS 32) in "));
        break;
#endif
#if PNC_RANDOM
    case PNC_ERR_RANDOM:
        PNC(out_rom)(s, PNC_PSTR("bad random parameter in "));
        break;
#endif
#if PNC_ARRAYS
    case PNC_ERR_INDEX:
        PNC(out_rom)(s, PNC_PSTR("index of "));
        PNC(out_rom)(s, PNC(array_name)(s->error_arg));
        PNC(out_rom)(s, PNC_PSTR(" out of range in "));
        break;
#endif
    case PNC_ERR_QUEUE_OVERFLOW:
        PNC(out_rom)(s, PNC_PSTR("queue overflow in "));
        where = PNC(place_name)(s->error_arg);
        break;
    case PNC_ERR_COUNT_OVERFLOW:
        PNC(out_rom)(s, PNC_PSTR("token count overflow in "));
        where = PNC(place_name)(s->error_arg);
        break;
    case PNC_ERR_FAIL:
        PNC(out_rom)(s, PNC_PSTR("fail in "));
        PNC(out_rom)(s, where);
        PNC(out_rom)(s, PNC_PSTR(": "));
        where = PNC(fail_message)(s->error_arg);
        break;
#if PNC_GPENSIM
    case PNC_ERR_FROZEN_CLOCK:
        PNC(out_rom)(s, PNC_PSTR("GPenSIM's clock step is 0 (every firing time is 0), so its clock never reaches "
                                 "stop_at: GPenSIM would loop forever\n"));
        return;
#endif
    case PNC_ERR_IN_FLIGHT:
        PNC(out_rom)(s, PNC_PSTR("more firings in flight than the proven "));
        {
            char text[24];
            PNC(out)(s, text, PNC(value_text)(text, 0, 0, s->error_arg));
        }
        PNC(out_rom)(s, PNC_PSTR(" (tokens added to a place that is not an input)\n"));
        return;
    default:
        PNC(out_rom)(s, PNC_PSTR("zeno: more than "));
        {
            char text[24];
            PNC(out)(s, text, PNC(value_text)(text, 0, 0, PNC_MAX_EVENTS_PER_INSTANT));
        }
        PNC(out_rom)(s, PNC_PSTR(" events at one instant\n"));
        return;
    }
    PNC(out_rom)(s, where);
    PNC(out_rom)(s, PNC_PSTR("\n"));
}

void PNC(finish)(PNC(state) *s, int64_t until) {
    int reason = PNC(end_reason)(s), p;
#if PNC_TIME_BITS == 32
    int64_t end = reason == PNC_END_STOP ? until : reason == PNC_END_ERROR ? s->now : s->dead_at;
#else
    int64_t end = reason == PNC_END_STOP ? until : reason == PNC_END_ERROR ? s->now : s->flying_when[0];
#endif
#if PNC_GPENSIM
    if (reason == PNC_END_STOP && until < 0) {
        end = PNC(dticks)(s->clock); /* a run of MAX_LOOP loops ends where its clock is */
    }
#endif
    unsigned k;
    if (s->write == 0) {
        return;
    }
    PNC(out_time)(s, end);
    PNC(out_rom)(s, PNC_PSTR(" end "));
    if (reason == PNC_END_ERROR) {
        PNC(out_rom)(s, PNC_PSTR("error: "));
        PNC(error_text)(s);
    } else if (reason == PNC_END_STOP) {
        PNC(out_rom)(s, PNC_PSTR("stop\n"));
    } else {
        PNC(out_rom)(s, reason == PNC_END_QUIESCENT ? PNC_PSTR("quiescent\n") : PNC_PSTR("deadlock\n"));
    }
    PNC(out_time)(s, end);
    PNC(out_rom)(s, PNC_PSTR(" marking"));
    for (p = 0; p < PNC_PLACE_COUNT; p++) {
        if (s->marking[p] != 0u) {
            char text[24];
            PNC(out_rom)(s, PNC_PSTR(" "));
            PNC(out_rom)(s, PNC(place_name)(p));
            PNC(out_rom)(s, PNC_PSTR("="));
            PNC(out)(s, text, PNC(value_text)(text, 0, 0, (int64_t)s->marking[p]));
        }
    }
    if (s->flying > 0u) {
        PNC(out_rom)(s, PNC_PSTR(" firing"));
    }
    for (k = 0; k < s->flying; k++) {
        unsigned i = PNC(ring)(s->flying_first + k);
        PNC(out_rom)(s, PNC_PSTR(" "));
        PNC(out_rom)(s, PNC(transition_name)((int)s->flying_transition[i]));
        PNC(out_rom)(s, PNC_PSTR("@"));
        PNC(out_time)(s, PNC(at)(s, s->flying_when[i]));
    }
    PNC(out_rom)(s, PNC_PSTR("\n"));
}
#endif

/* the engine's own macros end with it: the next model's engine defines them again */
#undef PNC_UNSELECTED
#undef PNC_NOT_INDEXED
#undef PNC_NO_KEY
#undef PNC_NO_CANDIDATE
#undef PNC_INSTANT_STARTS
#undef PNC_INSTANT_COMPLETIONS
#undef PNC_INSTANT_CHANGED
#undef PNC_ALL_WORK
#if PNC_GPENSIM
#undef PNC_D_ONE
#endif
#undef PNC_WHEN_NEVER
#if PNC_TIME_BITS == 32
#undef PNC_EPOCH_MASK
#undef PNC_TIME_LIMIT
#endif
