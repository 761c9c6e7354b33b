// Feature switches. A specialized program has each feature compiled in or
// out (#if); the "uber" program (UBER = 1) compiles every feature in and
// switches it with a uniform. Tests render both and compare.
#if UBER
uniform int u_dir_count;
uniform int u_point_count;
uniform int u_spot_count;
uniform bool u_specular_on;
uniform bool u_atten_on;
uniform bool u_local_viewer_on;
#define DIR_COUNT u_dir_count
#define POINT_COUNT u_point_count
#define SPOT_COUNT u_spot_count
#define SPECULAR_ON u_specular_on
#define ATTEN_ON u_atten_on
#define LOCAL_VIEWER_ON u_local_viewer_on
#else
#define DIR_COUNT NUM_DIR_LIGHTS
#define POINT_COUNT NUM_POINT_LIGHTS
#define SPOT_COUNT NUM_SPOT_LIGHTS
#define SPECULAR_ON true
#define ATTEN_ON true
#define LOCAL_VIEWER_ON true
#endif
