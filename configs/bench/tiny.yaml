# Test-size benchmark: seconds. Same structure as the defaults in agents/benchmark.py.
name: bench_tiny
biped:
  duration: 4.0
  seeds: [0]
  slopes: [0.0, 0.10]
  terrains: ["sine:8,0.08"]
  irregular_seeds: [1]
  pushes: {forces: [280.0], phases: [0.0, 0.5], start: 2.0, duration: 0.2}
pair:
  duration: 20.0
  seeds: [0]
  mismatches: [{u0_offset: 0.15}]
  phase_offsets: [0.3]
