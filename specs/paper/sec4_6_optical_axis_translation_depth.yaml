# Gans, Hutchinson & Corke (2003), section 4.6: Translation along the optical axis with differing depth estimation (Figs. 22-23)
name: sec4_6_optical_axis_translation_depth
description: "Translation along the optical axis with differing depth estimation (Figs. 22-23)"
paper: "4.6"
seed: 2003
task:
  kind: optical_axis_translation
  magnitudes: {from: -1.0, to: 1.0, step: 0.1}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true, goal, initial]
noise:
  sigma_px: 0.0
  trials: 1
gains: auto
# Findings of section 4.6 (Figs. 22-23). Magnitude > 0 is an advance toward the target (initial
# depth 1.4 - m), < 0 a retreat (initial depth 1.4 + |m|).
expect:
  - id: all_succeed
    paper: "4.6"
    claim: "there are no stability issues for translation along the optical axis: every system succeeds in every depth mode"
    where: {}
    outcome: success
  - id: error_does_not_vary
    paper: "4.6.1"
    claim: "the remaining pixel error does not vary much with the depth estimate (a few tenths of a pixel)"
    metric: final_error_px
    max: 1.5
  - id: hvs_kd_true_error_half_pixel
    paper: "4.6.1"
    claim: "HVS and KD: the remaining error rises from 0.5 px (true and goal depth) to 1 px with the initial depth"
    where: {controller: [hvs, kd], depth: [true, goal], magnitude: [-1, -0.5, 0.5, 1]}
    metric: final_error_px
    mean: {max: 0.7}
    status: known_difference
    reason: "A remaining error of 0.5 px is impossible under the halting rule the paper states: servoing stops at the first iteration whose mean error is below 1 px, and with gains that zero a DOF in about 30 iterations the error falls by only ~10 % per iteration, so the error at the halt lies between ~0.9 and 1 px (vsbench: 0.97 px mean). The paper's 0.5-1 px difference must come from a halting rule it does not describe."
  - id: initial_depth_slower_on_advance
    paper: "4.6.2"
    claim: "IBVS, HVS, KD and 2.5D need about twice as many iterations with the initial depth (advances: mean over 0.1..1 m at least 1.5 x the true-depth mean of 30)"
    where: {controller: [ibvs, hvs, kd, 2.5d], depth: initial, magnitude: {from: 0.1, to: 1.0}}
    metric: iterations
    mean: {min: 45}
  - id: initial_depth_slower_on_retreat
    paper: "4.6.2"
    claim: "IBVS, HVS, KD and 2.5D need about twice as many iterations with the initial depth, 'because the initial depth is larger than the goal or instantaneous depth, which effectively reduces the gain' (retreats: mean over -1..-0.1 m at least 1.5 x the true-depth mean of 27)"
    where: {controller: [ibvs, hvs, kd, 2.5d], depth: initial, magnitude: {from: -1.0, to: -0.1}}
    metric: iterations
    mean: {min: 40}
    status: known_difference
    reason: "The paper's explanation has the sign of the effect reversed. In IBVS the translation rows of L^+ scale with the depth estimate (v ~ Z^), HVS and KD scale t/d* by d^ (d0 in the initial mode) and 2.5D's translation by its reference point's depth estimate (Z0): a larger depth estimate is a larger translational gain. The initial depth is larger than the goal depth only for retreat starts, and there vsbench is faster with it (19.9 iterations on average over the four laws against 26.9 with true depth); it is slower, by the paper's factor of about two, only for advances, where the initial depth is smaller (57.0 against 30.1)."
  - id: pcsh_immune_to_depth_retreat
    paper: "4.6.2"
    claim: "PC&SH does not use the depth for Tz and is immune to the choice: at -1 m all three modes need the same iterations (within 38-46, 10 % of its 42; IBVS's modes spread over 18-32)"
    where: {controller: pcsh, magnitude: -1}
    metric: iterations
    min: 38
    max: 46
  - id: pcsh_immune_to_depth_advance
    paper: "4.6.2"
    claim: "PC&SH is immune to the choice of depth: at +1 m all three modes need the same iterations (within 32-38, 10 % of its 35; IBVS's modes spread over 32-116)"
    where: {controller: pcsh, magnitude: 1}
    metric: iterations
    min: 32
    max: 38
  - id: pcsh_retreat_slower
    paper: "4.6.2"
    claim: "(4.2.2) PC&SH is not symmetric: retreats need more iterations than advances (mean over -1..-0.1 m above 31, ...)"
    where: {controller: pcsh, magnitude: {from: -1.0, to: -0.1}}
    metric: iterations
    mean: {min: 31}
  - id: pcsh_advance_faster
    paper: "4.6.2"
    claim: "(... mean over 0.1..1 m below 31)"
    where: {controller: pcsh, magnitude: {from: 0.1, to: 1.0}}
    metric: iterations
    mean: {max: 31}
