# The paper's training set: RK, UK, UL by the robot and by the demonstrator (RL is held out);
# the defaults of apps.train.DataConfig.
{}
