# The lattices of Arie et al. 2011 Sec 2.2.2 (P 10x10, Vd 6x6, Vv 12x12) with our sigma of Eq 1
# per modality: the defaults of mtrnn.brain.TPMConfig (the one source; why each sigma is what it
# is: docs/decisions.md). A variant is a file beside this one with the fields it changes.
{}
