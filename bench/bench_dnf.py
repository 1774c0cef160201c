"""Benchmarks of the DNF library (issue: 100 fields of 100 neurons >= 15,000 Euler steps/s on
one core, the fastest public DNF code, in C++, doing ~7,900; one step of the joint-action
architecture <= 200 us).

    python bench/bench_dnf.py

Prints steps/s of 100 stacked 100-neuron fields sharing a kernel (one GEMM a step) and with a
kernel each (a batched product), beside one field stepped 100 times as the baseline measured in
the same run; then the time of one step of conf/dnf/joint_action.yaml, bare and inside the
whole-construction scenario (Silva 2016 Exp 5: inputs and gates changing as the task goes
on), and the scenario's simulated seconds per wall second with the robot loop; then learning
(NARLE Eq 2, dnf/hebbian.py): two 100-neuron fields with a 100 x 100 Hebbian coupling, and
the 100 fields with a memory trace each, learning on, against the same without learning.
"""

from __future__ import annotations

import time
from pathlib import Path

import torch

from dnf import Architecture, ArchitectureConfig, FieldConfig, KernelConfig, load
from dnf.hebbian import LearnConfig, TraceConfig, WeightsConfig
from runio.process import flush_denormals

ROOT = Path(__file__).resolve().parent.parent


def rate(arch: Architecture, n: int) -> float:
    arch.run(20, record=False)
    t = time.perf_counter()
    arch.run(n, record=False)
    return n / (time.perf_counter() - t)


def main() -> None:
    flush_denormals()        # as the toolkit's commands run (runio.process)
    torch.set_num_threads(1)
    k = KernelConfig(A=3.0, sigma=3.0, w_inhib=0.8)
    shared = Architecture(ArchitectureConfig(fields=[
        FieldConfig(name=f"f{i}", size=100, tau=10, populations=["a", "b"], kernel=k)
        for i in range(100)]))
    own = Architecture(ArchitectureConfig(fields=[
        FieldConfig(name=f"f{i}", size=100, tau=10, populations=["a", "b"],
                    kernel=KernelConfig(A=3.0, sigma=2.0 + i / 50, w_inhib=0.8))
        for i in range(100)]))
    single = Architecture(ArchitectureConfig(fields=[FieldConfig(name="f", size=100, tau=10,
                                                                 kernel=k)]))
    r1 = rate(single, 3000)
    print(f"baseline, 1 field x 100 neurons:           {r1:9.0f} steps/s "
          f"(= {r1 / 100:.0f} steps/s of 100 fields stepped one by one)")
    for name, a in (("shared kernel", shared), ("a kernel per field", own)):
        r = rate(a, 3000)
        print(f"100 fields x 100 neurons, {name:18s} {r:9.0f} steps/s  ({r / (r1 / 100):.0f}x "
              f"one by one; target >= 15,000; C++ reference ~7,900)")
    ja = Architecture(load(ROOT / "conf" / "dnf" / "joint_action.yaml"))
    r = rate(ja, 3000)
    print(f"joint-action architecture ({len(ja.cfg.fields)} fields, {ja.N} neurons, "
          f"{len(ja.pops)} populations), no input: {1e6 / r:.0f} us per step")
    from joint.scenario import load_scenario, run

    spent = []
    step = Architecture.step

    def timed(self):
        t = time.perf_counter()
        step(self)
        spent.append(time.perf_counter() - t)

    Architecture.step = timed
    try:
        tl, _ = run(load_scenario(ROOT / "conf" / "scenario" / "exp5.yaml"), record=False)
    finally:
        Architecture.step = step
    us = 1e6 * sum(spent) / len(spent)
    print(f"  inside scenario exp5 ({len(spent)} steps): {us:.0f} us per step (target <= 200 us);"
          f" with the robot loop {tl['end_s'] / tl['wall_s']:.0f} s simulated per s "
          f"({1e6 * tl['wall_s'] / tl['steps']:.0f} us per 50 ms step)")
    learning(k)


def learning(k: KernelConfig) -> None:
    two = [FieldConfig(name=n, size=100, tau=10, kernel=k) for n in ("u1", "u2")]
    for window in ("never", "always"):
        a = Architecture(ArchitectureConfig(fields=two, weights=[WeightsConfig(
            source="u1", target="u2", learn=LearnConfig(tau=50, window=window))]))
        print(f"2 fields x 100 neurons, a 100 x 100 Hebbian coupling, learning "
              f"{'on ' if window == 'always' else 'off'}: {rate(a, 3000):9.0f} steps/s")
    fields = [FieldConfig(name=f"f{i}", size=100, tau=10, populations=["a", "b"], kernel=k)
              for i in range(100)]
    for window in ("never", "always"):
        a = Architecture(ArchitectureConfig(fields=fields, traces=[
            TraceConfig(field=f"f{i}", learn=LearnConfig(tau=200, window=window))
            for i in range(100)]))
        print(f"100 fields x 100 neurons, a memory trace each, learning "
              f"{'on ' if window == 'always' else 'off'}: {rate(a, 1000):9.0f} steps/s")


if __name__ == "__main__":
    main()
