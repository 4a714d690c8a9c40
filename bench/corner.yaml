# Bench: interreflections in a corner (docs/path_orders.md). Two perpendicular 0.5 m quads, a
# back quad parallel to the wall at 0.6 m and a side quad in the plane x = 0.25 meeting it at
# its edge; orders 3 to 5, each measured on its own (`ellipsis bench` reports every order).
scene:
  objects:
    - {shape: quad, size: [0.5, 0.5], position: [0.0, 0.0, 0.6], albedo: 0.8}
    - {shape: quad, size: [0.5, 0.5], position: [0.25, 0.0, 0.35], rotation: [0, 90, 0], albedo: 0.8}
capture: {grid: [8, 8], extent: [0.3, 0.3]}
time: {bins: 64, bin_width: 0.04, start: 0.6}
render: {max_bounces: 5}
ground_truth: {enabled: false}
bench:
  ladder:
    pathtrace: [1024, 4096, 16384, 65536]
    ellipsoidal: [4, 16, 64, 256]
  reference: {method: ellipsoidal, samples: 4096}
