"""Plan by searching the MTRNN's initial state for a goal, then enact each plan in MuJoCo.

    python plan.py goal=left                      # loads outputs/latest
    python plan.py goal=knocked_right checkpoint=outputs/2026-12-13/10-00-00_train
    python plan.py goal=left planner.optim=sgd planner.lr=0.2 planner.iterations=2000 \
        planner.softmin=0                                                           # paper

Goals are conf/goal/*.yaml. Writes outputs/<date>/<time>_plan_<goal>/ (summary.json, tb/).
"""

from apps.cli import main

if __name__ == "__main__":
    main("plan")
