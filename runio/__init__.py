"""Files a run writes (summaries, timelines, checkpoint metadata), shared by `mtrnn` and `joint`
so neither depends on the other."""
