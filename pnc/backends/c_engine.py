"""The C engine's interface, declared once.

pnc/runtime/pnc_engine.c is one engine for every model: it reads the model
through configuration macros (`PNC_*`) that the generated header defines
before it pastes the engine in, and undefines after it (so two controllers
can live in one program).  `ENGINE_MACROS` declares each of them: its name,
its parameters, what the engine reads it as, and the block of the header that
defines it (a macro that reads a table comes right after that table).

From this one declaration come:
- the `#define`s of the generated header (`header_defines`, from the values
  `pnc.backends.c.header_context` computes) and its `#undef`s (`header_undefs`);
- the configuration of the hand-written engine test model
  (tests/c/engine_test.c, through `define_lines`);
- the check (tests/test_runtime_c.py) that the engine reads no `PNC_` name
  that nobody declares or defines, and that every declared name is read.

`OPTIONS` are the switches a user may set before including a header (their
defaults live in pnc_engine.h); `HEADER_MACROS` are macros the header defines
for its own generated code (not read by the engine), undefined with the rest.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Macro:
    name: str          # a family (one macro per record type) ends in "_": PNC_FIRST_CELL_<record id>
    params: str = ""   # "(t, arc)" for a function-like macro
    meaning: str = ""
    block: str = "view"  # where the header defines it (see the template's `pnc_defines.<block>`)
    when: str = ""     # the condition under which the header defines it and the engine reads it ("": always)


ENGINE_MACROS: tuple[Macro, ...] = (
    Macro("PNC", "(name)", "the model's prefix on every engine symbol: PNC(step) is <model>_step"),
    Macro("PNC_PLACE_COUNT", meaning="places"),
    Macro("PNC_TRANSITION_COUNT", meaning="transitions"),
    Macro("PNC_VAR_COUNT", meaning="variables"),
    Macro("PNC_CANDIDATE_BYTES", meaning="bytes of the candidate bit set (one bit per transition)"),
    Macro("PNC_IN_FLIGHT", meaning="firings that can be in flight at once (the state's flying arrays)"),
    Macro("PNC_CLOCKS", meaning="transitions whose guard waits on the clock (wake-up slots)"),
    Macro("PNC_TIME_BITS", meaning="32: completions and wake-ups kept as ticks after the clock's epoch "
          "(<N>_TIME_BITS, docs/firmware.md); 64: as ticks"),
    Macro("PNC_WHEN_T", meaning="the type of a kept completion or wake-up (uint32_t or int64_t)"),
    Macro("PNC_LONG_FT", meaning="1: a firing time may exceed 2^31 - 1 ticks (the intervals do not prove "
          "otherwise): checked under TIME_BITS 32"),
    Macro("PNC_GPENSIM", meaning="1: GPenSIM's run-time rules (sampled clock, completion queue)"),
    Macro("PNC_GP_STEP", meaning="GPenSIM's delta_T as a double's bits", when="PNC_GPENSIM"),
    Macro("PNC_GP_START", meaning="the clock's start as a double's bits", when="PNC_GPENSIM"),
    Macro("PNC_GP_START_TICKS", meaning="the clock's start in ticks", when="PNC_GPENSIM"),
    Macro("PNC_GP_MAX_LOOP", meaning="GPenSIM's MAX_LOOP: the last step", when="PNC_GPENSIM"),
    Macro("PNC_GP_PRIORITISED", meaning="1: completions are ordered by priority", when="PNC_GPENSIM"),
    Macro("PNC_PRIORITY_CLASS", "(t)", "transition t's place among the model's priorities",
          when="PNC_GP_PRIORITISED"),
    Macro("PNC_GP_DYNAMIC_PRIORITY", meaning="1: some priority is a variable (GPenSIM's priorset)",
          when="PNC_GPENSIM"),
    Macro("PNC_PRIORITY_VAR", "(t)", "1 + the variable holding transition t's priority; 0: fixed",
          when="PNC_GP_DYNAMIC_PRIORITY"),
    Macro("PNC_PRIORITY_FIXED", "(t)", "transition t's fixed priority", when="PNC_GP_DYNAMIC_PRIORITY"),
    Macro("PNC_NAME_ORDER", "(i)", "the i-th transition by name", when="PNC_GP_DYNAMIC_PRIORITY"),
    Macro("PNC_RANDOM", meaning="1: some logic draws random numbers (a seed, a firing count per transition)"),
    Macro("PNC_ARRAYS", meaning="1: the model has arrays, made when a run starts (implies PNC_RANDOM)"),
    Macro("PNC_ARRAY_COUNT", meaning="arrays", block="arrays", when="PNC_ARRAYS"),
    Macro("PNC_ARRAY_STEPS", meaning="the most sort/reverse/shuffle steps of an array", block="arrays",
          when="PNC_ARRAYS"),
    Macro("PNC_ARRAY_FIRST", "(a)", "where array a's values start in the state's array_values (a + 1: its end)",
          block="arrays", when="PNC_ARRAYS"),
    Macro("PNC_ARRAY_BASE", "(a)", "how array a's values are made: PNC_ARRAY_LISTED or a distribution",
          block="arrays", when="PNC_ARRAYS"),
    Macro("PNC_ARRAY_ARG", "(a, k)", "argument k of array a's draw (a list: where its values start)",
          block="arrays", when="PNC_ARRAYS"),
    Macro("PNC_ARRAY_LIST", "(i)", "the i-th listed value of the arrays", block="arrays", when="PNC_ARRAYS"),
    Macro("PNC_ARRAY_STEP", "(a, k)", "array a's k-th step (PNC_ARRAY_SORT, _REVERSE, _SHUFFLE; 0: none)",
          block="arrays", when="PNC_ARRAYS"),
    Macro("PNC_JOURNAL", meaning="variable writes one firing's logic can make (the undo journal)"),
    Macro("PNC_HAS_QUEUES", meaning="1: the model has typed places (token queues)"),
    Macro("PNC_OUTPUT_TOKENS", meaning="1: some transition builds its output token (`output o;`)"),
    Macro("PNC_OUTPUT_CELL", "(t)", "the slot cell of transition t's output token", "output_cell",
          when="PNC_OUTPUT_TOKENS"),
    Macro("PNC_QUEUES", meaning="typed places"),
    Macro("PNC_INDEX_CELLS", meaning="cells of the queue index (first_of: per indexed queue, one per key; 0: none)"),
    Macro("PNC_RECORDS", meaning="record types"),
    Macro("PNC_INPUT_COUNT", meaning="places tokens are pushed into from outside"),
    Macro("PNC_INBOX", meaning="letters of the inbox interrupts post into (<N>_INBOX; 0: no typed input place)"),
    Macro("PNC_LETTER_T", meaning="the type of an inbox letter (a place and a token)", when="PNC_INBOX > 0"),
    Macro("PNC_TICK_WORK", meaning="the work one tick may do (<N>_TICK_WORK: candidates examined, starts, completions)"),
    Macro("PNC_MAX_EVENTS_PER_INSTANT", meaning="firings at one instant before a run stops with 'zeno'"),
    Macro("PNC_COUNT_MAX", meaning="the most tokens a place may hold (the counter type's range)"),
    Macro("PNC_TICKS_PER_TU", meaning="clock ticks per time unit (10**precision)"),
    Macro("PNC_PRECISION", meaning="decimal places of fixed-point values and times"),
    Macro("PNC_COUNT_T", meaning="the type of a place's token count"),
    Macro("PNC_RANK_T", meaning="the type of a transition's rank in the start order"),
    Macro("PNC_TRANSITION_T", meaning="the type of a transition index"),
    Macro("PNC_PLACE_T", meaning="the type of a place index"),
    Macro("PNC_VAR_T", meaning="the type of a variable index"),
    Macro("PNC_CELL_T", meaning="the type of a token cell index"),
    Macro("PNC_NO_CELL", meaning="the cell index that means none"),
    Macro("PNC_FLYING_T", meaning="the type of an index into the flying arrays"),
    Macro("PNC_READ_OFFSET", "(x)", "reads an entry of an offset table (arc_first, readers_first)"),
    Macro("PNC_READ_PLACE", "(x)", "reads an entry of a place table"),
    Macro("PNC_READ_RANK", "(x)", "reads an entry of a rank table"),
    Macro("PNC_READ_CELL", "(x)", "reads an entry of a cell table"),
    Macro("PNC_READ_COUNT", "(x)", "reads an entry of a token count table (m0)"),
    Macro("PNC_ARC_WEIGHT", "(arc)", "the weight of an input or output arc"),
    Macro("PNC_INHIBITOR_WEIGHT", "(arc)", "the weight of an inhibitor arc: enabled while tokens < weight"),
    Macro("PNC_SHAPE", "(t)", "transition t's arc shape", "shape"),
    Macro("PNC_ARC_PLACE", "(t, arc)", "the place of arc `arc` of transition t", "arc_place"),
    Macro("PNC_PLACE_READERS", "(x)", "the reader pattern of place x", "place_readers"),
    Macro("PNC_VAR_READERS", "(x)", "the reader pattern of variable x", "var_readers"),
    Macro("PNC_VAR_GLOBAL", "(i)", "the number of the variable stored at index i", "var_global",
          when="PNC_VAR_COUNT > 0"),
    Macro("PNC_IO", meaning="1: the model declares inputs or outputs (io_touched before an output changes, io_event "
          "after each event: the ideal plant and the output hook)"),
    Macro("PNC_M0_MARKED", meaning="the untyped places marked in m0, when m0 is stored sparsely", block="m0",
          when="defined(PNC_M0_MARKED)"),
    Macro("PNC_SCAN", "(rank)", "the transition of a rank in the start order"),
    Macro("PNC_RANK", "(t)", "transition t's rank in the start order"),
    Macro("PNC_CLOCK_OF", "(t)", "transition t's wake-up slot (PNC_NO_CLOCK: none)", when="PNC_CLOCKS > 0"),
    Macro("PNC_NO_CLOCK", meaning="the wake-up slot that means none", when="PNC_CLOCKS > 0"),
    Macro("PNC_CLOCK_TRANSITION", "(c)", "the transition of wake-up slot c", when="PNC_CLOCKS > 0"),
)

#: switches a user may define before including a header (defaults in pnc_engine.h)
OPTIONS: tuple[Macro, ...] = (
    Macro("PNC_TRACE", meaning="1 (default): the engine can write the trace; 0 leaves the writer out"),
    Macro("PNC_CALLBACKS", meaning="1 (default): a callback after each firing; 0 leaves it out"),
)

#: macros the header defines for its own generated code (the logic and the pools), not read by the engine
HEADER_MACROS: tuple[Macro, ...] = (
    Macro("PNC_FT", "(t)", "transition t's constant firing time in ticks", "ft"),
    Macro("PNC_CELLS", meaning="token cells of all record types"),
    Macro("PNC_FIRST_CELL_", meaning="the first cell of a record type's pool (one macro per record id)"),
)

DECLARED: dict[str, Macro] = {m.name: m for m in ENGINE_MACROS + HEADER_MACROS}


def define_lines(bodies: dict[str, str]) -> list[str]:
    """`#define` lines for `bodies` (a declared name, or a family's name with
    its suffix, -> its replacement text), in the order given.  An undeclared
    name is an error here, not a macro the engine silently never reads."""
    lines = []
    for name, body in bodies.items():
        lines.append(f"#define {name}{_declared(name).params} {body}")
    return lines


def _declared(name: str) -> Macro:
    macro = DECLARED.get(name) or next((m for m in DECLARED.values() if m.name.endswith("_")
                                        and name.startswith(m.name)), None)
    if macro is None:
        raise KeyError(f"{name} is not declared in pnc.backends.c_engine")
    return macro


def header_defines(c: dict) -> dict[str, list[str]]:
    """The `#define` lines of each block of the generated header, from the
    template context `c` of `pnc.backends.c.header_context`."""
    bodies = {**_counts(c), **_types(c), **_tables(c)}
    blocks: dict[str, list[str]] = {m.block: [] for m in DECLARED.values()}
    for name, body in bodies.items():
        blocks[_declared(name).block] += define_lines({name: body})
    return blocks


def header_undefs(c: dict) -> list[str]:
    """Every declared name undefined again after the engine (a family: each
    record's), so nothing of one controller leaks into the next."""
    names = [m.name for m in ENGINE_MACROS + HEADER_MACROS if not m.name.endswith("_")]
    names += [f"PNC_FIRST_CELL_{r['id']}" for r in c["records"]]
    return [f"#undef {name}" for name in names]


def _flag(value) -> str:
    return "1" if value else "0"


def _counts(c: dict) -> dict[str, str]:
    g = c["gpensim"]
    bodies = {
        "PNC": f"{c['n']}_##name", "PNC_PLACE_COUNT": str(c["place_count"]),
        "PNC_TRANSITION_COUNT": str(c["transition_count"]), "PNC_VAR_COUNT": str(c["var_count"]),
        "PNC_CANDIDATE_BYTES": f"{(c['transition_count'] + 7) // 8}u", "PNC_IN_FLIGHT": f"{c['in_flight']}u",
        "PNC_CLOCKS": str(c["clocks"]), "PNC_GPENSIM": _flag(g), "PNC_RANDOM": _flag(c["random"]),
        "PNC_ARRAYS": _flag(c["arrays"]),
        "PNC_TIME_BITS": f"{c['N']}_TIME_BITS", "PNC_WHEN_T": f"{c['n']}_when", "PNC_LONG_FT": _flag(c["long_ft"]),
    }
    a = c["arrays"]
    if a:
        n = c["n"]
        bodies.update({"PNC_ARRAY_COUNT": f"{a['count']}u", "PNC_ARRAY_STEPS": f"{a['steps']}u",
                       "PNC_ARRAY_FIRST": f"((unsigned)PNC_R32({n}_array_first[a]))",
                       "PNC_ARRAY_BASE": f"PNC_R8({n}_array_base[a])",
                       "PNC_ARRAY_ARG": f"PNC_R64({n}_array_arg[2u * (a) + (k)])",
                       "PNC_ARRAY_LIST": f"PNC_R64({n}_array_list[i])",
                       "PNC_ARRAY_STEP": f"PNC_R8({n}_array_step[{a['steps']}u * (a) + (k)])"})
    if g:
        bodies.update({
            "PNC_GP_STEP": f"UINT64_C({g['step']}) /* GPenSIM's delta_T, {g['step_text']} TU: a double's bits */",
            "PNC_GP_START": f"UINT64_C({g['start']}) /* the clock's start, {g['start_text']} TU */",
            "PNC_GP_START_TICKS": f"INT64_C({g['start_ticks']})", "PNC_GP_MAX_LOOP": str(g["max_loop_c"]),
            "PNC_GP_PRIORITISED": _flag(g["prioritised"]),
        })
        if g["prioritised"]:
            bodies["PNC_PRIORITY_CLASS"] = f"PNC_R16({c['n']}_priority_class[t])"
        bodies["PNC_GP_DYNAMIC_PRIORITY"] = _flag(g["dynamic_priority"])
        if g["dynamic_priority"]:
            n = c["n"]
            bodies.update({"PNC_PRIORITY_VAR": f"PNC_R16({n}_priority_var[t])",
                           "PNC_PRIORITY_FIXED": f"PNC_R64({n}_priority_fixed[t])",
                           "PNC_NAME_ORDER": f"PNC_R16({n}_name_order[i])"})
    bodies.update({
        "PNC_JOURNAL": f"{c['journal']}u", "PNC_HAS_QUEUES": _flag(c["queues"]),
        "PNC_OUTPUT_TOKENS": _flag(c["output_tokens"]), "PNC_QUEUES": f"{c['queues']}u",
        "PNC_INDEX_CELLS": f"{c['index_cells']}u",
        "PNC_RECORDS": f"{len(c['records'])}u", "PNC_INPUT_COUNT": f"{len(c['inputs'])}u",
        "PNC_INBOX": f"{c['N']}_INBOX" if c["inbox"] else "0u",
        "PNC_TICK_WORK": f"{c['N']}_TICK_WORK", "PNC_MAX_EVENTS_PER_INSTANT": f"{c['max_events']}u", "PNC_COUNT_MAX": f"{c['counter_max']}u",
        "PNC_TICKS_PER_TU": f"INT64_C({c['scale']})", "PNC_PRECISION": str(c["precision"]),
        "PNC_IO": _flag(c["io"]),
    })
    return bodies


def _types(c: dict) -> dict[str, str]:
    read, n = c["read"], c["n"]
    return {
        "PNC_COUNT_T": f"{n}_count", "PNC_RANK_T": c["rank_type"], "PNC_TRANSITION_T": c["transition_type"],
        "PNC_PLACE_T": c["place_type"], "PNC_VAR_T": c["var_type"], "PNC_CELL_T": c["cell_type"], "PNC_NO_CELL": f"(({c['cell_type']}){c['no_cell']})",
        "PNC_FLYING_T": c["flying_type"], "PNC_READ_OFFSET": f"{read[c['offset_type']]}(x)",
        "PNC_READ_PLACE": f"{read[c['place_type']]}(x)", "PNC_READ_RANK": f"{read[c['rank_type']]}(x)",
        "PNC_READ_CELL": f"(({c['cell_type']}){read[c['cell_type']]}(x))",
        "PNC_READ_COUNT": f"{read[c['counter_type']]}(x)",
    }


def _tables(c: dict) -> dict[str, str]:
    """The macros that read the header's tables (and the pools' cell ranges)."""
    read, n, N = c["read"], c["n"], c["N"]
    bodies = {
        "PNC_INHIBITOR_WEIGHT": f"((uint32_t){read[c['extra_type']]}({n}_arc_extra[arc]))" if c["has_extra"]
        else "1u",
        "PNC_ARC_WEIGHT": "1u                   /* every input and output arc has weight 1 */" if c["unit_weights"]
        else f"((uint32_t){read[c['weight_type']]}({n}_arc_weight[arc]))",
        "PNC_SCAN": "(rank)                      /* every priority is the same: rank = index */"
        if c["identity_scan"] else f"{read[c['rank_type']]}({n}_scan[rank])",
        "PNC_RANK": "((unsigned)(t))" if c["identity_scan"] else f"{read[c['rank_type']]}({n}_rank[t])",
    }
    if c["inbox"]:
        bodies["PNC_LETTER_T"] = f"{n}_letter"
    if c["clocks"]:
        bodies["PNC_CLOCK_OF"] = f"{read[c['clock_slot_type']]}({n}_clock_of[t])"
        bodies["PNC_NO_CLOCK"] = c["no_clock"]
        bodies["PNC_CLOCK_TRANSITION"] = f"{read[c['transition_type']]}({n}_clock_transitions[c])"
    pools = [f" + {N}_POOL_{r['c']}" for r in c["records"]]
    for i, r in enumerate(c["records"]):
        bodies[f"PNC_FIRST_CELL_{r['id']}"] = f"(0u{''.join(pools[:i])})"
    bodies["PNC_CELLS"] = f"(0u{''.join(pools)})"
    bodies["PNC_SHAPE"] = f"{read[c['shape_type']]}({n}_arc_shape[t])"
    place = read[c["place_type"]]
    bodies["PNC_ARC_PLACE"] = f"({place}({n}_arc_base[t]) + {place}({n}_arc_place[arc]))"
    for what in ("place", "var"):
        readers = c[f"{what}_readers"]
        bodies[f"PNC_{what.upper()}_READERS"] = f"{read[readers['pattern_type']]}({n}_{what}_readers_of[x])"
    if c["var_count"]:
        bodies["PNC_VAR_GLOBAL"] = f"{read[c['var_type']]}({n}_var_global[i])"
    if c["m0_sparse"]:
        bodies["PNC_M0_MARKED"] = str(c["m0_marked"])
    if c["queues"] and c["output_tokens"]:
        bodies["PNC_OUTPUT_CELL"] = f"((unsigned){read[c['output_cell_type']]}({n}_output_cell[t]))"
    bodies["PNC_FT"] = "((void)(t), INT64_C(0))     /* every constant firing time is 0 */" if c["zero_ft"] \
        else f"PNC_R64({n}_ft[t])"
    return bodies
