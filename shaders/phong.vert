// Vertex stage. The program is "#version 330 core" + core::glslDefines(key) +
// phongshading.glsl + this file (ui::GlRenderer assembles it).
// Positions go to clip space through modelViewProjection (multiplied in double on the CPU);
// world-space position and normal go on to the fragment stage. INTERP_GOURAUD evaluates the
// equation here, per vertex, and hands the fragment stage the linear (unclamped) colour of
// the selected term.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
#ifdef HAS_TEXTURES
layout(location = 2) in vec2 texCoord;  // CONTRACT §6 (u, v); (0, 0) for a mesh without them
out vec2 uv;
#endif

uniform mat4 modelMatrix;
uniform mat4 modelViewProjection;
uniform mat3 normalMatrix;
// BAKED_EYE (core::glslBakedEye): the camera position as a constant, like the lights and the
// material (phongshading.glsl); the program without it draws while the camera moves.
#ifdef BAKED_EYE
const vec3 eye = BAKED_EYE;
#else
uniform vec3 eye;
#endif

// The same clip position in every variant: a receiver drawn by the shadowed program inside its
// shadow footprint and by the plain one outside it (GlRenderer::drawObjects) relies on equal
// depths to keep each pixel once.
invariant gl_Position;

out vec3 worldPosition;
out vec3 worldNormal;
#if defined(INTERP_GOURAUD) && !defined(TERM_VISIBILITY)
// Centroid: under multisampling a pixel the triangle covers in part takes its colour inside
// the triangle, as the CPU's samples do, not extrapolated to the pixel's centre beyond the
// edge (below 0 at a dark limb, which the linear mean of CONTRACT §3 keeps). One sample a
// pixel: the centre, as before.
#ifdef HAS_TEXTURES
// The terms apart: the maps scale the diffuse and specular ones per pixel (CONTRACT §6).
centroid out vec3 vertexAmbient;
centroid out vec3 vertexDiffuse;
centroid out vec3 vertexSpecular;
#else
centroid out vec3 vertexColor;  // the visibility view is per pixel under every interpolation
#endif
#endif

void main()
{
    worldPosition = (modelMatrix * vec4(position, 1.0)).xyz;
    worldNormal = normalMatrix * normal;
#ifdef HAS_TEXTURES
    uv = texCoord;
#endif
#if defined(INTERP_GOURAUD) && !defined(TERM_VISIBILITY)
#ifdef HAS_TEXTURES
    Terms t = shade(worldPosition, worldNormal, eye - worldPosition);
    vertexAmbient = t.ambient;
    vertexDiffuse = t.diffuse;
    vertexSpecular = t.specular;
#else
    vertexColor = selectTerm(shade(worldPosition, worldNormal, eye - worldPosition));
#endif
#endif
    gl_Position = modelViewProjection * vec4(position, 1.0);
}
