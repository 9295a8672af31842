world:
  collision_objects:
    - id: bracket
      pose: {position: [0.4, 0, 0.1], orientation: [0, 0, 0, 1]}
      meshes:
        - vertices:
            - {x: 0, y: 0, z: 0}
            - {x: 0.2, y: 0, z: 0}
            - [0, 0.2, 0]
            - {x: 0, y: 0, z: 0.2}
          triangles:
            - vertex_indices: [0, 1, 2]
            - vertex_indices: [0, 1, 3]
            - {vertex_indices: [0, 2, 3]}
      mesh_poses:
        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}
      primitives:
        - {type: box, dimensions: [0.1, 0.1, 0.1]}
      primitive_poses:
        - {position: [0, 0, -0.05], orientation: [0, 0, 0, 1]}
