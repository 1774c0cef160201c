"""Online intention evidence (mtrnn.evidence): which learned intention explains what the robot
sees a demonstrator do, step by step; novelty when none does; recognition uses the same."""

from pathlib import Path

import numpy as np
import pytest

from mtrnn.brain import Brain
from mtrnn.evidence import EvidenceConfig, IntentionEvidence, run
from mtrnn.recognize import recognize
from robots.demos import load_demos

ROOT = Path(__file__).resolve().parent.parent
FIRST = ROOT / "tests" / "data" / "regression"      # RK, UK, UL
IMITATED = ROOT / "tests" / "data" / "imitation"    # + RL from the demonstrator


@pytest.fixture(scope="module")
def brains():
    return {"first": Brain.from_run(FIRST), "imitated": Brain.from_run(IMITATED)}


@pytest.fixture(scope="module")
def shipped():
    return load_demos(ROOT / "data" / "demos", modes=("other",))


@pytest.fixture(scope="module")
def new_views():
    """The demonstrator's four actions at views it was never trained on."""
    from robots.teacher import Teacher

    t = Teacher()
    return [(a, v, t.run(a, mode="other", view_deg=v).arrays())
            for a in ("RK", "RL", "UK", "UL") for v in (-25, -10, 10, 25)]


def end_of_first(labels) -> int:
    """The scored step (from step 1) at which the first primitive ends."""
    return max(i for i, lab in enumerate(labels[1:]) if lab in "RU")


@pytest.mark.parametrize("model", ["first", "imitated"])
def test_shipped_sequences_are_named_and_the_unlearned_is_novel(brains, shipped, model):
    brain = brains[model]
    r = recognize(brain, shipped)
    learned = [i for i, d in enumerate(shipped) if d.action in brain.actions]
    right = sum(r["labels"][i] == shipped[i].action for i in learned)
    assert right >= 0.95 * len(learned), (r["labels"], r["truth"])
    for i, d in enumerate(shipped):
        if d.action not in brain.actions:
            assert r["labels"][i] == "novel", (d.file, r["switch_gain"][i])
        else:
            assert r["labels"][i] != "novel", d.file          # no learned action is novel
    assert r["accuracy"] >= 0.95


@pytest.mark.parametrize("model", ["first", "imitated"])
def test_new_views_and_r_vs_u_by_the_end_of_the_first_primitive(brains, new_views, model):
    brain = brains[model]
    named = first_ok = 0
    for a, _, ar in new_views:
        h = run(brain, ar["P"], ar["Vd"], ar["Vv"])
        want = a if a in brain.actions else "novel"
        named += h.label == want
        first = h.primitive_posterior(0)[a[0]][end_of_first(ar["labels"])]
        first_ok += first > 0.5
    assert named >= 0.95 * len(new_views), named
    assert first_ok == len(new_views)


def test_online_steps_equal_the_recording_and_occlusion_keeps_the_label(brains):
    """Watching the demonstrator live gives the recording's evidence step for step; hiding the
    retina for 30 steps mid-way (its input replaced by the copies' own predictions) keeps the
    sequence's label."""
    from robots.demonstrator import Demonstrator
    from robots.env import Hoap3Env

    brain = brains["first"]
    env = Hoap3Env()
    obs = env.reset(mode="other", view_deg=15.0)
    demo = Demonstrator(env)
    demo.begin("UL")
    live = IntentionEvidence(brain)
    frames = []
    while obs is not None:
        live.observe(obs.P, obs.Vd, obs.Vv)
        frames.append(obs)
        obs = demo.step()
    P, Vd, Vv = (np.array([getattr(o, k) for o in frames]) for k in ("P", "Vd", "Vv"))
    offline = run(brain, P, Vd, Vv)
    np.testing.assert_array_equal(live.history().nll, offline.nll)
    assert offline.label == "UL"
    occluded = run(brain, P, Vd, Vv, hidden={t: ("Vv",) for t in range(40, 70)})
    assert occluded.label == "UL" and not occluded.ever_novel
    assert not np.array_equal(occluded.nll, offline.nll)


def test_novel_composition_is_flagged_during_its_second_primitive(brains, shipped):
    brain = brains["first"]
    d = next(d for d in shipped if d.action == "RL" and d.view_deg == 0)
    h = run(brain, d.P, d.Vd, d.Vv)
    t = h.first_novel()
    assert t is not None and t > end_of_first(d.labels)      # R alone is RK's: not novel
    assert h.switch_gain[:end_of_first(d.labels)].max() < h.cfg.switch_nats


def test_bad_evidence_config_is_refused(brains):
    with pytest.raises(ValueError, match="temperature must be > 0.*window must be in 1..200"):
        IntentionEvidence(brains["first"], EvidenceConfig(temperature=0, window=0))
