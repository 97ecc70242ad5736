"""The analysis results: one `ScopeResult` per module / composed model, in a
`Report`.  `None` means unknown and is `null` in JSON (`to_json`, stable and
documented in docs/analysis.md); pnc.reports.verdicts renders them for people.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

#: verdicts that describe the P/T skeleton only when transitions carry run-time
#: logic (a guard can add a deadlock or kill a transition; it cannot add tokens)
SKELETON_ONLY = ("deadlock_free", "deadlocks", "live", "live_transitions", "reversible", "home_marking",
                 "states", "edges", "quiescent_states")


@dataclass(frozen=True)
class Deadlock:
    marking: dict          # place -> tokens (places with no token left out)
    trace: tuple           # transition names, shortest from m0
    trace_spans: tuple = ()  # "file:line:col" of each transition's declaration


@dataclass(frozen=True)
class ScopeResult:
    scope: str                      # "module" | "model"
    name: str
    places: int
    transitions: int
    complete: bool
    stop_reason: str | None = None
    seconds: float = 0.0
    states: int | None = None
    edges: int | None = None
    explored_states: int = 0
    bounded: bool | None = None
    bounds: dict = field(default_factory=dict)  # place -> int | "omega" | None
    k_bound: int | None = None
    safe: bool | None = None
    max_token_sum: int | None = None
    observed_max: dict | None = None
    pumping: dict | None = None
    covering_witness: dict | None = None
    coverability_nodes: int | None = None
    coverability_complete: bool | None = None
    deadlock_free: bool | None = None
    deadlocks: list = field(default_factory=list)
    dead_transitions: list | None = None
    live: bool | None = None
    live_transitions: list | None = None
    reversible: bool | None = None
    home_marking: bool | None = None
    home_states: int | None = None
    terminal_components: int | None = None
    p_invariants: list = field(default_factory=list)
    t_invariants: list = field(default_factory=list)
    invariants_complete: dict = field(default_factory=dict)
    conservative: bool | None = None
    strictly_conservative: bool | None = None
    guarded_transitions: list = field(default_factory=list)
    # transitions whose logic draws random numbers: each draw is a free choice over its range, never one
    # sampled value (nothing here depends on the seed)
    random_draws: list = field(default_factory=list)
    environment: list = field(default_factory=list)
    closure: list = field(default_factory=list)
    bytes_per_state: float | None = None
    priorities: str = "none"        # "none" (no ip) | "ignored" (default) | "filter"
    bound_reasons: dict | None = None  # place -> "p-invariant" | "inhibitor" (incomplete explorations)
    properties: list = field(default_factory=list)  # PropertyResult (pnc.analysis.properties), declared order
    properties_only: bool = False   # --properties-only: no other verdict was computed
    timed: dict | None = None       # the split net's verdicts, where the atomic graph does not cover the timed runs
    untimed_bounds: dict | None = None  # the atomic graph's maxima, where `bounds` had to be raised for timed runs
    semantics: dict = field(default_factory=dict)  # verdict -> ["untimed"] or ["untimed", "timed"]
    engine: str = "explicit"        # the engine that answered: "explicit" | "symbolic" | "por"
    reduction: str | None = None    # the reduction behind the verdicts (POR), None: the full state space
    quiescent_states: int | None = None  # markings where only the environment can move, inputs empty
    quiescent_witness: dict | None = None  # {"marking", "trace"} of the first one found
    composition: dict | None = None  # verdicts from the modules alone (pnc.analysis.composition), when used
    written_elsewhere: dict = field(default_factory=dict)  # a module's place -> the other modules that change it
    template: str | None = None     # the module's template, for an instance (the reports merge agreeing ones)
    own_names: tuple = ()           # its places and transitions in declaration order (reports only, not JSON)

    @property
    def over_approximated(self) -> list[str]:
        """Verdicts that hold for the skeleton only: guards restrict it, and
        ignored priorities (the default) widen it."""
        return list(SKELETON_ONLY) if self.guarded_transitions or self.priorities == "ignored" else []

    def approximation_reasons(self) -> list[str]:
        """Why the skeleton has more behaviour than the model, in words."""
        reasons = []
        guarded = self.guarded_transitions
        if len(guarded) == 1:
            reasons.append(f"the guard of {guarded[0]} is not evaluated")
        elif 1 < len(guarded) <= 3:
            reasons.append(f"the guards of {', '.join(guarded)} are not evaluated")
        elif guarded:
            reasons.append(f"the guards of {len(guarded)} transitions are not evaluated")
        if self.priorities == "ignored":
            reasons.append("priorities are ignored")
        return reasons

    def caveats(self, verdict: str) -> list[str]:
        """What limits `verdict` (a field name, e.g. "deadlock_free"), in
        words a report prints beside it: empty when it holds for the model
        itself.  Extra behaviour of the skeleton (guards not evaluated,
        priorities ignored) cannot add tokens, so upper bounds, a transition
        found dead and an AG found true stand; the other answers may be
        artefacts of it."""
        found = []
        skeleton_bound = verdict in ("bounded", "safe") and getattr(self, verdict) is False
        dead_none = verdict == "dead_transitions" and self.dead_transitions == []
        if self.over_approximated and (verdict in SKELETON_ONLY or skeleton_bound or dead_none):
            found.append(skeleton_caveat(self))
        return found + self.module_alone()

    def property_caveats(self, prop) -> list[str]:
        """`caveats` for one PropertyResult: an AG found false, an EF found
        true and an ω may come from behaviour the model does not have."""
        found = []
        if self.over_approximated and prop.kind.doubtful(prop.value):
            found.append(skeleton_caveat(self))
        return found + self.module_alone()

    def module_alone(self) -> list[str]:
        """For a module whose places other modules change: every verdict is
        about the module alone, those places changed by it only."""
        if self.scope != "module" or not self.written_elsewhere:
            return []
        by = [f"{place} is written by {' and '.join(modules)}" for place, modules in self.written_elsewhere.items()]
        return [f"for module {self.name} alone; " + "; ".join(by)]

    def to_json(self) -> dict:
        data = asdict(self)
        del data["own_names"]  # the reports' means of comparing instances; the JSON names them elsewhere
        data["deadlocks"] = [{"marking": d.marking, "trace": list(d.trace), "trace_spans": list(d.trace_spans)}
                             for d in self.deadlocks]
        data["over_approximated"] = self.over_approximated
        data["caveats"] = {v: self.caveats(v) for v in CAVEATED if self.caveats(v)}
        data["properties"] = [{**p.to_json(), "caveats": self.property_caveats(p)} for p in self.properties]
        return data


#: the verdicts that `ScopeResult.caveats` qualifies (JSON: "caveats")
CAVEATED = ("bounded", "safe", "deadlock_free", "dead_transitions", "live", "reversible", "home_marking", "states")


def skeleton_caveat(r: ScopeResult) -> str:
    return "for the P/T skeleton only: " + " and ".join(r.approximation_reasons())


@dataclass(frozen=True)
class Report:
    pnc_version: str
    model: str
    results: tuple[ScopeResult, ...]

    def to_json(self) -> dict:
        return {"pnc_version": self.pnc_version, "model": self.model,
                "results": [r.to_json() for r in self.results]}
