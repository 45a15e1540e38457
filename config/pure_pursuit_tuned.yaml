# hrbr-nav tune: pure pursuit lookahead tuned with CMA-ES
# command: .venv/bin/hrbr-nav tune --courses line_offset_1m step_3m course1_figure8 random:101 random:102 --law pure_pursuit --budget 2000 --seed 0 --popsize 8 --vehicle-config config/kinematic_real.yaml --dynamic-config config/jackal_real.yaml -o config/pure_pursuit_tuned.yaml --overwrite --report docs/tuning/pure_pursuit
law: pure_pursuit
lookahead_distance: 0.348273
