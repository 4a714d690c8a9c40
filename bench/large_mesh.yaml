# Bench: cost against triangle count. A sphere of tessellation 7 (327680 triangles, radius
# 0.25 m) behind a quad occluder (so visibility rays are needed), 8x8 scan, 64 bins of 2 cm.
# Above render.cluster_above triangles the ellipsoidal estimator chooses clusters first
# (docs/rendering.md, "Clusters"). The path tracer computes the reference, so the ellipsoidal
# curve is checked against an independent estimator; its error is estimated and recorded
# like any other.
scene:
  objects:
    - {shape: sphere, size: [0.25], tessellation: 7, position: [0.0, 0.0, 0.7], albedo: 0.8}
    - {shape: quad, size: [0.15, 0.15], position: [-0.1, 0.0, 0.3], albedo: 0.8}
capture: {grid: [8, 8], extent: [0.8, 0.8]}
time: {bins: 64, bin_width: 0.02, start: 0.6}
ground_truth: {enabled: false}
bench:
  ladder:
    pathtrace: [1024, 4096, 16384, 65536, 262144, 1048576]
    ellipsoidal: [1, 4, 16, 64, 256, 1024, 2048]
  reference: {method: pathtrace, samples: 16777216}
  # Its rungs are short (0.03-1.2 s): 3 seeds each, so that a rung's error is not one seed's.
  repeats: 3
