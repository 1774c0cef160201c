# Occlusion (Erlhagen 2014 Sec 5.2 at the bench): the partner's hand and the block are hidden from the
# robot for 2.5 s, from when U has been seen (the block going up) to the start of L. Nothing is
# scored meanwhile (the retina does not see them and the neck, which tracks the block, holds
# still); the evidence accumulated so far (its cumulative NLL) and the fields carry the
# inference across the gap, and the robot still imitates UL.
name: occlusion_ul
description: the partner shows UL, hand and block hidden for 2.5 s from mid-U, the robot does UL
paper: "Erlhagen 2014 Sec 5.2 (occlusion)"
task: imitate
partner: [{does: UL, occlude: [35, 60]}]
expect: {decisions: [UL], enacted: [UL], outcome: UL, novel: false}
