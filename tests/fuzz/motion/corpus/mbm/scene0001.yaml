fixed_frame_transforms:
  - transform:
      rotation: [0, 0, 0, 1]
      translation: [0, 0, 0]
    child_frame_id: world
world:
  collision_objects:
    - id: table
      pose: {position: [0.5, 0, 0.2], orientation: [0, 0, 0, 1]}
      primitives:
        - {type: box, dimensions: [0.6, 0.8, 0.05]}
        - {type: cylinder, dimensions: [0.2, 0.03]}
        - {type: sphere, dimensions: [0.04]}
      primitive_poses:
        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}
        - {position: {x: 0.1, y: 0, z: 0.1}, orientation: {x: 0, y: 0, z: 0, w: 1}}
        - {position: [0, 0.2, 0.1], orientation: [0, 0, 0.7071068, 0.7071068]}
