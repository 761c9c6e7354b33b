"""Every limit the program enforces, named once (docs: README "design choices")."""

# input budgets
# A scene file is a few hundred bytes; 1 MiB leaves room for comments and still
# parses in milliseconds.
MAX_SCENE_BYTES = 1 << 20
# tomllib's time and memory grow with the square of a dotted key's parts
# (30000 parts: 5 GB); the deepest key a scene needs has 3.
MAX_KEY_PARTS = 16
# A mesh file is read whole by trimesh before its triangles can be counted, at
# ~630 bytes of peak memory a triangle (an OBJ with normals: ~77 bytes of text
# a triangle): 384 MiB is an OBJ of ~5M triangles, the triangle budget below.
MAX_MESH_FILE_BYTES = 384 << 20
# Triangles in one mesh, checked before a primitive is built and after a file is
# parsed. Past trimesh's parse a triangle costs ~190 bytes at peak (1M -> 3M
# triangles at 1280x720: 392 -> 758 MiB, docs/benchmarks.md), so 5M stay near 1 GB.
MAX_TRIANGLES = 5_000_000
MESH_BYTES_PER_TRIANGLE = 200
# Pixels of one frame, from the memory each command holds per pixel (measured,
# docs/benchmarks.md): render keeps a float32 RGBA colour buffer, a depth
# buffer and the 8-bit picture; compare also keeps the float64 reference and
# one image, difference and FLIP map per method.
FRAME_MEMORY_BUDGET = 4 << 30
RENDER_BYTES_PER_PIXEL = 28
COMPARE_BYTES_PER_PIXEL = 600
# Depth: a 24-bit depth buffer resolves depths whose 1 - d stays above 2^-24;
# near is raised to this fraction of the closest vertex depth when no triangle
# crosses it, and far lowered to the farthest vertex depth times 1 + DEPTH_FIT_MARGIN.
DEPTH_FIT_NEAR = 0.5
DEPTH_FIT_MARGIN = 0.01
DEPTH_BITS = 24
# A scene whose mesh extent lies outside [2^-SCALE_FREE_OCTAVES, 2^SCALE_FREE_OCTAVES]
# is rescaled by a power of two (exact in floating point) to extent ~1 before
# shading, so guard floors in the shaders act at the same relative size.
SCALE_FREE_OCTAVES = 6
