"""A joint task at the bench: the HOAP-3 watches the demonstrator, its MTRNN's evidence feeds the
DNF joint-action fields, and the fields choose which learned intention it enacts (imitate,
complete toward a shared goal, warn of an error, take turns).

    python partner.py                               # task=complete_left_u, outputs/latest
    python partner.py task=error_left               # warns, the partner stops, robot does UL
    python partner.py task=novelty_rl checkpoint=tests/data/regression   # the first model
    python -m apps.partner_report                       # every task against the logic

Tasks are conf/task/*.yaml; the architecture is conf/dnf/selector.yaml, expanded for the
model's intentions. Writes outputs/<date>/<time>_partner_<task>/ (timeline.json, summary.json,
the fields' PNG, tb/, an mp4 where OpenGL is available).
"""

from apps.cli import main

if __name__ == "__main__":
    main("partner")
