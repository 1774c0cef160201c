"""Run a joint-action scenario: the robot infers its partner's goal and emotion and picks a
complementary action (Erlhagen & Bicho, Erlhagen 2014 and Silva 2016).

    python joint.py                               # s51_anticipation (Erlhagen 2014 Sec 5.1)
    python joint.py scenario=exp1_2               # Silva 2016 Experiment 1-2
    python joint.py -m scenario=exp4_fear,exp4_neutral,exp4_happy
    python -m joint.report                        # every scenario against the papers

Scenarios are conf/scenario/*.yaml; the architecture is conf/dnf/joint_action.yaml. Writes
outputs/<date>/<time>_joint_<scenario>/ (timeline.json, summary.json, PNG, tb/).
"""

from apps.cli import main

if __name__ == "__main__":
    main("joint")
