"""Scene file -> validated, immutable Scene: the scene, its meshes and objects, the camera, reading and budgets."""
