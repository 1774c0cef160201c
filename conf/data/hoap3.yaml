# The paper's training set: RK, UK, UL by the robot and by the demonstrator (RL is held out).
root: data/demos
actions: [RK, UK, UL]
modes: [self, other]
