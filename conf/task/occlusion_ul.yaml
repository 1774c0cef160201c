# Occlusion (000 Sec 5.2 at the bench): the partner's hand and the block are hidden from the
# retina for 25 control steps in the middle of U. The neck angles and the evidence accumulated
# so far (its cumulative NLL, a memory) and the fields' memory (AOL_first) carry the
# inference: the robot still imitates UL.
name: occlusion_ul
description: the partner shows UL, hand and block hidden for 2.5 s mid-U, the robot does UL
paper: "000 Sec 5.2 (occlusion)"
task: imitate
partner: [{does: UL, occlude: [18, 43]}]
expect: {decisions: [UL], enacted: [UL], outcome: UL, novel: false}
