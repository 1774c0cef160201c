"""The joint-action task: the toy-vehicle world, the scripted partner, the robot in the loop,
scenarios (papers 000 Sec 4-5 and 001 Sec 4-5)."""
