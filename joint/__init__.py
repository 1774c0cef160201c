"""The joint-action task: the toy-vehicle world, the scripted partner, the robot in the loop,
scenarios (Erlhagen 2014 Sec 4-5 and Silva 2016 Sec 4-5)."""
