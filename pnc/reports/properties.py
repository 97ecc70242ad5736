"""The properties' answers and the two semantics, in words: shared by the
text, markdown and HTML reports, so that all three say the same thing.

Every verdict of `pnc analyse` is about the *untimed* runs (each firing an
instant, in any order: the classical semantics the explorer uses); where
the analysis also proved it for every *timed* run (a firing takes its
inputs when it starts and gives its outputs when it completes, as the
controllers run), `ScopeResult.semantics` says so, per verdict, and each
property carries its own timed answer (docs/analysis.md, "Timed semantics").
"""

from __future__ import annotations

from pnc.analysis.results import ScopeResult

#: once at the top of every report
LEGEND = ("Untimed runs: every order in which the transitions can fire, each firing an instant (the classical "
          "Petri-net semantics the verdicts are computed in). Timed runs: how pnc simulate and the generated "
          "controllers run, a firing taking its inputs when it starts and giving its outputs when it completes, "
          "whatever the firing times. Every verdict holds for the untimed runs; those marked \"timed too\" hold "
          "for every timed run as well.")

#: once, when some verdict is tagged "for the P/T skeleton only" (ScopeResult.caveats)
SKELETON_LEGEND = ("A verdict tagged \"for the P/T skeleton only\" is about the net without its run-time logic (the "
                   "guards it names not evaluated, priorities ignored): that logic can only forbid firings, so it "
                   "may add a deadlock, kill a transition or rule a witness out. Upper bounds, safety, transitions "
                   "found dead and AG properties found true hold for the model itself.")

#: how an answer was found, in words
METHODS = {"structural": "proven from the structure (place bounds, P-invariants)",
           "explicit": "by exploring the reachable markings",
           "symbolic": "by a symbolic exploration (decision diagrams)",
           "state equation": "proven by the state equation (an integer programme over the firing counts)",
           "explicit, state equation": "by exploring the reachable markings up to the bound the state equation "
                                       "proves",
           "query simplification": "proven by simplifying the formula (transitions that never fire, places "
                                   "that never change)"}


def timed_too(r: ScopeResult, verdict: str) -> bool:
    """Whether `verdict` (a ScopeResult field) also holds for every timed run."""
    if "timed" not in r.semantics.get(verdict, ()):
        return False
    # transitions dead untimed never start in a timed run; but "none dead" untimed says nothing about timed runs
    return verdict != "dead_transitions" or bool(r.dead_transitions)


def deadlock_free_untimed_only(r: ScopeResult) -> str | None:
    """Why a deadlock-free verdict is not proven for the timed runs (None
    when it is, or when there is no such verdict)."""
    if r.deadlock_free is not True or timed_too(r, "deadlock_free"):
        return None
    timed = r.timed
    if not timed:
        return "not proven for the timed runs"
    if not timed["complete"]:
        return f"not proven for the timed runs: {_stopped(timed)}"
    if timed.get("possible_deadlocks"):
        return "not proven for the timed runs: possible timed deadlocks below"
    return "not proven for the timed runs"


def _stopped(timed: dict) -> str:
    reason = timed.get("stop_reason") or "not explored"
    if reason.startswith("the split net was not explored"):
        return reason.replace("the split net", "their exploration")
    # a symbolic exploration counts no states until its fixpoint
    after = f" after {timed['explored_states']:,} states" if timed.get("explored_states") else ""
    if reason == "time":
        return f"their exploration ran out of time{after}"
    if reason == "work":
        return f"their exploration ran out of its work budget{after}"
    return f"their exploration stopped ({reason}){after}"


def timed_summary(r: ScopeResult) -> list[str]:
    """What the exploration of the timed runs found (empty when the untimed
    graph already covers them and no separate exploration was needed)."""
    timed = r.timed
    if not timed:
        return []
    split = timed["split"]
    how = (f"explored with {_names(split)} split into a start and a completion" if split else
           "explored with the priorities dropped")
    if not timed["complete"]:
        return [f"timed runs: {how}; {_stopped(timed)}, so only the verdicts marked \"timed too\" hold for them"]
    found = f"{timed['explored_states']:,} markings"
    if timed["deadlock_free"]:
        return [f"timed runs: {how} ({found}): deadlock-free in every timed run"]
    lines = [(f"timed runs: {how} ({found}): not proven deadlock-free; possible timed deadlocks (the firing times "
              "may rule them out):")]
    for dead in timed["possible_deadlocks"]:
        marking = ", ".join(f"{p}={v}" for p, v in dead["marking"].items()) or "(empty)"
        lines.append(f"  {marking} after {timed_steps(dead['trace'], split) or 'nothing (m0)'}")
    return lines


def _names(names, limit: int = 6) -> str:
    if len(names) <= limit:
        return ", ".join(names)
    return ", ".join(names[:limit]) + f" and {len(names) - limit} more"


def timed_steps(trace, split) -> str:
    """A firing sequence of the start/complete split net in words:
    'tA starts, tA completes, tB fires'; a start not completed at the end is
    said to be still firing."""
    split = set(split)
    words, firing = [], []
    for name in trace:
        started = name.removesuffix(":complete")
        if started != name:
            words.append(f"{started} completes")
            if started in firing:
                firing.remove(started)
        elif name in split or f"{name}:complete" in trace:
            words.append(f"{name} starts")
            firing.append(name)
        else:
            words.append(f"{name} fires")
    text = ", ".join(words)
    still = list(dict.fromkeys(firing))
    if len(still) == 1:
        text += f" (and {still[0]} is still firing: its inputs are taken, its outputs not given yet)"
    elif still:
        text += f" (and {', '.join(still)} are still firing)"
    return text


# --------------------------------------------------------------------------
# Properties


def value_text(prop) -> str:
    """The untimed answer: true / false / a bound / unbounded / unknown."""
    value = prop.value
    if value is None:
        return "unknown"
    if isinstance(value, bool):
        return "true" if value else "false"
    return "unbounded (ω)" if value == "omega" else str(value)


def meaning(prop) -> str:
    """What the untimed answer means, for a reader who does not read CTL."""
    if prop.value is None:
        return f"not decided: {prop.reason}" if prop.reason else "not decided"
    return prop.kind.meaning(prop.value, places=len(prop.formula.split(",")))


def method_text(prop) -> str:
    if not prop.method:
        return ""
    return METHODS.get(prop.method, f"by the {prop.method} engine")


#: the engines whose witnesses are real firing sequences, not always the shortest
NOT_SHORTEST = ("symbolic", "por")


def witness_text(prop) -> tuple[str, str] | None:
    """(label, firing sequence) of the untimed witness, if there is one."""
    if not prop.witness and not prop.loop:
        return None
    engine = (prop.method or "").split(",")[0]
    # a breadth-first search (explicit) finds a shortest sequence; the symbolic engine and partial-order
    # reduction find one, often longer (issue 21: 17 firings where 9 do)
    from pnc.analysis.reduce import fuses

    label = "after firing" if engine not in NOT_SHORTEST else \
        (f"after firing (found by the {engine} engine; a shorter sequence may exist: "
         "--engine explicit finds the shortest)")
    if engine not in NOT_SHORTEST and fuses(getattr(prop, "reduction", None)):
        # shortest on the reduced net, where a fused transition is one firing of several
        label = ("after firing (found on the reduced net, where fused transitions count as one firing; "
                 "a shorter sequence may exist: --no-reductions finds the shortest)")
    steps = " ".join(prop.witness or ()) or "nothing (m0)"
    if prop.loop:
        steps += f", then repeat {' '.join(prop.loop)}"
    return label, steps


def timed_text(prop, r: ScopeResult) -> str:
    """The answer for every timed run, in words ("" when none was asked:
    an MCC formula is about the untimed semantics only)."""
    timed = prop.timed
    if timed is None:
        return ""
    value = timed.get("value")
    if "possible_witness" in timed:
        possibly = prop.kind.possibly
        split = (r.timed or {}).get("split", ()) if timed.get("source") == "split net" else ()
        steps = timed_steps(timed["possible_witness"], split) or "nothing (m0)"
        return f"{possibly}, if the firing times allow: {steps}"
    if value is None:
        return f"unknown ({timed['reason']})" if timed.get("reason") else "unknown"
    if not prop.kind.asks_formula:
        if value == prop.value:
            return "timed too"
        return "unbounded (ω)" if value == "omega" else f"at most {value} (tokens in flight)"
    return "timed too" if value == prop.value else ("true" if value else "false")


#: where a property has no timed answer: MCC formulas are about the classical semantics
NOT_ASKED = "not asked (an untimed formula)"


def counts(properties) -> str:
    """'5 true, 2 false, 1 bound' for a heading."""
    tally = {"true": 0, "false": 0, "bound": 0, "unbounded (ω)": 0, "unknown": 0}
    for prop in properties:
        value = value_text(prop)
        tally["bound" if value not in tally else value] += 1
    shown = [f"{n} {key}" + ("s" if key == "bound" and n != 1 else "") for key, n in tally.items() if n]
    return ", ".join(shown)
