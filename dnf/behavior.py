"""An elementary behaviour (EB; NARLE Fig 2a, after Richter, Sandamirskaya & Schöner 2012):
fields and projections that an architecture declares under `behaviors:` and that expand to

- `<name>_intention_node` (0-D, self-sustaining): the behaviour is on;
- `<name>_intention` (1-D): the behaviour's parameter, e.g. where to move; it peaks where its
  task input is while the intention node boosts it (projection node -> field); its peak sets
  the motor attractor (read it with `Architecture.field_u`);
- `<name>_cos` (1-D): the condition of satisfaction, preshaped by the prediction from the
  intention (projection intention -> CoS, below threshold alone) and driven by the perceived
  state (an input the architecture's user sets, below threshold alone): it peaks where the two
  match;
- `<name>_cos_node` (0-D): on iff the CoS field has a peak (max projection), and it inhibits
  the intention node, which ends the behaviour.

    behaviors:
      - {name: reach, size: 50}

Our constants (the paper has none) make the intention node bistable (on after a go input,
held on without it), the intention field and the CoS field each need both of their inputs, and
the CoS node's inhibition outweigh the intention node's self-excitation.
"""

from __future__ import annotations

from dataclasses import dataclass

from dnf.kernel import KernelConfig
from dnf.projection import ProjectionConfig


@dataclass
class BehaviorConfig:
    name: str = ""
    size: int = 50           # neurons of the intention and CoS fields
    tau: float = 5.0         # time scale of all four
    node_tau: float = 2.0
    boost: float = 2.0       # intention node -> intention field (uniform)
    prediction: float = 2.0  # intention field -> CoS field (below threshold alone)
    inhibition: float = -6.0  # CoS node -> intention node

    def validate(self, where: str) -> list[str]:
        p = []
        if not self.name or "." in self.name:
            p.append(f"{where}: a behaviour needs a name without dots")
        if self.size < 2:
            p.append(f"{where}: size must be >= 2, got {self.size}")
        for k in ("tau", "node_tau"):
            if not getattr(self, k) > 0:
                p.append(f"{where}: {k} must be > 0, got {getattr(self, k)}")
        if self.inhibition >= 0:
            p.append(f"{where}: inhibition must be < 0 (the CoS node ends the behaviour), "
                     f"got {self.inhibition}")
        return p

    def names(self) -> dict[str, str]:
        n = self.name
        return {"intention_node": f"{n}_intention_node", "intention": f"{n}_intention",
                "cos": f"{n}_cos", "cos_node": f"{n}_cos_node"}

    def fields(self) -> list[dict]:
        """The four fields, as FieldConfig keyword dicts."""
        n = self.names()
        node = KernelConfig(A=3.0, sigma=1.0, w_inhib=0.0)         # w(0) = 3: self-sustain
        # weak: the two fields follow their inputs and hold no peak of their own
        peak = KernelConfig(A=0.1, sigma=2.0, w_inhib=0.0)
        return [
            dict(name=n["intention_node"], size=1, tau=self.node_tau, h=-2.0, kernel=node),
            dict(name=n["intention"], size=self.size, tau=self.tau, h=-4.0, kernel=peak),
            dict(name=n["cos"], size=self.size, tau=self.tau, h=-4.0, kernel=peak),
            dict(name=n["cos_node"], size=1, tau=self.node_tau, h=-2.0,
                 kernel=KernelConfig(A=0.0, w_inhib=0.0))]

    def projections(self) -> list[ProjectionConfig]:
        n = self.names()
        return [
            ProjectionConfig(source=n["intention_node"], target=n["intention"],
                             weight=self.boost),
            ProjectionConfig(source=n["intention"], target=n["cos"], weight=self.prediction),
            ProjectionConfig(source=n["cos"], target=n["cos_node"], reduce=[0], mode="max",
                             weight=4.0),
            ProjectionConfig(source=n["cos_node"], target=n["intention_node"],
                             weight=self.inhibition)]
