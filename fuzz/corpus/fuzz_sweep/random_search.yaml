name: random_seed
scenarios: [../ci/short_repeat.yaml, ../ci/tiny_teach.yaml]
seeds: [1, 2]
repeats: 1
report: false
set: {recording.points: false}
random:
  count: 4
  seed: 9
  params:
    autonomy.detector.bfar_b: {uniform: [250, 400]}
    autonomy.mpc.weights.position: {log_uniform: [2, 50]}
    autonomy.detector.training_cells: {integer: [40, 90]}
    autonomy.detector.method: {choice: [bfar, cacfar]}
rank: {metric: summary.gt_lateral_rmse_m, order: descending}
