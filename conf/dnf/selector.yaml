# The selector (the toolkit's design, Sec 8): Erlhagen & Bicho's joint-action layers (Erlhagen 2014
# Sec 3-5: AOL, ASL, IL, CSGL/OML as memory, AEL, EML) over the HOAP-3's learned MTRNN
# intentions at the bench. Expanded by selector/architecture.py for the loaded model:
#   - a populations entry `$intentions` stands for the model's action list (e.g. RK, UK, UL),
#     `$first` for their first primitives (R, U), `$goals` for conf/goal/*.yaml;
#   - a connection with `for: [a]`, `[g]` or `[a, g]` is declared once per intention a and/or
#     goal g, with $a, $a.first, $a.second, $g filled in; `when: reaches` keeps the pairs
#     where intention a reaches goal g (selector/intentions.py), `when: not_reaches` the others;
#     `only: {first: R}` or `{second: K}` keeps the intentions with that primitive.
# External inputs (selector/loop.py): the intention evidence's posterior into ASL (amplitude =
# gain x posterior) and, summed over the intentions sharing it, into AOL_first; its novelty
# flag into NOVEL; the partner's hand seen at the block's side into AOL_side
# (selector/perception.py); the task's mode into TASK and shared goal into GOAL; the hand-over
# into TURN.robot; the conditions of satisfaction of achieved goals and done intentions into
# DONE and DONE_act. The evidence is cumulative, so its last posterior stays the input after
# the partner has finished (a perceptual memory), and is withdrawn from ASL when the partner
# gives its action up.
#
# Units as conf/dnf/joint_action.yaml: a coupling weight of 1 ignites a decision bump from rest
# (slowly; the loop's on/off inputs are 1.5), 0.6 sustains one; three sources of 0.4 must agree
# (1.2) where two (0.8) may not. Templates (the regimes checked by tests/test_selector.py):
#   decision: mono-stable, one winner, lives while its input does;
#   memory:   multi-bump, bistable: outlives its input (NOVEL, DONE, DONE_act).
name: selector
expanded_by: selector.architecture.build
dt: 1.0
templates:
  decision: &decision {tau: 5, h: -5, beta: 4, k: 4.3, pop_sigma: 2.5,
                       kernel: {A: 1.5, sigma: 2.5, w_inhib: 0.3}}
  memory: &memory {tau: 5, h: -2, beta: 4, k: 2.5, pop_sigma: 2.5,
                   kernel: {kind: mexican_hat, A: 2.5, sigma: 2, A_inh: 1.2, sigma_inh: 5,
                            w_inhib: 0, cutoff: 6}}
fields:
  # what the robot sees the partner do (Erlhagen 2014 AOL): its first primitive, as the evidence shows
  # it, and its hand at the block's side (only K goes there)
  - {<<: *decision, name: AOL_first, size: 20, populations: [$first]}
  - {<<: *decision, name: AOL_side, size: 10, populations: [side]}
  # action simulation: the partner's intention (Erlhagen 2014 ASL), one winner, fed by the posterior
  - {<<: *decision, name: ASL, size: 40, populations: [$intentions]}
  # no learned intention explains what the partner does (a memory once seen)
  - {<<: *memory, name: NOVEL, size: 10, populations: [novel]}
  # the partner's goal (Erlhagen 2014 IL): where the inferred intention leads
  - {<<: *decision, name: IL, size: 30, populations: [$goals]}
  # the shared task goal, and the task
  - {<<: *decision, name: GOAL, size: 30, populations: [$goals]}
  - {<<: *decision, name: TASK, size: 30, populations: [imitate, complete, take_turns]}
  - {<<: *decision, name: TURN, size: 10, populations: [robot]}
  # memory of what has been done (Erlhagen 2014 CSGL's achieved sub-goals): goals and intentions
  - {<<: *memory, name: DONE, size: 30, populations: [$goals]}
  - {<<: *memory, name: DONE_act, size: 40, populations: [$intentions]}
  # what the task says the robot should do next (Erlhagen 2014's CSGL_next, one field per task so that a
  # task's sources never add up in another's): imitate the partner's intention, complete the
  # partner's first primitive toward the shared goal, or take a turn with one not yet done
  - {<<: *decision, name: IMITATE, size: 40, populations: [$intentions]}
  - {<<: *decision, name: COMPLETE, size: 40, populations: [$intentions]}
  - {<<: *decision, name: TURNS, size: 40, populations: [$intentions]}
  # action monitoring (Erlhagen 2014 Sec 5.2, Silva 2016 EML): an error in intention when the partner's goal
  # contradicts the shared goal
  - {<<: *decision, name: EML, size: 30, populations: [$goals]}
  # action execution (Erlhagen 2014 AEL): the intention the robot enacts, or a warning
  - {<<: *decision, name: AEL, size: 50, populations: [$intentions, warn]}
connections:
  - {for: [a], only: {second: K}, source: AOL_side.side, target: ASL.$a, weight: 0.8}
  - {for: [a, g], when: reaches, source: ASL.$a, target: IL.$g, weight: 1.5}
  - {source: NOVEL.novel, target: [ASL, IL, IMITATE, COMPLETE, TURNS, AEL], weight: -3.0}
  # imitation: the partner's intention, once it is the robot's turn
  - {source: TASK.imitate, target: IMITATE, weight: 0.4}
  - {for: [a], source: ASL.$a, target: IMITATE.$a, weight: 0.4}
  - {source: TURN.robot, target: IMITATE, weight: 0.4}
  # completion (Erlhagen 2014 Sec 5.1's anticipation): the intention that reaches the shared goal among
  # those that share the partner's first primitive, decided as soon as that is seen
  - {source: TASK.complete, target: COMPLETE, weight: 0.4}
  - {for: [a, g], when: reaches, source: GOAL.$g, target: COMPLETE.$a, weight: 0.4}
  - {for: [a], source: AOL_first.$a.first, target: COMPLETE.$a, weight: 0.4}
  # taking turns: any intention not yet done, on the robot's turn (ties broken by a weak
  # preference for the earlier learned, an input of the loop)
  - {source: TASK.take_turns, target: TURNS, weight: 0.6}
  - {source: TURN.robot, target: TURNS, weight: 0.4}
  - {for: [a], source: [IMITATE.$a, COMPLETE.$a, TURNS.$a], target: AEL.$a, weight: 1.2}
  # error in intention: the partner's goal is not the shared one -> warn
  - {for: [g], source: IL.$g, target: EML.$g, weight: 0.9}
  - {for: [g], source: GOAL.$g, target: EML, weight: 0.5}
  - {for: [g], source: GOAL.$g, target: EML.$g, weight: -0.5}
  - {for: [g], source: EML.$g, target: AEL.warn, weight: 3.0}
  # never repeat what was done: an achieved goal, an intention already performed
  - {for: [a, g], when: reaches, source: DONE.$g, target: [COMPLETE.$a, TURNS.$a, AEL.$a],
     weight: -1.5}
  - {for: [a], source: DONE_act.$a, target: [TURNS.$a, AEL.$a], weight: -1.5}
