// Fragment stage (see phong.vert for how the program is assembled).
//   INTERP_PHONG:   normal interpolated (turned to the side of its triangle the eye sees),
//                   the equation per pixel.
//   INTERP_FLAT:    one normal per face: the geometric normal cross(dFdx p, dFdy p) of the
//                   triangle's plane (exact for a plane, no duplicated vertices needed), the
//                   equation per pixel with that normal; faceForward makes its sign irrelevant.
//   INTERP_GOURAUD: the linear colour from the vertices, interpolated; clamp and encode here,
//                   per pixel, so that interpolation happens in linear light as in the CPU's
//                   reference (clamping per vertex would flatten highlights further).
in vec3 worldPosition;
in vec3 worldNormal;
#if defined(INTERP_GOURAUD) && !defined(TERM_VISIBILITY)
#ifdef HAS_TEXTURES
centroid in vec3 vertexAmbient;  // centroid: phong.vert says why
centroid in vec3 vertexDiffuse;
centroid in vec3 vertexSpecular;
#else
centroid in vec3 vertexColor;
#endif
#endif
#ifdef HAS_TEXTURES
// CONTRACT §6, the twin of core::textureAt and core::materialAt (core/model/texturelookup.h),
// in the fragment stage (it takes derivatives). The texture's rows are the image's, top row
// first, so GL's t is 1 − v; GL_REPEAT wraps; the texels are decoded before they are filtered
// (GL_SRGB8 under "srgb"). The filter (ui::RenderOptions::TextureFilter) stands for the CPU's
// mean of exact bilinear lookups over --samples; docs/tradeoff.md measures how closely. An
// object without a map samples a white texel (T = 1). Each map is bound twice: `kdMap` with
// the chosen filter, `kdMapNear` trilinear; where the map is magnified (a pixel spans at most
// one texel) the second is read, since Mesa llvmpipe's anisotropic filter rings there
// (docs/tradeoff.md, "Texture filtering"), and anisotropy has nothing to do at magnification.
in vec2 uv;
uniform sampler2D kdMap;
uniform sampler2D ksMap;
uniform sampler2D kdMapNear;
uniform sampler2D ksMapNear;

vec3 textureAt(sampler2D map, sampler2D near, vec2 uv)
{
    vec2 st = vec2(uv.x, 1.0 - uv.y);
    vec2 dx = dFdx(st), dy = dFdy(st);
    vec2 size = vec2(textureSize(map, 0));
    bool magnified = max(dot(dx * size, dx * size), dot(dy * size, dy * size)) <= 1.0;
    return magnified ? textureGrad(near, st, dx, dy).rgb : textureGrad(map, st, dx, dy).rgb;
}

// k_d(p) = kd ⊙ T_kd(p), k_s(p) = ks ⊙ T_ks(p): the diffuse and specular terms are linear in
// kd and ks, so the terms made with kd and ks are scaled by T.
Terms materialAt(Terms t, vec2 uv)
{
    t.diffuse *= textureAt(kdMap, kdMapNear, uv);
    t.specular *= textureAt(ksMap, ksMapNear, uv);
    return t;
}
#define MAPPED(t) materialAt(t, uv)
#else
#define MAPPED(t) t
#endif

// BAKED_EYE (core::glslBakedEye): the camera position as a constant, like the lights and the
// material (phongshading.glsl); the program without it draws while the camera moves.
#ifdef BAKED_EYE
const vec3 eye = BAKED_EYE;
#else
uniform vec3 eye;
#endif
#if defined(TERM_AMBIENT) || defined(TERM_DIFFUSE) || defined(TERM_SPECULAR)
// The term views' exposure (ui::RenderOptions::termExposure): scaled before clamping.
uniform float exposure;
#endif

#ifdef ACCUMULATE
uniform float accumWeight;
#endif

out vec4 fragColor;

void main()
{
#if defined(TERM_VISIBILITY)
    // V as a grey, per pixel under every interpolation (V is not interpolated by the CPU
    // either); n as the lit views take it: the face's normal (flat), else the interpolated
    // one on the side of its triangle the eye sees.
    vec3 v = safeNormalize(eye - worldPosition);
    vec3 g = cross(dFdx(worldPosition), dFdy(worldPosition));
#if defined(INTERP_FLAT)
    vec3 n = faceForward(safeNormalize(g), v);
#else
    vec3 n = safeNormalize(worldNormal);
    vec3 side = dot(g, g) > 0.0 ? faceForward(g, v) : v;
    n = dot(n, side) < 0.0 ? -n : n;
#endif
    vec3 color = vec3(visibilityView(worldPosition, n));
#elif defined(INTERP_GOURAUD) && defined(HAS_TEXTURES)
    vec3 color = selectTerm(MAPPED(Terms(vertexAmbient, vertexDiffuse, vertexSpecular)));
#elif defined(INTERP_GOURAUD)
    vec3 color = vertexColor;
#elif defined(INTERP_FLAT)
    vec3 faceNormal = cross(dFdx(worldPosition), dFdy(worldPosition));
    vec3 color = selectTerm(MAPPED(shade(worldPosition, faceNormal, eye - worldPosition)));
#else
    // Two-sided lighting on a mesh: the side is the triangle's, not the interpolated normal's.
    // Near a tessellated silhouette the interpolated normal of a triangle that faces the eye
    // can point away from it; flipping it by n·v (shade()) would light the dark limb from
    // behind (bright dots). So the triangle's own facing decides: g, the normal of its plane
    // turned to the eye (exact for a plane; it agrees with gl_FrontFacing whenever the
    // winding agrees with the vertex normals, which imported models do not promise), and the
    // interpolated normal is flipped to g's side. A degenerate g (no area on screen) falls
    // back to the flip by n·v.
    vec3 v = unitVector(eye - worldPosition);
    vec3 n = unitVector(worldNormal);
#ifdef SIDE_BY_WINDING
    // The vertex normals of the triangles drawn lie on one side of them (core::normalSide;
    // GlRenderer draws the few that do not without this define) and GlRenderer made that side
    // the front face: an interpolated normal, a blend of its triangle's three, lies on that
    // side too, so the triangle's facing is gl_FrontFacing (no derivatives, no degenerate case).
    n = gl_FrontFacing ? n : -n;
#else
    vec3 g = cross(dFdx(worldPosition), dFdy(worldPosition));
    vec3 side = dot(g, g) > 0.0 ? faceForward(g, v) : v;
    n = dot(n, side) < 0.0 ? -n : n;
#endif
    vec3 color = selectTerm(MAPPED(shadeFacing(worldPosition, n, v)));
#endif
#if defined(TERM_AMBIENT) || defined(TERM_DIFFUSE) || defined(TERM_SPECULAR)
    color *= exposure;
#endif
#ifdef ACCUMULATE
    // One of the passes over points of a finite light (ui::GlRenderer::renderToImage): the
    // linear colour, weighted and summed by blending; clamped and encoded after the last.
    fragColor = vec4(color, 1.0) * accumWeight;
#else
    fragColor = vec4(encodeOutput(color), 1.0);
#endif
}
