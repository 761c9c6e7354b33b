"""Every limit and guard floor, named once.

The validator and loader read their ranges from here; the GLSL reads the
guard floors and the viewer's error block as #defines that the preprocessor
(pyrender_app/gl/shaders.py) writes from GLSL_DEFINES, so the float32 programs
and their float64 twin (pyrender_app/shading/reference.py) cannot drift apart.
docs/scene-format.md gives each limit's user-facing range.
"""

from __future__ import annotations

# --- scene limits (docs/scene-format.md) ------------------------------------
MAX_SIZE = 16384          # a render target side; GPUs and llvmpipe allow this
MAX_TEXTURE_SIZE = 16384  # a texture side (texels): GL_MAX_TEXTURE_SIZE of llvmpipe and most GPUs
# Coordinates (translate, positions, target, mesh vertices after scale and
# translate) beyond 1e8 in magnitude are out of range: float32 keeps 24 bits, so
# past 1e8 a vertex cannot be placed to better than ~8 units and squared
# lengths approach float32's range in Eq. 27-38. docs/design.md: coordinate range.
MAX_COORD = 1e8
MAX_COEFF = 1e6           # colours, ka, kd, ks: radiance stays far from float32 overflow
MAX_INTENSITY = 1e6       # a light's intensity, for the same reason
MAX_SHININESS = 1e6       # the Phong exponent n
MAX_SPOT_EXPONENT = 1e6   # Warn's spot exponent
MAX_ATTEN = 1e12          # c2 d^2 stays finite in float32 for any in-range distance
MAX_DEPTH = 1e10          # near and far: the projection's 2 far near / (near - far) stays finite
DEPTH_SCALE_MIN = 2.0 ** -90    # GL depth in alpha, s / d: s no smaller, so s / MAX_DEPTH stays a normal float32
MAX_LIGHTS = 8            # of any type: 8 point lights with reflect vectors need ~20 vec4 varyings
MAX_FOCAL = 1e30          # 1/tan(fov_y/2) beyond this overflows the float32 projection
# The narrowest perspective view, in degrees. A mesh reaching past a narrow view lands
# at huge screen coordinates: llvmpipe drops triangles past ~1e9 pixels (a 2-unit plane
# seen from 3 units lost 3/4 of the view at fov_y = 1e-8); at 1e-4 that plane's corners
# stay within ~1e6 pixels. The scan-line engine clips at a guard band (scanline/engine.py),
# so no coordinate reaches its span bounds' int64 (they overflowed at fov_y = 1e-17).
MIN_FOV_Y = 1e-4
MIN_DIRECTION_LENGTH = 1e-100   # a vector shorter than this has no direction in float64
MIN_PRIMITIVE_SIZE = 1e-8       # primitive radii and sizes: float32 needs a scale
MAX_SUBDIVISIONS = 7      # icosphere: 20 * 4^7 = 327680 triangles
MIN_SECTIONS = 3          # cylinder/torus/uv-sphere sections around a circle
MAX_SECTIONS = 4096       # sections and plane/box counts along one side
MIN_PARALLEL_SINE = 1e-6  # camera up closer than this to the view direction is parallel
MAX_ROTATE_DEGREES = 360.0   # [mesh] rotate: each angle within one turn either way
MAX_OBJECTS = 4096        # objects of a scene: rows of the material table texture (GL 3.3 allows 1024 x 4096+)
# [camera] frame = true: the camera stands back this much beyond where the mesh's
# bounding sphere touches the narrower side of the view, so the silhouette keeps a margin
FRAME_MARGIN = 1.05
# an orthographic camera framing a mesh stands this many bounding radii from its centre:
# outside the sphere, with near and far bracketing it (the picture does not depend on it)
ORTHO_FRAME_DISTANCE = 3.0
# [camera] pose: a camera-to-world matrix is rigid when its rotation's columns are orthonormal
# and its last row is (0, 0, 0, 1) to this (float32 poses, as datasets store them, are within 1e-7)
POSE_TOLERANCE = 1e-5
# [[objects]] pose: an affine object-to-world matrix whose 3x3 part has a smallest singular value
# below this fraction of its largest flattens the object (its normals lose their direction)
MIN_POSE_SINGULAR_RATIO = 1e-6
MAX_YMAG = 1e8            # [camera] ymag (orthographic half height): within the coordinates' range
# The narrowest orthographic view, as a fraction of the mesh's extent (its bounding box's
# diagonal): ymag >= MIN_YMAG_RATIO x extent. A mesh's corners then land within 1e6 of the
# view's half height in clip space; past ~1e8 GL's clipping in float32 loses triangles (a
# plane filling the view lost half of it at ymag = 1e-8 of its size, at 32x24 and 800x600
# alike), and the scan-line engine drew none of it at 1e-25. The analogue of MIN_FOV_Y.
MIN_YMAG_RATIO = 1e-6

# Light counts compiled into the "uber" program (every feature in, switched by uniforms).
UBER_DIRECTIONAL_LIGHTS = 4
UBER_POINT_LIGHTS = 2
UBER_SPOT_LIGHTS = 2
# Up to this many point/spot lights always fit GL 3.3's minimum of 15 varying vectors.
ALWAYS_LINKING_POSITIONAL_LIGHTS = 4

# --- guard floors (glsl/common/guards.glsl says which hard case needs each) ---
TINY2 = 1e-30             # smallest squared length we divide by (float32 normals start at 1e-38)
TINY_DIST2 = 1e-12        # squared-distance floor of the per-triangle scale k = 1/|F - c|: k <= 1e6
# floor of a positive pow base, float32's smallest normal (GL flushes below it): pow(0, 0) = 1,
# not NaN; a base <= 0 with an exponent > 0 gives 0 exactly, not TINY^n (0.42 at n = 0.01)
TINY = 2.0 ** -126
ATTEN_FLOOR = 1e-6        # floor of the attenuation denominator c0 + c1 d + c2 d^2
FLOAT64_TINY = 1e-300     # a float64 divisor floor where only "not zero" matters
SINGULAR_SCALE = 1e-12    # a mesh file node's zero scale, as a fraction of its largest, when it turns normals
POW_FLOOR = 1e-12         # the scan-line engine computes no highlight below it (pow_cut = POW_FLOOR^(1/n))

# --- counts on the command line ---------------------------------------------------
MAX_REPEATS = 1000        # timed rounds (bench, claims): 31 take minutes; 1000 a working day
MAX_COUNT = 1_000_000     # any other count (--frames, --layers)
BENCH_REPEATS = 15        # bench's and advise's default timed rounds: medians steady to a few % on llvmpipe

# --- the Python API's GL contexts (docs/api.md) --------------------------------
# Contexts of closed renderers kept for the next ones (~0.5 MB each on llvmpipe): making
# and freeing an EGL context leaks ~55 KB in the driver, so 1500 renderers stay flat.
IDLE_CONTEXTS = 4

# --- pa.show (output/pictures.py) ----------------------------------------------
SHOW_WAIT_S = 2.0         # xdg-open / open that fails (no viewer for the display) exits within this
SHOWN_PICTURES = 8        # pictures kept in the temp folder for viewers still reading them

# --- PNG files (output/images.py) -----------------------------------------------
# zlib's level for every PNG written: 3, the smallest files of its fast levels (1-3); 4 and
# up search longer matches and take twice the time for ~25% smaller files
# (docs/benchmarks.md: PNG encoding).
PNG_DEFLATE_LEVEL = 3
# Values encoded to 8 bits at a time: the pass's temporaries (~17 bytes a value) stay in cache.
ENCODE_CHUNK_VALUES = 1 << 16
PNG_CHUNK_BYTES = 1 << 30   # IDAT data per chunk: a chunk's length field holds at most 2^31 - 1

# --- viewer --------------------------------------------------------------------
ERROR_BLOCK = 16          # the viewer's max-error pass reduces BLOCK x BLOCK pixels per texel

# Passed to every GLSL program as #defines (float literals keep GLSL's float type).
GLSL_DEFINES = {
    "TINY2": repr(TINY2), "TINY_DIST2": repr(TINY_DIST2), "TINY": repr(TINY),
    "ATTEN_FLOOR": repr(ATTEN_FLOOR), "BLOCK": str(ERROR_BLOCK),
}

# --- input budgets (docs/benchmarks.md: where each number was measured) ----------
# A scene file is a few hundred bytes; 1 MiB leaves room for comments and still
# parses in milliseconds.
MAX_SCENE_BYTES = 1 << 20
# tomllib's time and memory grow with the square of a dotted key's parts
# (30000 parts: 5 GB); the deepest key a scene needs has 3.
MAX_KEY_PARTS = 16
# A mesh file is read whole by trimesh before its triangles can be counted, at
# ~630 bytes of peak memory a triangle (a plain OBJ streamed by obj_reader.py:
# ~70); an OBJ with normals is ~77 bytes of text a triangle: 384 MiB is an OBJ
# of ~5M triangles, the triangle budget below.
MAX_MESH_FILE_BYTES = 384 << 20
MAX_IMAGE_FILE_BYTES = 256 << 20   # a texture image file (read whole, then decoded)
PLY_HEADER_BYTES = 64 << 10  # a PLY header is read this far for its checks
OBJ_CHUNK_BYTES = 4 << 20    # the plain-OBJ reader's piece of the file: its text never held whole
# Triangles in one mesh, checked before a primitive is built and after a file is
# parsed. Past the parse a triangle costs ~90 bytes at peak (1M -> 3M triangles
# at 1280x720: 281 -> 454 MiB, docs/benchmarks.md), so 5M stay well under 1 GB.
MAX_TRIANGLES = 5_000_000
MESH_BYTES_PER_TRIANGLE = 200
# Pixels of one frame, from the memory each command holds per pixel (measured,
# docs/benchmarks.md): render keeps a float32 RGBA colour buffer, a depth
# buffer and the 8-bit picture; compare also keeps the float64 reference and
# one image, difference and FLIP map per method.
FRAME_MEMORY_BUDGET = 4 << 30
RENDER_BYTES_PER_PIXEL = 28
# the scan-line engine: its (H, W, 4) output in the state's dtype, a float32 copy,
# the visible-triangle ids and the 8-bit picture (float64: 32 + 16 + 4 + 4)
SCANLINE_RENDER_BYTES_PER_PIXEL = 56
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

# --- golden pictures (pyrender_app.testing; docs/testing.md: choosing tolerances) ---
# The default max_abs, when a check names no tolerance: half an 8-bit step. Measured on the
# demo, an exact method differs from its float64 twin by <= 1.4e-5 on llvmpipe (320x240),
# and from softpipe (a second GL) by <= 6.9e-4 pixel by pixel, 3.7e-4 within GOLDEN_SHIFT.
GOLDEN_MAX_ABS = 2e-3
# Where two GLs place an edge differently (a pixel centre on an edge falls to the far surface
# on one: 0.25 at 1 of 7004 pixels at 160x120), a pixel may take any value within the range
# of the other image's pixels this close to it.
GOLDEN_SHIFT = 1
MAX_GOLDEN_SHIFT = 3

# --- batch (docs/batch.md) ----------------------------------------------------------
# A jobs file is read whole and validated before any job runs: one job is ~200 bytes,
# so 256 MiB is ~1M jobs, their checks a few seconds.
MAX_JOBS_BYTES = 256 << 20
# A job's name is the stem of its files: with ".depth.npy" and the temp file's
# prefix and suffix (atomic.py, ~20 bytes) it stays under a file system's 255.
MAX_JOB_NAME_BYTES = 200
# Scenes a batch worker keeps loaded (its most recent): jobs come grouped by scene,
# so one is the common case; two let a worker on a shared cluster alternate.
BATCH_SCENES_KEPT = 2
# A job whose worker process died (a crash, the OOM killer) is run again this many
# times, each time in a fresh worker, before it is recorded as failed.
BATCH_RETRIES = 1
# Off a terminal, one progress line on stderr this often (seconds).
BATCH_PROGRESS_SECONDS = 5.0
