"""The toy vehicle's assembly plan (Erlhagen 2014 Sec 4; Silva 2016 Sec 5.2's column order): the
immediate prerequisites of each sub-goal, and the joint-action architecture's connections that
follow from it.

`FIXED` is the plan as the papers give it (`joint.world.PLAN`) and as
`conf/dnf/joint_action.yaml` is wired.
`with_plan(arch, plan)` swaps another plan in, e.g. the one `python -m joint.learn_plan` learns
from a demonstration: it drops the architecture's plan-derived connections (CSGL_done -> CSGL_next
excitation, CSGL_done -> EML_execution) and adds those of `connections(plan)`, which for `FIXED`
are exactly the shipped ones (tests/test_plan_learning.py). The partner's anticipated goal
(IL.attach_wheel -> CSGL_next.nut_H, Erlhagen 2014 Sec 5.1) is part of goal inference and stays
as the YAML wires it.

A plan file is YAML: `prerequisites: {sub-goal: [sub-goal, ...], ...}` over
`joint.world.SUBGOALS`, `base` the root that is always there.
"""

from __future__ import annotations

from pathlib import Path

from dnf.config import ArchitectureConfig, ConnectionConfig
from joint.world import PLAN, SUBGOALS

Plan = dict[str, tuple[str, ...]]

FIXED: Plan = PLAN
#: the most prerequisites one sub-goal may have: any n - 1 of n must stay below ignition (1)
MAX_PREREQ = 3


class PlanError(ValueError):
    pass


def problems(plan: Plan, where: str = "plan") -> list[str]:
    """Every problem of a plan: unknown sub-goals, a sub-goal missing or without
    prerequisites, too many, a cycle (so some sub-goal could never be reached)."""
    p = []
    for s, pre in plan.items():
        if s not in SUBGOALS[1:]:
            p.append(f"{where}: unknown sub-goal {s!r}; sub-goals: {', '.join(SUBGOALS[1:])}")
        if not isinstance(pre, (list, tuple)) or not pre:
            p.append(f"{where}.{s}: needs a non-empty list of prerequisites, got {pre!r}")
            continue
        for x in pre:
            if x not in SUBGOALS:
                p.append(f"{where}.{s}: unknown prerequisite {x!r}")
        if len(pre) > MAX_PREREQ:
            p.append(f"{where}.{s}: {len(pre)} prerequisites, at most {MAX_PREREQ}")
    for s in SUBGOALS[1:]:
        if s not in plan:
            p.append(f"{where}: no prerequisites for {s!r} (base alone is the root)")
    if not p:
        done, left = {"base"}, dict(plan)
        while left:
            ready = [s for s, pre in left.items() if set(pre) <= done]
            if not ready:
                p.append(f"{where}: a cycle: {', '.join(sorted(left))} can never all be "
                         f"reached")
                break
            for s in ready:
                done.add(s)
                del left[s]
    return p


def connections(plan: Plan) -> list[ConnectionConfig]:
    """The plan as couplings (units of conf/dnf/joint_action.yaml: 1 ignites).

    Possible next: each prerequisite done excites CSGL_next of the sub-goal, 1.3 for a single
    one, 1.4 / n each for n (all of them ignite, n - 1 do not). Error in execution: the
    sub-goal done excites its EML_execution population, each prerequisite done inhibits it,
    so it fires while one is missing: +1.3 / -1.3 for one, +(0.3 + n) / -1.0 each for n.
    A sub-goal that needs only the base (always there) has no execution check."""
    out = []
    for s in SUBGOALS[1:]:
        pre = plan[s]
        n = len(pre)
        w = 1.3 if n == 1 else 1.4 / n
        out += [ConnectionConfig(f"CSGL_done.{x}", f"CSGL_next.{s}", w) for x in pre]
    for s in SUBGOALS[1:]:
        pre = plan[s]
        if tuple(pre) == ("base",):
            continue
        n = len(pre)
        out.append(ConnectionConfig(f"CSGL_done.{s}", f"EML_execution.{s}",
                                    1.3 if n == 1 else 0.3 + n))
        out += [ConnectionConfig(f"CSGL_done.{x}", f"EML_execution.{s}",
                                 -1.3 if n == 1 else -1.0) for x in pre]
    return out


def _derived(c: ConnectionConfig) -> bool:
    return c.source.startswith("CSGL_done.") and (
        (c.target.startswith("CSGL_next.") and c.weight > 0)
        or c.target.startswith("EML_execution."))


def with_plan(arch: ArchitectureConfig, plan: Plan) -> ArchitectureConfig:
    """A copy of the joint-action architecture wired by `plan` instead."""
    import copy

    err = problems(plan)
    if err:
        raise PlanError("; ".join(err))
    out = copy.deepcopy(arch)
    out.connections = [c for c in out.connections if not _derived(c)] + connections(plan)
    return out.check()


def of(arch: ArchitectureConfig) -> Plan:
    """The plan an architecture is wired by (its CSGL_done -> CSGL_next excitation)."""
    plan: dict[str, list[str]] = {}
    for c in arch.connections:
        if c.source.startswith("CSGL_done.") and c.target.startswith("CSGL_next.") \
                and c.weight > 0:
            plan.setdefault(c.target.split(".")[1], []).append(c.source.split(".")[1])
    return {s: tuple(pre) for s, pre in plan.items()}


def save(plan: Plan, path: str | Path) -> None:
    import yaml

    from runio.atomic import write_bytes

    write_bytes(Path(path), yaml.safe_dump(
        {"prerequisites": {s: list(p) for s, p in plan.items()}}, sort_keys=False).encode())


def load(path: str | Path) -> Plan:
    """A plan file, checked: one error names every problem."""
    from runio.checks import read_yaml

    path = Path(path)
    d = read_yaml(path, PlanError)
    if not isinstance(d, dict) or set(d) != {"prerequisites"} \
            or not isinstance(d["prerequisites"], dict):
        raise PlanError(f"{path}: expected one key, prerequisites: {{sub-goal: [...]}}")
    plan = {s: tuple(p) if isinstance(p, list) else p for s, p in d["prerequisites"].items()}
    err = problems(plan, str(path))
    if err:
        raise PlanError("; ".join(err))
    return plan
