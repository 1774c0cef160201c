"""Amari fields: analytic checks (Erlhagen 2014 Eq 4-9), regimes, decisions, multi-bump memory,
couplings, forgetting (Erlhagen 2014 Eq 11) and YAML validation."""

from pathlib import Path

import numpy as np
import pytest

from dnf import Architecture, ArchitectureConfig, ArchitectureError, FieldConfig, KernelConfig
from dnf.config import ConnectionConfig, ForgetConfig, from_dict, load

ROOT = Path(__file__).resolve().parent.parent
K = KernelConfig(A=2.0, sigma=15.0, w_inhib=0.2)


def one_field(h, output="step", kernel=K, size=500, pops=("mid",), **kw):
    return Architecture(ArchitectureConfig(dt=0.5, fields=[FieldConfig(
        name="F", size=size, tau=5.0, h=h, output=output, kernel=kernel,
        populations=list(pops), pop_sigma=8.0, **kw)]))


def width(u):
    return int((u > 0).sum())


@pytest.mark.parametrize("h_paper", [6.0, 12.0])
def test_bump_width_matches_amari(h_paper):
    a2 = K.bump_widths(h_paper)[-1]
    band = K.lattice_bump_band(h_paper)
    f = one_field(-h_paper)
    f.set_input("s", "F.mid", 3 * h_paper)
    f.run(300, record=False)
    f.set_input("s", None)
    f.run(600, record=False)
    m = width(f.field_u("F"))
    assert band[0] <= m <= band[1]
    assert abs(m - a2) / a2 < 0.06, (m, a2, band)


def test_bistable_keeps_and_monostable_loses_the_bump():
    wm, _ = K.W_max()
    for h_paper, survives in ((0.5 * wm, True), (1.2 * wm, False)):
        f = one_field(-h_paper)
        f.set_input("s", "F.mid", 2.5 * wm)
        f.run(200, record=False)
        assert width(f.field_u("F")) > 0            # the input alone drives it up
        f.set_input("s", None)
        f.run(800, record=False)
        assert (width(f.field_u("F")) > 0) == survives, h_paper


def test_weak_input_leaves_the_rest_state_stable():
    f = one_field(-6.0, output="sigmoid", beta=4.0)
    f.set_input("s", "F.mid", 3.0)                 # preshaping: subthreshold
    hist = f.run(400)
    assert hist["F"].max() < 0
    assert hist["F"][-1].max() == pytest.approx(-3.0, abs=0.05)


def decision_field():
    """Self-stabilised (h > W_m = 7.0 in the papers' sign): a decision needs its evidence."""
    kern = KernelConfig(A=3.0, sigma=4.0, w_inhib=1.0)
    assert kern.W_max()[0] < 8.0
    return one_field(-8.0, output="sigmoid", beta=4.0, size=120, pops=("A", "B"), kernel=kern)


def test_decision_follows_the_stronger_evidence_and_switches_when_it_changes():
    f = decision_field()
    f.set_input("a", "F.A", 10.0)
    f.set_input("b", "F.B", 9.0)
    f.run(300, record=False)
    assert f.active("F") == ["A"] and f.winner("F") == "A"
    f.set_input("a", "F.A", 0.0)                   # evidence for A goes, B's grows
    f.set_input("b", "F.B", 11.0)
    f.run(400, record=False)
    assert f.active("F") == ["B"]


def test_limited_range_kernel_holds_several_bumps_global_inhibition_one():
    pops = ("p0", "p1", "p2", "p3")
    local = KernelConfig(A=3.0, sigma=3.0, w_inhib=0.8, cutoff=12.0)
    glob = KernelConfig(A=3.0, sigma=3.0, w_inhib=0.8)
    for kern, n_expected in ((local, 3), (glob, 1)):
        f = one_field(-3.0, output="sigmoid", beta=4.0, size=160, pops=pops, kernel=kern)
        for p in ("p0", "p1", "p3"):
            f.set_input(p, f"F.{p}", 5.0)
        f.run(200, record=False)
        for p in ("p0", "p1", "p3"):
            f.set_input(p, None)
        f.run(600, record=False)
        assert len(f.active("F")) == n_expected, kern


def two_fields(weight=5.0, forget=None):
    cfg = ArchitectureConfig(dt=0.5, fields=[
        FieldConfig(name="S", size=60, tau=5, h=-2, populations=["x", "y"],
                    kernel=KernelConfig(A=3, sigma=3, w_inhib=0.5), forget=forget),
        FieldConfig(name="T", size=60, tau=5, h=-3, populations=["u", "v"], k=0.8,
                    kernel=KernelConfig(A=3, sigma=3, w_inhib=0.5))],
        connections=[ConnectionConfig("S.x", "T.v", weight)])
    return Architecture(cfg)


def test_coupling_is_gated_by_the_sources_suprathreshold_activity():
    a = two_fields()
    a.run(100, record=False)
    assert a.active("T") == []
    a.set_input("in", "S.x", 5.0)
    a.run(200, record=False)
    assert a.active("S") == ["x"] and a.active("T") == ["v"]
    b = two_fields()
    b.set_input("in", "S.y", 5.0)                  # the other source population: no coupling
    b.run(300, record=False)
    assert b.active("S") == ["y"] and b.active("T") == []


def test_memory_forgets_by_adapting_h():
    keep = two_fields()
    lose = two_fields(forget=ForgetConfig(h_mono=-14.0, r_forget=0.02, r_restore=0.05))
    for a in (keep, lose):
        a.set_input("in", "S.x", 5.0)
        a.run(100, record=False)
        a.set_input("in", None)
        a.run(800, record=False)
    assert keep.active("S") == ["x"]
    assert lose.active("S") == []
    lose.run(800, record=False)                    # h recovers: the field can remember again
    assert lose.h[lose.slices["S"]].mean() == pytest.approx(-2.0, abs=0.1)


def test_noise_is_seeded():
    def run(seed):
        cfg = ArchitectureConfig(fields=[FieldConfig(name="F", size=30, tau=5, noise=0.3)])
        return Architecture(cfg, seed=seed).run(50)["F"]
    assert np.array_equal(run(1), run(1)) and not np.array_equal(run(1), run(2))


def test_yaml_errors_name_every_problem(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("""
fields:
  - {name: A, size: 20, tau: 0, populations: [x, x]}
  - {name: A, size: 20, tau: 5, populations: [y]}
  - {name: B, size: 20, tau: 5, populations: [z], kernal: {A: 1}}
connections:
  - {source: A.x, target: B.nope}
""")
    with pytest.raises(ArchitectureError) as e:
        load(bad)
    msg = str(e.value)
    assert "bad.yaml" in msg and "kernal" in msg
    bad.write_text(bad.read_text().replace(", kernal: {A: 1}", ""))
    with pytest.raises(ArchitectureError) as e:
        load(bad)
    msg = str(e.value)
    for needle in ("duplicate field name 'A'", "tau must be > 0", "duplicate population 'x'",
                   "unknown population 'nope'"):
        assert needle in msg, needle


def test_shipped_architectures_load():
    """Every conf/dnf/*.yaml loads and runs; a template (selector.yaml, expanded for a model by
    selector.architecture, tested in test_selector.py) says so instead."""
    import yaml

    for p in sorted((ROOT / "conf" / "dnf").glob("*.yaml")):
        if "expanded_by" in yaml.safe_load(p.read_text()):
            with pytest.raises(ArchitectureError, match="a template, to be expanded by"):
                load(p)
            continue
        Architecture(load(p)).run(5)
    with pytest.raises(ArchitectureError, match="unknown field"):
        from_dict({"fields": [{"name": "A", "populations": ["x"]}],
                   "connections": [{"source": "A.x", "target": "Q.y"}]})


K2 = KernelConfig(A=1.0, sigma=2.0, w_inhib=0.2)


def two_d(h, pops=("a", "b", "c", "d"), kernel=K2):
    return Architecture(ArchitectureConfig(dt=1.0, fields=[FieldConfig(
        name="M", shape=[20, 24], tau=5.0, h=h, beta=4.0, kernel=kernel,
        populations=list(pops), pop_sigma=2.0)]))


def test_2d_bump_forms_where_the_input_is_and_follows_the_regime():
    for h, survives in ((-2.0, True), (-9.0, False)):
        f = two_d(h)
        f.set_input("s", "M@6.5,15.5", 12.0)
        f.run(100, record=False)
        u = f.field_u("M").reshape(20, 24)
        r, c = np.nonzero(u > 0)
        assert abs(r.mean() - 6) < 1 and abs(c.mean() - 15) < 1     # centred on the input
        assert 0 < (u > 0).sum() < 60                                # localised, radial
        assert abs(np.ptp(r) - np.ptp(c)) <= 1
        f.set_input("s", None)
        f.run(400, record=False)
        assert ((f.field_u("M") > 0).sum() > 0) == survives, h


def test_2d_populations_tile_the_field_and_decide():
    f = two_d(-6.0, kernel=KernelConfig(A=3.0, sigma=2.0, w_inhib=0.4))
    assert f.cfg.field("M").size == 480
    f.set_input("x", "M.b", 9.0)
    f.set_input("y", "M.c", 8.0)
    f.run(200, record=False)
    assert f.active("M") == ["b"] and f.winner("M") == "b"
    centre = f.cfg.field("M").centre_xy("c")
    assert np.allclose(centre, [15.0, 6.0])          # 2 x 2 grid of cells on 20 x 24


def test_2d_shape_and_position_errors():
    with pytest.raises(ArchitectureError, match="shape must be"):
        from_dict({"fields": [{"name": "M", "shape": [4, 0]}]})
    with pytest.raises(ArchitectureError, match="2-D"):
        two_d(-2.0).set_input("s", "M@3", 1.0)
