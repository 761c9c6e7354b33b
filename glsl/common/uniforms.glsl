// Material, camera and lights. Only what the scene calls for is declared.
uniform vec3 u_color;            // C: diffuse and ambient albedo
uniform float u_ka;
#if STAGE_NEEDS_DIFFUSE
uniform float u_kd;
#endif
#if USE_SPECULAR && STAGE_NEEDS_SPECULAR
uniform vec3 u_specular_color;
uniform float u_ks;
uniform float u_shininess;       // n of Eq. 1
#endif
#if STAGE_NEEDS_VIEW
uniform vec3 u_view_dir;         // v = normalize(E - T): V of an infinite viewer, axis of Eq. 38
#define INFINITE_VIEW u_view_dir
#else
#define INFINITE_VIEW vec3(0.0)   // this stage computes no highlight: V is unused
#endif

#if NUM_DIR_LIGHTS > 0 && STAGE_LIGHTS
uniform vec3 u_dir_L[NUM_DIR_LIGHTS];         // -normalize(direction): toward the light
uniform vec3 u_dir_radiance[NUM_DIR_LIGHTS];  // intensity * color
#endif
#if NUM_POINT_LIGHTS > 0 && (STAGE_LIGHTS || STAGE_POSITIONAL_VARYINGS)
uniform vec3 u_point_pos[NUM_POINT_LIGHTS];   // F - E (camera-relative)
#endif
#if NUM_POINT_LIGHTS > 0 && STAGE_LIGHTS
uniform vec3 u_point_radiance[NUM_POINT_LIGHTS];
#if USE_ATTENUATION
uniform vec3 u_point_atten[NUM_POINT_LIGHTS]; // c0, c1, c2
#endif
#endif
#if NUM_SPOT_LIGHTS > 0 && (STAGE_LIGHTS || STAGE_POSITIONAL_VARYINGS)
uniform vec3 u_spot_pos[NUM_SPOT_LIGHTS];     // F - E
#endif
#if NUM_SPOT_LIGHTS > 0 && STAGE_LIGHTS
uniform vec3 u_spot_S[NUM_SPOT_LIGHTS];       // S = -normalize(direction)
uniform float u_spot_exponent[NUM_SPOT_LIGHTS];
uniform vec3 u_spot_radiance[NUM_SPOT_LIGHTS];
#if USE_ATTENUATION
uniform vec3 u_spot_atten[NUM_SPOT_LIGHTS];
#endif
#endif
