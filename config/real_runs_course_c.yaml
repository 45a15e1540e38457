# The two real Jackal runs on course C (the paper's Table 10 experiments, 2E), as shipped in
# ../shared/data/real_runs/ beside the repository (README there). Relative paths are resolved
# relative to this file. Used by `hrbr-nav sim calibrate --from-runs`, `sim validate` and
# `sim report` (docs/sim_to_real.md).
runs:
  - name: pp_C
    bag: ../../shared/data/real_runs/pp_C
    course: course2_c
    law: pure_pursuit
  - name: fzy_C
    bag: ../../shared/data/real_runs/fzy_C
    course: course2_c
    law: hrbr_fuzzy
