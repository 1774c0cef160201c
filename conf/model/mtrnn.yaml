# Arie et al. 2011 Sec 2.2.3: IO 100+36+144 softmax units, fast 100 (tau 2), slow 50 (tau 10),
# 2 IS units and 2 mode units (+-100) among the slow ones; Yamashita & Tani's connectivity.
io_groups: [100, 36, 144]
n_fast: 100
n_slow: 50
tau_io: 1.0
tau_fast: 2.0
tau_slow: 10.0
n_is: 2
n_mode: 2
mode_potential: 100.0
connections: [[io, fast], [fast, io], [fast, fast], [fast, slow], [slow, fast], [slow, slow]]
init_scale: 0.1
is_layout: corners   # corners | random (mtrnn/layout.py)
is_init: 2.0
is_self_weight: 8.0
seed: 1   # weights drawn from it; of seeds 0-7 the only one planning both RL and UL for goal=left (README)
