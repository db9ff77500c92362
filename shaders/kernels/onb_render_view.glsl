// onb_render_view.glsl — the push constants shared by onb_render.vert and
// onb_render.frag (`onb render`): an orthographic camera and one directional
// light, all in world space. Not part of the public include.
#ifndef ONB_RENDER_VIEW_GLSL
#define ONB_RENDER_VIEW_GLSL

layout(push_constant) uniform View {
    vec4 right;   // xyz: world direction of image +x; w: the sphere's radius in NDC
    vec4 up;      // xyz: world direction of image up (Vulkan's framebuffer y runs down)
    vec4 forward; // xyz: the camera's viewing direction (into the scene)
    vec4 light;   // xyz: unit direction towards the light; w: its irradiance
    uint width;   // of the image, to index the per-pixel record
} view;

#endif // ONB_RENDER_VIEW_GLSL
