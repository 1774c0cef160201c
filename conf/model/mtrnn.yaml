# The paper's network (Arie et al. 2011 Sec 2.2.3): IO 100+36+144 softmax units, fast 100
# (tau 2), slow 50 (tau 10), 2 IS and 2 mode units (+-100) among the slow ones, Yamashita &
# Tani's connectivity. Its sizes are the defaults of mtrnn.model.MTRNNConfig (the one source);
# a variant is a file beside this one with the fields it changes, e.g. `n_fast: 200`.
{}
