// What the framework feeds every surface shader (framework/shaders/cg/README.md).
// Included by the framework's shaders and by yours: do not redeclare these.
#include "cg/constants.glsl"
#include "cg/material.glsl"

// CG_UNIFORM is "uniform", except when the grader runs your functions and shaders one
// input at a time (CG_PROBE): then these are plain globals it sets for each input.
#ifdef CG_PROBE
#define CG_UNIFORM
#else
#define CG_UNIFORM uniform
#endif

CG_UNIFORM mat4 uModel;           // object to world
CG_UNIFORM mat4 uView;            // world to camera
CG_UNIFORM mat4 uProjection;      // camera to clip
CG_UNIFORM mat4 uViewProjection;  // world to clip: uProjection * uView
CG_UNIFORM mat3 uNormalMatrix;    // inverse transpose of uModel's upper 3x3: normals to world
CG_UNIFORM vec3 uCameraPosition;  // the eye, in world space
CG_UNIFORM vec3 uAmbient;         // ambient radiance L_a (the ambient term is ka * L_a)
CG_UNIFORM vec3 uBackground;
CG_UNIFORM Material uMaterial;

// Lights, in world space. Loop to CG_NUM_POINT_LIGHTS and CG_NUM_DIR_LIGHTS: the
// framework compiles the scene's counts in (so loops unroll and unused code vanishes);
// in the "uber-shader" it compares against (CG_DYNAMIC), they are uniforms.
#ifdef CG_DYNAMIC
CG_UNIFORM int uPointLightCount;
CG_UNIFORM int uDirLightCount;
#endif
#ifdef CG_PROBE
int uReflectionModel;  // cg/brdf_dispatch.glsl's uniform, set for each input
#endif
CG_UNIFORM vec3 uPointLightPosition[CG_POINT_LIGHT_CAPACITY];
CG_UNIFORM vec3 uPointLightIntensity[CG_POINT_LIGHT_CAPACITY];  // radiant intensity I, W/sr
CG_UNIFORM vec3 uDirLightDirection[CG_DIR_LIGHT_CAPACITY];      // L: unit, towards the light
CG_UNIFORM vec3 uDirLightIrradiance[CG_DIR_LIGHT_CAPACITY];     // E on a surface facing the light, W/m^2
