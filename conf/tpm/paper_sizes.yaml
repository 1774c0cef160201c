# Lattices of Arie et al. 2011 Sec 2.2.2. sigma (Eq 1) per modality: the paper's 0.1 makes the
# 8-D P code nearly flat and the 192-D retina code one-hot, so each is set for ~5-20 active units.
# The retina's is soft (2.0, not 0.5): a code that changes smoothly with the image makes acting
# on the real retina far more robust (executed successes 21/45 vs 9/45 at 0.5, 15/45 at 5.0).
# The neck angles' is 0.004, not 0.002: the untaught offsets -1 and +1 cm fall between the taught
# ones in a smoother code; over model seeds 0-7 the trained actions executed 327/360 against
# 301/360 and the IIS map of `goal=left` grew (README); at 0.008 the IS map has 18 % X.
P: {rows: 10, cols: 10, sigma: 0.003, epochs: 60}
Vd: {rows: 6, cols: 6, sigma: 0.004, epochs: 60}
Vv: {rows: 12, cols: 12, sigma: 2.0, epochs: 60}
