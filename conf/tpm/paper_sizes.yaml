# Lattices of Arie et al. 2011 Sec 2.2.2. sigma (Eq 1) per modality: the paper's 0.1 makes the
# 8-D P code nearly flat and the 192-D retina code one-hot, so each is set for ~5-20 active units.
# The retina's is soft (2.0, not 0.5): a code that changes smoothly with the image makes acting
# on the real retina far more robust (executed successes 21/45 vs 9/45 at 0.5, 15/45 at 5.0).
P: {rows: 10, cols: 10, sigma: 0.003, epochs: 60}
Vd: {rows: 6, cols: 6, sigma: 0.002, epochs: 60}
Vv: {rows: 12, cols: 12, sigma: 2.0, epochs: 60}
