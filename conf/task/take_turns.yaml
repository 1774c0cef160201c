# Turn-taking (ours): partner and robot take turns until every learned intention was shown
# once. The partner shows UK, then UL; on each of its turns the robot enacts one that nobody has
# done yet (DONE_act's memory inhibits the rest), the earlier learned first: RK, then RL.
name: take_turns
description: turns until each learned intention was shown once; the robot never repeats one
paper: "ours: Erlhagen 2014 CSGL's memory of achieved sub-goals, at the bench"
task: take_turns
needs: [RL]
partner: [{does: UK}, {does: UL}]
expect: {decisions: [RK, RL], enacted: [RK, RL]}
