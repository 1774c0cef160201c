"""The partner-aware HOAP-3: DNF joint-action fields choose which learned MTRNN intention the
robot enacts, from what it sees its partner do. The one package that joins `mtrnn/` (the learned
intentions, their online evidence, sensory-guided acting) and `dnf/` (the fields); `dnf/` and
`joint/` import neither `mtrnn/` nor `robots/`."""
