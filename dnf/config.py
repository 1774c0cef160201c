"""Declarative DNF architectures: fields, populations, connections, external inputs (YAML).

Naming follows the DNF toolkits (cedar, dft): a field element has a `size` (neurons) or, for a
2-D field, a `shape` [rows, cols] (size is then rows x cols), a time scale `tau`, a resting
level `h` (negative: the papers' global inhibition h > 0 is -h here), an
output sigmoid slope `beta` and `threshold`, and a lateral-interaction `kernel`. Populations are
named points spread evenly along their field (centre of population i of P: (i + 0.5) size / P);
on a 2-D field they tile it row by row on a grid of ceil(sqrt(P)) columns.
Connections are declared from source to target, `source: FIELD.pop`, `target: FIELD.pop`, with a
`weight` a_mj: while the source population is suprathreshold, the target gets a Gaussian input of
amplitude weight x the target field's `k` at the target population (Erlhagen 2014 Eq 10, Silva 2016
Eq 4). A target that names a whole field (`target: FIELD`) gets a uniform input instead (a global
boost or, with a negative weight, a switch that disables the field, as Silva 2016's positive emotion
disables the error checks); `source` or `target` may be a list, which declares one connection per
pair. `validate()` collects every problem into one message.

    fields:
      - {name: AOL, size: 60, tau: 10, h: -3, populations: [above, side], kernel: {A: 4}}
    connections:
      - {source: AOL.above, target: IL.nut, weight: 1.0}
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from dnf.behavior import BehaviorConfig
from dnf.hebbian import TraceConfig, WeightsConfig, learn_problems
from dnf.kernel import KernelConfig
from dnf.projection import ProjectionConfig
from runio.checks import build

#: The most memory a field's lateral-interaction matrices may take (float32 n x n each): a
#: field of 16,384 neurons; beyond it a typo in `size` would try to allocate terabytes.
MAX_KERNEL_BYTES = 1 << 30
ORDERS = ("euler", "cosivina")


class ArchitectureError(ValueError):
    pass


@dataclass
class ForgetConfig:
    """Memory that forgets by adapting the resting level (Erlhagen 2014 Eq 11, Bicho et al. 2000):
    while the field holds a bump h relaxes at rate `r_forget` to `h_mono` (mono-stable: the bump
    decays), otherwise at rate `r_restore` back to the field's bistable h."""
    h_mono: float = -8.0
    r_forget: float = 0.0
    r_restore: float = 0.05


@dataclass
class FieldConfig:
    name: str = ""
    size: int = 60
    shape: list[int] = field(default_factory=list)   # [rows, cols] (2-D) or [a, b, c] (3-D)
    # the boundary: circular wraps the kernel's distances and inputs around (a ring; a torus
    # in 2-D), as cosivina's circular fields; not circular: the field ends at its edges
    circular: bool = False
    tau: float = 10.0
    h: float = -3.0
    beta: float = 4.0
    threshold: float = 0.0
    output: str = "sigmoid"        # sigmoid | step (Amari's Heaviside)
    kernel: KernelConfig = field(default_factory=KernelConfig)
    k: float = 1.0                 # scale of all coupling input (Erlhagen 2014 Eq 10)
    pop_sigma: float = 3.0         # width of the Gaussian input at a population (neurons)
    noise: float = 0.0             # std of the white noise on du (per sqrt(time))
    populations: list[str] = field(default_factory=list)
    forget: ForgetConfig | None = None

    def __post_init__(self):
        if 2 <= len(self.shape) <= 3 and all(isinstance(d, int) and d > 0 for d in self.shape):
            self.size = int(np.prod(self.shape))

    @property
    def dims(self) -> int:
        """0 for a node (one neuron, no shape), 1 for a field of `size`, else len(shape)."""
        return len(self.grid())

    def grid(self) -> tuple[int, ...]:
        """Neurons along each dimension (a node: none)."""
        if self.shape:
            return tuple(self.shape)
        return () if self.size == 1 else (self.size,)

    def coords(self) -> np.ndarray:
        """(size, dims) position of each neuron (grid steps, centred in its cell; a node and
        a 1-D field: one column), in the order of the flat state (row-major)."""
        if len(self.shape) < 2:
            return (np.arange(self.size) + 0.5)[:, None]
        return np.indices(self.shape).reshape(len(self.shape), -1).T + 0.5

    def periods(self) -> tuple[int, ...] | None:
        """Neurons along each dimension of a circular field (None: not circular)."""
        if not self.circular:
            return None
        return tuple(self.shape) if self.shape else (self.size,)

    def pop_grid(self) -> tuple[int, int]:
        P = max(len(self.populations), 1)
        if not self.shape:
            return 1, P
        cols = int(np.ceil(np.sqrt(P)))
        return int(np.ceil(P / cols)), cols

    def cell(self) -> np.ndarray:
        """Extent of one population's cell along each dimension."""
        rows, cols = self.pop_grid()
        if not self.shape:
            return np.array([self.size / cols])
        return np.array([self.shape[0] / rows, self.shape[1] / cols])

    def centre_xy(self, pop: str) -> np.ndarray:
        i = self.populations.index(pop)
        rows, cols = self.pop_grid()
        if not self.shape:
            return np.array([(i + 0.5) * self.size / cols])
        return (np.array([i // cols, i % cols]) + 0.5) * self.cell()

    def centre(self, pop: str) -> float:
        """Position along a 1-D field (along the columns of a 2-D one)."""
        return float(self.centre_xy(pop)[-1])


@dataclass
class ConnectionConfig:
    source: str = ""
    target: str = ""
    weight: float = 1.0


@dataclass
class ArchitectureConfig:
    name: str = ""
    dt: float = 1.0
    # euler: each step's lateral input from the state it starts from; cosivina: the same but
    # for the first step after a reset, which has none (dnf.architecture.Architecture.step)
    order: str = "euler"
    fields: list[FieldConfig] = field(default_factory=list)
    connections: list[ConnectionConfig] = field(default_factory=list)
    # graded couplings between fields of any dimension (dnf.projection), Hebbian weights and
    # memory traces (dnf.hebbian)
    projections: list[ProjectionConfig] = field(default_factory=list)
    weights: list[WeightsConfig] = field(default_factory=list)
    traces: list[TraceConfig] = field(default_factory=list)
    # elementary behaviours, each expanded into its fields and projections (dnf.behavior)
    behaviors: list[BehaviorConfig] = field(default_factory=list)

    def field(self, name: str) -> FieldConfig:
        for f in self.fields:
            if f.name == name:
                return f
        raise KeyError(name)

    def expanded(self) -> ArchitectureConfig:
        """The architecture with its elementary behaviours' fields and projections added."""
        if not self.behaviors:
            return self
        fields = [FieldConfig(**d) for b in self.behaviors for d in b.fields()]
        projections = [pr for b in self.behaviors for pr in b.projections()]
        return replace(self, fields=self.fields + fields,
                       projections=self.projections + projections, behaviors=[])

    def validate(self) -> list[str]:
        p = [q for i, b in enumerate(self.behaviors) for q in b.validate(f"behaviors[{i}]")]
        return p + (self.expanded()._validate() if not p else [])

    def _validate(self) -> list[str]:
        p = []
        names = [f.name for f in self.fields]
        for n in sorted({n for n in names if names.count(n) > 1}):
            p.append(f"duplicate field name {n!r}")
        if self.dt <= 0:
            p.append(f"dt must be > 0, got {self.dt}")
        if self.order not in ORDERS:
            p.append(f"order must be one of {', '.join(ORDERS)}, got {self.order!r}")
        for f in self.fields:
            w = f"field {f.name or '<unnamed>'}"
            if not f.name or "." in f.name:
                p.append(f"{w}: a field needs a name without dots")
            if f.tau <= 0:
                p.append(f"{w}: tau must be > 0, got {f.tau}")
            if f.size < 1:
                p.append(f"{w}: size must be >= 1, got {f.size}")
            for k in ("beta", "k", "pop_sigma"):
                if not getattr(f, k) > 0:
                    p.append(f"{w}: {k} must be > 0, got {getattr(f, k)}")
            if f.noise < 0:
                p.append(f"{w}: noise must be >= 0, got {f.noise}")
            if f.shape and (len(f.shape) not in (2, 3) or not all(isinstance(d, int) and d > 0
                                                                  for d in f.shape)):
                p.append(f"{w}: shape must be [rows, cols] or [a, b, c] of positive integers, "
                         f"got {f.shape}")
            if len(f.shape) == 3 and f.populations:
                p.append(f"{w}: a 3-D field has no populations (couple it by projections)")
            if f.output not in ("sigmoid", "step"):
                p.append(f"{w}: output must be sigmoid or step, got {f.output!r}")
            if f.tau > 0 and self.dt > f.tau:
                p.append(f"{w}: dt {self.dt} exceeds tau {f.tau} (Euler would be unstable)")
            for n in sorted({n for n in f.populations if f.populations.count(n) > 1}):
                p.append(f"{w}: duplicate population {n!r}")
            for n in f.populations:
                if not n or "." in n or "@" in n:
                    p.append(f"{w}: population name {n!r} must be non-empty, without . or @")
            if len(f.populations) > f.size:
                p.append(f"{w}: {len(f.populations)} populations do not fit in {f.size} neurons")
            p += f.kernel.validate(w)
        kernel_bytes = sum(4 * f.size ** 2 for f in self.fields)
        if kernel_bytes > MAX_KERNEL_BYTES:
            big = max(self.fields, key=lambda f: f.size)
            p.append(f"fields' interaction matrices would take {kernel_bytes / 2**30:.3g} GiB, "
                     f"more than {MAX_KERNEL_BYTES / 2**30:.0f} GiB (largest: field {big.name} "
                     f"of size {big.size})")
        for i, c in enumerate(self.connections):
            for end in ("source", "target"):
                ref = getattr(c, end)
                problem = self.resolve_problem(ref, whole_field=end == "target")
                if problem:
                    p.append(f"connection {i} ({c.source} -> {c.target}): {end} {problem}")
        p += self._graded_problems()
        return p

    def _grid(self, name) -> tuple[int, ...] | None:
        try:
            return self.field(name).grid()
        except (KeyError, TypeError):
            return None

    def _graded_problems(self) -> list[str]:
        """Projections, Hebbian weights and traces: known fields, compatible dimensions, and
        learning rules only where learning is allowed."""
        p = []

        def window(ref):
            return self.resolve_problem(ref, whole_field=True)

        def unknown(w, *names):
            return [f"{w}: unknown field {n!r}" for n in names if self._grid(n) is None]

        for i, c in enumerate(self.projections):
            w = f"projection {i} ({c.source} -> {c.target})"
            p += unknown(w, c.source, c.target)
            p += c.problems(w, self._grid(c.source), self._grid(c.target))
        for i, c in enumerate(self.weights):
            w = f"weights {i} ({c.source} -> {c.target})"
            p += unknown(w, c.source, c.target)
            if c.frozen and c.learn is not None:
                p.append(f"{w}: a learning rule on a frozen coupling (drop learn, or frozen)")
            p += learn_problems(w, c.learn, window)
        seen = set()
        for i, c in enumerate(self.traces):
            w = f"trace {i} ({c.field})"
            p += unknown(w, c.field)
            if c.field in seen:
                p.append(f"{w}: field {c.field!r} has a trace already")
            seen.add(c.field)
            p += learn_problems(w, c.learn, window)
        return p

    def resolve_problem(self, ref: str, whole_field: bool = False) -> str | None:
        if whole_field and isinstance(ref, str) and "." not in ref:
            return None if any(f.name == ref for f in self.fields) else \
                f"{ref!r}: unknown field {ref!r}"
        if not isinstance(ref, str) or ref.count(".") != 1:
            return f"{ref!r} must be FIELD.population" + (" or FIELD" if whole_field else "")
        fname, pop = ref.split(".")
        try:
            f = self.field(fname)
        except KeyError:
            return f"{ref!r}: unknown field {fname!r}"
        if pop not in f.populations:
            return f"{ref!r}: unknown population {pop!r} of {fname} (has {f.populations})"
        return None

    def check(self) -> ArchitectureConfig:
        problems = self.validate()
        if problems:
            raise ArchitectureError(f"architecture {self.name or '<unnamed>'}: "
                                    + "; ".join(problems))
        return self

    def to_dict(self) -> dict:
        return asdict(self)


def from_dict(d: dict, name: str = "") -> ArchitectureConfig:
    """Build (and validate) an architecture from plain data: every key type-checked by the
    dataclasses' annotations (a string for a number, 10.5 neurons, NaN, a bare string for a
    list are errors), unknown keys are errors too."""
    problems: list[str] = []
    if not isinstance(d, dict):
        raise ArchitectureError(f"architecture {name or '<unnamed>'}: expected a mapping")
    if "expanded_by" in d:     # a template (e.g. conf/dnf/selector.yaml), not an architecture
        raise ArchitectureError(f"architecture {name or '<unnamed>'}: a template, to be "
                                f"expanded by {d['expanded_by']}")
    # `templates:` only holds YAML anchors that fields merge in (`<<: *decision`)
    top = build(ArchitectureConfig, {k: v for k, v in d.items()
                                     if k not in ("fields", "connections", "templates")},
                "architecture", problems)
    top.name = top.name or name
    for key in ("fields", "connections"):
        if not isinstance(d.get(key, []), list):
            problems.append(f"{key} must be a list, got {d[key]!r}")
    fields = d.get("fields", []) if isinstance(d.get("fields", []), list) else []
    top.fields = [build(FieldConfig, f, f"fields[{i}]", problems) for i, f in enumerate(fields)]
    top.connections = []
    conns = d.get("connections", []) if isinstance(d.get("connections", []), list) else []
    for i, c in enumerate(conns):
        if not isinstance(c, dict):
            top.connections.append(build(ConnectionConfig, c, f"connections[{i}]", problems))
            continue
        ends = {}
        for end in ("source", "target"):      # lists: one connection per pair
            v = c.get(end, "")
            ends[end] = v if isinstance(v, list) else [v]
            if isinstance(v, list) and not v:
                problems.append(f"connections[{i}].{end} is an empty list (no connection)")
        for s_ in ends["source"]:
            for t in ends["target"]:
                top.connections.append(build(ConnectionConfig, {**c, "source": s_, "target": t},
                                             f"connections[{i}]", problems))
    if problems:
        raise ArchitectureError(f"architecture {top.name or '<unnamed>'}: "
                                + "; ".join(dict.fromkeys(problems)))
    return top.check()


def load(path: str | Path) -> ArchitectureConfig:
    """Read and validate a YAML architecture (e.g. conf/dnf/joint_action.yaml)."""
    import yaml

    path = Path(path)
    try:
        d = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise ArchitectureError(f"{path}: cannot read ({e})") from e
    if not isinstance(d, dict):
        raise ArchitectureError(f"{path}: expected a mapping at the top")
    try:
        return from_dict(d, name=path.stem)
    except ArchitectureError as e:
        raise ArchitectureError(f"{path}: {e}") from e
