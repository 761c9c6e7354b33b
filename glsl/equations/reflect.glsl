// Eq. 9: R = 2N'(L.N') - L, with N' of unit length. Returns R.V.
float eq09_reflect_dot(vec3 Nu, vec3 L, vec3 V) {
    vec3 R = 2.0 * Nu * dot(L, Nu) - L;
    return dot(R, V);
}
