// Fragment stage (see phong.vert for how the program is assembled).
//   INTERP_PHONG:   normal interpolated, the equation per pixel.
//   INTERP_FLAT:    one normal per face: the geometric normal cross(dFdx p, dFdy p) of the
//                   triangle's plane (exact for a plane, no duplicated vertices needed), the
//                   equation per pixel with that normal; faceForward makes its sign irrelevant.
//   INTERP_GOURAUD: the linear colour from the vertices, interpolated; clamp and encode here,
//                   per pixel, so that interpolation happens in linear light as in the CPU's
//                   reference (clamping per vertex would flatten highlights further).
in vec3 worldPosition;
in vec3 worldNormal;
#ifdef INTERP_GOURAUD
in vec3 vertexColor;
#endif

uniform vec3 eye;

out vec4 fragColor;

void main()
{
#if defined(INTERP_GOURAUD)
    vec3 color = vertexColor;
#elif defined(INTERP_FLAT)
    vec3 faceNormal = cross(dFdx(worldPosition), dFdy(worldPosition));
    vec3 color = selectTerm(shade(worldPosition, faceNormal, eye - worldPosition));
#else
    vec3 color = selectTerm(shade(worldPosition, worldNormal, eye - worldPosition));
#endif
    fragColor = vec4(encodeOutput(color), 1.0);
}
