"""The selector's DNF architecture made for a loaded model: conf/dnf/selector.yaml expanded with
its learned intentions and the shared goals (the YAML's header gives the template syntax), then
built and validated by `dnf.config` like any architecture.

What the loop reads and writes must be there: `REQUIRED` names each field and the populations it
must have; an architecture that does not fit the model (a field missing, an intention without its
population) is one clear error naming each problem.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import yaml

from dnf.config import ArchitectureConfig, ArchitectureError, from_dict
from selector.intentions import Intention

ROOT = Path(__file__).resolve().parent.parent
SELECTOR = ROOT / "conf" / "dnf" / "selector.yaml"
#: field -> the populations the loop uses ($intentions, $first, $goals: as in the YAML)
REQUIRED = {"AOL_first": ["$first"], "AOL_side": ["side"], "ASL": ["$intentions"],
            "NOVEL": ["novel"],
            "IL": ["$goals"], "GOAL": ["$goals"], "TASK": ["imitate", "complete", "take_turns"],
            "TURN": ["robot"], "DONE": ["$goals"], "DONE_act": ["$intentions"],
            "IMITATE": ["$intentions"], "COMPLETE": ["$intentions"], "TURNS": ["$intentions"],
            "EML": ["$goals"], "AEL": ["$intentions", "warn"]}


def _lists(intentions: list[Intention], goals: list[str]) -> dict[str, list[str]]:
    return {"$intentions": [i.name for i in intentions],
            "$first": list(dict.fromkeys(i.first for i in intentions)),
            "$goals": list(goals)}


def _populations(pops, lists, where, problems) -> list:
    if not isinstance(pops, list):
        return pops                       # dnf.config reports it
    out = []
    for p in pops:
        if isinstance(p, str) and p.startswith("$"):
            if p not in lists:
                problems.append(f"{where}: unknown list {p!r} (known: {', '.join(lists)})")
            else:
                out += lists[p]
        else:
            out.append(p)
    return out


def _fill(text, a: Intention | None, g: str | None):
    if not isinstance(text, str):
        return text
    if a is not None:
        text = text.replace("$a.first", a.first).replace("$a.second", a.second)
        text = text.replace("$a", a.name)
    if g is not None:
        text = text.replace("$g", g)
    return text


def expand(doc: dict, intentions: list[Intention], goals: list[str]) -> dict:
    """The template `doc` with every `$list`, `for:` and `when:` expanded (plain data)."""
    problems: list[str] = []
    lists = _lists(intentions, goals)
    out = {k: v for k, v in doc.items() if k not in ("fields", "connections", "expanded_by")}
    out["fields"] = []
    for i, f in enumerate(doc.get("fields") or []):
        if isinstance(f, dict) and "populations" in f:
            f = {**f, "populations": _populations(f["populations"], lists, f"fields[{i}]",
                                                  problems)}
        out["fields"].append(f)
    out["connections"] = []
    for i, c in enumerate(doc.get("connections") or []):
        if not isinstance(c, dict) or "for" not in c:
            if isinstance(c, dict) and "when" in c:
                problems.append(f"connections[{i}]: 'when' needs 'for'")
            out["connections"].append(c)
            continue
        loop, when = c["for"], c.get("when")
        if not isinstance(loop, list) or not loop or not set(loop) <= {"a", "g"} or \
                len(set(loop)) != len(loop):
            problems.append(f"connections[{i}]: 'for' must be [a], [g] or [a, g], got {loop!r}")
            continue
        if when not in (None, "reaches", "not_reaches") or (when and loop != ["a", "g"]):
            problems.append(f"connections[{i}]: 'when' must be reaches or not_reaches with "
                            f"for: [a, g], got {when!r}")
            continue
        only = c.get("only") or {}
        if not isinstance(only, dict) or not set(only) <= {"first", "second"} or \
                ("a" not in loop and only):
            problems.append(f"connections[{i}]: 'only' must be {{first: P}} and/or "
                            f"{{second: P}} with for: [a, ...], got {only!r}")
            continue
        over_a = [a for a in intentions if all(getattr(a, k) == v for k, v in only.items())] \
            if "a" in loop else [None]
        over_g = goals if "g" in loop else [None]
        body = {k: v for k, v in c.items() if k not in ("for", "when", "only")}
        for a, g in itertools.product(over_a, over_g):
            if when is not None and (g in a.goals) != (when == "reaches"):
                continue
            out["connections"].append({k: ([_fill(x, a, g) for x in v] if isinstance(v, list)
                                           else _fill(v, a, g)) for k, v in body.items()})
    if problems:
        raise ArchitectureError("; ".join(problems))
    return out


def fit_problems(doc: dict, intentions: list[Intention], goals: list[str]) -> list[str]:
    """What the loop needs and the expanded architecture `doc` lacks (see `REQUIRED`)."""
    lists = _lists(intentions, goals)
    p = []
    names = {f.get("name"): f.get("populations") or [] for f in doc.get("fields") or []
             if isinstance(f, dict)}
    for fld, pops in REQUIRED.items():
        if fld not in names:
            p.append(f"field {fld} missing (the selector reads and writes it)")
            continue
        want = _populations(pops, lists, fld, [])
        lack = [x for x in want if not isinstance(names[fld], list) or x not in names[fld]]
        if lack:
            p.append(f"field {fld} lacks populations {lack} (the model's intentions "
                     f"{lists['$intentions']}, goals {goals})")
    return p


def build(intentions: list[Intention], goals: list[str],
          path: Path | str = SELECTOR) -> ArchitectureConfig:
    """The selector architecture for these intentions and goals, validated; one
    ArchitectureError naming the file and every problem otherwise."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise ArchitectureError(f"{path}: cannot read ({' '.join(str(e).split())})") from e
    if not isinstance(doc, dict):
        raise ArchitectureError(f"{path}: expected a mapping at the top")
    try:
        expanded = expand(doc, intentions, goals)
        problems = fit_problems(expanded, intentions, goals)
        if problems:
            raise ArchitectureError("does not fit the model: " + "; ".join(problems))
        return from_dict(expanded, name=path.stem)
    except ArchitectureError as e:
        raise ArchitectureError(f"{path}: {e}") from e
