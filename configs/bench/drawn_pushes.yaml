# Biped-only draw of pushes on flat ground: backward 200-350 N and forward 300-420 N at ten
# drawn phases, one seed (60 runs per contender).
#   taga-envs bench --draw configs/bench/drawn_pushes.yaml --seed S --biped-model biped_terrain
name: drawn_pushes
draw:
  pair: null
  biped:
    seeds: 1
    slopes: null
    hills: null
    sines: null
    composites: null
    irregular: null
    pushes: {forward_count: 2, forward: [300.0, 420.0], backward_count: 4, backward: [-350.0, -200.0],
             phases: 10, start: [6.0, 10.0]}
