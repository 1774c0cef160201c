"""NARLE's learning in `dnf/` (Sandamirskaya et al., Eq 2): Hebbian weights between fields and
memory traces, checked against the rule's closed form, and the couplings between fields of
0-3 dimensions (expand, project) that its architectures are built from."""

import math

import numpy as np
import pytest
import torch

from dnf import Architecture, ArchitectureConfig, ArchitectureError, FieldConfig, KernelConfig
from dnf.config import from_dict
from dnf.hebbian import LearnConfig, TraceConfig, WeightsConfig
from dnf.projection import ProjectionConfig

FLAT = KernelConfig(A=0.0, w_inhib=0.0)                  # no lateral interaction


def two_fields(learn, weight=0.0, init=0.0, n=(12, 15), h=-4.0, kernel=FLAT, tau=1.0,
               nodes=()):
    fields = [FieldConfig(name="u1", size=n[0], tau=tau, h=h, kernel=kernel),
              FieldConfig(name="u2", size=n[1], tau=tau, h=h, kernel=kernel)]
    fields += [FieldConfig(name=m, size=1, tau=1.0, h=-2.0, kernel=FLAT) for m in nodes]
    cfg = ArchitectureConfig(name="hebb", fields=fields, weights=[WeightsConfig(
        source="u1", target="u2", weight=weight, init=init, learn=learn)])
    return Architecture(cfg, dtype=torch.float64)


def test_eq2_with_the_window_open_follows_its_closed_form():
    """eps = 1 and fixed outputs a = f(u1), b = f(u2): W(t) = ab + (W0 - ab) exp(-t/tau_l)
    (within 1 % of the change, up to 5 tau_l); the target gets no input from W here (weight
    0), so the outputs stay fixed."""
    arch = two_fields(LearnConfig(tau=100.0, window="always"), init=0.3)
    arch.set_input("a", "u1@4", 6.0, sigma=1.5)
    arch.set_input("b", "u2@9", 6.0, sigma=1.5)
    arch.u = arch._drive.clone()          # start at the fixed point u = h + s
    a = arch.output(arch.u)[arch.slices["u1"]].clone()
    b = arch.output(arch.u)[arch.slices["u2"]].clone()
    ab = torch.outer(a, b)
    W = arch.learned["weights.0"]
    for t in range(1, 501):
        arch.step()
        if t % 100 == 0:
            closed = ab + (0.3 - ab) * math.exp(-t / 100.0)
            assert float((W - closed).abs().max()) <= 0.01 * float((0.3 - ab).abs().max())
    assert torch.equal(arch.output(arch.u)[arch.slices["u1"]], a)     # outputs stayed fixed


def test_a_closed_window_leaves_the_weights_bit_identical():
    for window in ("never", "gate"):                       # gate: a node that stays off
        arch = two_fields(LearnConfig(tau=5.0, window=window), weight=1.0, init=0.3,
                          nodes=("gate",))
        arch.set_input("a", "u1@4", 6.0)
        arch.set_input("b", "u2@9", 6.0)
        before = arch.learned["weights.0"].clone()
        arch.run(200, record=False)
        assert torch.equal(arch.learned["weights.0"], before)


def test_after_learning_a_peak_in_u1_alone_ignites_u2_at_the_learned_place():
    """Selective fields; while the `teach` node is on, peaks at u1@10 and u2@35 are paired
    by Eq 2; afterwards a peak in u1 alone makes a peak in u2 at 35 (+-1 neuron), which it
    did not before."""
    peak = KernelConfig(A=3.0, sigma=2.0, w_inhib=0.2)
    cfg = ArchitectureConfig(name="pairing", fields=[
        FieldConfig(name="u1", size=50, tau=5.0, h=-3.0, kernel=peak),
        FieldConfig(name="u2", size=50, tau=5.0, h=-3.0, kernel=peak),
        FieldConfig(name="teach", size=1, tau=1.0, h=-2.0, kernel=FLAT)],
        weights=[WeightsConfig(source="u1", target="u2", weight=0.6,
                               learn=LearnConfig(tau=20.0, window="teach"))])

    def recall(arch):
        arch.reset()
        arch.set_input("a", "u1@10.5", 5.0)
        arch.run(150, record=False)
        u2 = arch.field_u("u2")
        return bool(u2.max() > 0), int(np.argmax(u2))

    arch = Architecture(cfg, dtype=torch.float64)
    assert not recall(arch)[0]                            # before: u1 alone does nothing
    arch.reset()
    arch.set_input("teach", "teach", 4.0)
    arch.set_input("a", "u1@10.5", 5.0)
    arch.set_input("b", "u2@35.5", 5.0)
    arch.run(150, record=False)
    on, where = recall(arch)
    assert on and abs(where - 35) <= 1


def test_a_target_window_learns_each_event_onto_its_own_neurons_and_keeps_the_earlier():
    """`window: target` (eps per target neuron): pairing u1@10 with u2@35, then u1@30 with
    u2@5, leaves the first pair's weight as it was once the fields are back at rest (bit for
    bit), where a window open for the whole field (`always`) decays it during the second.
    The fields are input-driven (no self-sustained peaks)."""
    peak = KernelConfig(A=1.0, sigma=2.0, w_inhib=0.2)

    def arch(window):
        return Architecture(ArchitectureConfig(name="events", fields=[
            FieldConfig(name="u1", size=50, tau=5.0, h=-3.0, kernel=peak),
            FieldConfig(name="u2", size=50, tau=5.0, h=-3.0, kernel=peak)],
            weights=[WeightsConfig(source="u1", target="u2", weight=0.0,
                                   learn=LearnConfig(tau=10.0, window=window))]),
            dtype=torch.float64)

    got = {}
    for window in ("target", "always"):
        a = arch(window)
        a.set_input("a", "u1@10.5", 5.0)
        a.set_input("b", "u2@35.5", 5.0)
        a.run(60, record=False)
        first = float(a.learned["weights.0"][10, 35])
        a.set_input("b", None)
        a.set_input("a", None)
        a.run(30, record=False)                          # both fields back to rest
        kept = float(a.learned["weights.0"][10, 35])
        a.set_input("a", "u1@30.5", 5.0)
        a.set_input("b", "u2@5.5", 5.0)
        a.run(60, record=False)
        got[window] = (first, kept, float(a.learned["weights.0"][10, 35]),
                       float(a.learned["weights.0"][30, 5]))
    first, kept, after, second = got["target"]
    assert first > 0.9 and after == kept and second > 0.9
    first, kept, after, second = got["always"]
    assert after < 0.01 * kept                          # a global window forgot the first


def test_a_memory_trace_grows_as_one_minus_exp_and_biases_only_its_place():
    """A peak held at x0 for T steps: P(x0) = 1 - exp(-T / tau_l) (Euler, within 1 %); then
    a uniform input too weak to ignite the field ignites it only where the trace is."""
    tau_l, T = 500.0, 250

    def field():
        cfg = ArchitectureConfig(name="trace", fields=[FieldConfig(
            name="u", size=40, tau=1.0, h=-2.0, kernel=FLAT)],
            traces=[TraceConfig(field="u", weight=5.0,
                                learn=LearnConfig(tau=tau_l, window="always"))])
        return Architecture(cfg, dtype=torch.float64)

    arch = field()
    arch.set_input("peak", "u@20.5", 8.0, sigma=1.0)
    arch.run(T, record=False)
    P = arch.learned["trace.u"]
    assert float(P[20]) == pytest.approx(1 - math.exp(-T / tau_l), rel=0.01)
    assert float(P[30]) < 1e-6

    def boosted(a):
        a.reset()
        a.set_input("boost", "u", 1.0)                    # h + 1 = -1: below threshold
        a.run(20, record=False)
        return a.field_u("u")

    u = boosted(arch)
    assert set(np.nonzero(u > 0)[0]) <= set(range(18, 23)) and int(np.argmax(u)) == 20
    assert (boosted(field()) < 0).all()                   # no trace: nowhere


def test_two_expanded_peaks_make_one_2d_peak_at_their_crossing():
    cfg = ArchitectureConfig(name="expand", fields=[
        FieldConfig(name="a", size=20, tau=1.0, h=-4.0, kernel=FLAT),
        FieldConfig(name="b", size=30, tau=1.0, h=-4.0, kernel=FLAT),
        FieldConfig(name="c", shape=[20, 30], tau=1.0, h=-4.0, kernel=FLAT)],
        projections=[ProjectionConfig(source="a", target="c", onto=[0], weight=2.5),
                     ProjectionConfig(source="b", target="c", onto=[1], weight=2.5)])
    arch = Architecture(cfg, dtype=torch.float64)
    arch.set_input("a", "a@5.5", 8.0, sigma=1.0)
    arch.set_input("b", "b@12.5", 8.0, sigma=1.0)
    arch.run(10, record=False)
    c = arch.field_u("c").reshape(20, 30)
    rows, cols = np.nonzero(c > 0)
    assert np.unravel_index(np.argmax(c), c.shape) == (5, 12)
    assert set(rows) <= {4, 5, 6} and set(cols) <= {11, 12, 13}      # one peak, not two lines


def test_a_projected_2d_peak_gives_1d_peaks_at_its_row_and_column_and_a_max_node_sees_it():
    def arch(with_peak):
        cfg = ArchitectureConfig(name="project", fields=[
            FieldConfig(name="c", shape=[16, 24], tau=1.0, h=-4.0, kernel=FLAT),
            FieldConfig(name="rows", size=16, tau=1.0, h=-1.0, kernel=FLAT),
            FieldConfig(name="cols", size=24, tau=1.0, h=-1.0, kernel=FLAT),
            FieldConfig(name="any", size=1, tau=1.0, h=-2.0, kernel=FLAT)],
            projections=[
                ProjectionConfig(source="c", target="rows", reduce=[1], weight=1.0),
                ProjectionConfig(source="c", target="cols", reduce=[0], weight=1.0),
                ProjectionConfig(source="c", target="any", reduce=[0, 1], mode="max",
                                 weight=4.0)])
        a = Architecture(cfg, dtype=torch.float64)
        if with_peak:
            a.set_input("p", "c@7.5,20.5", 8.0, sigma=1.0)
        a.run(10, record=False)
        return a

    a = arch(True)
    assert int(np.argmax(a.field_u("rows"))) == 7 and a.field_u("rows").max() > 0
    assert int(np.argmax(a.field_u("cols"))) == 20 and a.field_u("cols").max() > 0
    assert a.field_u("any")[0] > 0 and arch(False).field_u("any")[0] < 0


def test_a_3d_field_projects_onto_a_2d_one_and_a_node_expands_over_a_field():
    cfg = ArchitectureConfig(name="dims", fields=[
        FieldConfig(name="v", shape=[4, 5, 6], tau=1.0, h=-4.0, kernel=FLAT),
        FieldConfig(name="s", shape=[5, 6], tau=1.0, h=-1.0, kernel=FLAT),
        FieldConfig(name="go", size=1, tau=1.0, h=-2.0, kernel=FLAT),
        FieldConfig(name="line", size=9, tau=1.0, h=-3.0, kernel=FLAT)],
        projections=[ProjectionConfig(source="v", target="s", reduce=[0], mode="max",
                                      weight=2.0),
                     ProjectionConfig(source="go", target="line", weight=3.5)])
    arch = Architecture(cfg, dtype=torch.float64)
    arch.set_input("p", "v@1.5,2.5,3.5", 8.0, sigma=0.5)
    arch.set_input("go", "go", 5.0)
    arch.run(10, record=False)
    s = arch.field_u("s").reshape(5, 6)
    assert np.unravel_index(np.argmax(s), s.shape) == (2, 3) and s.max() > 0
    assert (arch.field_u("line") > 0).all()              # the node's output, everywhere


def test_learned_weights_are_saved_and_loaded_and_a_bad_file_is_refused(tmp_path):
    arch = two_fields(LearnConfig(tau=10.0, window="always"), weight=1.0)
    arch.set_input("a", "u1@4", 6.0)
    arch.set_input("b", "u2@9", 6.0)
    arch.run(50, record=False)
    arch.save_learned(tmp_path / "hebb")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hebb.json", "hebb.safetensors"]
    fresh = two_fields(LearnConfig(tau=10.0, window="always"), weight=1.0)
    fresh.load_learned(tmp_path / "hebb")
    assert torch.equal(fresh.learned["weights.0"], arch.learned["weights.0"])
    other = two_fields(LearnConfig(tau=10.0, window="always"), n=(12, 16))
    with pytest.raises(ArchitectureError, match=r"weights.0 has shape \[12, 15\], the "
                                                r"coupling \[12, 16\]"):
        other.load_learned(tmp_path / "hebb")
    from safetensors.torch import save_file
    save_file({"weights.0": torch.full((12, 15), float("nan"), dtype=torch.float64)},
              tmp_path / "hebb.safetensors")
    before = fresh.learned["weights.0"].clone()
    with pytest.raises(ArchitectureError, match="weights.0 holds NaN or inf"):
        fresh.load_learned(tmp_path / "hebb")
    assert torch.equal(fresh.learned["weights.0"], before)          # nothing changed


def test_bad_learning_yaml_names_every_problem_at_once():
    bad = {"name": "bad", "fields": [
        {"name": "u1", "size": 20}, {"name": "u2", "size": 30}, {"name": "c", "shape": [20, 25]}],
        "projections": [{"source": "u2", "target": "c", "onto": [0]},
                        {"source": "u1", "target": "ghost"}],
        "weights": [{"source": "u1", "target": "u2", "frozen": True,
                     "learn": {"tau": 10, "window": "nobody.here"}}],
        "traces": [{"field": "missing"}]}
    with pytest.raises(ArchitectureError) as e:
        from_dict(bad)
    msg = str(e.value)
    for needle in [
        "projection 0 (u2 -> c): incompatible dimensions: source dimension 0 has 30 neurons, "
        "target dimension 0 20",
        "projection 1 (u1 -> ghost): unknown field 'ghost'",
        "weights 0 (u1 -> u2): a learning rule on a frozen coupling",
        "weights 0 (u1 -> u2): learn.window 'nobody.here': unknown field 'nobody'",
        "trace 0 (missing): unknown field 'missing'"]:
        assert needle in msg, msg
